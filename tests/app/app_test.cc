// The application's pieces: shards, the synthetic sequence through the tracker, and
// live-with-recording then replay giving the identical tracker outputs.

#include <atomic>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "heed/app/batch.h"
#include "heed/app/devices.h"
#include "heed/app/export_mcap.h"
#include "heed/app/live.h"
#include "heed/app/replay.h"
#include "heed/app/run.h"
#include "heed/app/run_summary.h"
#include "heed/app/synthetic_sequence.h"
#include "heed/io/session.h"
#include "source_tree.h"
#include "temp_files.h"

namespace heed::app {
namespace app_test {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

using testing::ReadFile;
using testing::TempDir;

// RunTrack's options for a session's rig, the default parameters and no callbacks.
TrackOptions TrackInto(const io::SessionReader& reader, std::int64_t frames,
                       const std::string& out_dir) {
  TrackOptions o;
  o.total_frames = frames;
  o.rig = reader.info().rig;
  o.out_dir = out_dir;
  return o;
}

TEST(AppTest, ParseShard) {
  int k = -1, n = -1;
  ParseShard("2/5", &k, &n);
  EXPECT_EQ(k, 2);
  EXPECT_EQ(n, 5);
  for (const char* bad : {"5/5", "-1/3", "1/0", "a/b", "1", "1/2x"}) {
    try {
      ParseShard(bad, &k, &n);
      FAIL() << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr("expected K/N with 0 <= K < N"));
    }
  }
}

TEST(AppTest, ShardsPartitionTheScenarios) {
  BatchOptions o;
  o.paths = {heed::test::SourceDir() + "/scenes"};
  const std::vector<std::string> all = ListScenarios(o);
  ASSERT_GE(all.size(), 12u);
  std::multiset<std::string> seen;
  for (int k = 0; k < 3; ++k) {
    o.shard_index = k;
    o.shard_count = 3;
    for (const auto& s : ListScenarios(o)) seen.insert(s);
  }
  EXPECT_EQ(seen, std::multiset<std::string>(all.begin(), all.end()));
  o.paths = {"/nonexistent.txt"};
  EXPECT_THROW(ListScenarios(o), std::invalid_argument);
}

TEST(AppTest, SummaryTableShowsBoxAndCentreMetrics) {
  BatchRow ok;
  ok.scenario = "scenes/default.yaml";
  ok.metrics = nlohmann::json::parse(R"({"tracking": {"clear": {"mota": -0.8214}},
      "tracking_3d": {"clear": {"mota": 0.912}, "identity": {"idf1": 0.9404}},
      "interest": {"f1": 0.6461}, "timing": {"realtime_factor": 5.33}})");
  BatchRow bad;
  bad.scenario = "scenes/broken.yaml";
  bad.seed = "3";
  bad.exit_code = 2;
  const std::string md = SummaryMarkdown({ok, bad});
  EXPECT_THAT(md,
              HasSubstr("| scenario | seed | result | MOTA | IDF1 | HOTA | 3D MOTA | 3D IDF1 |"));
  EXPECT_THAT(md, HasSubstr("| default | - | pass | -0.821 | - | - | 0.912 | 0.940 | 0.646 |"));
  EXPECT_THAT(md, HasSubstr("| 5.3 |\n"));
  EXPECT_THAT(md, HasSubstr("| broken | 3 | bad input | - |"));
}

// The synthetic visitor (a face photo on a head at 1.8 m) is found and judged interested once
// they stand still, and two runs give the same bytes.
TEST(AppTest, SyntheticSequenceIsTrackedDeterministically) {
  const fs::path dir = TempDir("synthetic");
  SyntheticSequenceOptions o;
  o.duration_s = 6.0;
  o.frame_rate_hz = 15.0;
  ASSERT_EQ(WriteSyntheticSequence((dir / "seq").string(), o), 90);
  TrackResult first, second;
  {
    io::SessionReader reader((dir / "seq").string());
    first = RunTrack(reader, TrackInto(reader, 90, (dir / "a").string()));
  }
  {
    io::SessionReader reader((dir / "seq").string());
    second = RunTrack(reader, TrackInto(reader, 90, (dir / "b").string()));
  }
  EXPECT_EQ(first.summary.frames, 90);
  EXPECT_GT(first.summary.frames_with_heads, 45);
  EXPECT_GT(first.summary.frames_interested, 0);
  EXPECT_EQ(first.summary.distinct_ids, second.summary.distinct_ids);
  EXPECT_EQ(ReadFile(dir / "a" / "outputs.jsonl"), ReadFile(dir / "b" / "outputs.jsonl"));
  EXPECT_EQ(ReadFile(dir / "a" / "tracks.txt"), ReadFile(dir / "b" / "tracks.txt"));
  fs::remove_all(dir);
}

// heed live with --record, then heed replay on the recording: the identical tracker outputs.
TEST(AppTest, RecordThenReplayGivesIdenticalOutputs) {
  const fs::path dir = TempDir("record");
  SyntheticSequenceOptions o;
  o.duration_s = 3.0;
  o.frame_rate_hz = 10.0;
  WriteSyntheticSequence((dir / "seq").string(), o);
  std::atomic<bool> stop{false};
  LiveOptions live;
  live.out_dir = (dir / "live").string();
  live.record_dir = (dir / "recorded").string();
  live.calibration_path = (dir / "stereo.yml").string();
  std::ofstream(live.calibration_path) << "%YAML:1.0\nsize: [320, 240]\n";
  io::SessionReader source((dir / "seq").string());
  const LiveSummary s = RunLive(source, nullptr, live, stop);
  EXPECT_EQ(s.frames, 30);
  EXPECT_EQ(ReadFile(dir / "recorded" / "calibration.yml"), "%YAML:1.0\nsize: [320, 240]\n");
  EXPECT_EQ(s.frames_recorded, 30);
  EXPECT_EQ(s.ended_because, loop::EndReason::kEndOfStream);
  EXPECT_EQ(s.message, "end of stream");
  io::SessionReader replay((dir / "recorded").string());
  RunTrack(replay, TrackInto(replay, 30, (dir / "replay").string()));
  const std::string a = ReadFile(dir / "live" / "outputs.jsonl");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, ReadFile(dir / "replay" / "outputs.jsonl"));
  fs::remove_all(dir);
}

// A camera that fails mid-run ends the run with its message; what was recorded is kept, and
// the pan/tilt is stopped.
class FailingCamera final : public StereoCamera {
 public:
  explicit FailingCamera(StereoCamera* inner) : inner_(inner) {}
  bool Grab(StereoFrame* f) override {
    if (++grabs_ > 5) throw std::runtime_error("megadcs:0001: camera disappeared");
    return inner_->Grab(f);
  }
  CameraModel Model() const override { return inner_->Model(); }
  std::string Describe() const override { return "failing"; }

 private:
  StereoCamera* inner_;
  int grabs_ = 0;
};

class RecordingPanTilt final : public PanTiltUnit {
 public:
  PanTiltLimits Limits() const override { return {}; }
  PanTiltState Read() override { return {}; }
  MoveResult MoveTo(double p, double t) override { return {p, t, false}; }
  void Stop() noexcept override { ++stops; }
  std::string Describe() const override { return "fake"; }
  int stops = 0;
};

TEST(AppTest, DeviceErrorEndsRunKeepsRecordingAndStopsPanTilt) {
  const fs::path dir = TempDir("failing");
  SyntheticSequenceOptions o;
  o.duration_s = 1.0;
  o.frame_rate_hz = 10.0;
  WriteSyntheticSequence((dir / "seq").string(), o);
  io::SessionReader source((dir / "seq").string());
  FailingCamera camera(&source);
  RecordingPanTilt pantilt;
  std::atomic<bool> stop{false};
  LiveOptions live;
  live.out_dir = (dir / "live").string();
  live.record_dir = (dir / "recorded").string();
  const LiveSummary s = RunLive(camera, &pantilt, live, stop);
  EXPECT_EQ(s.frames, 5);
  EXPECT_EQ(s.ended_because, loop::EndReason::kDeviceError);
  EXPECT_THAT(s.message, HasSubstr("camera disappeared"));
  EXPECT_EQ(pantilt.stops, 1);
  EXPECT_EQ(io::SessionReader((dir / "recorded").string()).frame_count(), 5u);
  fs::remove_all(dir);
}

// What `heed run` prints: the headline metrics, each expectation's verdict and value, and the
// stopped line only when stopped.
TEST(AppTest, RunSummaryNamesEachExpectationsVerdict) {
  RunResult r;
  r.frames = 120;
  r.metrics = nlohmann::json::parse(R"({"scenario": "default", "seeds": [1, 2],
      "tracking": {"clear": {"mota": 0.5}, "identity": {"idf1": 0.25}, "hota": {"hota": 0.125}},
      "interest": {"f1": 1.0}, "timing": {"realtime_factor": 6.04},
      "expectations": [
        {"metric": "interest.f1", "comparison": ">=", "threshold": 0.8, "value": 1.0, "pass": true,
         "outcome": "PASS"},
        {"metric": "tracking.clear.mota", "comparison": ">=", "threshold": 0.7, "value": 0.5,
         "pass": false, "outcome": "FAIL", "scope": "person 2"},
        {"metric": "centring.centred_fraction", "comparison": ">=", "threshold": 0.9,
         "value": null, "pass": false, "known_failure": "issue 3", "outcome": "KNOWN FAILURE"}]})");
  std::string text = RunSummaryText(r, "out/x");
  EXPECT_THAT(text, HasSubstr("default: 120 frames, MOTA 0.500, IDF1 0.250, HOTA 0.125, "
                              "interest F1 1.000, 6.0x realtime\n"));
  EXPECT_THAT(text, HasSubstr("(medians over seeds [1,2]; each seed's outputs in out/x/seed_N/)"));
  EXPECT_THAT(text, HasSubstr("  PASS  interest.f1 >= 0.8 (measured 1.000000)\n"));
  EXPECT_THAT(text,
              HasSubstr("  FAIL  tracking.clear.mota [person 2] >= 0.7 (measured 0.500000)\n"));
  EXPECT_THAT(text, HasSubstr("  KNOWN FAILURE  centring.centred_fraction >= 0.9 (measured none)"));
  EXPECT_THAT(text, HasSubstr("report: out/x/report.html\n"));
  EXPECT_THAT(text, Not(HasSubstr("stopped")));
  r.stopped = true;
  text = RunSummaryText(r, "out/x");
  EXPECT_THAT(text, HasSubstr("stopped after 120 frames: the metrics cover those frames only\n"));
}

TEST(AppTest, BatchCountsPassesFailuresAndErrors) {
  std::vector<BatchRow> rows(5);
  rows[1].exit_code = 1;
  rows[2].exit_code = 2;
  rows[3].exit_code = 134;  // killed by a signal
  const BatchCounts c = CountBatch(rows);
  EXPECT_EQ(c.passed, 2);
  EXPECT_EQ(c.failed, 1);
  EXPECT_EQ(c.errors, 2);
}

TEST(AppTest, LiveSummarySaysWhyAndWhere) {
  LiveSummary s;
  s.frames = 40;
  s.message = "frame limit";
  LiveOptions o;
  o.out_dir = "out/live";
  EXPECT_EQ(LiveSummaryText(s, o), "40 frames (frame limit); outputs in out/live/outputs.jsonl\n");
  o.record_dir = "out/rec";
  s.frames_recorded = 40;
  EXPECT_EQ(LiveSummaryText(s, o),
            "40 frames (frame limit); outputs in out/live/outputs.jsonl; 40 frames recorded in "
            "out/rec\n");
}

// The device names: sim and none open nothing, a simulated camera is refused with what to use
// instead, and a session camera is opened with its rig.
TEST(AppTest, DeviceOptionsOpenWhatTheNameSays) {
  EXPECT_EQ(OpenPanTiltOption("sim"), nullptr);
  EXPECT_EQ(OpenPanTiltOption("none"), nullptr);
  EXPECT_EQ(OpenLivePanTiltOption("none", [] { return 0.0; }), nullptr);
  RigGeometry rig;
  try {
    OpenCameraOption("sim", "", {}, &rig);
    FAIL() << "--camera sim accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("use `heed run SCENARIO`"));
  }
  const fs::path dir = TempDir("devices");
  SyntheticSequenceOptions o;
  o.duration_s = 0.2;
  o.frame_rate_hz = 10.0;
  WriteSyntheticSequence((dir / "seq").string(), o);
  rig.base_height_mm = -1.0;
  const auto camera = OpenCameraOption("session:" + (dir / "seq").string(), "", {}, &rig);
  ASSERT_NE(camera, nullptr);
  EXPECT_EQ(rig.base_height_mm,
            io::SessionReader((dir / "seq").string()).info().rig.base_height_mm);
  StereoFrame frame;
  EXPECT_TRUE(camera->Grab(&frame));
  const auto raw = OpenRawCameraOption("session:" + (dir / "seq").string(), "", {});
  EXPECT_TRUE(raw->Grab(&frame));
  try {
    OpenCameraOption("session:" + (dir / "missing").string(), "", {}, &rig);
    FAIL() << "a missing session accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("missing: no such session folder"));
  }
#ifdef HEED_HAVE_HARDWARE
  try {
    OpenRawCameraOption("uvc:0,1", "640by480", {});
    FAIL() << "--size 640by480 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("--size '640by480': expected WIDTHxHEIGHT"));
  }
#endif
  fs::remove_all(dir);
}

// heed export-mcap of a tracked session: every frame with the run's outputs and the session's
// ground truth; an outputs.jsonl of another length, or a run folder given as the session, is
// refused naming the file, and no half-written file is left.
TEST(AppTest, ExportMcapWritesEveryFrameAndRefusesAForeignRun) {
  const fs::path dir = TempDir("export_mcap");
  SyntheticSequenceOptions o;
  o.duration_s = 1.0;
  o.frame_rate_hz = 10.0;
  WriteSyntheticSequence((dir / "seq").string(), o);
  {
    io::SessionReader reader((dir / "seq").string());
    RunTrack(reader, TrackInto(reader, 10, (dir / "run").string()));
  }
  mcap::ExportOptions options;
  options.session_dir = (dir / "seq").string();
  options.file = (dir / "seq.mcap").string();
  options.run_dir = (dir / "run").string();
  const mcap::ExportSummary s = ExportMcap(options);
  EXPECT_EQ(s.frames, 10);
  EXPECT_EQ(s.outputs, (dir / "run" / "outputs.jsonl").string());
  EXPECT_TRUE(s.ground_truth);
  EXPECT_GT(s.messages, 10u * 3);  // at least both images and the outputs per frame
  EXPECT_GT(fs::file_size(options.file), 0u);

  // A run over a shorter session: not a run of this one.
  o.duration_s = 0.5;
  WriteSyntheticSequence((dir / "short").string(), o);
  options.session_dir = (dir / "short").string();
  options.file = (dir / "short.mcap").string();
  try {
    ExportMcap(options);
    FAIL() << "outputs of another run accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("outputs.jsonl: 10 lines, but the session"));
    EXPECT_THAT(e.what(), HasSubstr("has 5 frames: not a run of this session"));
  }
  EXPECT_FALSE(fs::exists(options.file));
  // The run's folder given as the session.
  options.session_dir = (dir / "run").string();
  options.run_dir.clear();
  try {
    ExportMcap(options);
    FAIL() << "a run folder accepted as a session";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("a run's outputs without a session (no session.json)"));
  }
  fs::remove_all(dir);
}

}  // namespace app_test
}  // namespace heed::app
