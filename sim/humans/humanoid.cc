// The glTF 2.0 humanoid generator (humanoid.h). Everything is authored in the character frame M
// (x forward, y left, z up, mm) and converted once, when written, to glTF's frame (metres,
// y up, facing +z: x_g = y_M, y_g = z_M, z_g = x_M).

#include "heed/sim/humans/humanoid.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "text.h"

namespace heed::sim {
namespace {

using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;
using json = nlohmann::json;
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// ---- Skeleton ---------------------------------------------------------------------------------

enum J {
  kRoot,
  kHips,
  kSpine,
  kChest,
  kNeck,
  kHead,
  kShoulderL,
  kUpperArmL,
  kLowerArmL,
  kHandL,
  kShoulderR,
  kUpperArmR,
  kLowerArmR,
  kHandR,
  kUpperLegL,
  kLowerLegL,
  kFootL,
  kUpperLegR,
  kLowerLegR,
  kFootR,
  kNumJoints
};
const std::array<const char*, kNumJoints> kJointNames = {
    "root",        "hips",        "spine",       "chest",       "neck",
    "head",        "shoulder_l",  "upper_arm_l", "lower_arm_l", "hand_l",
    "shoulder_r",  "upper_arm_r", "lower_arm_r", "hand_r",      "upper_leg_l",
    "lower_leg_l", "foot_l",      "upper_leg_r", "lower_leg_r", "foot_r"};
const std::array<int, kNumJoints> kParent = {
    -1,         kRoot,      kHips,      kSpine, kChest,     kNeck,      kChest,
    kShoulderL, kUpperArmL, kLowerArmL, kChest, kShoulderR, kUpperArmR, kLowerArmR,
    kHips,      kUpperLegL, kLowerLegL, kHips,  kUpperLegR, kLowerLegR};

Quat Ry(double a) { return Quat(Eigen::AngleAxisd(a, Vec3::UnitY())); }
Quat Rz(double a) { return Quat(Eigen::AngleAxisd(a, Vec3::UnitZ())); }

// Heights of the body's landmarks for a head of the age's size: an adult's are fractions f of the
// height; a larger (child's) head moves the neck and what is above it down with the head, and the
// body below the neck is compressed to fit (children's legs and trunk are shorter relative to
// their height). An adult's heights are the adult fractions exactly.
struct Heights {
  double H = 0;
  double head_scale = 1;  // head height / an adult's head height at this stature
  double Z(double f) const {
    if (head_scale == 1.0) return f * H;
    constexpr double kNeck = 0.845;
    if (f >= kNeck) return H - (1.0 - f) * head_scale * H;
    const double neck = H - (1.0 - kNeck) * head_scale * H;
    return f / kNeck * neck;
  }
};

// Body measurements in M (mm), from the height, age and build.
struct Body {
  double H = 0, girth = 1;
  Heights z;                       // landmark heights for the age's head size
  std::array<Vec3, kNumJoints> p;  // joint positions, bind pose (all joint rotations identity)
  Vec3 head_c, head_semi;          // head ellipsoid centre and semi-axes (x depth, y width, z)
  double arm_r = 0, forearm_r = 0, thigh_r = 0, shin_r = 0;
  double glass_r = 35, glass_h = 110;
  Vec3 palm_offset;  // hand joint (wrist) to palm centre
  Vec3 glass_local;  // glass centre from the right hand joint (bind axes)
  // Keypoints (bind pose, M).
  Vec3 eye_l, eye_r, mouth, chin, crown;
};

// Point on the head ellipsoid's front at lateral y and height z (relative to the centre).
Vec3 HeadFront(const Body& b, double y, double z) {
  const double u = y / b.head_semi.y(), v = z / b.head_semi.z();
  const double x = b.head_semi.x() * std::sqrt(std::max(0.0, 1.0 - u * u - v * v));
  return b.head_c + Vec3(x, y, z);
}

Body MakeBody(const HumanoidParams& hp, double eye_spacing_mm) {
  Body b;
  const double H = hp.height_mm;
  b.H = H;
  b.girth = hp.girth;
  const double g = hp.girth;
  const double sw = hp.shoulder_width_mm > 0 ? hp.shoulder_width_mm : 0.23 * H;
  const double age = hp.age_years > 0 ? hp.age_years : DefaultAgeForHeight(H);
  Heights& z = b.z;
  z = Heights{H, 1.0};
  if (age >= 18.0) {
    b.head_semi = Vec3(0.056 * H, 0.044 * H, 0.065 * H);
  } else {
    const HeadProportions hp_age = HeadProportionsForAge(age);
    const double hh = hp_age.height_over_stature * H;
    b.head_semi = 0.5 * hh * Vec3(hp_age.depth_over_height, hp_age.width_over_height, 1.0);
    z.head_scale = hp_age.height_over_stature / 0.13;
  }
  b.head_c = Vec3(0, 0, H - b.head_semi.z());
  b.arm_r = 0.026 * H * g;
  b.forearm_r = 0.021 * H * g;
  b.thigh_r = 0.043 * H * g;
  b.shin_r = 0.030 * H * g;
  const double torso_half = 0.075 * H * g;
  const double ya = std::max(0.5 * sw - 0.012 * H, torso_half + 0.6 * b.arm_r);
  b.p[kRoot] = Vec3(0, 0, 0);
  b.p[kHips] = Vec3(0, 0, z.Z(0.53));
  b.p[kSpine] = Vec3(0, 0, z.Z(0.60));
  b.p[kChest] = Vec3(0, 0, z.Z(0.70));
  b.p[kNeck] = Vec3(-0.005 * H, 0, z.Z(0.845));
  b.p[kHead] = Vec3(-0.006 * H, 0, z.Z(0.905));
  for (int s : {1, -1}) {  // left (+y) then right
    const int o = s > 0 ? 0 : 4;
    b.p[kShoulderL + o] = Vec3(-0.005 * H, s * 0.025 * H, z.Z(0.815));
    b.p[kUpperArmL + o] = Vec3(-0.005 * H, s * ya, z.Z(0.81));
    b.p[kLowerArmL + o] = Vec3(-0.010 * H, s * (ya + 0.008 * H), z.Z(0.624));
    b.p[kHandL + o] = Vec3(0.0, s * (ya + 0.014 * H), z.Z(0.478));
    const int l = s > 0 ? 0 : 3;
    b.p[kUpperLegL + l] = Vec3(0, s * 0.052 * H, z.Z(0.50));
    b.p[kLowerLegL + l] = Vec3(0.005 * H, s * 0.052 * H, z.Z(0.285));
    b.p[kFootL + l] = Vec3(0, s * 0.052 * H, z.Z(0.045));
  }
  b.palm_offset = Vec3(0, 0, -0.043 * H);
  // The glass: axis along the thumb (+x in the hand's bind axes), held against the palm.
  b.glass_local = b.palm_offset + Vec3(0, b.glass_r + 12.0, 0);
  // Face keypoints, consistent with the face texture's layout (face.h): eye line at 45 % of the
  // head height from the crown, mouth 0.295 head heights below it.
  const double hh = 2 * b.head_semi.z();
  const double eye_z = b.head_semi.z() - 0.45 * hh;
  const double mouth_z = eye_z - 0.295 * hh;
  b.eye_l = HeadFront(b, 0.5 * eye_spacing_mm, eye_z);
  b.eye_r = HeadFront(b, -0.5 * eye_spacing_mm, eye_z);
  b.mouth = HeadFront(b, 0, mouth_z);
  b.chin = HeadFront(b, 0, -0.96 * b.head_semi.z());
  b.crown = b.head_c + Vec3(0, 0, b.head_semi.z());
  return b;
}

// ---- Meshes -----------------------------------------------------------------------------------

struct Influences {
  std::array<int, 4> j{0, 0, 0, 0};
  std::array<double, 4> w{1, 0, 0, 0};
};

Influences One(int j) {
  Influences i;
  i.j = {j, 0, 0, 0};
  return i;
}

using WeightFn = std::function<Influences(const Vec3&)>;

// Smooth skinning along a limb segment A (joint `primary`) -> B: near A the weight blends with
// `parent`, near B with `child` (each reaching one half at the joint), over `blend_mm`.
WeightFn Segment(const Vec3& A, const Vec3& B, int primary, int parent, int child,
                 double blend_mm) {
  return [=](const Vec3& p) {
    const Vec3 ab = B - A;
    const double len = ab.norm();
    const double t = (p - A).dot(ab) / len;  // mm from A along the segment
    auto fall = [&](double d) {
      const double x = std::clamp(d / blend_mm, 0.0, 1.0);
      return 0.5 * (1.0 - x * x * (3.0 - 2.0 * x));
    };
    const double wp = parent >= 0 ? fall(t) : 0.0;
    const double wc = child >= 0 ? fall(len - t) : 0.0;
    Influences in;
    in.j = {primary, parent >= 0 ? parent : 0, child >= 0 ? child : 0, 0};
    in.w = {1.0 - wp - wc, wp, wc, 0.0};
    return in;
  };
}

struct MeshData {
  std::string name;
  int material = 0;
  std::vector<Vec3> pos, nrm;
  std::vector<Eigen::Vector2d> uv;
  std::vector<Influences> inf;
  std::vector<std::uint32_t> idx;

  std::uint32_t Add(const Vec3& p, const Vec3& n, const WeightFn& w,
                    const Eigen::Vector2d& t = Eigen::Vector2d::Zero()) {
    pos.push_back(p);
    nrm.push_back(n.normalized());
    uv.push_back(t);
    inf.push_back(w(p));
    return static_cast<std::uint32_t>(pos.size() - 1);
  }
  // Triangle a, b, c, wound counter-clockwise seen from outside (the side the normals face).
  void Tri(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    const Vec3 n = (pos[b] - pos[a]).cross(pos[c] - pos[a]);
    if (n.squaredNorm() < 1e-12) return;  // degenerate at a pole
    if (n.dot(nrm[a] + nrm[b] + nrm[c]) < 0) std::swap(b, c);
    idx.insert(idx.end(), {a, b, c});
  }
  // Quads of a (rows x cols) vertex grid starting at `first`.
  void Grid(std::uint32_t first, int rows, int cols,
            const std::function<bool(std::uint32_t)>& keep = nullptr) {
    for (int r = 0; r + 1 < rows; ++r) {
      for (int c = 0; c + 1 < cols; ++c) {
        const std::uint32_t a = first + r * cols + c, b = a + 1, d = a + cols, e = d + 1;
        if (keep && !(keep(a) && keep(b) && keep(d) && keep(e))) continue;
        Tri(a, d, e);
        Tri(a, e, b);
      }
    }
  }
};

// Ellipsoid (semi-axes along M axes) as a latitude/longitude grid; azimuth from `az0` to `az1`
// (radians, 0 = forward, +pi/2 = left). uv_fn gives texture coordinates from the unit-sphere
// direction.
void AddEllipsoid(MeshData* m, const Vec3& c, const Vec3& semi, int rings, int segs,
                  const WeightFn& w, double az0 = -kPi, double az1 = kPi,
                  const std::function<Eigen::Vector2d(const Vec3&)>& uv_fn = nullptr,
                  const std::function<bool(const Vec3&)>& keep = nullptr) {
  const std::uint32_t first = static_cast<std::uint32_t>(m->pos.size());
  std::vector<bool> kept;
  for (int r = 0; r <= rings; ++r) {
    const double th = kPi * r / rings;  // from the top
    for (int s = 0; s <= segs; ++s) {
      const double az = az0 + (az1 - az0) * s / segs;
      const Vec3 d(std::sin(th) * std::cos(az), std::sin(th) * std::sin(az), std::cos(th));
      const Vec3 p = c + semi.cwiseProduct(d);
      const Vec3 n = d.cwiseQuotient(semi);
      m->Add(p, n, w, uv_fn ? uv_fn(d) : Eigen::Vector2d::Zero());
      kept.push_back(!keep || keep(d));
    }
  }
  m->Grid(first, rings + 1, segs + 1, [&](std::uint32_t i) { return bool(kept[i - first]); });
}

// Capsule from A (radius ra) to B (radius rb) with hemispherical ends.
void AddCapsule(MeshData* m, const Vec3& A, const Vec3& B, double ra, double rb, int segs,
                const WeightFn& w) {
  const Vec3 u = (B - A).normalized();
  const Vec3 v = u.unitOrthogonal(), x = u.cross(v);
  const double len = (B - A).norm();
  struct Ring {
    Vec3 c;
    double r;
    double along;
  };  // along: normal's component on u
  std::vector<Ring> rings;
  const int cap = 5;
  for (int i = 0; i <= cap; ++i) {  // A's hemisphere, from the pole
    const double a = -0.5 * kPi + 0.5 * kPi * i / cap;
    rings.push_back({A + u * (ra * std::sin(a)), ra * std::cos(a), std::sin(a)});
  }
  const int mid = std::max(2, static_cast<int>(len / 40.0));
  const double slope = (ra - rb) / len;
  for (int i = 1; i < mid; ++i) {
    const double t = double(i) / mid;
    rings.push_back({A + u * (len * t), ra + (rb - ra) * t, slope});
  }
  for (int i = 0; i <= cap; ++i) {  // B's hemisphere, to the pole
    const double a = 0.5 * kPi * i / cap;
    rings.push_back({B + u * (rb * std::sin(a)), rb * std::cos(a), std::sin(a)});
  }
  const std::uint32_t first = static_cast<std::uint32_t>(m->pos.size());
  for (const Ring& r : rings) {
    for (int s = 0; s <= segs; ++s) {
      const double az = 2 * kPi * s / segs;
      const Vec3 radial = v * std::cos(az) + x * std::sin(az);
      const double rad = std::sqrt(std::max(0.0, 1.0 - r.along * r.along));
      m->Add(r.c + radial * r.r, radial * rad + u * r.along, w);
    }
  }
  m->Grid(first, static_cast<int>(rings.size()), segs + 1);
}

// Closed cylinder: base centre c0, axis (unit) a, radius r, height h.
void AddCylinder(MeshData* m, const Vec3& c0, const Vec3& a, double r, double h, int segs,
                 const WeightFn& w) {
  const Vec3 v = a.unitOrthogonal(), x = a.cross(v);
  for (int cap = 0; cap < 2; ++cap) {  // bottom and top discs
    const Vec3 c = c0 + a * (cap * h), n = cap ? a : Vec3(-a);
    const std::uint32_t centre = m->Add(c, n, w);
    const std::uint32_t first = static_cast<std::uint32_t>(m->pos.size());
    for (int s = 0; s < segs; ++s) {
      const double az = 2 * kPi * s / segs;
      m->Add(c + (v * std::cos(az) + x * std::sin(az)) * r, n, w);
    }
    for (int s = 0; s < segs; ++s) m->Tri(centre, first + s, first + (s + 1) % segs);
  }
  const std::uint32_t first = static_cast<std::uint32_t>(m->pos.size());
  for (int e = 0; e < 2; ++e) {
    for (int s = 0; s <= segs; ++s) {
      const double az = 2 * kPi * s / segs;
      const Vec3 radial = v * std::cos(az) + x * std::sin(az);
      m->Add(c0 + a * (e * h) + radial * r, radial, w);
    }
  }
  m->Grid(first, 2, segs + 1);
}

// Box between lo and hi (M axes), flat normals.
void AddBox(MeshData* m, const Vec3& lo, const Vec3& hi, const WeightFn& w) {
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      Vec3 n = Vec3::Zero();
      n[axis] = side ? 1 : -1;
      const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
      std::uint32_t q[4];
      for (int k = 0; k < 4; ++k) {
        Vec3 p;
        p[axis] = side ? hi[axis] : lo[axis];
        p[a1] = (k == 1 || k == 2) ? hi[a1] : lo[a1];
        p[a2] = (k >= 2) ? hi[a2] : lo[a2];
        q[k] = m->Add(p, n, w);
      }
      m->Tri(q[0], q[1], q[2]);
      m->Tri(q[0], q[2], q[3]);
    }
  }
}

// Piecewise-linear table lookup, x ascending.
double Interp(const std::vector<std::pair<double, double>>& t, double x) {
  if (x <= t.front().first) return t.front().second;
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (x <= t[i].first) {
      const double f = (x - t[i - 1].first) / (t[i].first - t[i - 1].first);
      return t[i - 1].second + f * (t[i].second - t[i - 1].second);
    }
  }
  return t.back().second;
}

enum Mat { kMatSkin, kMatShirt, kMatTrousers, kMatShoes, kMatHead, kMatHair, kMatGlass };

// The hair cap (and, for long hair, a drape behind the neck) on the head ellipsoid.
void AddHair(const HumanoidParams& hp, const Body& b, MeshData* hair) {
  const bool is_long = hp.hair == HairStyle::kLong;
  // Keep the cap above a cut height that falls from the hairline (front) to the nape (back).
  const std::vector<std::pair<double, double>> cut =
      is_long ? std::vector<std::pair<double, double>>{{0, 0.58},
                                                       {55, 0.45},
                                                       {75, -0.1},
                                                       {100, -0.75},
                                                       {180, -0.9}}
              : std::vector<std::pair<double, double>>{
                    {0, 0.58}, {55, 0.45}, {85, 0.2}, {120, -0.2}, {180, -0.45}};
  auto keep = [cut](const Vec3& d) {
    const double az = std::abs(std::atan2(d.y(), d.x())) / kDeg;
    return d.z() >= Interp(cut, az);
  };
  AddEllipsoid(
      hair, b.head_c, b.head_semi * 1.07, 24, 32, [](const Vec3&) { return One(kHead); }, -kPi, kPi,
      nullptr, keep);
  if (is_long) {  // a drape behind the neck, down to the shoulders
    const Vec3 c = b.head_c + Vec3(-0.55 * b.head_semi.x(), 0, -0.95 * b.head_semi.z());
    const Vec3 semi(0.35 * b.head_semi.x(), 0.95 * b.head_semi.y(), 0.9 * b.head_semi.z());
    AddEllipsoid(hair, c, semi, 12, 16, [](const Vec3&) { return One(kHead); });
  }
}

// A voluminous rounded afro standing off the head, or short hair with a bun behind the crown.
void AddStyledHair(const HumanoidParams& hp, const Body& b, MeshData* hair) {
  if (hp.hair == HairStyle::kBun) {
    AddHair(hp, b, hair);  // the short cap
    const Vec3 c = b.head_c + Vec3(-0.95 * b.head_semi.x(), 0, 0.5 * b.head_semi.z());
    AddEllipsoid(hair, c, Vec3::Constant(0.42 * b.head_semi.y()), 12, 16,
                 [](const Vec3&) { return One(kHead); });
    return;
  }
  const std::vector<std::pair<double, double>> cut = {
      {0, 0.55}, {55, 0.42}, {85, 0.15}, {120, -0.25}, {180, -0.5}};
  auto keep = [cut](const Vec3& d) {
    const double az = std::abs(std::atan2(d.y(), d.x())) / kDeg;
    return d.z() >= Interp(cut, az);
  };
  // It stands off the head by about a fifth of its size, more on top and at the sides.
  const Vec3 semi(b.head_semi.x() * 1.18, b.head_semi.y() * 1.32, b.head_semi.z() * 1.2);
  const Vec3 centre = b.head_c + Vec3(-0.08 * b.head_semi.x(), 0, 0.12 * b.head_semi.z());
  AddEllipsoid(
      hair, centre, semi, 24, 32, [](const Vec3&) { return One(kHead); }, -kPi, kPi, nullptr, keep);
}

std::vector<MeshData> MakeMeshes(const HumanoidParams& hp, const Body& b) {
  const auto& p = b.p;
  const double H = b.H, g = b.girth;
  std::vector<MeshData> meshes;
  meshes.reserve(8);  // references returned by mesh() stay valid
  auto mesh = [&](const char* name, int mat) -> MeshData& {
    meshes.push_back(MeshData{});
    meshes.back().name = name;
    meshes.back().material = mat;
    return meshes.back();
  };
  const double blend = 0.035 * H;
  // Sides around the torso (12, was 16) and limbs (10, was 16) for 320x240: a limb 80 mm across
  // is ~25 px at 2 m, and shading uses interpolated normals, so only silhouettes show the facets.
  // Rings along the limbs (bending at joints), head, hair, neck and hands keep their grid: 6.9k
  // triangles in all (9.2k before). Coarser variants (fewer rings, a 16 x 24 head, coarser skin)
  // reached 197 pairs/s but lowered the dim_light scenario's interest F1 below its threshold for
  // most seeds; this one passed it for 3 of 5 seeds, the original mesh for 3 to 4.
  const int segs = 12, limb_segs = 10;

  // Head first (MeshPart kHead), textured over its front half: planar projection onto the
  // face image (face.h layout); the back half maps to the image's plain-skin corner.
  MeshData& head = mesh("head", kMatHead);
  auto front_uv = [](const Vec3& d) {
    return Eigen::Vector2d(0.5 + 0.5 * d.y(), 0.5 - 0.5 * d.z());
  };
  auto back_uv = [](const Vec3&) { return Eigen::Vector2d(0.01, 0.99); };
  AddEllipsoid(
      &head, b.head_c, b.head_semi, 24, 16, [](const Vec3&) { return One(kHead); }, -0.5 * kPi,
      0.5 * kPi, front_uv);
  AddEllipsoid(
      &head, b.head_c, b.head_semi, 24, 16, [](const Vec3&) { return One(kHead); }, 0.5 * kPi,
      1.5 * kPi, back_uv);

  if (hp.hair != HairStyle::kNone) {
    if (hp.hair == HairStyle::kBun || hp.hair == HairStyle::kAfro) {
      AddStyledHair(hp, b, &mesh("hair", kMatHair));
    } else {
      AddHair(hp, b, &mesh("hair", kMatHair));
    }
  }

  // Skin: neck and hands.
  MeshData& skin = mesh("skin", kMatSkin);
  AddCapsule(&skin, p[kNeck] + Vec3(0, 0, -0.02 * H), p[kHead] + Vec3(0.01 * H, 0, 0.01 * H),
             0.032 * H * std::sqrt(g), 0.030 * H * std::sqrt(g), 16,
             Segment(p[kNeck], p[kHead], kNeck, kChest, kHead, 0.02 * H));
  for (int hand : {kHandL, kHandR}) {
    const Vec3 c = p[hand] + b.palm_offset;
    AddEllipsoid(&skin, c, Vec3(0.026 * H, 0.013 * H, 0.048 * H), 8, 12,
                 Segment(p[hand], c, hand, hand - 1, -1, 0.015 * H));
  }

  // Shirt: chest, abdomen, shoulders, arms.
  MeshData& shirt = mesh("shirt", kMatShirt);
  const double sw = std::abs(p[kUpperArmL].y());
  AddEllipsoid(&shirt, Vec3(-0.005 * H, 0, b.z.Z(0.745)),
               Vec3(0.064 * H * g, std::max(sw - 0.01 * H, 0.078 * H * g), b.z.Z(0.095)), 14, segs,
               Segment(p[kSpine], p[kNeck], kChest, kSpine, -1, 0.06 * H));
  AddEllipsoid(&shirt, Vec3(0, 0, b.z.Z(0.625)), Vec3(0.058 * H * g, 0.075 * H * g, b.z.Z(0.08)),
               12, segs, Segment(p[kSpine], p[kChest], kSpine, kHips, kChest, 0.05 * H));
  for (int s = 0; s < 2; ++s) {
    const int o = 4 * s;
    AddCapsule(&shirt, p[kShoulderL + o], p[kUpperArmL + o], 0.028 * H * g, b.arm_r * 1.1,
               limb_segs,
               Segment(p[kShoulderL + o], p[kUpperArmL + o], kShoulderL + o, kChest, kUpperArmL + o,
                       0.02 * H));
    AddCapsule(&shirt, p[kUpperArmL + o], p[kLowerArmL + o], b.arm_r, 0.85 * b.arm_r, limb_segs,
               Segment(p[kUpperArmL + o], p[kLowerArmL + o], kUpperArmL + o, kShoulderL + o,
                       kLowerArmL + o, blend));
    AddCapsule(&shirt, p[kLowerArmL + o], p[kHandL + o], b.forearm_r, 0.75 * b.forearm_r, limb_segs,
               Segment(p[kLowerArmL + o], p[kHandL + o], kLowerArmL + o, kUpperArmL + o, kHandL + o,
                       0.025 * H));
  }

  // Trousers: pelvis and legs.
  MeshData& trousers = mesh("trousers", kMatTrousers);
  AddEllipsoid(&trousers, Vec3(0, 0, b.z.Z(0.535)), Vec3(0.062 * H * g, 0.095 * H * g, b.z.Z(0.06)),
               12, segs, [](const Vec3&) { return One(kHips); });
  for (int s = 0; s < 2; ++s) {
    const int o = 3 * s;
    AddCapsule(&trousers, p[kUpperLegL + o], p[kLowerLegL + o], b.thigh_r, 0.70 * b.thigh_r,
               limb_segs,
               Segment(p[kUpperLegL + o], p[kLowerLegL + o], kUpperLegL + o, kHips, kLowerLegL + o,
                       blend));
    AddCapsule(&trousers, p[kLowerLegL + o], p[kFootL + o] + Vec3(0, 0, 0.01 * H), b.shin_r,
               0.72 * b.shin_r, limb_segs,
               Segment(p[kLowerLegL + o], p[kFootL + o], kLowerLegL + o, kUpperLegL + o, kFootL + o,
                       0.03 * H));
  }

  // Shoes: boxes under the ankles.
  MeshData& shoes = mesh("shoes", kMatShoes);
  for (int s = 0; s < 2; ++s) {
    const Vec3 a = p[kFootL + 3 * s];
    AddBox(&shoes, Vec3(a.x() - 0.035 * H, a.y() - 0.028 * H, 0.0),
           Vec3(a.x() + 0.115 * H, a.y() + 0.028 * H, a.z() + 0.012 * H),
           [s](const Vec3&) { return One(kFootL + 3 * s); });
  }

  // The glass (MeshPart kProp), rigid on the right hand, its axis along the thumb (+x).
  MeshData& glass = mesh("glass", kMatGlass);
  AddCylinder(&glass, p[kHandR] + b.glass_local - Vec3(0.5 * b.glass_h, 0, 0), Vec3::UnitX(),
              b.glass_r, b.glass_h, 12, [](const Vec3&) { return One(kHandR); });
  return meshes;
}

// ---- Clips ------------------------------------------------------------------------------------

// One key of a clip: local rotations of joints (identity if absent) and the hips' offset.
struct Key {
  double t = 0;
  std::array<Quat, kNumJoints> r;
  Vec3 hips_offset = Vec3::Zero();  // added to the hips' bind translation
  Key() { r.fill(Quat::Identity()); }
};

struct Clip {
  std::string name;
  std::vector<Key> keys;
  std::array<bool, kNumJoints> rotates{};  // joints with a rotation channel
  bool moves_hips = false;
};

double Bump(double phase, double centre, double sigma) {
  double d = std::fmod(phase - centre + 1.5, 1.0) - 0.5;  // periodic distance
  return std::exp(-0.5 * (d / sigma) * (d / sigma));
}

template <typename F>
Clip Sampled(const std::string& name, double duration_s, int n, F&& fill) {
  Clip c;
  c.name = name;
  for (int i = 0; i <= n; ++i) {
    Key k;
    k.t = duration_s * i / n;
    fill(k.t, &k);
    c.keys.push_back(k);
  }
  for (const Key& k : c.keys) {
    for (int j = 0; j < kNumJoints; ++j) {
      if (!k.r[j].isApprox(Quat::Identity(), 1e-12)) c.rotates[j] = true;
    }
    if (!k.hips_offset.isZero()) c.moves_hips = true;
  }
  return c;
}

// Two-bone IK for an arm: sets the upper arm, lower arm and hand locals (parents unrotated) so
// that the wrist reaches `wrist` and the hand has global rotation R_hand. Elbow towards `pole`.
void ArmIk(const Body& b, int upper, const Vec3& wrist, const Quat& R_hand, const Vec3& pole,
           Key* k) {
  const Vec3 S = b.p[upper], E0 = b.p[upper + 1], W0 = b.p[upper + 2];
  const double l1 = (E0 - S).norm(), l2 = (W0 - E0).norm();
  Vec3 d = wrist - S;
  const double dist = std::clamp(d.norm(), std::abs(l1 - l2) + 1.0, l1 + l2 - 1.0);
  const Vec3 e = d.normalized();
  const double ca = std::clamp((l1 * l1 + dist * dist - l2 * l2) / (2 * l1 * dist), -1.0, 1.0);
  const Vec3 perp = (pole - pole.dot(e) * e).normalized();
  const Vec3 E = S + l1 * (ca * e + std::sqrt(1 - ca * ca) * perp);
  const Vec3 W = S + e * dist;
  const Quat R1 = Quat::FromTwoVectors(E0 - S, E - S);
  const Quat R2 = Quat::FromTwoVectors(R1 * (W0 - E0), W - E) * R1;
  k->r[upper] = R1;
  k->r[upper + 1] = R1.conjugate() * R2;
  k->r[upper + 2] = R2.conjugate() * R_hand;
}

std::vector<Clip> MakeClips(const Body& b) {
  const double H = b.H;
  std::vector<Clip> clips;
  using F = HumanoidClipFacts;

  clips.push_back(Sampled("idle", F::kIdleDurationS, 32, [&](double t, Key* k) {
    const double w = 2 * kPi * t / F::kIdleDurationS;
    k->r[kChest] = Ry(1.2 * kDeg * std::sin(2 * w));  // breathing
    k->r[kHead] = Rz(3 * kDeg * std::sin(w)) * Ry(2 * kDeg * std::sin(w + 1.0));
    k->r[kUpperArmL] = Ry(-2 * kDeg * std::sin(w));
    k->r[kUpperArmR] = Ry(2 * kDeg * std::sin(w));
    k->hips_offset = Vec3(0, 8.0 * std::sin(w), 0);  // weight shift
  }));

  clips.push_back(Sampled("walk", F::kWalkCycleS, 32, [&](double t, Key* k) {
    const double ph = t / F::kWalkCycleS;  // right heel strike at 0, left at 0.5
    for (int s = 0; s < 2; ++s) {          // s 0: right leg, 1: left leg
      const double q = ph + 0.5 * s;
      const double flex = (10 + 20 * std::cos(2 * kPi * q)) * kDeg;  // thigh forward
      const double knee = (5 + 15 * Bump(q, 0.12, 0.07) + 55 * Bump(q, 0.72, 0.11)) * kDeg;
      const double ankle = (8 * Bump(q, 0.45, 0.1) - 15 * Bump(q, 0.62, 0.06)) * kDeg;
      const int leg = s == 0 ? kUpperLegR : kUpperLegL;
      k->r[leg] = Ry(-flex);
      k->r[leg + 1] = Ry(knee);
      k->r[leg + 2] = Ry(-ankle);
      // The arm swings with the opposite leg.
      const int arm = s == 0 ? kUpperArmR : kUpperArmL;
      k->r[arm] = Ry(18 * kDeg * std::cos(2 * kPi * q));
      k->r[arm + 1] = Ry(-(15 + 10 * std::cos(2 * kPi * q + kPi)) * kDeg);
    }
    k->r[kHips] = Rz(5 * kDeg * std::cos(2 * kPi * ph));
    k->r[kSpine] = Rz(-3 * kDeg * std::cos(2 * kPi * ph));
    k->r[kChest] = Rz(-3 * kDeg * std::cos(2 * kPi * ph));
    k->r[kHead] = Rz(1 * kDeg * std::cos(2 * kPi * ph));
    k->hips_offset = Vec3(0, -0.009 * H * std::sin(2 * kPi * ph),
                          -0.012 * H - 0.009 * H * std::cos(4 * kPi * ph));
  }));

  clips.push_back(Sampled("turn_head", F::kTurnHeadDurationS, 32, [&](double t, Key* k) {
    k->r[kHead] = Rz(F::kTurnHeadYawDeg * kDeg * std::sin(2 * kPi * t / F::kTurnHeadDurationS));
  }));

  clips.push_back(Sampled("nod", F::kNodDurationS, 32, [&](double t, Key* k) {
    const double s = std::sin(kPi * t / (2 * F::kNodPeakS));
    k->r[kHead] = Ry(F::kNodPitchDeg * kDeg * s * s);  // + pitches the face down
  }));

  // Drink: from holding the glass at the waist, raise it to the mouth by kDrinkAtMouthS and
  // hold it there, tilted, its rim at the lips (occluding the lower face).
  {
    const Quat R_hold = Ry(-90 * kDeg);  // fingers forward, thumb (glass axis) up
    const Quat R_drink = Ry(-40 * kDeg) * R_hold;
    const Vec3 glass_hold(0.17 * H, -0.09 * H, b.z.Z(0.60));
    const Vec3 axis_drink = R_drink * Vec3::UnitX();
    const Vec3 glass_drink = b.mouth + Vec3(8, 0, 0) - axis_drink * (0.5 * b.glass_h);
    const Vec3 pole(0.2, -0.6, -1.0);
    clips.push_back(Sampled("drink", F::kDrinkDurationS, 30, [&](double t, Key* k) {
      const double x = std::clamp(t / F::kDrinkAtMouthS, 0.0, 1.0);
      const double f = x * x * (3 - 2 * x);
      const Quat R = R_hold.slerp(f, R_drink);
      // The path arcs forward a little on its way up.
      const Vec3 c =
          glass_hold + f * (glass_drink - glass_hold) + Vec3(0.03 * H * std::sin(kPi * f), 0, 0);
      const Vec3 wrist = c - R * b.glass_local;
      ArmIk(b, kUpperArmR, wrist, R, pole, k);
      k->r[kUpperArmL] = Ry(-2 * kDeg * f);
    }));
  }

  // Crouch: hips down and back, feet flat on the floor (planar two-bone leg IK).
  clips.push_back(Sampled("crouch", F::kCrouchDurationS, 30, [&](double t, Key* k) {
    const double x = t < 1 ? t : (t < 2 ? 1.0 : 3.0 - t);
    const double c = x * x * (3 - 2 * x);
    const Vec3 drop(-0.06 * H * c, 0, -0.20 * H * c);
    k->hips_offset = drop;
    for (int s = 0; s < 2; ++s) {
      const int leg = s == 0 ? kUpperLegL : kUpperLegR;
      const Vec3 hip = b.p[leg] + drop, knee0 = b.p[leg + 1], ankle = b.p[leg + 2];
      const double l1 = (knee0 - b.p[leg]).norm(), l2 = (ankle - knee0).norm();
      const Vec3 d = ankle - hip;  // in the x-z plane
      const double dist = std::clamp(d.norm(), 1.0, l1 + l2 - 0.5);
      const double ca = std::clamp((l1 * l1 + dist * dist - l2 * l2) / (2 * l1 * dist), -1., 1.);
      // Angles from straight down, + forward (about -y).
      const double to_ankle = std::atan2(d.x(), -d.z());
      const double thigh = to_ankle + std::acos(ca);  // knee forward
      const Vec3 knee = hip + l1 * Vec3(std::sin(thigh), 0, -std::cos(thigh));
      const Vec3 shin_d = ankle - knee;
      const double shin = std::atan2(shin_d.x(), -shin_d.z());
      const double rest_thigh = std::atan2((knee0 - b.p[leg]).x(), -(knee0 - b.p[leg]).z());
      const double rest_shin = std::atan2((ankle - knee0).x(), -(ankle - knee0).z());
      k->r[leg] = Ry(-(thigh - rest_thigh));
      k->r[leg + 1] = Ry((thigh - rest_thigh) - (shin - rest_shin));
      k->r[leg + 2] = Ry(shin - rest_shin);  // foot stays flat
    }
    k->r[kSpine] = Ry(18 * kDeg * c);  // lean forward
    k->r[kChest] = Ry(8 * kDeg * c);
    k->r[kHead] = Ry(-20 * kDeg * c);  // keep looking ahead
    k->r[kUpperArmL] = Ry(-45 * kDeg * c);
    k->r[kUpperArmR] = Ry(-45 * kDeg * c);
  }));
  return clips;
}

// ---- glTF writing ------------------------------------------------------------------------------

// M (mm) -> glTF (m): x_g = y_M, y_g = z_M, z_g = x_M.
Eigen::Vector3f ToG(const Vec3& v, double scale) {
  return Eigen::Vector3f(float(v.y() * scale), float(v.z() * scale), float(v.x() * scale));
}
Quat ToG(const Quat& q) { return Quat(q.w(), q.y(), q.z(), q.x()); }  // same permutation

class BinaryBuffer {
 public:
  // Appends bytes as a new buffer view (4-byte aligned); returns its index.
  int View(const void* data, std::size_t bytes, int target, json* views) {
    while (bytes_.size() % 4) bytes_.push_back(0);
    json v = {{"buffer", 0}, {"byteOffset", bytes_.size()}, {"byteLength", bytes}};
    if (target) v["target"] = target;
    const auto* p = static_cast<const std::uint8_t*>(data);
    bytes_.insert(bytes_.end(), p, p + bytes);
    views->push_back(v);
    return static_cast<int>(views->size() - 1);
  }
  std::vector<std::uint8_t>& bytes() { return bytes_; }

 private:
  std::vector<std::uint8_t> bytes_;
};

constexpr int kFloat = 5126, kUShort = 5123, kUInt = 5125;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;

struct Writer {
  json doc;
  BinaryBuffer bin;

  Writer() {
    doc["bufferViews"] = json::array();
    doc["accessors"] = json::array();
  }
  template <typename T>
  int Accessor(const std::vector<T>& data, int comp_type, const char* type, int comps, int target,
               bool min_max = false) {
    const int view = bin.View(data.data(), data.size() * sizeof(T), target, &doc["bufferViews"]);
    json a = {{"bufferView", view},
              {"componentType", comp_type},
              {"count", data.size() / comps},
              {"type", type}};
    if (min_max) {
      std::vector<double> lo(comps, 1e300), hi(comps, -1e300);
      for (std::size_t i = 0; i < data.size(); ++i) {
        lo[i % comps] = std::min<double>(lo[i % comps], data[i]);
        hi[i % comps] = std::max<double>(hi[i % comps], data[i]);
      }
      a["min"] = lo;
      a["max"] = hi;
    }
    doc["accessors"].push_back(a);
    return static_cast<int>(doc["accessors"].size() - 1);
  }
};

json Colour(const Eigen::Vector3f& c) { return json::array({c[0], c[1], c[2], 1.0f}); }

std::string Base64(const std::vector<std::uint8_t>& in) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < in.size(); i += 3) {
    const std::uint32_t n = (std::uint32_t(in[i]) << 16) |
                            (i + 1 < in.size() ? std::uint32_t(in[i + 1]) << 8 : 0) |
                            (i + 2 < in.size() ? std::uint32_t(in[i + 2]) : 0);
    out += k[(n >> 18) & 63];
    out += k[(n >> 12) & 63];
    out += i + 1 < in.size() ? k[(n >> 6) & 63] : '=';
    out += i + 2 < in.size() ? k[n & 63] : '=';
  }
  return out;
}

using internal::Lower;

void Check(bool ok, const std::string& field, const std::string& what) {
  if (!ok) throw std::invalid_argument("HumanoidParams." + field + ": " + what);
}

using internal::Num;

void CheckColour(const Eigen::Vector3f& c, const std::string& field) {
  for (int i = 0; i < 3; ++i) {
    Check(c[i] >= 0.0f && c[i] <= 1.0f, field, "components must be in [0, 1], got " + Num(c[i]));
  }
}

}  // namespace

namespace {

// Head size by age (docs/notes.md, "Head size by age"): age (years), median stature (mm, both
// sexes), head height / stature, head width / head height, head depth / head height.
struct AgeRow {
  double age, stature_mm, height_over_stature, width_over_height, depth_over_height;
};
constexpr std::array<AgeRow, 10> kAgeTable = {{{1, 750, 0.235, 0.740, 0.920},
                                               {2, 870, 0.210, 0.730, 0.910},
                                               {3, 960, 0.195, 0.725, 0.905},
                                               {4, 1030, 0.185, 0.720, 0.900},
                                               {6, 1160, 0.172, 0.700, 0.890},
                                               {8, 1280, 0.161, 0.695, 0.885},
                                               {10, 1380, 0.152, 0.690, 0.880},
                                               {12, 1500, 0.143, 0.685, 0.875},
                                               {15, 1650, 0.136, 0.680, 0.868},
                                               {18, 1750, 0.130, 0.677, 0.862}}};

// The row pair around `x` in the column `key` (increasing), and the fraction between them.
template <typename Key>
std::pair<std::size_t, double> Bracket(double x, Key key) {
  if (x <= key(kAgeTable.front())) return {0, 0.0};
  for (std::size_t i = 1; i < kAgeTable.size(); ++i) {
    if (x <= key(kAgeTable[i])) {
      const double a = key(kAgeTable[i - 1]), b = key(kAgeTable[i]);
      return {i - 1, (x - a) / (b - a)};
    }
  }
  return {kAgeTable.size() - 2, 1.0};
}

}  // namespace

HeadProportions HeadProportionsForAge(double age_years) {
  const auto [i, f] = Bracket(age_years, [](const AgeRow& r) { return r.age; });
  const AgeRow &a = kAgeTable[i], &b = kAgeTable[i + 1];
  auto mix = [f = f](double x, double y) { return x + f * (y - x); };
  return {mix(a.height_over_stature, b.height_over_stature),
          mix(a.width_over_height, b.width_over_height),
          mix(a.depth_over_height, b.depth_over_height)};
}

double StatureForAgeMm(double age_years) {
  const auto [i, f] = Bracket(age_years, [](const AgeRow& r) { return r.age; });
  return kAgeTable[i].stature_mm + f * (kAgeTable[i + 1].stature_mm - kAgeTable[i].stature_mm);
}

double DefaultAgeForHeight(double height_mm) {
  if (height_mm >= 1500.0) return 18.0;
  const auto [i, f] = Bracket(height_mm, [](const AgeRow& r) { return r.stature_mm; });
  return kAgeTable[i].age + f * (kAgeTable[i + 1].age - kAgeTable[i].age);
}

void HumanoidParams::Validate() const {
  Check(height_mm >= kHumanoidMinHeightMm && height_mm <= kHumanoidMaxHeightMm, "height_mm",
        "must be in [" + Num(kHumanoidMinHeightMm) + ", " + Num(kHumanoidMaxHeightMm) + "], got " +
            Num(height_mm));
  Check(age_years == 0.0 || (age_years >= 1.0 && age_years <= 120.0), "age_years",
        "must be 0 (from the height) or in [1, 120], got " + Num(age_years));
  Check(shoulder_width_mm == 0.0 ||
            (shoulder_width_mm >= 0.15 * height_mm && shoulder_width_mm <= 0.32 * height_mm),
        "shoulder_width_mm",
        "must be 0 (automatic) or in [0.15, 0.32] x height_mm, got " + Num(shoulder_width_mm));
  Check(girth >= 0.7 && girth <= 1.6, "girth", "must be in [0.7, 1.6], got " + Num(girth));
  CheckColour(skin_rgb, "skin_rgb");
  CheckColour(hair_rgb, "hair_rgb");
  CheckColour(shirt_rgb, "shirt_rgb");
  CheckColour(trousers_rgb, "trousers_rgb");
  CheckColour(shoes_rgb, "shoes_rgb");
  CheckColour(glass_rgb, "glass_rgb");
  Check(hair == HairStyle::kNone || hair == HairStyle::kShort || hair == HairStyle::kLong ||
            hair == HairStyle::kBun || hair == HairStyle::kAfro,
        "hair", "unknown style " + std::to_string(static_cast<int>(hair)));
  try {
    face.Validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("HumanoidParams.face: ") + e.what());
  }
}

std::vector<std::string> HumanoidClipNames() {
  return {"idle", "walk", "turn_head", "nod", "drink", "crouch"};
}

std::vector<std::string> HumanoidJointNames() {
  return std::vector<std::string>(kJointNames.begin(), kJointNames.end());
}

namespace {

// One vertex's JOINTS_0 / WEIGHTS_0: repeated joints merged, zero weights dropped, normalised.
void AppendInfluences(const Influences& inf, std::vector<std::uint16_t>* jnt,
                      std::vector<float>* wts) {
  std::array<std::uint16_t, 4> jj{0, 0, 0, 0};
  std::array<float, 4> ww{0, 0, 0, 0};
  int n_used = 0;
  double total = 0;
  for (int k = 0; k < 4; ++k) {
    if (inf.w[k] <= 1e-6) continue;
    int slot = -1;
    for (int q = 0; q < n_used; ++q) {
      if (jj[q] == inf.j[k]) slot = q;
    }
    if (slot < 0) {
      slot = n_used++;
      jj[slot] = static_cast<std::uint16_t>(inf.j[k]);
    }
    ww[slot] += static_cast<float>(inf.w[k]);
    total += inf.w[k];
  }
  for (float& x : ww) x = static_cast<float>(x / total);
  jnt->insert(jnt->end(), jj.begin(), jj.end());
  wts->insert(wts->end(), ww.begin(), ww.end());
}

// Nodes: joints 0..19, then the keypoint nodes ("kp_*", read back by Character for
// HeadKeypoints); the mesh nodes follow (AddMeshes).
json MakeNodes(const Body& b) {
  constexpr double kM = 0.001;  // mm -> m
  json nodes = json::array();
  for (int j = 0; j < kNumJoints; ++j) {
    const Vec3 t = kParent[j] < 0 ? b.p[j] : Vec3(b.p[j] - b.p[kParent[j]]);
    const Eigen::Vector3f tg = ToG(t, kM);
    nodes.push_back({{"name", kJointNames[j]}, {"translation", {tg.x(), tg.y(), tg.z()}}});
  }
  for (int j = 0; j < kNumJoints; ++j) {
    if (kParent[j] >= 0) nodes[kParent[j]]["children"].push_back(j);
  }
  // Keypoint nodes ("kp_*", read back by Character for HeadKeypoints).
  const std::vector<std::tuple<const char*, int, Vec3>> kps = {
      {"kp_head_centre", kHead, b.head_c},
      {"kp_left_eye", kHead, b.eye_l},
      {"kp_right_eye", kHead, b.eye_r},
      {"kp_mouth", kHead, b.mouth},
      {"kp_chin", kHead, b.chin},
      {"kp_crown", kHead, b.crown},
      {"kp_hand_r_palm", kHandR, b.p[kHandR] + b.palm_offset}};
  for (const auto& [name, parent, pos] : kps) {
    const Eigen::Vector3f tg = ToG(Vec3(pos - b.p[parent]), kM);
    nodes[parent]["children"].push_back(nodes.size());
    nodes.push_back({{"name", name}, {"translation", {tg.x(), tg.y(), tg.z()}}});
  }

  return nodes;
}

// Skin: inverse bind matrices (joints unrotated: a translation each), column-major.
void AddSkin(const Body& b, Writer* writer) {
  constexpr double kM = 0.001;  // mm -> m
  Writer& w = *writer;
  json& doc = w.doc;
  std::vector<float> ibm;
  json joints = json::array();
  for (int j = 0; j < kNumJoints; ++j) {
    const Eigen::Vector3f tg = ToG(b.p[j], kM);
    const float m[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -tg.x(), -tg.y(), -tg.z(), 1};
    ibm.insert(ibm.end(), m, m + 16);
    joints.push_back(j);
  }
  doc["skins"] = json::array({{{"name", "humanoid"},
                               {"inverseBindMatrices", w.Accessor(ibm, kFloat, "MAT4", 16, 0)},
                               {"joints", joints},
                               {"skeleton", 0}}});
}

// Materials, the face texture (PNG in the buffer).
void AddMaterials(const HumanoidParams& hp, const cv::Mat& face_rgb, Writer* writer) {
  Writer& w = *writer;
  json& doc = w.doc;
  std::vector<std::uint8_t> png;
  {
    cv::Mat bgr;
    cv::cvtColor(face_rgb, bgr, cv::COLOR_RGB2BGR);
    if (!cv::imencode(".png", bgr, png)) throw std::runtime_error("WriteHumanoidGltf: PNG failed");
  }
  const int image_view = w.bin.View(png.data(), png.size(), 0, &doc["bufferViews"]);
  doc["images"] =
      json::array({{{"name", "face"}, {"bufferView", image_view}, {"mimeType", "image/png"}}});
  doc["samplers"] =
      json::array({{{"magFilter", 9729}, {"minFilter", 9987}, {"wrapS", 33071}, {"wrapT", 33071}}});
  doc["textures"] = json::array({{{"sampler", 0}, {"source", 0}}});
  auto material = [](const char* name, const Eigen::Vector3f& c) {
    return json{
        {"name", name},
        {"pbrMetallicRoughness",
         {{"baseColorFactor", Colour(c)}, {"metallicFactor", 0.0}, {"roughnessFactor", 0.8}}}};
  };
  doc["materials"] =
      json::array({material("skin", hp.skin_rgb), material("shirt", hp.shirt_rgb),
                   material("trousers", hp.trousers_rgb), material("shoes", hp.shoes_rgb),
                   material("head", Eigen::Vector3f(1, 1, 1)), material("hair", hp.hair_rgb),
                   material("glass", hp.glass_rgb)});
  doc["materials"][kMatHead]["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
  // Closed surfaces: back faces culled (glTF's default). The hair cap is open at its rim.
  for (json& m : doc["materials"]) m["doubleSided"] = false;
  doc["materials"][kMatHair]["doubleSided"] = true;
}

// Meshes, one node each (appended to `nodes`), and the scene.
void AddMeshes(const std::vector<MeshData>& meshes, json nodes, Writer* writer) {
  constexpr double kM = 0.001;  // mm -> m
  Writer& w = *writer;
  json& doc = w.doc;
  json scene_nodes = json::array({0});
  for (const MeshData& m : meshes) {
    std::vector<float> pos, nrm, uv, wts;
    std::vector<std::uint16_t> jnt;
    for (std::size_t i = 0; i < m.pos.size(); ++i) {
      const Eigen::Vector3f p = ToG(m.pos[i], kM), n = ToG(m.nrm[i], 1.0);
      pos.insert(pos.end(), {p.x(), p.y(), p.z()});
      nrm.insert(nrm.end(), {n.x(), n.y(), n.z()});
      uv.insert(uv.end(), {float(m.uv[i].x()), float(m.uv[i].y())});
      AppendInfluences(m.inf[i], &jnt, &wts);
    }
    json attrs = {{"POSITION", w.Accessor(pos, kFloat, "VEC3", 3, kArrayBuffer, true)},
                  {"NORMAL", w.Accessor(nrm, kFloat, "VEC3", 3, kArrayBuffer)},
                  {"JOINTS_0", w.Accessor(jnt, kUShort, "VEC4", 4, kArrayBuffer)},
                  {"WEIGHTS_0", w.Accessor(wts, kFloat, "VEC4", 4, kArrayBuffer)}};
    if (m.material == kMatHead)
      attrs["TEXCOORD_0"] = w.Accessor(uv, kFloat, "VEC2", 2, kArrayBuffer);
    const int indices = w.Accessor(m.idx, kUInt, "SCALAR", 1, kElementArrayBuffer);
    doc["meshes"].push_back(
        {{"name", m.name},
         {"primitives",
          json::array({{{"attributes", attrs}, {"indices", indices}, {"material", m.material}}})}});
    scene_nodes.push_back(nodes.size());
    nodes.push_back({{"name", "mesh_" + m.name}, {"mesh", doc["meshes"].size() - 1}, {"skin", 0}});
  }
  doc["nodes"] = nodes;
  doc["scenes"] = json::array({{{"name", "humanoid"}, {"nodes", scene_nodes}}});
}

// Animations: a rotation channel per rotating joint, a translation channel for the hips.
void AddAnimations(const std::vector<Clip>& clips, const Body& b, Writer* writer) {
  constexpr double kM = 0.001;  // mm -> m
  Writer& w = *writer;
  json& doc = w.doc;
  for (const Clip& c : clips) {
    json anim = {{"name", c.name}, {"channels", json::array()}, {"samplers", json::array()}};
    std::vector<float> times;
    for (const Key& k : c.keys) times.push_back(static_cast<float>(k.t));
    const int input = w.Accessor(times, kFloat, "SCALAR", 1, 0, true);
    auto add = [&](int node, const char* path_name, const std::vector<float>& values,
                   const char* type, int comps) {
      anim["samplers"].push_back({{"input", input},
                                  {"output", w.Accessor(values, kFloat, type, comps, 0)},
                                  {"interpolation", "LINEAR"}});
      anim["channels"].push_back({{"sampler", anim["samplers"].size() - 1},
                                  {"target", {{"node", node}, {"path", path_name}}}});
    };
    for (int j = 0; j < kNumJoints; ++j) {
      if (!c.rotates[j]) continue;
      std::vector<float> q;
      Quat prev = Quat::Identity();
      for (const Key& k : c.keys) {
        Quat g = ToG(k.r[j]).normalized();
        if (g.dot(prev) < 0) g.coeffs() *= -1;  // shortest path between keys
        prev = g;
        q.insert(q.end(), {float(g.x()), float(g.y()), float(g.z()), float(g.w())});
      }
      add(j, "rotation", q, "VEC4", 4);
    }
    if (c.moves_hips) {
      std::vector<float> t;
      for (const Key& k : c.keys) {
        const Eigen::Vector3f tg = ToG(Vec3(b.p[kHips] - b.p[kRoot] + k.hips_offset), kM);
        t.insert(t.end(), {tg.x(), tg.y(), tg.z()});
      }
      add(kHips, "translation", t, "VEC3", 3);
    }
    doc["animations"].push_back(anim);
  }
}

// Serialise: .glb (JSON chunk + BIN chunk) or .gltf (buffer as a base64 data URI).
std::string Serialise(const std::string& ext, Writer* writer) {
  json& doc = writer->doc;
  std::vector<std::uint8_t>& bytes = writer->bin.bytes();
  while (bytes.size() % 4) bytes.push_back(0);
  std::string out;
  if (ext == ".gltf") {
    doc["buffers"] =
        json::array({{{"byteLength", bytes.size()},
                      {"uri", "data:application/octet-stream;base64," + Base64(bytes)}}});
    out = doc.dump(1);
  } else {
    doc["buffers"] = json::array({{{"byteLength", bytes.size()}}});
    std::string js = doc.dump();
    while (js.size() % 4) js += ' ';
    auto u32 = [&out](std::uint32_t v) {
      for (int i = 0; i < 4; ++i) out += static_cast<char>((v >> (8 * i)) & 0xff);
    };
    const std::uint32_t total = 12 + 8 + js.size() + 8 + bytes.size();
    u32(0x46546C67);  // "glTF"
    u32(2);
    u32(total);
    u32(static_cast<std::uint32_t>(js.size()));
    u32(0x4E4F534A);  // "JSON"
    out += js;
    u32(static_cast<std::uint32_t>(bytes.size()));
    u32(0x004E4942);  // "BIN"
    out.append(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  }
  return out;
}

}  // namespace

void WriteHumanoidGltf(const HumanoidParams& hp, const std::string& path) {
  hp.Validate();
  const std::string ext = Lower(std::filesystem::path(path).extension().string());
  if (ext != ".glb" && ext != ".gltf") {
    throw std::invalid_argument("WriteHumanoidGltf: '" + path +
                                "': the file name must end in .glb or .gltf");
  }
  // The face texture, sized to this head.
  Body probe = MakeBody(hp, 62.0);
  FaceParams fp = hp.face;
  fp.head_width_mm = 2 * probe.head_semi.y();
  fp.head_height_mm = 2 * probe.head_semi.z();
  // A child's eyes are closer together (with the head's width; an adult's default stays 62 mm).
  if (!fp.eye_spacing_mm && probe.z.head_scale != 1.0) {
    fp.eye_spacing_mm = 62.0 * fp.head_width_mm / 154.0;
  }
  if (fp.source == FaceSource::kProcedural && !fp.skin_rgb) fp.skin_rgb = hp.skin_rgb;
  const cv::Mat face_rgb = MakeFaceTexture(fp);
  const double eye_mm = (FaceTextureLeftEyePx(fp) - FaceTextureRightEyePx(fp)).norm() /
                        (fp.width_px / fp.head_width_mm);
  const Body b = MakeBody(hp, eye_mm);
  const std::vector<MeshData> meshes = MakeMeshes(hp, b);
  const std::vector<Clip> clips = MakeClips(b);

  Writer w;
  w.doc["asset"] = {{"version", "2.0"}, {"generator", "heed humanoid generator"}};
  w.doc["scene"] = 0;
  const json nodes = MakeNodes(b);
  AddSkin(b, &w);
  AddMaterials(hp, face_rgb, &w);
  AddMeshes(meshes, nodes, &w);
  AddAnimations(clips, b, &w);
  const std::string out = Serialise(ext, &w);
  std::ofstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("WriteHumanoidGltf: cannot open '" + path + "' for writing");
  f.write(out.data(), static_cast<std::streamsize>(out.size()));
  if (!f) throw std::runtime_error("WriteHumanoidGltf: failed writing '" + path + "'");
}

}  // namespace heed::sim
