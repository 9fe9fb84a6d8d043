#pragma once
// A furnished room built from boxes and planes with procedural textures (textures.h), lit by a
// ceiling lamp and a window's directional light. Deterministic for a seed.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "heed/sim/world.h"

namespace heed::sim {

enum class SurfaceTexture { kCarpet, kWood, kTiles, kPlaster, kSkin };

struct RoomConfig {
  /// The room's floor rectangle in W: centre and size (mm). The default fits a rig at the
  /// origin looking along +x_W: 1 m of room behind it, 5 m in front, 2.5 m to either side.
  Eigen::Vector2d centre_W_mm{2000.0, 0.0};
  double size_x_mm = 6000.0;
  double size_y_mm = 5000.0;
  double height_mm = 2600.0;
  SurfaceTexture floor = SurfaceTexture::kCarpet;  ///< kSkin: the seed's skin-coloured floor
  SurfaceTexture walls = SurfaceTexture::kPlaster;
  double texture_repeat_mm = 600.0;  ///< the textures tile every this many mm
  bool furniture = true;             ///< a table, a shelf, a sofa and a cupboard along the walls
  bool lights = true;  ///< a ceiling lamp (point) and window light (directional) + ambient
  std::uint64_t seed = 1;
  void Validate() const;  ///< throws std::invalid_argument naming the field
};

struct RoomIds {
  int floor = 0, ceiling = 0;
  int wall_far = 0, wall_near = 0, wall_left = 0, wall_right = 0;  ///< +x, -x, +y, -y walls
  std::vector<int> furniture;
  std::vector<int> lights;  ///< light indices
};

/// Adds the room's objects (ObjectKind::kProp) and lights to `world`.
RoomIds AddRoom(const RoomConfig& config, World* world);

/// The texture for a surface kind (seeded).
Texture MakeSurfaceTexture(SurfaceTexture kind, std::uint64_t seed, int size_px = 256);

}  // namespace heed::sim
