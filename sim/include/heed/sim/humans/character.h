#pragma once
// A rigged, skinned character loaded with assimp (glTF 2.0, COLLADA, DirectX .X, FBX where it
// works), posed by sampling and blending skeletal clips, with the head's orientation controllable
// on top of the clip, and CPU linear-blend skinning into heed::sim::Mesh.
//
// Character frame M (every output of this header): z up, x forward (the way the body faces in
// its bind pose), y left, origin on the floor between the feet, millimetres. Files are converted
// once, at load: glTF is metres, y up, facing +z; other formats use CharacterLoadOptions.
//
// Mesh order and tags: Pose() always returns the same number of meshes in the same order, and
// MeshParts() (parallel to it) says which ones form the head (draw them with the head's instance
// id for visibility ground truth). A hidden prop (the glass when show_glass is false) comes out
// with its vertices but zero indices: nothing to draw, indices stay stable for caching.
//
// assimp headers never appear here (docs/notes.md, "Design rules").

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "heed/sim/mesh.h"

namespace heed::sim {

/// What a mesh of a character is, for instance ids in ground truth.
enum class MeshPart {
  kBody,  ///< torso, limbs, clothes
  kHead,  ///< the head skin (face) and hair: everything that moves with the head joint
  kProp,  ///< carried objects (the glass)
};

/// An axis of the file's coordinates, for CharacterLoadOptions.
enum class FileAxis { kAuto, kPosX, kNegX, kPosY, kNegY, kPosZ, kNegZ };

struct CharacterLoadOptions {
  /// File units to millimetres. 0 = automatic: glTF is metres (1000); otherwise assimp's
  /// "UnitScaleFactor" metadata (FBX: centimetres per unit) when present, else 1 (the file is
  /// taken to be in millimetres) -- set it, or target_height_mm, for other files.
  double scale_to_mm = 0.0;
  /// If > 0, scale the character uniformly so that its bind pose is this tall (mm); this
  /// replaces scale_to_mm. Handy for files in unknown units (e.g. DirectX .X).
  double target_height_mm = 0.0;
  /// The file's up axis. kAuto = +Y (glTF, and assimp's own convention after import), or the
  /// file's "UpAxis" metadata (FBX) when assimp provides it.
  FileAxis up_axis = FileAxis::kAuto;
  /// The file's axis the body faces in the bind pose. kAuto = +Z (glTF), or "FrontAxis" metadata.
  FileAxis forward_axis = FileAxis::kAuto;
  /// Translate so the bind pose stands on z = 0 with x = y = 0 midway between the feet (or at the
  /// centre of the bounding box if no feet are found).
  bool place_on_floor = true;
  /// Joint names; empty = found by name ("head", "neck", "hand" + right/"_r"/"R_", ...).
  std::string head_joint;
  std::string right_hand_joint;

  void Validate() const;  ///< throws std::invalid_argument naming the field
};

/// One clip sampled at one time; several are blended with normalised weights.
struct ClipSample {
  std::string clip;     ///< a name from ClipNames()
  double time_s = 0.0;  ///< seconds from the clip's start
  double weight = 1.0;  ///< >= 0; weights of all samples are normalised (sum 0 = bind pose)
  bool loop = true;     ///< true: time wraps over the duration; false: clamps (hold the end)
};

/// Head orientation on top of the clip, relative to the torso (the neck's parent joint), in the
/// torso's bind-pose axes (= M axes when the torso is not bent). Right-handed about M axes:
/// yaw_rad > 0 turns the face to the character's left (about +z), pitch_rad > 0 tips the face
/// down (about +y). weight 0 = the clip's head, 1 = exactly this orientation, between: slerp.
struct HeadLook {
  double yaw_rad = 0.0;
  double pitch_rad = 0.0;
  double weight = 0.0;
};

struct CharacterPose {
  std::vector<ClipSample> clips;  ///< empty = bind pose
  HeadLook look;
  bool show_glass = false;  ///< kProp meshes are drawn only when true
};

/// Where the head and its features are in M after posing (mm, unit vectors).
struct HeadKeypoints {
  Eigen::Vector3d head_centre_M_mm = Eigen::Vector3d::Zero();  ///< centre of the head ellipsoid
  Eigen::Vector3d face_forward_M = Eigen::Vector3d::UnitX();   ///< out of the face (nose)
  Eigen::Vector3d face_up_M = Eigen::Vector3d::UnitZ();        ///< chin to crown
  double head_width_mm = 0.0;                                  ///< ear to ear (bind pose)
  double head_height_mm = 0.0;                                 ///< chin to crown (bind pose)
  double head_depth_mm = 0.0;                                  ///< nose to back (bind pose)
  Eigen::Vector3d left_eye_M_mm = Eigen::Vector3d::Zero();     ///< the character's left eye
  Eigen::Vector3d right_eye_M_mm = Eigen::Vector3d::Zero();
  Eigen::Vector3d mouth_M_mm = Eigen::Vector3d::Zero();
  Eigen::Vector3d chin_M_mm = Eigen::Vector3d::Zero();
  Eigen::Vector3d crown_M_mm = Eigen::Vector3d::Zero();       ///< top of the head
  Eigen::Vector3d hand_right_M_mm = Eigen::Vector3d::Zero();  ///< right hand (palm) centre
};

/// A loaded character. Immutable after Load(); Pose() is const and may run from several threads.
class Character final {
 public:
  /// Loads a model file. Throws std::runtime_error naming the file (missing, unreadable,
  /// unsupported format, no meshes) or std::invalid_argument for bad options.
  static std::unique_ptr<Character> Load(const std::string& path,
                                         const CharacterLoadOptions& options = {});
  ~Character();
  Character(const Character&) = delete;
  Character& operator=(const Character&) = delete;

  const std::string& Path() const;
  std::vector<std::string> ClipNames() const;  ///< in file order
  bool HasClip(const std::string& clip) const;
  /// Throws std::invalid_argument naming the clip (and the clips there are) if unknown.
  double ClipDurationS(const std::string& clip) const;
  /// False for a model without bones: allowed; its meshes follow their nodes (static unless the
  /// file animates those nodes), and HeadLook has no effect.
  bool HasSkeleton() const;
  std::vector<std::string> JointNames() const;  ///< the skinning bones, in a fixed order
  double BindHeightMm() const;                  ///< bind-pose height (floor to crown)

  /// Parallel to the meshes that Pose() returns; constant for a character. A mesh is kProp if
  /// its name contains "glass" or "prop", kHead if >= 90 % of its skin weight is on the head
  /// joint's subtree, else kBody.
  const std::vector<MeshPart>& MeshParts() const;
  /// The file's mesh names, parallel to MeshParts() (the generator's: head, hair, skin, shirt,
  /// trousers, shoes, glass).
  const std::vector<std::string>& MeshNames() const;
  /// The bind-pose meshes in M (indices, uvs and materials are the same in every pose).
  const std::vector<Mesh>& BindMeshes() const;

  /// Poses the character: meshes come out CPU-skinned in M (positions and normals), with the
  /// head's keypoints. `meshes_M` is resized to MeshParts().size(); pass the same vector again to
  /// reuse its storage. Either output may be null. Throws std::invalid_argument for an unknown
  /// clip name, a negative weight or a non-finite time/angle.
  void Pose(const CharacterPose& pose, std::vector<Mesh>* meshes_M, HeadKeypoints* head) const;

  /// The HeadLook that turns the face towards a point p_MoT_M_mm (e.g. the robot's camera,
  /// expressed in M) given the rest of `pose`, with the given weight. Angles are clamped to
  /// +-80 deg yaw and +-60 deg pitch.
  HeadLook LookAt(const CharacterPose& pose, const Eigen::Vector3d& p_MoT_M_mm,
                  double weight = 1.0) const;

  struct Impl;

 private:
  explicit Character(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace heed::sim
