#pragma once
// The simulated world: everything the stereo head can see at a time t. The World is plain state:
// the caller (the scenario runner) adds objects, lights and people once, then before each frame
// sets what changes (object poses, people's root poses, clips, head looks, intent) for that
// frame's time; StereoHead/SimStereoCamera render whatever the World holds, evaluating only the
// lights' time functions at the frame's time.
//
// Frames: W world, floor-fixed, z up, floor at z = 0, mm (heed/tracker/geometry.h). An object's
// meshes are in its own frame O, placed by X_WO. A person's meshes are in the character frame M
// (z up, x forward, y left, origin on the floor between the feet; character.h), placed by X_WM.
//
// Instance ids (the renderer's id image, CV_32S, 0 = background):
//   objects          1, 2, 3, ... in the order added (the object id is its instance id)
//   person k (k-th added, from 0): body kPersonInstanceBase + 2k, head kPersonInstanceBase + 2k + 1
// Iteration is always in the order added (std::map/vector; no unordered containers).

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "heed/sim/humans/character.h"
#include "heed/sim/mesh.h"
#include "heed/sim/object_kind.h"
#include "heed/sim/renderer.h"
#include "heed/sim/shapes.h"
#include "heed/sim/textures.h"

namespace heed::sim {

inline constexpr std::uint32_t kPersonInstanceBase = 1u << 20;

/// What the World needs of a person's body: posed meshes in M, which of them form the head, and
/// the head's keypoints. heed::sim::Character provides it (MakeCharacterModel); tests and
/// benchmarks may use a stand-in (stand_in_person.h).
class PersonModel {
 public:
  virtual ~PersonModel() = default;
  /// Parallel to the meshes Pose() returns; constant.
  virtual const std::vector<MeshPart>& MeshParts() const = 0;
  /// Meshes posed in M (resized to MeshParts().size()) and the head's keypoints in M.
  virtual void Pose(const CharacterPose& pose, std::vector<Mesh>* meshes_M,
                    HeadKeypoints* head) const = 0;
  /// True if the meshes never change with the pose (then they are uploaded once).
  virtual bool StaticMeshes() const { return false; }
  virtual std::string Describe() const = 0;
};

/// Wraps a loaded Character (requires heed_sim_humans; HEED_SIM_HAVE_HUMANS is then defined).
std::shared_ptr<const PersonModel> MakeCharacterModel(std::shared_ptr<const Character> character);

/// What the caller sets for a person each frame.
struct PersonState {
  Eigen::Isometry3d X_WM = Eigen::Isometry3d::Identity();  ///< root pose on the floor
  CharacterPose pose;                                      ///< clips, head look, glass
  bool intent = false;  ///< the caller's label "wants to interact" (ground truth only)
  bool present = true;  ///< false: not drawn and not in ground truth
};

/// A light whose parameters may change over time, sampled at each frame's time.
struct LightKeyframe {
  double t_s = 0.0;
  Light light;
};

class World final {
 public:
  World() = default;
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // --- Objects (static meshes; their poses may change every frame at no upload cost) ---------
  /// Adds meshes (in O) at X_WO; returns the object id (= instance id, from 1). Throws
  /// std::invalid_argument for an empty name or no meshes.
  int AddObject(const std::string& name, ObjectKind kind, std::vector<Mesh> meshes_O,
                const Eigen::Isometry3d& X_WO);
  /// A box of the given size centred on O.
  int AddBox(const std::string& name, ObjectKind kind, const Eigen::Vector3d& size_mm,
             const Material& material, const Eigen::Isometry3d& X_WO, double uv_repeat_mm = 0.0);
  /// A picture of width x height mm lying in O's plane x = 0 and facing +x_O, upright with
  /// +z_O up (shapes.h MakeQuad). Use PictureFacing() for X_WO.
  int AddPicture(const std::string& name, Texture image_rgb, double width_mm, double height_mm,
                 const Eigen::Isometry3d& X_WO);
  /// Any static model assimp reads (shapes.h LoadStaticModel; throws naming the file).
  int AddModel(const std::string& name, const std::string& path, const Eigen::Isometry3d& X_WO,
               const ModelLoadOptions& options = {});
  /// Moves an object (e.g. a distractor each frame). Throws std::out_of_range for an unknown id.
  void SetObjectPose(int object_id, const Eigen::Isometry3d& X_WO);
  void SetObjectVisible(int object_id, bool visible);

  struct Object {
    int id = 0;
    std::string name;
    ObjectKind kind = ObjectKind::kProp;
    std::vector<std::shared_ptr<const Mesh>> meshes_O;
    Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
    bool visible = true;
  };
  const std::vector<Object>& Objects() const { return objects_; }
  const Object& GetObject(int object_id) const;

  // --- Lights ---------------------------------------------------------------------------------
  /// A constant light; returns its index.
  int AddLight(const Light& light);
  /// A light given as a function of time (called at every frame's time; must be deterministic).
  int AddLight(std::function<Light(double t_s)> light_at);
  /// A light interpolated linearly between keyframes (colour, intensity, position, direction,
  /// range), held constant before the first and after the last. Keyframes sorted by time.
  int AddLightKeyframes(std::vector<LightKeyframe> keyframes);
  void SetAmbient(const Eigen::Vector3f& ambient_rgb);
  void SetAmbientOverTime(std::function<Eigen::Vector3f(double t_s)> ambient_at);
  /// The lights at time t (throws std::invalid_argument if there are more than kMaxLights).
  Lighting LightingAt(double t_s) const;

  // --- People ---------------------------------------------------------------------------------
  /// Adds a person with the caller's id (any int, unique). Throws std::invalid_argument for a
  /// duplicate id or a null model.
  void AddPerson(int person_id, std::shared_ptr<const PersonModel> model,
                 const PersonState& state = {});
  /// Convenience: wraps the Character with MakeCharacterModel.
  void AddPerson(int person_id, std::shared_ptr<const Character> character,
                 const PersonState& state = {});
  /// Sets a person's state for the next frame. Throws std::out_of_range for an unknown id.
  void SetPersonState(int person_id, const PersonState& state);
  const PersonState& GetPersonState(int person_id) const;

  struct Person {
    int id = 0;
    std::uint32_t body_instance_id = 0, head_instance_id = 0;
    std::shared_ptr<const PersonModel> model;
    PersonState state;
  };
  const std::vector<Person>& People() const { return people_; }

  /// "object 'door' (distractor)", "person 3 head", "background": for messages and debugging.
  std::string DescribeInstance(std::uint32_t instance_id) const;

 private:
  Person& FindPerson(int person_id);
  std::vector<Object> objects_;
  std::vector<std::function<Light(double)>> lights_;
  std::function<Eigen::Vector3f(double)> ambient_ = [](double) {
    return Eigen::Vector3f(0.35f, 0.35f, 0.35f);
  };
  std::vector<Person> people_;
  std::map<int, size_t> person_index_;
};

/// Pose X_WO for a picture (or any MakeQuad) centred at `centre_W_mm` facing along `normal_W`
/// (towards the viewer), upright (its +z as close to world +z as the normal allows).
Eigen::Isometry3d PictureFacing(const Eigen::Vector3d& centre_W_mm,
                                const Eigen::Vector3d& normal_W);

}  // namespace heed::sim
