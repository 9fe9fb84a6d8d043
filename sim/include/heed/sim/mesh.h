#pragma once
// The triangle mesh handed from the scene and the humans (sim/humans) to the renderer (sim/src).
// Units: millimetres; a mesh's vertices are in its own frame M, placed by a pose X_WM.

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace heed::sim {

/// Surface appearance: a base colour, optionally modulated by an 8-bit RGB texture.
struct Material {
  Eigen::Vector3f base_colour_rgb{0.8f, 0.8f, 0.8f};  ///< linear 0..1
  /// CV_8UC3 in RGB order, row 0 is the top of the image (v = 0 at the top). May be null.
  std::shared_ptr<const cv::Mat> texture_rgb;
  float specular = 0.05f;
  /// True: both sides of each triangle are drawn (pictures, walls, open surfaces). False: the
  /// renderer skips triangles seen from behind (counter-clockwise = outside, as glTF's
  /// doubleSided false); right for closed meshes seen from outside, whose back faces are always
  /// hidden, and about half their raster work.
  bool double_sided = true;
};

struct Mesh {
  std::vector<Eigen::Vector3f> positions_M_mm;
  std::vector<Eigen::Vector3f> normals_M;  ///< unit length, one per vertex
  std::vector<Eigen::Vector2f> uvs;        ///< texture coordinates, (0,0) top-left; may be empty
  std::vector<std::uint32_t> indices;      ///< three per triangle, counter-clockwise outside
  Material material;
};

}  // namespace heed::sim
