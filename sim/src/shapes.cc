#include "heed/sim/shapes.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>

namespace heed::sim {

namespace {

void Require(bool ok, const char* where, const char* field, double value, const char* expected) {
  if (ok) return;
  std::ostringstream os;
  os << where << ": " << field << " = " << value << ": expected " << expected;
  throw std::invalid_argument(os.str());
}

// Appends a rectangle centred at c spanned by unit axes a (image right) and b (image up), facing
// n = a x b, half extents hu, hv. uv (0,0) at the top-left; repeat_mm > 0 tiles the texture.
void AddFace(Mesh* m, const Eigen::Vector3f& c, const Eigen::Vector3f& a, const Eigen::Vector3f& b,
             float hu, float hv, double repeat_mm) {
  const Eigen::Vector3f n = a.cross(b).normalized();
  const auto base = static_cast<std::uint32_t>(m->positions_M_mm.size());
  const float us = repeat_mm > 0 ? static_cast<float>(2.0 * hu / repeat_mm) : 1.0f;
  const float vs = repeat_mm > 0 ? static_cast<float>(2.0 * hv / repeat_mm) : 1.0f;
  m->positions_M_mm.push_back(c - a * hu - b * hv);  // bottom-left
  m->positions_M_mm.push_back(c + a * hu - b * hv);  // bottom-right
  m->positions_M_mm.push_back(c + a * hu + b * hv);  // top-right
  m->positions_M_mm.push_back(c - a * hu + b * hv);  // top-left
  m->uvs.push_back({0.0f, vs});
  m->uvs.push_back({us, vs});
  m->uvs.push_back({us, 0.0f});
  m->uvs.push_back({0.0f, 0.0f});
  for (int i = 0; i < 4; ++i) m->normals_M.push_back(n);
  for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) m->indices.push_back(base + i);
}

}  // namespace

Mesh MakeQuad(double width_mm, double height_mm, const Material& material, double uv_repeat_mm) {
  Require(width_mm > 0 && std::isfinite(width_mm), "MakeQuad", "width_mm", width_mm, "> 0");
  Require(height_mm > 0 && std::isfinite(height_mm), "MakeQuad", "height_mm", height_mm, "> 0");
  Require(uv_repeat_mm >= 0, "MakeQuad", "uv_repeat_mm", uv_repeat_mm, ">= 0");
  Mesh m;
  m.material = material;
  AddFace(&m, Eigen::Vector3f::Zero(), Eigen::Vector3f::UnitY(), Eigen::Vector3f::UnitZ(),
          static_cast<float>(width_mm / 2), static_cast<float>(height_mm / 2), uv_repeat_mm);
  return m;
}

Mesh MakeFloor(double size_x_mm, double size_y_mm, const Material& material, double uv_repeat_mm) {
  Require(size_x_mm > 0 && std::isfinite(size_x_mm), "MakeFloor", "size_x_mm", size_x_mm, "> 0");
  Require(size_y_mm > 0 && std::isfinite(size_y_mm), "MakeFloor", "size_y_mm", size_y_mm, "> 0");
  Require(uv_repeat_mm >= 0, "MakeFloor", "uv_repeat_mm", uv_repeat_mm, ">= 0");
  Mesh m;
  m.material = material;
  AddFace(&m, Eigen::Vector3f::Zero(), Eigen::Vector3f::UnitX(), Eigen::Vector3f::UnitY(),
          static_cast<float>(size_x_mm / 2), static_cast<float>(size_y_mm / 2), uv_repeat_mm);
  return m;
}

Mesh MakeBox(const Eigen::Vector3d& size_mm, const Material& material, double uv_repeat_mm) {
  for (int i = 0; i < 3; ++i)
    Require(size_mm[i] > 0 && std::isfinite(size_mm[i]), "MakeBox", "size_mm[i]", size_mm[i],
            "> 0");
  Require(uv_repeat_mm >= 0, "MakeBox", "uv_repeat_mm", uv_repeat_mm, ">= 0");
  Mesh m;
  m.material = material;
  m.material.double_sided = false;  // closed (shapes.h)
  const Eigen::Vector3f h = (size_mm / 2).cast<float>();
  const Eigen::Vector3f X = Eigen::Vector3f::UnitX(), Y = Eigen::Vector3f::UnitY(),
                        Z = Eigen::Vector3f::UnitZ();
  AddFace(&m, X * h.x(), Y, Z, h.y(), h.z(), uv_repeat_mm);    // +x
  AddFace(&m, -X * h.x(), -Y, Z, h.y(), h.z(), uv_repeat_mm);  // -x
  AddFace(&m, Y * h.y(), -X, Z, h.x(), h.z(), uv_repeat_mm);   // +y
  AddFace(&m, -Y * h.y(), X, Z, h.x(), h.z(), uv_repeat_mm);   // -y
  AddFace(&m, Z * h.z(), X, Y, h.x(), h.y(), uv_repeat_mm);    // +z
  AddFace(&m, -Z * h.z(), X, -Y, h.x(), h.y(), uv_repeat_mm);  // -z
  return m;
}

Mesh MakeEllipsoid(const Eigen::Vector3d& semi_axes_mm, int segments, const Material& material) {
  for (int i = 0; i < 3; ++i)
    Require(semi_axes_mm[i] > 0 && std::isfinite(semi_axes_mm[i]), "MakeEllipsoid",
            "semi_axes_mm[i]", semi_axes_mm[i], "> 0");
  Require(segments >= 6 && segments <= 1024, "MakeEllipsoid", "segments", segments, "6..1024");
  Mesh m;
  m.material = material;
  m.material.double_sided = false;  // closed (shapes.h)
  const int stacks = segments / 2;
  const double a = semi_axes_mm.x(), b = semi_axes_mm.y(), c = semi_axes_mm.z();
  for (int i = 0; i <= stacks; ++i) {
    const double theta = M_PI * i / stacks;
    for (int j = 0; j <= segments; ++j) {
      const double phi = 2.0 * M_PI * j / segments;
      const Eigen::Vector3d d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                              std::cos(theta));
      const Eigen::Vector3d p(a * d.x(), b * d.y(), c * d.z());
      m.positions_M_mm.push_back(p.cast<float>());
      m.normals_M.push_back(Eigen::Vector3d(p.x() / (a * a), p.y() / (b * b), p.z() / (c * c))
                                .normalized()
                                .cast<float>());
      m.uvs.push_back({static_cast<float>(j) / segments, static_cast<float>(i) / stacks});
    }
  }
  const int row = segments + 1;
  for (int i = 0; i < stacks; ++i) {
    for (int j = 0; j < segments; ++j) {
      const std::uint32_t v00 = i * row + j, v10 = (i + 1) * row + j, v11 = (i + 1) * row + j + 1,
                          v01 = i * row + j + 1;
      if (i != stacks - 1) m.indices.insert(m.indices.end(), {v00, v10, v11});
      if (i != 0) m.indices.insert(m.indices.end(), {v00, v11, v01});
    }
  }
  return m;
}

Mesh MakeCylinder(double radius_mm, double height_mm, int segments, const Material& material) {
  Require(radius_mm > 0 && std::isfinite(radius_mm), "MakeCylinder", "radius_mm", radius_mm, "> 0");
  Require(height_mm > 0 && std::isfinite(height_mm), "MakeCylinder", "height_mm", height_mm, "> 0");
  Require(segments >= 3 && segments <= 1024, "MakeCylinder", "segments", segments, "3..1024");
  Mesh m;
  m.material = material;
  m.material.double_sided = false;  // closed (shapes.h)
  const float r = static_cast<float>(radius_mm), h = static_cast<float>(height_mm);
  for (int j = 0; j <= segments; ++j) {  // side
    const float phi = static_cast<float>(2.0 * M_PI * j / segments);
    const Eigen::Vector3f d(std::cos(phi), std::sin(phi), 0.0f);
    m.positions_M_mm.push_back(d * r);
    m.positions_M_mm.push_back(d * r + Eigen::Vector3f(0, 0, h));
    m.normals_M.push_back(d);
    m.normals_M.push_back(d);
    m.uvs.push_back({static_cast<float>(j) / segments, 1.0f});
    m.uvs.push_back({static_cast<float>(j) / segments, 0.0f});
  }
  for (int j = 0; j < segments; ++j) {
    const std::uint32_t b0 = 2 * j, t0 = 2 * j + 1, b1 = 2 * j + 2, t1 = 2 * j + 3;
    m.indices.insert(m.indices.end(), {b0, b1, t1, b0, t1, t0});
  }
  for (int cap = 0; cap < 2; ++cap) {  // bottom (-z) and top (+z)
    const float z = cap == 0 ? 0.0f : h;
    const Eigen::Vector3f n(0, 0, cap == 0 ? -1.0f : 1.0f);
    const auto centre = static_cast<std::uint32_t>(m.positions_M_mm.size());
    m.positions_M_mm.push_back({0, 0, z});
    m.normals_M.push_back(n);
    m.uvs.push_back({0.5f, 0.5f});
    for (int j = 0; j <= segments; ++j) {
      const float phi = static_cast<float>(2.0 * M_PI * j / segments);
      m.positions_M_mm.push_back({r * std::cos(phi), r * std::sin(phi), z});
      m.normals_M.push_back(n);
      m.uvs.push_back({0.5f + 0.5f * std::cos(phi), 0.5f - 0.5f * std::sin(phi)});
    }
    for (int j = 0; j < segments; ++j) {
      const std::uint32_t p0 = centre + 1 + j, p1 = centre + 2 + j;
      if (cap == 0)
        m.indices.insert(m.indices.end(), {centre, p1, p0});
      else
        m.indices.insert(m.indices.end(), {centre, p0, p1});
    }
  }
  return m;
}

}  // namespace heed::sim
