#pragma once
// Frames of the rig, written once and used by the tracker's compensation step (seed 2.2.4), the
// simulator's rendering and the scoring, so the three cannot disagree. Drake-style names: X_AB is
// the pose of frame B in frame A, p_AoQ_A the position of Q from A's origin expressed in A.
//
//   W  world: floor-fixed, right-handed, z up, floor at z = 0, x/y on the floor (mm).
//   P  pan/tilt base: origin where the pan and tilt axes meet; axes as the camera's at zero pan
//      and tilt (x right, y down, z forward). The seed's "world coordinates" (2.2.4) are P.
//   N  the pan/tilt head after pan then tilt: X_PN = R_y(pan) * R_x(tilt).
//      pan > 0 turns the optical axis to the right (+x_P), tilt > 0 turns it up (-y_P).
//   L  left camera (optical centre, camera axes); fixed in N by the mounting offset p_NoL_N.
//   R  right camera: L translated by the baseline along +x_L.

#include <Eigen/Geometry>

namespace heed {

/// Where the pan/tilt base stands and where the left camera sits on the head.
struct RigGeometry {
  /// Height of the pan/tilt axes above the floor (mm). Used for the seed's height band (2.2.4).
  double base_height_mm = 1200.0;
  /// Left camera optical centre from the axes' intersection, in N (mm): the MEGA-DCS is 90 mm
  /// wide and centred on the pan axis, so the left camera is 45 mm to the left, and its optical
  /// centre sits above and in front of the tilt axis.
  Eigen::Vector3d p_NoL_N_mm{-45.0, -60.0, 30.0};

  void Validate() const;
};

/// Pose of the pan/tilt head N in the base P at the given angles.
inline Eigen::Isometry3d X_PN(double pan_rad, double tilt_rad) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(pan_rad, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(tilt_rad, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return X;
}

/// Pose of the left camera L in the head N.
inline Eigen::Isometry3d X_NL(const RigGeometry& rig) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = rig.p_NoL_N_mm;
  return X;
}

/// Pose of the left camera L in the base P at the given angles.
inline Eigen::Isometry3d X_PL(const RigGeometry& rig, double pan_rad, double tilt_rad) {
  return X_PN(pan_rad, tilt_rad) * X_NL(rig);
}

/// Pose of the base P in the world W: base axes' intersection at (x, y) on the floor plane and
/// rig.base_height_mm above it, facing yaw_rad (0 looks along +x_W, positive turns left, about
/// +z_W). P's y axis points down (-z_W), its z axis forward.
inline Eigen::Isometry3d X_WP(double x_mm, double y_mm, double height_mm, double yaw_rad) {
  Eigen::Matrix3d R;
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  // Columns: P's x (right), y (down), z (forward) expressed in W.
  R.col(0) = Eigen::Vector3d(s, -c, 0.0);
  R.col(1) = Eigen::Vector3d(0.0, 0.0, -1.0);
  R.col(2) = Eigen::Vector3d(c, s, 0.0);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = Eigen::Vector3d(x_mm, y_mm, height_mm);
  return X;
}

/// Height above the floor (mm) of a point given in the base frame P.
inline double HeightAboveFloorMm(const RigGeometry& rig, const Eigen::Vector3d& p_PoQ_P_mm) {
  return rig.base_height_mm - p_PoQ_P_mm.y();
}

}  // namespace heed
