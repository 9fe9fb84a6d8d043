#pragma once
// A stand-in person for tests and benchmarks when no Character is wanted: an ellipsoid body on
// two cylinder legs and an ellipsoid head (MeshPart::kHead) that turns with CharacterPose.look
// about its centre. Clips are ignored. Frame M as character.h: z up, x forward, y left.

#include <memory>
#include <string>
#include <vector>

#include "heed/sim/world.h"

namespace heed::sim {

struct StandInPersonParams {
  double height_mm = 1750.0;
  double head_width_mm = 150.0, head_height_mm = 230.0, head_depth_mm = 190.0;
  /// Tessellation: the head ellipsoid has 2 s (s/2 - 1) triangles, the body a quarter as many.
  /// The default gives about 5k triangles in all.
  int segments = 64;
  Eigen::Vector3f skin_rgb{0.85f, 0.62f, 0.48f};
  Eigen::Vector3f clothes_rgb{0.2f, 0.3f, 0.55f};
  Texture face_texture;  ///< optional, wrapped around the head (u = 0.5 faces +x)
  /// True: meshes are re-posed and re-uploaded every frame as if skinned (benchmarks).
  bool dynamic = true;
  void Validate() const;
};

class StandInPerson final : public PersonModel {
 public:
  explicit StandInPerson(const StandInPersonParams& params = {});
  const std::vector<MeshPart>& MeshParts() const override { return parts_; }
  void Pose(const CharacterPose& pose, std::vector<Mesh>* meshes_M,
            HeadKeypoints* head) const override;
  bool StaticMeshes() const override { return !params_.dynamic; }
  std::string Describe() const override { return "stand-in person"; }
  int TriangleCount() const;

 private:
  StandInPersonParams params_;
  std::vector<MeshPart> parts_;
  Mesh body_M_, head_H_;  // head in its own frame H (centre at the origin)
  Eigen::Vector3d head_centre_M_mm_;
};

}  // namespace heed::sim
