#pragma once
// Simple meshes for scenes and tests, and static props read with assimp. All in mm, in the
// shape's own frame O; place them with a pose X_WO. Triangles are counter-clockwise seen from
// outside; normals are unit length. The closed shapes (box, ellipsoid, cylinder) set their
// material's double_sided to false: the renderer skips their back faces, which are hidden from
// any camera outside them (a camera inside one sees through it).

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "heed/sim/mesh.h"

namespace heed::sim {

/// A rectangle in O's plane x = 0, facing +x_O, centred on O (a picture). Seen from the +x side
/// (looking along -x_O with +z_O up) the texture is upright and not mirrored: image right = +y_O,
/// image up = +z_O. uv (0,0) = the image's top-left.
/// `uv_repeat_mm` > 0 repeats the texture every that many mm instead of stretching it once.
Mesh MakeQuad(double width_mm, double height_mm, const Material& material,
              double uv_repeat_mm = 0.0);

/// A horizontal rectangle in O's plane z = 0 facing +z_O (a floor), size_x by size_y.
/// Texture u along +x_O, v along -y_O; `uv_repeat_mm` as in MakeQuad.
Mesh MakeFloor(double size_x_mm, double size_y_mm, const Material& material,
               double uv_repeat_mm = 0.0);

/// An axis-aligned box centred on O with the given edge lengths; 24 vertices, 12 triangles.
/// Each face maps the texture once, or repeats it every `uv_repeat_mm`.
Mesh MakeBox(const Eigen::Vector3d& size_mm, const Material& material, double uv_repeat_mm = 0.0);

/// An ellipsoid centred on O with semi-axes (a, b, c) along x, y, z; `segments` around z and
/// segments / 2 from pole to pole (2 * segments * (segments / 2 - 1) triangles). u wraps around
/// z starting at +x, v runs from the +z pole (0) to the -z pole (1).
Mesh MakeEllipsoid(const Eigen::Vector3d& semi_axes_mm, int segments, const Material& material);

/// A vertical cylinder of the given radius and height standing on O's z = 0 plane, with caps.
Mesh MakeCylinder(double radius_mm, double height_mm, int segments, const Material& material);

/// Options for reading a static model with assimp.
struct ModelLoadOptions {
  double scale_to_mm = 1.0;  ///< file units to mm (1000 for a file in metres)
  /// Rotate the file's +y-up convention to heed's +z-up (x stays, y -> z, z -> -y).
  bool y_up_to_z_up = false;
  void Validate() const;  ///< throws std::invalid_argument naming the field
};

/// Reads every mesh of a model file assimp can read (OBJ, PLY, STL, glTF, COLLADA, ...) into
/// static meshes in the model's frame, with the node transforms applied, missing normals
/// generated, and diffuse colours and diffuse textures (files relative to the model, or
/// embedded) as materials. Throws std::runtime_error naming the file when it is missing,
/// unreadable, in an unsupported format, holds no triangles, or names a texture that cannot be
/// read.
std::vector<Mesh> LoadStaticModel(const std::string& path, const ModelLoadOptions& options = {});

}  // namespace heed::sim
