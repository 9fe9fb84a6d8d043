#pragma once
// What kind of thing a World object is (world.h), for ground truth (ground_truth.h) and scoring.
// Its own header so that ground truth, which names it, does not need the world.

namespace heed::sim {

enum class ObjectKind {
  kProp,        ///< room, furniture, static models
  kPicture,     ///< a flat picture (cartoon face, photo), on a wall or held
  kDistractor,  ///< something that moves and is not a person (ball, door, pet-sized box)
};

}  // namespace heed::sim
