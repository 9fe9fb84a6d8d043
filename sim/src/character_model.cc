// The World's adapter for heed::sim::Character (sim/humans). Built only when heed_sim_humans
// exists (HEED_SIM_HAVE_HUMANS); without it these two functions are not defined.
#include "heed/sim/world.h"

#ifdef HEED_SIM_HAVE_HUMANS

#include <stdexcept>

namespace heed::sim {

namespace {
class CharacterModel final : public PersonModel {
 public:
  explicit CharacterModel(std::shared_ptr<const Character> c) : c_(std::move(c)) {}
  const std::vector<MeshPart>& MeshParts() const override { return c_->MeshParts(); }
  void Pose(const CharacterPose& pose, std::vector<Mesh>* meshes_M,
            HeadKeypoints* head) const override {
    c_->Pose(pose, meshes_M, head);
  }
  bool StaticMeshes() const override { return !c_->HasSkeleton(); }
  std::string Describe() const override { return "character " + c_->Path(); }

 private:
  std::shared_ptr<const Character> c_;
};
}  // namespace

std::shared_ptr<const PersonModel> MakeCharacterModel(std::shared_ptr<const Character> character) {
  if (!character)
    throw std::invalid_argument(
        "MakeCharacterModel: character: expected a loaded Character, got null");
  return std::make_shared<const CharacterModel>(std::move(character));
}

void World::AddPerson(int person_id, std::shared_ptr<const Character> character,
                      const PersonState& state) {
  AddPerson(person_id, MakeCharacterModel(std::move(character)), state);
}

}  // namespace heed::sim

#endif  // HEED_SIM_HAVE_HUMANS
