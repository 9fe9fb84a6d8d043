// The scorer's end-of-run outputs as it now writes them: gt.txt and tracks.txt written frame by
// frame are the files WriteMot writes from the whole sequences; an expectation's time window is
// scored in a scope of its own, so a window over the whole run measures what the whole run does;
// HOTA's spill files are gone after the run; a file that cannot be written is named.

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "heed/loop/scorer.h"
#include "heed/scoring/mot_io.h"
#include "heed/tracker/tracker.h"

namespace heed::loop {
namespace scorer_outputs_test {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

HeadReport Head(int id, double x_mm) {
  HeadReport h;
  h.id = id;
  h.face_rect_px = cv::Rect(100 + id, 80, 30, 40);
  h.p_PoH_P_mm = Eigen::Vector3d(x_mm, 0, 2000);
  h.p_LoH_L_mm = h.p_PoH_P_mm;
  return h;  // since_face_s 0: counts as a person
}

// Two people coming and going, tracker heads that swap ids and vanish, empty frames.
struct Played {
  scoring::HeadSequence gt, tracker;
  RunResult result;
};

Played Play(const fs::path& out, int frames) {
  static const scenes::Scenario s = scenes::ParseScenario(
      "name: outputs\nduration_s: 12\nframe_rate_hz: 10\npeople:\n"
      "  - {id: 1, intent: [[1, 6]]}\n  - {id: 2}\n"
      "expect:\n"
      "  - {metric: interest.f1, op: \">=\", value: 0}\n"
      "  - {metric: interest.f1, during_s: [0, 12], op: \">=\", value: 0}\n"
      "  - {metric: tracking_3d.hota.hota, op: \">=\", value: 0}\n"
      "  - {metric: tracking_3d.hota.hota, during_s: [0, 12], op: \">=\", value: 0}\n"
      "  - {metric: tracking_3d.identity.idf1, during_s: [2, 5], op: \">=\", value: 0}\n",
      "outputs.yaml");
  ScorerOptions o;
  o.out_dir = out.string();
  o.frames_total = frames;
  o.key_frames = 1;
  o.event_key_frames = 0;
  ScorerSink sink(s, TrackerParams{}, Eigen::Isometry3d::Identity(), o);
  StereoFrame frame;
  frame.left_bgr = cv::Mat(240, 320, CV_8UC3, cv::Scalar::all(40));
  const TrackerDebugImages debug;
  Timing timing;
  Played played;
  for (int i = 0; i < frames; ++i) {
    io::FrameTruth truth;
    truth.t_s = 0.1 * i;
    std::vector<scoring::HeadObservation> gt, tracker;
    for (int id : {1, 2}) {
      if ((i + 7 * id) % 23 < 4) continue;  // out of view now and then
      const double x = id == 1 ? -300.0 : 300.0;
      const cv::Rect2d box(100 + id, 80, 30, 40);
      truth.people.push_back({id, id == 1 && truth.t_s >= 1.0 && truth.t_s < 6.0, true, 1.0, box,
                              cv::Rect2d(105 + id, 85, 20, 20), Eigen::Vector3d(x, 0, 2000)});
      gt.push_back({id, {box.x, box.y, box.width, box.height}, Eigen::Vector3d(x, 0, 2000), 1.0});
    }
    TrackerOutput output;
    output.timestamp_s = truth.t_s;
    if (i % 17 != 3) output.heads.push_back(Head(10 + (i / 40) % 2, -300.0));  // id swaps
    if (i % 5 != 0) output.heads.push_back(Head(20, 320.0));
    if (i % 29 == 0) output.heads.clear();  // empty frames
    if (i % 3 != 0 && !output.heads.empty()) output.interested_id = output.heads[0].id;
    for (const HeadReport& h : output.heads) {
      tracker.push_back({h.id,
                         {double(h.face_rect_px.x), double(h.face_rect_px.y),
                          double(h.face_rect_px.width), double(h.face_rect_px.height)},
                         h.p_PoH_P_mm,
                         1.0});
    }
    played.gt.frames.push_back(gt);
    played.tracker.frames.push_back(tracker);
    frame.timestamp_s = truth.t_s;
    sink.OnFrame({i, frame, output, debug, &truth});
    timing.source_ms.Add(1.0);
    timing.tracker_ms.Add(1.0);
  }
  played.result = sink.Finish(timing);
  return played;
}

TEST(ScorerOutputsTest, MotFilesAsTheWholeSequencesGiveThem) {
  const fs::path out = fs::path(testing::TempDir()) / "scorer_outputs_mot";
  fs::remove_all(out);
  const Played p = Play(out, 120);
  for (const auto& [name, seq] :
       {std::pair{"gt.txt", &p.gt}, std::pair{"tracks.txt", &p.tracker}}) {
    std::ostringstream whole;
    scoring::WriteMot(whole, scoring::ToMotRecords(*seq));
    EXPECT_EQ(ReadFile(out / name), whole.str()) << name;
  }
  fs::remove_all(out);
}

TEST(ScorerOutputsTest, AWindowOverTheWholeRunMeasuresTheWholeRun) {
  const fs::path out = fs::path(testing::TempDir()) / "scorer_outputs_window";
  fs::remove_all(out);
  const Played p = Play(out, 120);
  const nlohmann::json& e = p.result.metrics["expectations"];
  ASSERT_EQ(e.size(), 5u);
  ASSERT_TRUE(e[0]["value"].is_number());
  ASSERT_TRUE(e[2]["value"].is_number());
  EXPECT_EQ(e[0]["value"].get<double>(), e[1]["value"].get<double>());  // bit for bit
  EXPECT_EQ(e[2]["value"].get<double>(), e[3]["value"].get<double>());
  EXPECT_GT(e[2]["value"].get<double>(), 0.0);
  EXPECT_TRUE(e[4]["value"].is_number());
  // The run's samples are handed back after the report borrowed them.
  EXPECT_EQ(p.result.samples->size(), 120u);
  fs::remove_all(out);
}

TEST(ScorerOutputsTest, AFileThatCannotBeWrittenIsNamed) {
  const fs::path out = fs::path(testing::TempDir()) / "scorer_outputs_unwritable";
  fs::remove_all(out);
  fs::create_directories(out / "tracks.txt");  // a folder where the file goes
  try {
    Play(out, 20);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr((out / "tracks.txt").string() + ": cannot open for writing"));
  }
  EXPECT_TRUE(fs::exists(out / "metrics.json"));  // written before, as it was
  fs::remove_all(out);
}

TEST(ScorerOutputsTest, SpillFilesAreRemovedAndTheTimelineHasEveryFrame) {
  const fs::path out = fs::path(testing::TempDir()) / "scorer_outputs_spill";
  fs::remove_all(out);
  Play(out, 120);
  for (const fs::directory_entry& e : fs::directory_iterator(out)) {
    EXPECT_EQ(e.path().extension().string().find(".spill"), std::string::npos) << e.path();
  }
  std::ifstream timeline(out / "timeline.jsonl");
  std::string line;
  int lines = 0;
  while (std::getline(timeline, line)) {
    EXPECT_EQ(nlohmann::json::parse(line)["frame"].get<int>(), ++lines);
  }
  EXPECT_EQ(lines, 120);
  fs::remove_all(out);
}

TEST(ScorerOutputsTest, ASpillFileThatCannotBeWrittenIsNamed) {
  const fs::path out = fs::path(testing::TempDir()) / "scorer_outputs_spill_unwritable";
  fs::remove_all(out);
  fs::create_directories(out / ".hota-run-3d.spill");  // a folder where the spill file goes
  try {
    Play(out, 20);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr((out / ".hota-run-3d.spill").string() + ": cannot create"));
  }
  fs::remove_all(out);
}

}  // namespace scorer_outputs_test
}  // namespace heed::loop
