// The rig's frames (geometry.h) and the pan/tilt compensation transform (seed 2.2.4).
#include <cmath>

#include <gtest/gtest.h>

#include "heed/tracker/control.h"
#include "heed/tracker/geometry.h"

namespace heed {
namespace geometry_test {

TEST(Geometry, PanAndTiltSigns) {
  const Eigen::Vector3d axis = X_PN(0.3, 0.0).linear() * Eigen::Vector3d::UnitZ();
  EXPECT_GT(axis.x(), 0.2);  // pan > 0 turns the optical axis right (+x_P)
  const Eigen::Vector3d up = X_PN(0.0, 0.3).linear() * Eigen::Vector3d::UnitZ();
  EXPECT_LT(up.y(), -0.2);  // tilt > 0 turns it up (-y_P)
  EXPECT_NEAR((X_PN(0, 0).linear() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
}

TEST(Geometry, CameraPoseAndHeight) {
  RigGeometry rig;
  const Eigen::Isometry3d X = X_PL(rig, 0.0, 0.0);
  EXPECT_NEAR((X.translation() - rig.p_NoL_N_mm).norm(), 0.0, 1e-12);
  // A point on the left camera's axis 2 m away, at zero angles: 60 mm above the axes.
  const Eigen::Vector3d p_P = X * Eigen::Vector3d(0, 0, 2000);
  EXPECT_NEAR(HeightAboveFloorMm(rig, p_P), rig.base_height_mm + 60.0, 1e-9);
  // Panned by 90 degrees, a point ahead of the camera lies along +x_P.
  const Eigen::Vector3d q = X_PL(rig, M_PI / 2, 0.0) * Eigen::Vector3d(0, 0, 2000);
  EXPECT_GT(q.x(), 1900);
  // The world pose of the base: P's y axis points down, z forward along yaw 0 = +x_W.
  const Eigen::Isometry3d X_W = X_WP(1000, 0, 1200, 0.0);
  const Eigen::Vector3d w = X_W * Eigen::Vector3d(0, 100, 500);
  EXPECT_NEAR(w.z(), 1100, 1e-9);
  EXPECT_NEAR(w.x(), 1500, 1e-9);
}

TEST(Geometry, CompensationKeepsBaseFixedPointsFixed) {
  RigGeometry rig;
  PanTiltState a, b;
  a.pan_rad = 0.1;
  a.tilt_rad = -0.05;
  b.pan_rad = 0.35;
  b.tilt_rad = 0.12;
  const Eigen::Vector3d p_P(300, -100, 2500);
  const Eigen::Vector3d p_L0 = X_PL(rig, a.pan_rad, a.tilt_rad).inverse() * p_P;
  HeadState h;
  h.T_mm = p_L0;
  h.V_mm_s = Eigen::Vector3d(100, 0, 0);
  h.V_hat_mm_s.Add(Eigen::Vector3d(0, 50, 0), 0.05);
  CompensateHead(CameraMotion(rig, a, b), &h);
  const Eigen::Vector3d p_L1 = X_PL(rig, b.pan_rad, b.tilt_rad).inverse() * p_P;
  EXPECT_NEAR((h.T_mm - p_L1).norm(), 0.0, 1e-9);
  // Velocities: rotated only (same norm, rotated like a base-fixed direction).
  const Eigen::Matrix3d R = CameraMotion(rig, a, b).linear();
  EXPECT_NEAR((h.V_mm_s - R * Eigen::Vector3d(100, 0, 0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(h.V_mm_s.norm(), 100.0, 1e-9);
  EXPECT_NEAR(h.VHat().norm(), 50.0, 1e-9);
  // Turning right by 0.25 rad moves a static point leftwards in the camera frame.
  EXPECT_LT(p_L1.x(), p_L0.x());
}

}  // namespace geometry_test
}  // namespace heed
