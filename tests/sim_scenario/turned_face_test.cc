// seed_profile_faces on rendered people: group_face_turn's third person (skin tone 7, which the
// fixed skin bounds reject, turned 38 degrees from the robot, beyond the frontal cascade) gets a
// head state only when the face search on the loose mask's blobs also tries the profile cascade.
// The pan/tilt is left at home, so the person stays in view the whole run.
#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "heed/scenes/scenario.h"
#include "heed/sim/scenario_world.h"
#include "heed/tracker/tracker.h"
#include "source_tree.h"

namespace heed::sim {
namespace turned_face_test {

namespace fs = std::filesystem;

// Frames (of `frames`) in which a head that has shown a face lies on person `id`'s head: its
// box's centre inside the person's ground-truth head box.
int FramesWithAFaceOn(const scenes::Scenario& s, bool seed_profile_faces, int id, int frames) {
  const fs::path dir =
      fs::temp_directory_path() / ("heed_turned_face_" + std::to_string(seed_profile_faces));
  ScenarioCamera camera(s, dir, nullptr, 1);
  TrackerParams params;  // the heed profile
  params.seed_profile_faces = seed_profile_faces;
  Tracker tracker(params, s.rig.geometry);
  tracker.SetPanTiltLimits(camera.PanTilt().Limits());
  int found = 0;
  StereoFrame frame;
  for (int i = 0; i < frames && camera.Grab(&frame); ++i) {
    const TrackerOutput out = tracker.Step(frame);
    for (const io::PersonTruth& p : camera.LastTruth().people) {
      if (p.id != id || p.head_box_px.area() <= 0) continue;
      for (const HeadReport& h : out.heads) {
        const cv::Point2d c(h.face_rect_px.x + h.face_rect_px.width / 2.0,
                            h.face_rect_px.y + h.face_rect_px.height / 2.0);
        if (std::isfinite(h.since_face_s) && p.head_box_px.contains(c)) {
          ++found;
          break;
        }
      }
    }
  }
  fs::remove_all(dir);
  return found;
}

TEST(TurnedFaceTest, ATurnedPersonWhoseSkinTheFixedBoundsRejectIsFoundByTheProfileCascade) {
  scenes::Scenario s =
      scenes::LoadScenario(heed::test::SourceDir() + "/scenes/group_face_turn.yaml");
  s.seed = 1;
  // The scene's 10 s at 15 Hz. Persons 1 and 2, sideways to the robot, count from their profile
  // faces either way (head states exist on them: profile_faces); person 3, whose skin makes no
  // head state, in 41 of the 150 frames with the switch, none without (the same on seeds 1-5:
  // nothing in these images depends on the seed).
  constexpr int kFrames = 150;
  EXPECT_EQ(FramesWithAFaceOn(s, false, 3, kFrames), 0);
  EXPECT_GT(FramesWithAFaceOn(s, true, 3, kFrames), 20);
  EXPECT_GT(FramesWithAFaceOn(s, false, 1, kFrames), kFrames / 2);
}

}  // namespace turned_face_test
}  // namespace heed::sim
