// Character on the generated humanoid: rest pose, clips, blending, head look, drink, keypoints,
// mesh parts and errors.

#include "heed/sim/humans/character.h"

#include <cmath>
#include <filesystem>
#include <map>

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>
#include <assimp/Importer.hpp>

#include "heed/sim/humans/humanoid.h"

namespace heed::sim {
namespace character_test {

using ::testing::HasSubstr;
constexpr double kDeg = M_PI / 180.0;

class CharacterTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    path_ = new std::string((std::filesystem::path(::testing::TempDir()) /
                             ("humans_character_" + std::to_string(::getpid()) + ".glb"))
                                .string());
    HumanoidParams p;
    p.face.seed = 5;
    WriteHumanoidGltf(p, *path_);
    character_ = Character::Load(*path_).release();
  }
  static void TearDownTestSuite() {
    delete character_;
    std::filesystem::remove(*path_);
    delete path_;
  }
  static HeadKeypoints Head(const CharacterPose& pose) {
    HeadKeypoints k;
    character_->Pose(pose, nullptr, &k);
    return k;
  }
  static std::vector<Mesh> Meshes(const CharacterPose& pose) {
    std::vector<Mesh> m;
    character_->Pose(pose, &m, nullptr);
    return m;
  }
  static CharacterPose Clip(const std::string& name, double t, bool loop = true) {
    CharacterPose p;
    p.clips = {{name, t, 1.0, loop}};
    return p;
  }
  static double MaxDiff(const std::vector<Mesh>& a, const std::vector<Mesh>& b) {
    double d = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      for (std::size_t v = 0; v < a[i].positions_M_mm.size(); ++v) {
        d = std::max(d, double((a[i].positions_M_mm[v] - b[i].positions_M_mm[v]).norm()));
      }
    }
    return d;
  }
  static std::string* path_;
  static Character* character_;
};
std::string* CharacterTest::path_ = nullptr;
Character* CharacterTest::character_ = nullptr;

TEST_F(CharacterTest, ClipsJointsAndDurations) {
  EXPECT_TRUE(character_->HasSkeleton());
  EXPECT_EQ(character_->JointNames(), HumanoidJointNames());
  EXPECT_EQ(character_->ClipNames(), HumanoidClipNames());
  // Durations through mTicksPerSecond (1000 for glTF in assimp 5.2.5).
  EXPECT_NEAR(character_->ClipDurationS("walk"), HumanoidClipFacts::kWalkCycleS, 1e-6);
  EXPECT_NEAR(character_->ClipDurationS("nod"), HumanoidClipFacts::kNodDurationS, 1e-6);
  EXPECT_NEAR(character_->BindHeightMm(), 1750.0, 12.0);  // crown + hair
}

TEST_F(CharacterTest, RestPoseSkinningReproducesTheFilesBindVertices) {
  // Read the raw glTF vertices with assimp and convert by hand: M = (z, x, y) * 1000.
  Assimp::Importer importer;
  const aiScene* sc = importer.ReadFile(
      *path_, aiProcess_Triangulate | aiProcess_GenSmoothNormals | aiProcess_JoinIdenticalVertices |
                  aiProcess_SortByPType | aiProcess_FlipUVs | aiProcess_ValidateDataStructure);
  ASSERT_NE(sc, nullptr);
  std::map<std::string, const aiMesh*> raw;
  for (unsigned i = 0; i < sc->mNumMeshes; ++i) raw[sc->mMeshes[i]->mName.C_Str()] = sc->mMeshes[i];
  const std::vector<Mesh> posed = Meshes(CharacterPose{});
  const auto& names = character_->MeshNames();
  ASSERT_EQ(posed.size(), names.size());
  ASSERT_EQ(posed.size(), 7u);
  double max_err = 0;
  for (std::size_t k = 0; k < posed.size(); ++k) {
    const aiMesh* m = raw.at(names[k]);
    ASSERT_EQ(posed[k].positions_M_mm.size(), m->mNumVertices) << names[k];
    for (unsigned v = 0; v < m->mNumVertices; ++v) {
      const Eigen::Vector3f want(m->mVertices[v].z * 1000, m->mVertices[v].x * 1000,
                                 m->mVertices[v].y * 1000);
      max_err = std::max(max_err, double((posed[k].positions_M_mm[v] - want).norm()));
      EXPECT_NEAR(posed[k].normals_M[v].norm(), 1.0, 1e-4);
    }
  }
  EXPECT_LT(max_err, 0.01);  // mm
  EXPECT_LT(MaxDiff(posed, character_->BindMeshes()), 1e-3);
}

TEST_F(CharacterTest, CharacterFrameStandsOnTheFloorFacingX) {
  const HeadKeypoints k = Head(CharacterPose{});
  EXPECT_NEAR(k.face_forward_M.x(), 1.0, 1e-9);
  EXPECT_NEAR(k.face_up_M.z(), 1.0, 1e-9);
  // Eyes in front of the head centre, left eye at +y, 62 mm +- 3 mm apart.
  EXPECT_GT(k.left_eye_M_mm.x(), k.head_centre_M_mm.x() + 50);
  EXPECT_GT(k.left_eye_M_mm.y(), 20);
  EXPECT_LT(k.right_eye_M_mm.y(), -20);
  EXPECT_NEAR((k.left_eye_M_mm - k.right_eye_M_mm).norm(), 62, 3.5);
  EXPECT_NEAR(k.head_width_mm, 0.088 * 1750, 2);
  EXPECT_NEAR(k.head_height_mm, 0.13 * 1750, 2);
  EXPECT_NEAR(k.crown_M_mm.z(), 1750, 1);
  EXPECT_LT(k.chin_M_mm.z(), k.mouth_M_mm.z());
  // Feet on the floor, centred.
  float min_z = 1e9f, sum_y = 0;
  int n = 0;
  for (const Mesh& m : character_->BindMeshes()) {
    for (const auto& p : m.positions_M_mm) {
      min_z = std::min(min_z, p.z());
      sum_y += p.y();
      ++n;
    }
  }
  EXPECT_NEAR(min_z, 0.0, 1e-3);
  EXPECT_NEAR(sum_y / n, 0.0, 5.0);
}

TEST_F(CharacterTest, NodPeakPitchesTheFaceDownByTheAuthoredAngle) {
  const HeadKeypoints k = Head(Clip("nod", HumanoidClipFacts::kNodPeakS));
  const double pitch_down = std::asin(-k.face_forward_M.z());
  EXPECT_NEAR(pitch_down / kDeg, HumanoidClipFacts::kNodPitchDeg, 0.5);
  EXPECT_NEAR(k.face_forward_M.y(), 0.0, 1e-6);
  // Between the nods the face is level again.
  EXPECT_NEAR(Head(Clip("nod", 0.8)).face_forward_M.z(), 0.0, 0.02);
}

TEST_F(CharacterTest, TurnHeadClipYawsLeftThenRight) {
  const HeadKeypoints left = Head(Clip("turn_head", 1.0));
  const HeadKeypoints right = Head(Clip("turn_head", 3.0));
  EXPECT_NEAR(std::atan2(left.face_forward_M.y(), left.face_forward_M.x()) / kDeg,
              HumanoidClipFacts::kTurnHeadYawDeg, 1.0);
  EXPECT_NEAR(std::atan2(right.face_forward_M.y(), right.face_forward_M.x()) / kDeg,
              -HumanoidClipFacts::kTurnHeadYawDeg, 1.0);
}

TEST_F(CharacterTest, HeadLookTurnsTheFaceOnTopOfTheClip) {
  CharacterPose p;
  p.look = {30 * kDeg, 0.0, 1.0};
  HeadKeypoints k = Head(p);
  EXPECT_NEAR(std::atan2(k.face_forward_M.y(), k.face_forward_M.x()) / kDeg, 30.0, 1e-6);
  EXPECT_NEAR(k.face_forward_M.z(), 0.0, 1e-9);
  // Pitch + is down; on top of a nodding clip, weight 1 overrides the clip's head.
  p = Clip("nod", HumanoidClipFacts::kNodPeakS);
  p.look = {0.0, 10 * kDeg, 1.0};
  k = Head(p);
  EXPECT_NEAR(std::asin(-k.face_forward_M.z()) / kDeg, 10.0, 1e-6);
  // Weight 0.5 is halfway (slerp) between the clip's 20 deg and the look's 10 deg.
  p.look.weight = 0.5;
  EXPECT_NEAR(std::asin(-Head(p).face_forward_M.z()) / kDeg, 15.0, 0.05);
  // Weight 0 leaves the clip alone.
  p.look.weight = 0.0;
  EXPECT_NEAR(std::asin(-Head(p).face_forward_M.z()) / kDeg, HumanoidClipFacts::kNodPitchDeg, 0.5);
  // The eyes move with the head: a 30 deg yaw swings the left eye backwards.
  CharacterPose yaw;
  yaw.look = {30 * kDeg, 0.0, 1.0};
  EXPECT_LT(Head(yaw).left_eye_M_mm.x(), Head(CharacterPose{}).left_eye_M_mm.x() - 10);
}

TEST_F(CharacterTest, HeadLookIsRelativeToTheTorso) {
  // While walking the torso twists; a look at yaw 0 keeps the face square to the torso.
  CharacterPose p = Clip("walk", 0.0);
  p.look = {0.0, 0.0, 1.0};
  const HeadKeypoints k = Head(p);
  const double yaw = std::atan2(k.face_forward_M.y(), k.face_forward_M.x()) / kDeg;
  // hips +5 deg, spine -3, chest -3 at phase 0: torso at -1 deg.
  EXPECT_NEAR(yaw, -1.0, 0.05);
}

TEST_F(CharacterTest, LookAtTurnsTheFaceTowardsAPoint) {
  const HeadKeypoints rest = Head(CharacterPose{});
  // A point 1 m away, 30 deg to the left and a little below the head.
  const Eigen::Vector3d target =
      rest.head_centre_M_mm +
      1000.0 * Eigen::Vector3d(std::cos(30 * kDeg), std::sin(30 * kDeg), -0.2).normalized();
  CharacterPose p;
  p.look = character_->LookAt(p, target);
  EXPECT_NEAR(p.look.yaw_rad / kDeg, 30.0, 0.01);
  EXPECT_GT(p.look.pitch_rad, 0.0);  // down
  const HeadKeypoints k = Head(p);
  const Eigen::Vector3d to_target = (target - k.head_centre_M_mm).normalized();
  EXPECT_GT(k.face_forward_M.dot(to_target), std::cos(2 * kDeg));
  // Out of reach: clamped to 80 deg.
  const Eigen::Vector3d behind = rest.head_centre_M_mm + Eigen::Vector3d(-1000, 10, 0);
  EXPECT_NEAR(character_->LookAt(CharacterPose{}, behind).yaw_rad / kDeg, 80.0, 1e-9);
}

TEST_F(CharacterTest, BlendWeightsZeroAndOneEqualEachClipAlone) {
  const auto walk = Meshes(Clip("walk", 0.3));
  const auto nod = Meshes(Clip("nod", 0.4));
  CharacterPose mix;
  mix.clips = {{"walk", 0.3, 1.0}, {"nod", 0.4, 0.0}};
  EXPECT_LT(MaxDiff(Meshes(mix), walk), 1e-3);
  mix.clips = {{"walk", 0.3, 0.0}, {"nod", 0.4, 1.0}};
  EXPECT_LT(MaxDiff(Meshes(mix), nod), 1e-3);
  // Weights are normalised: 2 and 0 is the same as 1 and 0.
  mix.clips = {{"walk", 0.3, 2.0}, {"nod", 0.4, 0.0}};
  EXPECT_LT(MaxDiff(Meshes(mix), walk), 1e-3);
  // Half and half sits in between: the nod's head pitch is halved (walk's head is level).
  mix.clips = {{"turn_head", 0.0, 0.5}, {"nod", 0.4, 0.5}};
  EXPECT_NEAR(std::asin(-Head(mix).face_forward_M.z()) / kDeg,
              0.5 * HumanoidClipFacts::kNodPitchDeg, 0.3);
  EXPECT_GT(MaxDiff(walk, nod), 50.0);  // the clips differ at all
}

TEST_F(CharacterTest, LoopingWrapsAndNonLoopingHolds) {
  const double T = HumanoidClipFacts::kWalkCycleS;
  EXPECT_LT(MaxDiff(Meshes(Clip("walk", 0.2)), Meshes(Clip("walk", 0.2 + 3 * T))), 0.01);
  EXPECT_LT(MaxDiff(Meshes(Clip("walk", 0.2)), Meshes(Clip("walk", 0.2 - T))), 0.01);
  EXPECT_LT(MaxDiff(Meshes(Clip("drink", 10.0, false)), Meshes(Clip("drink", 3.0, false))), 0.01);
}

TEST_F(CharacterTest, WalkAlternatesTheFeet) {
  // Index of the shoes mesh; left shoe vertices have y > 0.
  const auto& names = character_->MeshNames();
  const std::size_t shoes = std::find(names.begin(), names.end(), "shoes") - names.begin();
  ASSERT_LT(shoes, names.size());
  auto foot_x = [&](double t, bool left) {
    const auto m = Meshes(Clip("walk", t));
    double sum = 0;
    int n = 0;
    for (const auto& p : m[shoes].positions_M_mm) {
      if ((p.y() > 0) == left) sum += p.x(), ++n;
    }
    return sum / n;
  };
  // Right heel strike at phase 0: right foot ahead; half a cycle later the left.
  EXPECT_GT(foot_x(0.0, false), foot_x(0.0, true) + 200);
  EXPECT_GT(foot_x(0.55, true), foot_x(0.55, false) + 200);
}

TEST_F(CharacterTest, DrinkBringsTheHandToTheMouthAndTheGlassCoversTheLowerFace) {
  const HeadKeypoints start = Head(Clip("drink", 0.0, false));
  EXPECT_GT((start.hand_right_M_mm - start.mouth_M_mm).norm(), 400);
  CharacterPose p = Clip("drink", HumanoidClipFacts::kDrinkAtMouthS + 0.5, false);
  p.show_glass = true;
  const HeadKeypoints k = Head(p);
  EXPECT_LT((k.hand_right_M_mm - k.mouth_M_mm).norm(), 100.0);
  // The glass sits in front of the mouth: some glass vertex is within 40 mm of the line of
  // sight through the mouth and in front of it.
  const auto& parts = character_->MeshParts();
  const std::size_t glass = std::find(parts.begin(), parts.end(), MeshPart::kProp) - parts.begin();
  ASSERT_LT(glass, parts.size());
  const auto meshes = Meshes(p);
  ASSERT_FALSE(meshes[glass].indices.empty());
  double nearest = 1e9;
  for (const auto& v : meshes[glass].positions_M_mm) {
    const Eigen::Vector3d q = v.cast<double>();
    if (q.x() > k.mouth_M_mm.x()) {
      nearest = std::min(
          nearest, Eigen::Vector2d(q.y() - k.mouth_M_mm.y(), q.z() - k.mouth_M_mm.z()).norm());
    }
  }
  EXPECT_LT(nearest, 40.0);
}

TEST_F(CharacterTest, MeshPartsAndHiddenGlass) {
  const auto& parts = character_->MeshParts();
  const auto& names = character_->MeshNames();
  ASSERT_EQ(parts.size(), names.size());
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const MeshPart want = names[i] == "glass"                          ? MeshPart::kProp
                          : (names[i] == "head" || names[i] == "hair") ? MeshPart::kHead
                                                                       : MeshPart::kBody;
    EXPECT_EQ(parts[i], want) << names[i];
  }
  const std::size_t glass = std::find(names.begin(), names.end(), "glass") - names.begin();
  const std::size_t head = std::find(names.begin(), names.end(), "head") - names.begin();
  std::vector<Mesh> m;
  CharacterPose p;
  character_->Pose(p, &m, nullptr);
  EXPECT_TRUE(m[glass].indices.empty());
  EXPECT_FALSE(m[glass].positions_M_mm.empty());
  p.show_glass = true;
  character_->Pose(p, &m, nullptr);  // reusing the vector
  EXPECT_EQ(m[glass].indices, character_->BindMeshes()[glass].indices);
  // The head carries the face texture (RGB) with uvs.
  ASSERT_NE(m[head].material.texture_rgb, nullptr);
  EXPECT_EQ(m[head].material.texture_rgb->type(), CV_8UC3);
  EXPECT_EQ(m[head].uvs.size(), m[head].positions_M_mm.size());
}

TEST_F(CharacterTest, TheFaceTextureIsMappedOntoTheFront) {
  // The head vertex nearest to the left eye keypoint looks up a dark texel (the eye), the one
  // nearest the forehead a bright one; uv (0,0) is the top-left (mesh.h).
  const std::size_t head =
      std::find(character_->MeshNames().begin(), character_->MeshNames().end(), "head") -
      character_->MeshNames().begin();
  const Mesh& m = character_->BindMeshes()[head];
  const cv::Mat& tex = *m.material.texture_rgb;
  const HeadKeypoints k = Head(CharacterPose{});
  auto texel_near = [&](const Eigen::Vector3d& p) {
    std::size_t best = 0;
    for (std::size_t v = 0; v < m.positions_M_mm.size(); ++v) {
      if ((m.positions_M_mm[v].cast<double>() - p).norm() <
          (m.positions_M_mm[best].cast<double>() - p).norm()) {
        best = v;
      }
    }
    const Eigen::Vector2f uv = m.uvs[best];
    const cv::Vec3b c = tex.at<cv::Vec3b>(std::min(tex.rows - 1, int(uv.y() * tex.rows)),
                                          std::min(tex.cols - 1, int(uv.x() * tex.cols)));
    return (c[0] + c[1] + c[2]) / 3.0;
  };
  const Eigen::Vector3d forehead =
      k.head_centre_M_mm + Eigen::Vector3d(0.5 * k.head_depth_mm, 0, 0.25 * k.head_height_mm);
  EXPECT_LT(texel_near(k.left_eye_M_mm) + 40, texel_near(forehead));
  EXPECT_LT(texel_near(k.right_eye_M_mm) + 40, texel_near(forehead));
}

TEST_F(CharacterTest, BadPosesAreNamed) {
  try {
    Head(Clip("dance", 0.0));
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("no clip 'dance'"));
    EXPECT_THAT(e.what(), HasSubstr("walk"));
  }
  CharacterPose p = Clip("walk", 0.0);
  p.clips[0].weight = -1;
  EXPECT_THROW(
      {
        try {
          Head(p);
        } catch (const std::invalid_argument& e) {
          EXPECT_THAT(e.what(), HasSubstr("ClipSample.weight"));
          throw;
        }
      },
      std::invalid_argument);
  p = Clip("walk", std::nan(""));
  EXPECT_THROW(Head(p), std::invalid_argument);
  p = CharacterPose{};
  p.look.weight = 2;
  EXPECT_THROW(Head(p), std::invalid_argument);
  EXPECT_THROW(character_->ClipDurationS("dance"), std::invalid_argument);
}

}  // namespace character_test
}  // namespace heed::sim
