// The StereoCamera port of the simulator: pose chain, time, perception modes, determinism.
#include "heed/sim/sim_stereo_camera.h"

#include <memory>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "heed/sim/room.h"
#include "heed/sim/stand_in_person.h"
#include "sim_test_util.h"

namespace heed::sim {
namespace sim_stereo_camera_test {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// A room with two stand-in people 2 m and 3 m in front of the rig, one facing it, one turned away.
std::shared_ptr<World> MakeWorld() {
  auto w = std::make_shared<World>();
  AddRoom(RoomConfig{}, w.get());
  StandInPersonParams p;
  p.height_mm = 1450;
  auto model = std::make_shared<StandInPerson>(p);
  PersonState facing;
  facing.X_WM.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  facing.X_WM.translation() = Eigen::Vector3d(2000, 300, 0);
  facing.intent = true;
  w->AddPerson(1, model, facing);
  PersonState away;
  away.X_WM.translation() = Eigen::Vector3d(3000, -400, 0);  // faces +x, away from the rig
  w->AddPerson(2, model, away);
  return w;
}

SimStereoCameraConfig Config(PerceptionMode mode) {
  SimStereoCameraConfig c;
  c.mode = mode;
  c.head.sensor.noise_sigma = 2.0;
  c.head.seed = 3;
  return c;
}

TEST(SimStereoCamera, RendersAtThePanTiltsTruePoseAndTime) {
  auto world = MakeWorld();
  SimulatedPanTiltConfig pc;
  pc.initial_pan_rad = 0.1;
  auto pt = std::make_shared<SimulatedPanTilt>(pc);
  SimStereoCamera cam(Config(PerceptionMode::kFull), world, pt);
  EXPECT_EQ(cam.Describe(), "sim:full");
  pt->MoveTo(-0.2, 0.1);
  pt->AdvanceTo(0.2);  // mid-move
  StereoFrame f;
  ASSERT_TRUE(cam.Grab(&f));
  EXPECT_DOUBLE_EQ(f.timestamp_s, 0.2);
  const PanTiltState truth = pt->TrueState();
  EXPECT_TRUE(truth.moving);
  const FrameGroundTruth& gt = cam.LastGroundTruth();
  EXPECT_DOUBLE_EQ(gt.pantilt_true.pan_rad, truth.pan_rad);
  EXPECT_DOUBLE_EQ(gt.time_s, 0.2);
  const RigGeometry rig;
  const Eigen::Isometry3d expected =
      heed::X_WP(0, 0, rig.base_height_mm, 0) * heed::X_PL(rig, truth.pan_rad, truth.tilt_rad);
  EXPECT_TRUE(gt.X_WL.isApprox(expected, 1e-12));
  EXPECT_EQ(f.left_bgr.type(), CV_8UC3);
  EXPECT_EQ(f.right_bgr.size(), cv::Size(320, 240));
  EXPECT_TRUE(f.disparity_px16.empty());
  EXPECT_FALSE(f.known_faces.has_value());
  EXPECT_EQ(f.camera.fx_px, 577.0);
  // Each person's head centre projects to the centre of its ground-truth head box.
  for (const PersonGroundTruth& p : gt.people) {
    const Eigen::Vector2d c = f.camera.Project(p.p_LoH_L_mm);
    EXPECT_NEAR(c.x(), p.head_box_px.x + p.head_box_px.width / 2, 1.0);
  }
  EXPECT_THAT([&] { cam.Grab(&f); },
              ThrowsMessage<std::runtime_error>(HasSubstr("advance the pan/tilt's time")));
}

TEST(SimStereoCamera, OracleModesFillDisparityAndFaces) {
  auto world = MakeWorld();
  auto pt = std::make_shared<SimulatedPanTilt>();
  SimStereoCamera cam(Config(PerceptionMode::kOracle), world, pt);
  pt->AdvanceTo(0.1);
  StereoFrame f;
  cam.Grab(&f);
  ASSERT_EQ(f.disparity_px16.type(), CV_16S);
  EXPECT_TRUE(f.right_bgr.empty());  // not needed with oracle depth
  EXPECT_EQ(cv::countNonZero(f.disparity_px16 != cam.LastImages().disparity_px16), 0);
  ASSERT_TRUE(f.known_faces.has_value());
  const FrameGroundTruth& gt = cam.LastGroundTruth();
  ASSERT_EQ(gt.people.size(), 2u);
  EXPECT_TRUE(gt.people[0].face_visible);   // facing the rig
  EXPECT_FALSE(gt.people[1].face_visible);  // turned away: |yaw| ~ 180
  EXPECT_GT(std::fabs(gt.people[1].face_yaw_deg), 150.0);
  ASSERT_EQ(f.known_faces->size(), 1u);
  EXPECT_EQ((*f.known_faces)[0].box_px, gt.people[0].face_box_pixels);

  SimStereoCamera faces_only(Config(PerceptionMode::kOracleFaces), world, pt);
  faces_only.Grab(&f);
  EXPECT_TRUE(f.disparity_px16.empty());
  EXPECT_FALSE(f.right_bgr.empty());
  EXPECT_TRUE(f.known_faces.has_value());
  SimStereoCamera depth_only(Config(PerceptionMode::kOracleDepth), world, pt);
  depth_only.Grab(&f);
  EXPECT_FALSE(f.disparity_px16.empty());
  EXPECT_FALSE(f.known_faces.has_value());
}

// Two runs of the same scene, times and seed give identical bytes (noise included).
TEST(SimStereoCamera, TwoRunsGiveIdenticalImages) {
  auto run = [] {
    auto world = MakeWorld();
    auto pt = std::make_shared<SimulatedPanTilt>();
    SimStereoCamera cam(Config(PerceptionMode::kFull), world, pt);
    std::vector<std::uint64_t> hashes;
    pt->MoveTo(0.3, 0.05);
    for (int i = 1; i <= 3; ++i) {
      PersonState s = world->GetPersonState(1);
      s.pose.look = HeadLook{0.1 * i, 0.0, 1.0};
      s.X_WM.translation().y() += 50.0 * i;
      world->SetPersonState(1, s);
      pt->AdvanceTo(i / 15.0);
      StereoFrame f;
      cam.Grab(&f);
      hashes.push_back(testing::Hash(f.left_bgr));
      hashes.push_back(testing::Hash(f.right_bgr));
      hashes.push_back(testing::Hash(cam.LastImages().depth_mm));
    }
    return hashes;
  };
  const auto a = run(), b = run();
  EXPECT_EQ(a, b);
  EXPECT_NE(a[0], a[3]);  // the frames do differ
}

TEST(SimStereoCamera, BadConfigNamesTheField) {
  auto world = MakeWorld();
  auto pt = std::make_shared<SimulatedPanTilt>();
  SimStereoCameraConfig c;
  c.rig.base_height_mm = -5;
  EXPECT_THAT([&] { SimStereoCamera cam(c, world, pt); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("rig.base_height_mm = -5")));
  c = SimStereoCameraConfig{};
  c.head.camera.fx_px = -1;
  EXPECT_THAT([&] { SimStereoCamera cam(c, world, pt); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("CameraModel.fx_px")));
  EXPECT_THAT([&] { SimStereoCamera cam(SimStereoCameraConfig{}, world, nullptr); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("pantilt")));
  EXPECT_EQ(ParsePerceptionMode("oracle-faces"), PerceptionMode::kOracleFaces);
  EXPECT_THAT([] { ParsePerceptionMode("magic"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("'magic'")));
}

}  // namespace sim_stereo_camera_test
}  // namespace heed::sim
