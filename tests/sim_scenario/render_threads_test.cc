// Rendering on two threads (the right view and the ground truth on a second OSMesa context) gives
// the bytes of one thread: the same images, ground truth and tracker outputs frame after frame
// of a closed loop, in each perception mode, with head shadows, noise and auto exposure on.
#include <filesystem>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "heed/io/frame_truth.h"
#include "heed/scenes/scenario.h"
#include "heed/sim/scenario_world.h"
#include "heed/tracker/tracker.h"
#include "source_tree.h"

namespace heed::sim {
namespace render_threads_test {

namespace fs = std::filesystem;

struct Played {
  std::vector<cv::Mat> left, right, disparity;
  std::vector<std::string> truth, commands;
  std::int64_t ahead_hits = 0, ahead_misses = 0;  // frames rendered ahead (threads 2)
};

std::string CommandText(const TrackerOutput& o) {
  std::ostringstream text;
  text << o.command.move << " " << o.command.pan_rad << " " << o.command.tilt_rad << " heads";
  for (const HeadReport& h : o.heads) text << " " << h.id;
  return text.str();
}

// The scenario closed loop (tracker commands the simulated pan/tilt) for `frames` frames.
// `nudge_every` > 0: every so many frames a small extra command as well, so that the head's
// motion changes after the next frame was rendered ahead.
Played Play(const scenes::Scenario& s, int threads, int frames, int nudge_every = 0) {
  // One folder per test and thread count: ctest runs this file's tests side by side, and each
  // removes its folder when done.
  const fs::path dir =
      fs::temp_directory_path() /
      ("heed_render_threads_" +
       std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
       std::to_string(threads));
  ScenarioCamera camera(s, dir, nullptr, threads);
  Tracker tracker(TrackerParams{}, s.rig.geometry);
  tracker.SetPanTiltLimits(camera.PanTilt().Limits());
  Played p;
  StereoFrame frame;
  for (int i = 0; i < frames && camera.Grab(&frame); ++i) {
    const TrackerOutput out = tracker.Step(frame);
    if (out.command.move) camera.PanTilt().MoveTo(out.command.pan_rad, out.command.tilt_rad);
    if (nudge_every > 0 && i % nudge_every == 0)
      camera.PanTilt().MoveTo(frame.pantilt.pan_rad + (i % 2 == 0 ? 0.01 : -0.01),
                              frame.pantilt.tilt_rad);
    p.left.push_back(frame.left_bgr.clone());
    p.right.push_back(frame.right_bgr.clone());
    p.disparity.push_back(frame.disparity_px16.clone());
    p.truth.push_back(io::ToJson(camera.LastTruth()).dump());
    p.commands.push_back(CommandText(out));
  }
  p.ahead_hits = camera.AheadHits();
  p.ahead_misses = camera.AheadMisses();
  fs::remove_all(dir);
  return p;
}

bool Same(const cv::Mat& a, const cv::Mat& b) {
  if (a.empty() || b.empty()) return a.empty() && b.empty();
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

void ExpectSame(const Played& one, const Played& two, const std::string& mode) {
  ASSERT_EQ(one.left.size(), two.left.size()) << mode;
  for (size_t i = 0; i < one.left.size(); ++i) {
    EXPECT_TRUE(Same(one.left[i], two.left[i])) << mode << " frame " << i << " left";
    EXPECT_TRUE(Same(one.right[i], two.right[i])) << mode << " frame " << i << " right";
    EXPECT_TRUE(Same(one.disparity[i], two.disparity[i])) << mode << " frame " << i;
    EXPECT_EQ(one.truth[i], two.truth[i]) << mode << " frame " << i;
    EXPECT_EQ(one.commands[i], two.commands[i]) << mode << " frame " << i;
  }
}

TEST(RenderThreadsTest, TwoThreadsGiveTheBytesOfOneInEveryMode) {
  scenes::Scenario s =
      scenes::LoadScenario(heed::test::SourceDir() + "/scenes/two_people_one_interested.yaml");
  s.seed = 2;
  s.shadows = true;
  s.rig.noise_sigma = 2.0;
  s.rig.auto_exposure = true;
  for (const std::string mode : {"full", "oracle-depth", "oracle-faces", "oracle"}) {
    s.mode = mode;
    const int frames = mode == "full" ? 40 : 8;
    const Played one = Play(s, 1, frames);
    const Played two = Play(s, 2, frames);
    ASSERT_EQ(one.left.size(), static_cast<size_t>(frames)) << mode;
    ExpectSame(one, two, mode);
    EXPECT_EQ(one.ahead_hits + one.ahead_misses, 0) << mode << ": one thread renders nothing ahead";
    EXPECT_GT(two.ahead_hits, 0) << mode << ": frames rendered ahead were used";
    if (mode == "full") {
      // The run was a closed loop that moved the head, with both people in view.
      EXPECT_NE(one.truth.front(), one.truth.back());
      EXPECT_NE(one.commands.front(), one.commands.back());
    }
  }
}

// Other scenes as they are (their own seeds, lights and people; no extra effects).
TEST(RenderThreadsTest, TwoThreadsGiveTheBytesOfOneInOtherScenes) {
  for (const std::string name : {"drinking", "fast_walker", "group_face_turn"}) {
    const scenes::Scenario s =
        scenes::LoadScenario(heed::test::SourceDir() + "/scenes/" + name + ".yaml");
    const Played one = Play(s, 1, 20);
    const Played two = Play(s, 2, 20);
    ASSERT_EQ(one.left.size(), 20u) << name;
    ExpectSame(one, two, name);
    EXPECT_EQ(two.ahead_hits + two.ahead_misses, 20) << name;  // frame 0 too, at start-up
  }
}

// Commands that change the head's motion after the next frame was rendered ahead: that frame is
// rendered again at the true pose, and the bytes stay those of one thread.
TEST(RenderThreadsTest, AFrameRenderedAheadIsRenderedAgainWhenTheHeadsMotionChanged) {
  scenes::Scenario s =
      scenes::LoadScenario(heed::test::SourceDir() + "/scenes/two_people_one_interested.yaml");
  s.seed = 3;
  s.rig.noise_sigma = 2.0;
  s.rig.auto_exposure = true;
  const Played one = Play(s, 1, 24, 3);
  const Played two = Play(s, 2, 24, 3);
  ASSERT_EQ(one.left.size(), 24u);
  ExpectSame(one, two, "nudged");
  EXPECT_GE(two.ahead_misses, 24 / 3 - 1);  // each nudge but the last frame's
  EXPECT_GT(two.ahead_hits, 0);
  EXPECT_EQ(two.ahead_hits + two.ahead_misses, 24);  // every frame was rendered ahead
}

// Frame 0 is rendered ahead while the caller goes on with its start-up: the first Grab takes
// it (the bytes of one thread, noise and auto exposure on), and a camera dropped before any
// Grab waits for that render first.
TEST(RenderThreadsTest, TheFirstFrameIsRenderedAheadAtStartUp) {
  scenes::Scenario s =
      scenes::LoadScenario(heed::test::SourceDir() + "/scenes/two_people_one_interested.yaml");
  s.seed = 2;
  s.rig.noise_sigma = 2.0;
  s.rig.auto_exposure = true;
  const Played one = Play(s, 1, 1);
  const Played two = Play(s, 2, 1);
  ASSERT_EQ(two.left.size(), 1u);
  ExpectSame(one, two, "first frame");
  EXPECT_EQ(two.ahead_hits, 1);
  EXPECT_EQ(two.ahead_misses, 0);
  const fs::path dir = fs::temp_directory_path() / "heed_render_threads_dropped";
  for (int k = 0; k < 3; ++k) {
    ScenarioCamera dropped(s, dir, nullptr, 2);
    EXPECT_EQ(dropped.AheadHits() + dropped.AheadMisses(), 0);
  }
  fs::remove_all(dir);
}

TEST(RenderThreadsTest, AThreadCountOtherThanOneOrTwoIsRefused) {
  StereoHeadConfig c;
  c.threads = 3;
  EXPECT_THROW(c.Validate(), std::invalid_argument);
}

}  // namespace render_threads_test
}  // namespace heed::sim
