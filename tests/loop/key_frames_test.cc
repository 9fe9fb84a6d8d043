// The scorer's key frames at events: intent onset, attention gained, switched (an identity
// switch when both heads are the same person) and lost, and a head that counted as a person
// gone, each captioned in the report.

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "heed/loop/scorer.h"
#include "heed/tracker/tracker.h"

namespace heed::loop {
namespace key_frames_test {

using ::testing::HasSubstr;
using ::testing::Not;

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

HeadReport Head(int id) {
  HeadReport h;
  h.id = id;
  h.face_rect_px = cv::Rect(100, 80, 30, 40);
  h.p_PoH_P_mm = Eigen::Vector3d(0, 0, 2000);
  h.p_LoH_L_mm = Eigen::Vector3d(0, 0, 2000);
  return h;  // since_face_s 0: counts as a person
}

TEST(KeyFramesTest, EventsAreCaptionedAndSpaced) {
  const scenes::Scenario s = scenes::ParseScenario(
      "name: events\nduration_s: 5\nframe_rate_hz: 2\npeople:\n  - {id: 1, intent: [[1, 5]]}\n",
      "events.yaml");
  const std::filesystem::path out = std::filesystem::path(testing::TempDir()) / "key_frames";
  std::filesystem::remove_all(out);
  ScorerOptions o;
  o.out_dir = out.string();
  o.frames_total = 10;
  o.key_frames = 0;  // events only
  o.event_key_frames = 8;
  ScorerSink sink(s, TrackerParams{}, Eigen::Isometry3d::Identity(), o);
  StereoFrame frame;
  frame.left_bgr = cv::Mat(240, 320, CV_8UC3, cv::Scalar::all(40));
  const TrackerDebugImages debug;
  Timing timing;
  for (int i = 0; i < 10; ++i) {
    io::FrameTruth truth;
    truth.t_s = 0.5 * i;
    // Person 1 stands where heads 5 and 6 are (2 m ahead): both are person 1.
    truth.people.push_back({1,
                            truth.t_s >= 1.0,
                            true,
                            1.0,
                            cv::Rect2d(100, 80, 30, 40),
                            {},
                            Eigen::Vector3d(0, 0, 2000)});
    TrackerOutput output;
    output.timestamp_s = truth.t_s;
    if (i >= 2 && i < 6) output.heads.push_back(Head(5));  // head 5 from frame 3 to frame 6
    if (i >= 5 && i < 8) output.heads.push_back(Head(6));
    if (i >= 4 && i < 6) output.interested_id = 5;  // gained at frame 5
    if (i >= 6 && i < 8) output.interested_id = 6;  // switched at frame 7, lost at frame 9
    frame.timestamp_s = truth.t_s;
    sink.OnFrame({i, frame, output, debug, &truth});
    timing.source_ms.Add(1.0);
    timing.tracker_ms.Add(1.0);
  }
  sink.Finish(timing);
  const std::string html = ReadFile(out / "report.html");
  EXPECT_THAT(html, HasSubstr("<figcaption>1.00 s, frame 3: intent onset: person 1</figcaption>"));
  EXPECT_THAT(html,
              HasSubstr("<figcaption>2.00 s, frame 5: attention gained: head 5</figcaption>"));
  EXPECT_THAT(html, HasSubstr("frame 7: attention switched: head 5 to 6 (both on person 1: an "
                              "identity switch); head 5 lost"));
  EXPECT_THAT(html, HasSubstr("frame 9: attention lost: head 6; head 6 lost"));
  EXPECT_THAT(html, Not(HasSubstr("frame 1<")));  // nothing happened at the first frame
  std::filesystem::remove_all(out);
}

}  // namespace key_frames_test
}  // namespace heed::loop
