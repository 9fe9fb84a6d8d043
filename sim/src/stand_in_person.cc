#include "heed/sim/stand_in_person.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>

namespace heed::sim {

void StandInPersonParams::Validate() const {
  auto fail = [](const char* f, double v, const char* e) {
    std::ostringstream os;
    os << "StandInPersonParams." << f << " = " << v << ": expected " << e;
    throw std::invalid_argument(os.str());
  };
  if (!(height_mm >= 500 && height_mm <= 2500)) fail("height_mm", height_mm, "500..2500");
  if (!(head_width_mm > 50 && head_width_mm < 400)) fail("head_width_mm", head_width_mm, "50..400");
  if (!(head_height_mm > 50 && head_height_mm < 400))
    fail("head_height_mm", head_height_mm, "50..400");
  if (!(head_depth_mm > 50 && head_depth_mm < 400)) fail("head_depth_mm", head_depth_mm, "50..400");
  if (!(segments >= 8 && segments <= 512)) fail("segments", segments, "8..512");
}

namespace {
void Append(const Mesh& src, const Eigen::Affine3f& X, Mesh* dst) {
  const auto base = static_cast<std::uint32_t>(dst->positions_M_mm.size());
  for (size_t i = 0; i < src.positions_M_mm.size(); ++i) {
    dst->positions_M_mm.push_back(X * src.positions_M_mm[i]);
    dst->normals_M.push_back((X.linear() * src.normals_M[i]).normalized());
    dst->uvs.push_back(src.uvs[i]);
  }
  for (std::uint32_t i : src.indices) dst->indices.push_back(base + i);
}
}  // namespace

StandInPerson::StandInPerson(const StandInPersonParams& params) : params_(params) {
  params_.Validate();
  parts_ = {MeshPart::kBody, MeshPart::kHead};
  const double H = params_.height_mm, hh = params_.head_height_mm;
  head_centre_M_mm_ = Eigen::Vector3d(0, 0, H - hh / 2);
  Material skin;
  skin.base_colour_rgb = params_.skin_rgb;
  skin.texture_rgb = params_.face_texture;
  if (skin.texture_rgb) skin.base_colour_rgb = Eigen::Vector3f::Ones();
  // The ellipsoid's u = 0 is at +x; turn it half a turn so the texture's centre (u = 0.5) faces
  // forward and the seam is at the back.
  head_H_ =
      MakeEllipsoid(Eigen::Vector3d(params_.head_depth_mm / 2, params_.head_width_mm / 2, hh / 2),
                    params_.segments, skin);
  const Eigen::Matrix3f Rz =
      Eigen::AngleAxisf(static_cast<float>(M_PI), Eigen::Vector3f::UnitZ()).toRotationMatrix();
  for (auto& p : head_H_.positions_M_mm) p = Rz * p;
  for (auto& n : head_H_.normals_M) n = Rz * n;

  Material clothes;
  clothes.base_colour_rgb = params_.clothes_rgb;
  const int s = std::max(8, params_.segments / 2);
  const double torso_h = 0.36 * H, leg_h = 0.47 * H;
  const Mesh torso = MakeEllipsoid(Eigen::Vector3d(120, 0.13 * H, torso_h / 2), s, clothes);
  const Mesh leg = MakeCylinder(0.04 * H, leg_h, s / 2, clothes);
  body_M_.material = clothes;
  Append(torso,
         Eigen::Affine3f(Eigen::Translation3f(0, 0, static_cast<float>(leg_h + torso_h / 2 - 30))),
         &body_M_);
  Append(leg, Eigen::Affine3f(Eigen::Translation3f(0, static_cast<float>(0.06 * H), 0)), &body_M_);
  Append(leg, Eigen::Affine3f(Eigen::Translation3f(0, static_cast<float>(-0.06 * H), 0)), &body_M_);
}

int StandInPerson::TriangleCount() const {
  return static_cast<int>((body_M_.indices.size() + head_H_.indices.size()) / 3);
}

void StandInPerson::Pose(const CharacterPose& pose, std::vector<Mesh>* meshes_M,
                         HeadKeypoints* head) const {
  const double w = std::clamp(pose.look.weight, 0.0, 1.0);
  // character.h: yaw > 0 turns the face to the left (about +z), pitch > 0 tips it down (+y).
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(w * pose.look.yaw_rad, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(w * pose.look.pitch_rad, Eigen::Vector3d::UnitY()))
                                .toRotationMatrix();
  Eigen::Isometry3d X_MH = Eigen::Isometry3d::Identity();
  X_MH.linear() = R;
  X_MH.translation() = head_centre_M_mm_;
  if (meshes_M) {
    meshes_M->resize(2);
    (*meshes_M)[0] = body_M_;
    Mesh& h = (*meshes_M)[1];
    h = head_H_;
    const Eigen::Affine3f Xf(X_MH.matrix().cast<float>());
    for (auto& p : h.positions_M_mm) p = Xf * p;
    for (auto& n : h.normals_M) n = Xf.linear() * n;
  }
  if (head) {
    const double d = params_.head_depth_mm / 2, wd = params_.head_width_mm / 2,
                 hh = params_.head_height_mm / 2;
    head->head_centre_M_mm = head_centre_M_mm_;
    head->face_forward_M = R * Eigen::Vector3d::UnitX();
    head->face_up_M = R * Eigen::Vector3d::UnitZ();
    head->head_width_mm = params_.head_width_mm;
    head->head_height_mm = params_.head_height_mm;
    head->head_depth_mm = params_.head_depth_mm;
    head->left_eye_M_mm = X_MH * Eigen::Vector3d(0.85 * d, 0.42 * wd, 0.15 * hh);
    head->right_eye_M_mm = X_MH * Eigen::Vector3d(0.85 * d, -0.42 * wd, 0.15 * hh);
    head->mouth_M_mm = X_MH * Eigen::Vector3d(0.85 * d, 0, -0.45 * hh);
    head->chin_M_mm = X_MH * Eigen::Vector3d(0.5 * d, 0, -hh);
    head->crown_M_mm = X_MH * Eigen::Vector3d(0, 0, hh);
    head->hand_right_M_mm = Eigen::Vector3d(0, -0.2 * params_.height_mm, 0.5 * params_.height_mm);
  }
}

}  // namespace heed::sim
