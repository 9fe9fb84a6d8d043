#include "heed/sim/room.h"

#include <sstream>
#include <stdexcept>

namespace heed::sim {

void RoomConfig::Validate() const {
  auto fail = [](const char* f, double v, const char* e) {
    std::ostringstream os;
    os << "RoomConfig." << f << " = " << v << ": expected " << e;
    throw std::invalid_argument(os.str());
  };
  if (!centre_W_mm.allFinite()) fail("centre_W_mm", centre_W_mm.norm(), "finite coordinates");
  if (!(size_x_mm >= 1000 && size_x_mm <= 50000)) fail("size_x_mm", size_x_mm, "1000..50000");
  if (!(size_y_mm >= 1000 && size_y_mm <= 50000)) fail("size_y_mm", size_y_mm, "1000..50000");
  if (!(height_mm >= 1800 && height_mm <= 10000)) fail("height_mm", height_mm, "1800..10000");
  if (!(texture_repeat_mm >= 50 && texture_repeat_mm <= 10000))
    fail("texture_repeat_mm", texture_repeat_mm, "50..10000");
}

Texture MakeSurfaceTexture(SurfaceTexture kind, std::uint64_t seed, int size_px) {
  switch (kind) {
    case SurfaceTexture::kCarpet:
      return MakeCarpetTexture(seed, size_px);
    case SurfaceTexture::kWood:
      return MakeWoodTexture(seed, size_px);
    case SurfaceTexture::kTiles:
      return MakeTilesTexture(seed, size_px);
    case SurfaceTexture::kPlaster:
      return MakePlasterTexture(seed, size_px);
    case SurfaceTexture::kSkin:
      return MakeSkinFloorTexture(seed, size_px);
  }
  throw std::invalid_argument("MakeSurfaceTexture: kind: unknown surface texture");
}

namespace {
Eigen::Isometry3d At(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}
Material Textured(Texture t, float specular = 0.05f) {
  Material m;
  m.base_colour_rgb = Eigen::Vector3f::Ones();
  m.texture_rgb = std::move(t);
  m.specular = specular;
  return m;
}
}  // namespace

RoomIds AddRoom(const RoomConfig& c, World* world) {
  c.Validate();
  if (world == nullptr) throw std::invalid_argument("AddRoom: world: expected a World, got null");
  RoomIds ids;
  const double cx = c.centre_W_mm.x(), cy = c.centre_W_mm.y();
  const double hx = c.size_x_mm / 2, hy = c.size_y_mm / 2, H = c.height_mm;
  const double rep = c.texture_repeat_mm;
  const Material floor = Textured(MakeSurfaceTexture(c.floor, c.seed));
  const Material wall = Textured(MakeSurfaceTexture(c.walls, c.seed + 1), 0.02f);
  ids.floor = world->AddObject("floor", ObjectKind::kProp,
                               {MakeFloor(c.size_x_mm, c.size_y_mm, floor, rep)}, At(cx, cy, 0));
  Material ceiling = Textured(MakePlasterTexture(c.seed + 2), 0.0f);
  ceiling.base_colour_rgb = Eigen::Vector3f(0.95f, 0.95f, 0.95f);
  Eigen::Isometry3d X_ceiling = At(cx, cy, H);
  X_ceiling.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();  // faces down
  ids.ceiling = world->AddObject("ceiling", ObjectKind::kProp,
                                 {MakeFloor(c.size_x_mm, c.size_y_mm, ceiling, rep)}, X_ceiling);
  auto add_wall = [&](const char* name, double x, double y, const Eigen::Vector3d& inward,
                      double len) {
    return world->AddObject(name, ObjectKind::kProp, {MakeQuad(len, H, wall, rep)},
                            PictureFacing(Eigen::Vector3d(x, y, H / 2), inward));
  };
  ids.wall_far = add_wall("wall +x", cx + hx, cy, -Eigen::Vector3d::UnitX(), c.size_y_mm);
  ids.wall_near = add_wall("wall -x", cx - hx, cy, Eigen::Vector3d::UnitX(), c.size_y_mm);
  ids.wall_left = add_wall("wall +y", cx, cy + hy, -Eigen::Vector3d::UnitY(), c.size_x_mm);
  ids.wall_right = add_wall("wall -y", cx, cy - hy, Eigen::Vector3d::UnitY(), c.size_x_mm);

  if (c.furniture) {
    const Material wood = Textured(MakeWoodTexture(c.seed + 3), 0.15f);
    Material sofa;
    sofa.base_colour_rgb = Eigen::Vector3f(0.45f, 0.18f, 0.15f);
    sofa.texture_rgb = MakeCarpetTexture(c.seed + 4);
    Material metal;
    metal.base_colour_rgb = Eigen::Vector3f(0.55f, 0.57f, 0.6f);
    metal.specular = 0.4f;
    // A table near the far wall, left of centre.
    const double tx = cx + hx - 1200, ty = cy + 0.35 * hy;
    ids.furniture.push_back(
        world->AddBox("table top", ObjectKind::kProp, {1200, 700, 40}, wood, At(tx, ty, 740), 800));
    for (double sx : {-1.0, 1.0})
      for (double sy : {-1.0, 1.0})
        ids.furniture.push_back(world->AddBox("table leg", ObjectKind::kProp, {50, 50, 720}, wood,
                                              At(tx + sx * 550, ty + sy * 300, 360)));
    // A shelf against the far wall, right of centre.
    ids.furniture.push_back(world->AddBox("shelf", ObjectKind::kProp, {350, 900, 1800}, wood,
                                          At(cx + hx - 180, cy - 0.45 * hy, 900), 600));
    // A sofa against the left wall.
    ids.furniture.push_back(world->AddBox("sofa seat", ObjectKind::kProp, {1800, 850, 420}, sofa,
                                          At(cx - 0.2 * hx, cy + hy - 430, 210), 400));
    ids.furniture.push_back(world->AddBox("sofa back", ObjectKind::kProp, {1800, 200, 450}, sofa,
                                          At(cx - 0.2 * hx, cy + hy - 110, 620), 400));
    // A metal cupboard against the right wall.
    ids.furniture.push_back(world->AddBox("cupboard", ObjectKind::kProp, {800, 450, 1100}, metal,
                                          At(cx + 0.2 * hx, cy - hy + 230, 550)));
  }
  if (c.lights) {
    Light lamp;
    lamp.kind = Light::Kind::kPoint;
    lamp.position_W_mm = Eigen::Vector3d(cx, cy, H - 150);
    lamp.colour_rgb = Eigen::Vector3f(1.0f, 0.95f, 0.85f);
    lamp.intensity = 0.55f;
    ids.lights.push_back(world->AddLight(lamp));
    Light window;
    window.kind = Light::Kind::kDirectional;
    window.direction_W = Eigen::Vector3d(0.5, -0.3, -0.6);
    window.colour_rgb = Eigen::Vector3f(0.9f, 0.95f, 1.0f);
    window.intensity = 0.3f;
    ids.lights.push_back(world->AddLight(window));
    world->SetAmbient(Eigen::Vector3f(0.4f, 0.4f, 0.4f));
  }
  return ids;
}

}  // namespace heed::sim
