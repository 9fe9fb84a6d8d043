// The pan/tilt command (seed 2.2.4): dead band, absolute targets and their signs; and the
// compensation of the head states when the pan/tilt turns between frames.
#include <gtest/gtest.h>

#include "heed/tracker/control.h"
#include "heed/tracker/tracker.h"
#include "synthetic_scene.h"

namespace heed {
namespace pantilt_test {

TEST(PanTilt, CommandSignsAndDeadBand) {
  const CameraModel cam;
  const RigGeometry rig;
  const TrackerParams p;
  PanTiltState now;
  now.pan_rad = 0.1;
  now.tilt_rad = -0.05;
  // Near the centre (within 10 % of the size): no move.
  PanTiltCommand c = PanTiltCommandFor(cam, rig, p, now, {40, -30, 2000});
  EXPECT_FALSE(c.move);
  EXPECT_EQ(c.pan_rad, now.pan_rad);
  // Right of the centre by > 32 px: pan increases (turns right).
  c = PanTiltCommandFor(cam, rig, p, now, {300, 0, 2000});
  EXPECT_TRUE(c.move);
  EXPECT_GT(c.pan_rad, now.pan_rad);
  c = PanTiltCommandFor(cam, rig, p, now, {-300, 0, 2000});
  EXPECT_TRUE(c.move);
  EXPECT_LT(c.pan_rad, now.pan_rad);
  // Above the centre (y < 0) by > 24 px: tilt increases (turns up).
  c = PanTiltCommandFor(cam, rig, p, now, {0, -250, 2000});
  EXPECT_TRUE(c.move);
  EXPECT_GT(c.tilt_rad, now.tilt_rad);
  c = PanTiltCommandFor(cam, rig, p, now, {0, 250, 2000});
  EXPECT_TRUE(c.move);
  EXPECT_LT(c.tilt_rad, now.tilt_rad);
}

TEST(PanTilt, TargetCentresTheHead) {
  const RigGeometry rig;
  PanTiltState now;
  now.pan_rad = -0.2;
  now.tilt_rad = 0.1;
  const Eigen::Vector3d p_L(450, 320, 1800);
  const PanTiltCommand c = CentreTarget(rig, now, p_L);
  const Eigen::Vector3d p_P = X_PL(rig, now.pan_rad, now.tilt_rad) * p_L;
  const Eigen::Vector3d after = X_PL(rig, c.pan_rad, c.tilt_rad).inverse() * p_P;
  EXPECT_NEAR(after.x(), 0.0, 1e-6);
  EXPECT_NEAR(after.y(), 0.0, 1e-6);
  EXPECT_GT(after.z(), 1500);
  // The camera sits off the axes, so the angles differ from the naive atan of p_L.
  EXPECT_GT(c.pan_rad, now.pan_rad + 0.2);
  EXPECT_LT(c.tilt_rad, now.tilt_rad - 0.1);
}

// A still head; the pan/tilt turns between two frames. With compensation the head state keeps
// its id, its T matches the head in the new camera frame and V stays small.
TEST(PanTilt, TrackerCompensatesHeadStates) {
  const CameraModel cam;
  const RigGeometry rig;
  Tracker tracker(testing::ParamsReportingT(), rig);
  testing::Scene scene;
  scene.background_z_mm = 5000;
  scene.heads.push_back({});
  const Eigen::Vector3d p_P(150, -100, 1800);  // the head, fixed in the base frame
  PanTiltState pt;
  double t = 0;
  TrackerOutput out;
  auto frame_at = [&](const PanTiltState& s) {
    scene.heads[0].centre_mm = X_PL(rig, s.pan_rad, s.tilt_rad).inverse() * p_P;
    return testing::MakeFrame(cam, scene, t, testing::DepthSource::kDepth, s);
  };
  for (int i = 0; i < 20; ++i, t += 1 / 30.0) out = tracker.Step(frame_at(pt));
  ASSERT_EQ(out.heads.size(), 1u);
  const int id = out.heads[0].id;
  pt.pan_rad = 0.12;  // turned right: the head moves left in the image by ~70 px
  pt.tilt_rad = 0.05;
  out = tracker.Step(frame_at(pt));
  t += 1 / 30.0;
  ASSERT_EQ(out.heads.size(), 1u);
  EXPECT_EQ(out.heads[0].id, id);
  EXPECT_TRUE(out.heads[0].updated);
  EXPECT_LT((out.heads[0].p_LoH_L_mm - scene.heads[0].centre_mm).norm(), 20.0);
  EXPECT_LT(out.heads[0].v_L_mm_s.norm(), 300.0);  // no jump of 0.12 rad * 1.8 m * 30 Hz
  EXPECT_LT((out.heads[0].p_PoH_P_mm - p_P).norm(), 20.0);
}

}  // namespace pantilt_test
}  // namespace heed
