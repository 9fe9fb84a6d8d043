// The scenario compiler: a parsed scenario becomes a world (room, props, distractors, people),
// is posed at time t from its scripts, and plays frame by frame as a camera port with ground
// truth.
#include "heed/sim/scenario_world.h"

#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "heed/scenes/scenario.h"

namespace heed::sim {
namespace {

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
// it). Such a person is simply not visible.
TEST(ScenarioWorldTest, PersonFarToTheSideIsNotVisible) {
  const scenes::Scenario s = scenes::LoadScenario(std::string(HEED_TEST_DATA_DIR) +
                                                  "/repro/scenario-ub-sim-far-person.yaml");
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

}  // namespace
}  // namespace heed::sim
