// The scenario compiler: a parsed scenario becomes a world (room, props, distractors, people),
// is posed at time t from its scripts, and plays frame by frame as a camera port with ground
// truth.
#include "heed/sim/scenario_world.h"

#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "heed/scenes/scenario.h"
#include "heed/sim/humans/humanoid.h"
#include "source_tree.h"

namespace heed::sim {
namespace scenario_world_test {

namespace fs = std::filesystem;

constexpr const char* kScenario = R"(name: compiler test
duration_s: 1.05
frame_rate_hz: 10
mode: oracle
room: {size_m: [6, 5, 2.8], floor: wood, walls: plaster}
props:
  - {type: box, position_m: [3, 1.5, 0.25], size_m: [0.5, 0.5, 0.5], material: tiles}
distractors:
  - {type: ball, size_m: [0.3, 0.3, 0.3], path: [[0, 2.5, 1.0, 0.15, 0], [1, 2.5, -1.0, 0.15, 0]]}
people:
  - id: 3
    character: {height_m: 1.7, face: procedural}
    start_m: [2.0, 0.0]
    script:
      - {at_s: 0, do: face_robot}
    intent: [[0.5, 1]]
)";

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("heed_scenario_world_" + name);
  fs::remove_all(dir);
  return dir;
}

TEST(ScenarioWorldTest, BuildsEveryPartAndWritesTheCharacters) {
  const scenes::Scenario s = scenes::ParseScenario(kScenario, "test.yaml");
  const fs::path dir = TempDir("build");
  const ScenarioWorld w = BuildWorld(s, dir / "characters");
  EXPECT_TRUE(fs::exists(dir / "characters" / "person_3.glb"));
  ASSERT_EQ(w.world->People().size(), 1u);
  ASSERT_EQ(w.distractor_object.size(), 1u);
  int props = 0, distractors = 0;
  for (const World::Object& o : w.world->Objects()) {
    props += o.kind == ObjectKind::kProp;
    distractors += o.kind == ObjectKind::kDistractor;
  }
  EXPECT_EQ(distractors, 1);
  EXPECT_GE(props, 2);  // the room's surfaces and the box
  fs::remove_all(dir);
}

TEST(ScenarioWorldTest, PosesDistractorsAndPeopleAtTimeT) {
  const scenes::Scenario s = scenes::ParseScenario(kScenario, "test.yaml");
  const fs::path dir = TempDir("pose");
  ScenarioWorld w = BuildWorld(s, dir);
  const int ball = w.distractor_object.at(0);
  PoseWorld(s, 0.5, Eigen::Vector3d(0, 0, 1450), &w);
  EXPECT_NEAR(w.world->GetObject(ball).X_WO.translation().y(), 0.0, 1e-6);  // half way
  PoseWorld(s, 1.0, Eigen::Vector3d(0, 0, 1450), &w);
  EXPECT_NEAR(w.world->GetObject(ball).X_WO.translation().y(), -1000.0, 1e-6);
  PoseWorld(s, 0.75, Eigen::Vector3d(0, 0, 1450), &w);  // inside the intent [0.5, 1)
  const PersonState& p = w.world->GetPersonState(3);
  EXPECT_TRUE(p.present);
  EXPECT_TRUE(p.intent);
  EXPECT_NEAR(p.X_WM.translation().x(), 2000.0, 1e-6);
  EXPECT_GT(p.pose.look.weight, 0.0);  // facing the robot turns the head to the camera
  fs::remove_all(dir);
}

TEST(ScenarioWorldTest, CameraPlaysTheScenarioFrameByFrame) {
  const scenes::Scenario s = scenes::ParseScenario(kScenario, "test.yaml");
  const fs::path dir = TempDir("camera");
  ScenarioCamera camera(s, dir);
  EXPECT_EQ(camera.frames(), 10);  // floor(1.05 s * 10 Hz)
  StereoFrame frame;
  for (int i = 0; i < 10; ++i) {
    ASSERT_TRUE(camera.Grab(&frame)) << i;
    EXPECT_DOUBLE_EQ(frame.timestamp_s, i * 0.1);
    const io::FrameTruth truth = camera.LastTruth();
    EXPECT_DOUBLE_EQ(truth.t_s, frame.timestamp_s);
    ASSERT_EQ(truth.people.size(), 1u);
    EXPECT_EQ(truth.people[0].id, 3);
    EXPECT_EQ(truth.people[0].intent, i >= 5);
  }
  EXPECT_TRUE(frame.known_faces.has_value());  // oracle mode
  EXPECT_FALSE(camera.Grab(&frame));
  fs::remove_all(dir);
}

// Found by fuzzing: a person 10^15 m to the side projects to a head box beyond int's range, which
// the ground truth cast to int (undefined behaviour; the sanitizer build of this test catches
// it). Such a person is simply not visible. A file can no longer say so (people and props stay
// inside the room), so the scenario is changed after parsing.
TEST(ScenarioWorldTest, PersonFarToTheSideIsNotVisible) {
  const std::string repro = heed::test::TestDataDir() + "/repro/scenario-ub-sim-far-person.yaml";
  try {
    scenes::LoadScenario(repro);
    FAIL() << "a person 10^15 m away was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr(
                              "far-person.yaml:27:49: props[1].position_m: expected a position "
                              "inside the room"));
  }
  scenes::Scenario s = scenes::ParseScenario(
      "duration_s: 0.4\nframe_rate_hz: 15\npeople:\n"
      "  - {id: 1, start_m: [2.0, 0.5], script: [{at_s: 0, do: face_robot}]}\n"
      "  - {id: 2, start_m: [2.1, -0.4], character: {face: procedural}}\n",
      "far.yaml");
  s.people[0].start_W_mm.y() = 1e18;
  const fs::path dir = TempDir("far");
  ScenarioCamera camera(s, dir);
  StereoFrame frame;
  int frames = 0;
  while (camera.Grab(&frame)) {
    ++frames;
    const io::FrameTruth truth = camera.LastTruth();
    ASSERT_EQ(truth.people.size(), 2u);
    EXPECT_EQ(truth.people[0].id, 1);
    EXPECT_EQ(truth.people[0].visible_fraction, 0.0) << "frame " << frames;
  }
  EXPECT_EQ(frames, 6);  // floor(0.4 s * 15 Hz)
  fs::remove_all(dir);
}

TEST(ScenarioWorldTest, UnknownModeIsNamedBeforeRendering) {
  scenes::Scenario s = scenes::ParseScenario(kScenario, "test.yaml");
  s.mode = "psychic";
  EXPECT_THROW(ScenarioCamera(s, TempDir("mode")), std::invalid_argument);
}

TEST(ScenarioWorldTest, AmbientIsDimmedAndTintedOverTime) {
  const scenes::Scenario listed = scenes::ParseScenario(
      "lights:\n  - {type: point, temperature_k: 2700}\n"
      "ambient: {intensity: [[0, 1], [2, 0.3]], colour: [1, 0.5, 0.25]}\n",
      "ambient.yaml");
  const fs::path dir = TempDir("ambient");
  const ScenarioWorld w = BuildWorld(listed, dir);
  EXPECT_NEAR(w.world->LightingAt(0).ambient_rgb.x(), 0.35f, 1e-6);
  EXPECT_NEAR(w.world->LightingAt(2).ambient_rgb.x(), 0.3f * 0.35f, 1e-6);
  EXPECT_NEAR(w.world->LightingAt(2).ambient_rgb.z(), 0.25f * 0.3f * 0.35f, 1e-6);
  const Light lamp = w.world->LightingAt(0).lights.at(0);
  EXPECT_GT(lamp.colour_rgb.x(), 1.5f * lamp.colour_rgb.z());  // warm
  // With the room's own lights the nominal ambient is the room's 0.4.
  const ScenarioWorld room =
      BuildWorld(scenes::ParseScenario("ambient: {intensity: 0.5}\n", "room.yaml"), dir);
  EXPECT_NEAR(room.world->LightingAt(0).ambient_rgb.y(), 0.2f, 1e-6);
  EXPECT_EQ(room.world->LightingAt(0).lights.size(), 2u);
  fs::remove_all(dir);
}

TEST(ScenarioWorldTest, ParserAndHumanoidAgreeOnHeightsAndErrorsNameTheLine) {
  EXPECT_EQ(scenes::kPersonMinHeightMm, kHumanoidMinHeightMm);
  EXPECT_EQ(scenes::kPersonMaxHeightMm, kHumanoidMaxHeightMm);
  const fs::path dir = TempDir("heights");
  // The limits themselves build (a toddler and a very tall adult), and a child of 0.95 m.
  const scenes::Scenario s = scenes::ParseScenario(
      "people:\n  - {id: 1, character: {height_m: 0.75}}\n  - {id: 2, character: {height_m: 2.3}}\n"
      "  - {id: 3, character: {height_m: 0.95, glasses: true, skin_tone: 10}}\n",
      "heights.yaml");
  EXPECT_NO_THROW(BuildWorld(s, dir));
  // A model file that is missing is named with the person's line.
  const scenes::Scenario missing = scenes::ParseScenario(
      "seed: 1\npeople:\n  - {id: 4, character: {file: /nonexistent/model.glb}}\n", "m.yaml");
  try {
    BuildWorld(missing, dir);
    FAIL() << "a missing model was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("m.yaml:3: people[id 4].character: "));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("/nonexistent/model.glb"));
  }
  // So is a prop's mesh file.
  const scenes::Scenario prop = scenes::ParseScenario(
      "seed: 1\nprops:\n  - {type: box}\n  - {type: mesh, file: /nonexistent/chair.obj}\n",
      "p.yaml");
  try {
    BuildWorld(prop, dir);
    FAIL() << "a missing mesh was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("p.yaml:4: props[1]: "));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("/nonexistent/chair.obj"));
  }
  fs::remove_all(dir);
}

TEST(ScenarioWorldTest, SittingLowersTheHeadAndHeadKeysPitchIt) {
  const scenes::Scenario s = scenes::ParseScenario(
      "people:\n  - id: 1\n    start_m: [2, 0]\n    script:\n"
      "      - {at_s: 0, do: stand}\n      - {at_s: 1, do: sit}\n"
      "      - {at_s: 4, do: talk}\n"
      "    head: [[5, 0, 20], [6, 0, 20]]\n",
      "sit.yaml");
  const fs::path dir = TempDir("sit");
  ScenarioWorld w = BuildWorld(s, dir);
  const PersonModel& character = *w.world->People().at(0).model;
  auto head_at = [&](double t) {
    PoseWorld(s, t, Eigen::Vector3d(0, 0, 1450), &w);
    HeadKeypoints k;
    character.Pose(w.world->GetPersonState(1).pose, nullptr, &k);
    return k;
  };
  const HeadKeypoints standing = head_at(0.5), sitting = head_at(3.0);
  EXPECT_LT(sitting.head_centre_M_mm.z(), standing.head_centre_M_mm.z() - 250);
  EXPECT_FALSE(w.world->GetPersonState(1).pose.clips.at(0).loop);  // held down, not repeated
  // Talking moves the head from frame to frame.
  EXPECT_GT((head_at(4.2).face_forward_M - head_at(4.4).face_forward_M).norm(), 0.01);
  // head: pitch 20 degrees up.
  const HeadKeypoints up = head_at(5.5);
  EXPECT_NEAR(std::asin(up.face_forward_M.z()), 20 * M_PI / 180, 4 * M_PI / 180);
  fs::remove_all(dir);
}

}  // namespace scenario_world_test
}  // namespace heed::sim
