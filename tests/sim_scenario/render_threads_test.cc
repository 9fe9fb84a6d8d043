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

namespace heed::sim {
namespace {

namespace fs = std::filesystem;

struct Played {
  std::vector<cv::Mat> left, right, disparity;
  std::vector<std::string> truth, commands;
};

std::string CommandText(const TrackerOutput& o) {
  std::ostringstream text;
  text << o.command.move << " " << o.command.pan_rad << " " << o.command.tilt_rad << " heads";
  for (const HeadReport& h : o.heads) text << " " << h.id;
  return text.str();
}

// The scenario closed loop (tracker commands the simulated pan/tilt) for `frames` frames.
Played Play(const scenes::Scenario& s, int threads, int frames) {
  const fs::path dir = fs::temp_directory_path() /
                       (threads == 1 ? "heed_render_threads_1" : "heed_render_threads_2");
  ScenarioCamera camera(s, dir, nullptr, threads);
  Tracker tracker(TrackerParams{}, s.rig.geometry);
  tracker.SetPanTiltLimits(camera.PanTilt().Limits());
  Played p;
  StereoFrame frame;
  for (int i = 0; i < frames && camera.Grab(&frame); ++i) {
    const TrackerOutput out = tracker.Step(frame);
    if (out.command.move) camera.PanTilt().MoveTo(out.command.pan_rad, out.command.tilt_rad);
    p.left.push_back(frame.left_bgr.clone());
    p.right.push_back(frame.right_bgr.clone());
    p.disparity.push_back(frame.disparity_px16.clone());
    p.truth.push_back(io::ToJson(camera.LastTruth()).dump());
    p.commands.push_back(CommandText(out));
  }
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
      scenes::LoadScenario(std::string(HEED_SOURCE_DIR) + "/scenes/two_people_one_interested.yaml");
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
    if (mode == "full") {
      // The run was a closed loop that moved the head, with both people in view.
      EXPECT_NE(one.truth.front(), one.truth.back());
      EXPECT_NE(one.commands.front(), one.commands.back());
    }
  }
}

TEST(RenderThreadsTest, AThreadCountOtherThanOneOrTwoIsRefused) {
  StereoHeadConfig c;
  c.threads = 3;
  EXPECT_THROW(c.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace heed::sim
