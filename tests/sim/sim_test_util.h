#pragma once
// Helpers shared by the simulator's tests.
#include <cstdint>
#include <string>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "heed/sim/shapes.h"

namespace heed::sim::testing {

/// Pose of a MakeQuad (facing +x_O, image up +z_O) so that it faces a camera looking along +z
/// of frame C from in front: x_O = -z_C, y_O = +x_C (image right), z_O = -y_C (image up).
inline Eigen::Isometry3d QuadFacingCamera(const Eigen::Vector3d& centre_C_mm) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().col(0) = -Eigen::Vector3d::UnitZ();
  X.linear().col(1) = Eigen::Vector3d::UnitX();
  X.linear().col(2) = -Eigen::Vector3d::UnitY();
  X.translation() = centre_C_mm;
  return X;
}

inline Material Flat(float r, float g, float b, float specular = 0.0f) {
  Material m;
  m.base_colour_rgb = Eigen::Vector3f(r, g, b);
  m.specular = specular;
  return m;
}

/// FNV-1a over a Mat's bytes (row by row).
inline std::uint64_t Hash(const cv::Mat& m) {
  std::uint64_t h = 1469598103934665603ULL;
  for (int r = 0; r < m.rows; ++r) {
    const auto* p = m.ptr<unsigned char>(r);
    for (size_t i = 0; i < m.cols * m.elemSize(); ++i) {
      h ^= p[i];
      h *= 1099511628211ULL;
    }
  }
  return h;
}

}  // namespace heed::sim::testing
