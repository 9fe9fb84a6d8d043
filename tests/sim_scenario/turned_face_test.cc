// seed_profile_faces on rendered people: group_face_turn's third person (skin tone 7, which the
// fixed skin bounds reject, turned 38 degrees from the robot, beyond the frontal cascade) gets a
// head state only when the face search on the loose mask's blobs also tries the profile cascade.
// The pan/tilt is left at home, so the person stays in view the whole run.
#include <cmath>
#include <cstdio>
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

// In the first `frames` frames: how many show a head that has shown a face on person `id`'s head
// (its box's centre inside the person's ground-truth head box), and the first such frame (-1 if
// none).
struct FaceOnPerson {
  int frames = 0;
  int first = -1;
};
FaceOnPerson FacesOn(const scenes::Scenario& s, const TrackerParams& params, int id, int frames,
                     const std::string& tag) {
  const fs::path dir = fs::temp_directory_path() / ("heed_turned_face_" + tag);
  ScenarioCamera camera(s, dir, nullptr, 1);
  Tracker tracker(params, s.rig.geometry);
  tracker.SetPanTiltLimits(camera.PanTilt().Limits());
  FaceOnPerson found;
  StereoFrame frame;
  for (int i = 0; i < frames && camera.Grab(&frame); ++i) {
    const TrackerOutput out = tracker.Step(frame);
    for (const io::PersonTruth& p : camera.LastTruth().people) {
      if (p.id != id || p.head_box_px.area() <= 0) continue;
      for (const HeadReport& h : out.heads) {
        const cv::Point2d c(h.face_rect_px.x + h.face_rect_px.width / 2.0,
                            h.face_rect_px.y + h.face_rect_px.height / 2.0);
        if (std::isfinite(h.since_face_s) && p.head_box_px.contains(c)) {
          ++found.frames;
          if (found.first < 0) found.first = i;
          break;
        }
      }
    }
  }
  fs::remove_all(dir);
  return found;
}

int FramesWithAFaceOn(const scenes::Scenario& s, bool seed_profile_faces, int id, int frames) {
  TrackerParams params;  // the heed profile
  params.seed_profile_faces = seed_profile_faces;
  return FacesOn(s, params, id, frames, std::to_string(seed_profile_faces)).frames;
}

TEST(TurnedFaceTest, ATurnedPersonWhoseSkinTheFixedBoundsRejectIsFoundByTheProfileCascade) {
  scenes::Scenario s =
      scenes::LoadScenario(heed::test::SourceDir() + "/scenes/group_face_turn.yaml");
  s.seed = 1;
  // The scene's 10 s at 15 Hz. Persons 1 and 2, sideways to the robot, count from their profile
  // faces either way (head states exist on them: profile_faces); person 3, whose skin makes no
  // head state, from frame 30 on with the switch (seed 1; frames 30 to 109 on seeds 1-5 with the
  // people lit per vertex, the same 42 on every seed on the per-pixel images), never without.
  constexpr int kFrames = 150;
  EXPECT_EQ(FramesWithAFaceOn(s, false, 3, kFrames), 0);
  EXPECT_GT(FramesWithAFaceOn(s, true, 3, kFrames), 20);
  EXPECT_GT(FramesWithAFaceOn(s, false, 1, kFrames), kFrames / 2);
}

// seed_revisit_blobs: the third person's chest shows as a blob at its depth; the face search
// there finds no face (the head lies above the blob), and the exploration's cycle comes back to
// that depth only every 2.6 s. Tried again one head height higher, the blob gives the profile
// face and the head state sooner. The scene's own pose (turned 38 degrees, facing the group's
// centre) no longer shows the difference on the people lit per vertex (RendererConfig::
// vertex_lighting_dynamic, the default): its third face is found at the same frame either way
// (frames 30, 45, 109, 109, 109 on seeds 1-5). Here the third person faces person 1 instead
// (the point (3.0, 0.6) m), turned 26 degrees from the robot the other way, where the first try
// at the blob finds no face.
TEST(TurnedFaceTest, ABlobTriedAgainAboveFindsTheTurnedFaceSooner) {
  scenes::Scenario s =
      scenes::LoadScenario(heed::test::SourceDir() + "/scenes/group_face_turn.yaml");
  s.seed = 1;
  bool turned = false;
  for (scenes::PersonSpec& p : s.people) {
    if (p.id != 3) continue;
    for (scenes::ActionSpec& a : p.script) {
      if (a.kind != scenes::ActionSpec::Kind::kFacePoint) continue;
      a.target_W_mm = Eigen::Vector2d(3000.0, 600.0);
      turned = true;
    }
  }
  ASSERT_TRUE(turned);
  constexpr int kFrames = 150;
  TrackerParams with;  // the heed profile: seed_profile_faces and seed_revisit_blobs on
  ASSERT_TRUE(with.seed_revisit_blobs);
  TrackerParams without = with;
  without.seed_revisit_blobs = false;
  const FaceOnPerson a = FacesOn(s, with, 3, kFrames, "revisit");
  const FaceOnPerson b = FacesOn(s, without, 3, kFrames, "no_revisit");
  std::printf("person 3: first face-head at frame %d with revisits (%d frames), %d without (%d)\n",
              a.first, a.frames, b.first, b.frames);
  ASSERT_GE(a.first, 0);
  EXPECT_TRUE(b.first < 0 || a.first + 15 <= b.first);  // at least 1 s sooner
  // Seed 1: frame 49 and 101 frames, against 109 and 41 (seeds 2-5: 90, 87, 49, 90 against 109).
  EXPECT_GT(a.frames, b.frames);
}

// seed_revisit_chest: on seed 3 the third person's blob at its depth is the chest, about three
// head heights below the face; a revisit that looks one head height above it misses the face,
// and the head's own blob is tried only when the exploration's cycle reaches the head's depth.
// Reaching three head heights above, a revisit of the chest finds the profile face.
TEST(TurnedFaceTest, ARevisitOfTheChestReachesTheTurnedFaceAboveIt) {
  scenes::Scenario s =
      scenes::LoadScenario(heed::test::SourceDir() + "/scenes/group_face_turn.yaml");
  s.seed = 3;
  constexpr int kFrames = 150;
  TrackerParams with;  // the heed profile
  ASSERT_TRUE(with.seed_revisit_chest);
  TrackerParams without = with;
  without.seed_revisit_chest = false;
  const FaceOnPerson a = FacesOn(s, with, 3, kFrames, "chest");
  const FaceOnPerson b = FacesOn(s, without, 3, kFrames, "no_chest");
  std::printf(
      "person 3: first face-head at frame %d with the chest's reach (%d frames), %d "
      "without (%d)\n",
      a.first, a.frames, b.first, b.frames);
  ASSERT_GE(a.first, 0);
  EXPECT_TRUE(b.first < 0 || a.first + 15 <= b.first);  // at least 1 s sooner
  EXPECT_GT(a.frames, b.frames);
}

}  // namespace turned_face_test
}  // namespace heed::sim
