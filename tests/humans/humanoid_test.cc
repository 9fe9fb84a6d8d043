// The glTF humanoid generator: the file loads back through assimp with its skeleton, clips and
// texture; bad params are named; the bytes are deterministic.

#include "heed/sim/humans/humanoid.h"

#include "heed/sim/humans/character.h"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>
#include <assimp/Importer.hpp>
#include <nlohmann/json.hpp>

namespace heed::sim {
namespace humanoid_test {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

std::string TempPath(const std::string& name) {
  return (std::filesystem::path(::testing::TempDir()) /
          ("humans_humanoid_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

std::string ReadBytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

TEST(HumanoidTest, LoadsBackThroughAssimpWithBonesClipsAndTexture) {
  const std::string path = TempPath("default.glb");
  WriteHumanoidGltf(HumanoidParams{}, path);
  Assimp::Importer importer;
  const aiScene* sc = importer.ReadFile(path, aiProcess_ValidateDataStructure);
  ASSERT_NE(sc, nullptr) << importer.GetErrorString();

  std::set<std::string> bones;
  std::set<std::string> meshes;
  for (unsigned i = 0; i < sc->mNumMeshes; ++i) {
    meshes.insert(sc->mMeshes[i]->mName.C_Str());
    for (unsigned b = 0; b < sc->mMeshes[i]->mNumBones; ++b) {
      bones.insert(sc->mMeshes[i]->mBones[b]->mName.C_Str());
    }
  }
  EXPECT_EQ(bones.size(), 20u);
  for (const std::string& j : HumanoidJointNames()) EXPECT_TRUE(bones.count(j)) << j;
  EXPECT_TRUE(meshes.count("head") && meshes.count("hair") && meshes.count("glass"));

  std::vector<std::string> clips;
  for (unsigned a = 0; a < sc->mNumAnimations; ++a) {
    clips.push_back(sc->mAnimations[a]->mName.C_Str());
    EXPECT_GT(sc->mAnimations[a]->mNumChannels, 0u);
  }
  EXPECT_THAT(clips, ElementsAre("idle", "walk", "turn_head", "nod", "drink", "crouch"));
  EXPECT_EQ(HumanoidClipNames(), clips);
  // glTF keys come at 1000 ticks/s in assimp 5.2.5 (docs/notes.md).
  EXPECT_DOUBLE_EQ(sc->mAnimations[3]->mTicksPerSecond, 1000.0);
  EXPECT_NEAR(sc->mAnimations[3]->mDuration / 1000.0, HumanoidClipFacts::kNodDurationS, 1e-6);

  // The face texture is embedded as a PNG.
  ASSERT_EQ(sc->mNumTextures, 1u);
  EXPECT_EQ(sc->mTextures[0]->mHeight, 0u);  // compressed
  EXPECT_STREQ(sc->mTextures[0]->achFormatHint, "png");
  std::filesystem::remove(path);
}

TEST(HumanoidTest, GltfTextFormHasEmbeddedBase64BufferAndSameContent) {
  const std::string path = TempPath("default.gltf");
  WriteHumanoidGltf(HumanoidParams{}, path);
  const nlohmann::json doc = nlohmann::json::parse(ReadBytes(path));
  EXPECT_EQ(doc["asset"]["version"], "2.0");
  ASSERT_EQ(doc["buffers"].size(), 1u);
  EXPECT_THAT(doc["buffers"][0]["uri"].get<std::string>(),
              HasSubstr("data:application/octet-stream;base64,"));
  EXPECT_EQ(doc["skins"][0]["joints"].size(), 20u);
  EXPECT_EQ(doc["animations"].size(), 6u);
  Assimp::Importer importer;
  const aiScene* sc = importer.ReadFile(path, 0);
  ASSERT_NE(sc, nullptr) << importer.GetErrorString();
  EXPECT_EQ(sc->mNumAnimations, 6u);
  std::filesystem::remove(path);
}

TEST(HumanoidTest, SameParamsGiveIdenticalBytesDifferentParamsDiffer) {
  HumanoidParams a;
  a.face.seed = 7;
  const std::string p1 = TempPath("a1.glb"), p2 = TempPath("a2.glb"), p3 = TempPath("b.glb");
  WriteHumanoidGltf(a, p1);
  WriteHumanoidGltf(a, p2);
  HumanoidParams b = a;
  b.face.seed = 8;
  WriteHumanoidGltf(b, p3);
  const std::string b1 = ReadBytes(p1), b2 = ReadBytes(p2), b3 = ReadBytes(p3);
  EXPECT_GT(b1.size(), 10000u);
  EXPECT_EQ(b1, b2);
  EXPECT_NE(b1, b3);
  for (const auto& p : {p1, p2, p3}) std::filesystem::remove(p);
}

TEST(HumanoidTest, ParametersChangeTheBody) {
  HumanoidParams tall;
  tall.height_mm = 1950;
  tall.girth = 1.4;
  tall.hair = HairStyle::kLong;
  HumanoidParams bald;
  bald.height_mm = 1600;
  bald.hair = HairStyle::kNone;
  const std::string p1 = TempPath("tall.glb"), p2 = TempPath("bald.glb");
  WriteHumanoidGltf(tall, p1);
  WriteHumanoidGltf(bald, p2);
  Assimp::Importer i1, i2;
  const aiScene* s1 = i1.ReadFile(p1, 0);
  const aiScene* s2 = i2.ReadFile(p2, 0);
  ASSERT_TRUE(s1 && s2);
  auto max_y = [](const aiScene* sc) {
    float y = -1e9f;
    for (unsigned i = 0; i < sc->mNumMeshes; ++i) {
      for (unsigned v = 0; v < sc->mMeshes[i]->mNumVertices; ++v) {
        y = std::max(y, sc->mMeshes[i]->mVertices[v].y);
      }
    }
    return y;
  };
  EXPECT_NEAR(max_y(s1), 1.95 * 1.005, 0.02);     // metres, hair adds a few mm
  EXPECT_NEAR(max_y(s2), 1.60, 0.005);            // no hair
  EXPECT_EQ(s2->mNumMeshes + 1, s1->mNumMeshes);  // no hair mesh
  std::filesystem::remove(p1);
  std::filesystem::remove(p2);
}

TEST(HumanoidTest, ValidateNamesTheField) {
  auto message = [](const HumanoidParams& p) {
    try {
      p.Validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  HumanoidParams p;
  p.height_mm = 300;
  EXPECT_THAT(message(p), HasSubstr("HumanoidParams.height_mm"));
  EXPECT_THAT(message(p), HasSubstr("300"));
  p = HumanoidParams{};
  p.girth = 3;
  EXPECT_THAT(message(p), HasSubstr("HumanoidParams.girth"));
  p = HumanoidParams{};
  p.shirt_rgb = Eigen::Vector3f(0.5f, 1.5f, 0.0f);
  EXPECT_THAT(message(p), HasSubstr("HumanoidParams.shirt_rgb"));
  p = HumanoidParams{};
  p.shoulder_width_mm = 100;
  EXPECT_THAT(message(p), HasSubstr("HumanoidParams.shoulder_width_mm"));
  p = HumanoidParams{};
  p.face.width_px = 2;
  EXPECT_THAT(message(p), HasSubstr("HumanoidParams.face: FaceParams.width_px"));
  EXPECT_EQ(message(HumanoidParams{}), "no error");
  // WriteHumanoidGltf validates before writing anything.
  p = HumanoidParams{};
  p.height_mm = -1;
  EXPECT_THROW(WriteHumanoidGltf(p, TempPath("bad.glb")), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(TempPath("bad.glb")));
}

TEST(HumanoidTest, BadPathsAreNamed) {
  try {
    WriteHumanoidGltf(HumanoidParams{}, TempPath("model.obj"));
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("must end in .glb or .gltf"));
  }
  try {
    WriteHumanoidGltf(HumanoidParams{}, "/nonexistent-dir/x/model.glb");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent-dir/x/model.glb"));
  }
}

TEST(HumanoidTest, HeadSizeFollowsAgeNotAUniformScale) {
  // The table (docs/notes.md, "Head size by age") and its inverse.
  EXPECT_DOUBLE_EQ(HeadProportionsForAge(6).height_over_stature, 0.172);
  EXPECT_DOUBLE_EQ(HeadProportionsForAge(40).height_over_stature, 0.13);
  EXPECT_DOUBLE_EQ(HeadProportionsForAge(0.5).height_over_stature, 0.235);  // clamped
  EXPECT_NEAR(HeadProportionsForAge(7).height_over_stature, 0.1665, 1e-12);
  EXPECT_DOUBLE_EQ(StatureForAgeMm(6), 1160);
  EXPECT_DOUBLE_EQ(DefaultAgeForHeight(1160), 6);
  EXPECT_DOUBLE_EQ(DefaultAgeForHeight(1500), 18);  // from 1.5 m up, an adult
  EXPECT_DOUBLE_EQ(DefaultAgeForHeight(kHumanoidMinHeightMm), 1);

  struct Case {
    double height_mm, age, head_h_mm, head_w_mm;
  };
  // A 1.15 m six-year-old's head is about 200 x 140 mm (an adult's scaled down: 150 x 101).
  for (const Case& c : {Case{1150, 6, 197.8, 138.5}, Case{1150, 0, 199.0, 139.6},
                        Case{kHumanoidMinHeightMm, 1, 176.3, 130.4}, Case{1750, 0, 227.5, 154.0},
                        Case{1750, 30, 227.5, 154.0}}) {
    HumanoidParams p;
    p.height_mm = c.height_mm;
    p.age_years = c.age;
    const std::string path = TempPath("age.glb");
    WriteHumanoidGltf(p, path);
    const std::unique_ptr<Character> ch = Character::Load(path);
    HeadKeypoints k;
    ch->Pose(CharacterPose{}, nullptr, &k);
    EXPECT_NEAR(k.head_height_mm, c.head_h_mm, 1.0) << c.height_mm << " mm, age " << c.age;
    EXPECT_NEAR(k.head_width_mm, c.head_w_mm, 1.0) << c.height_mm << " mm, age " << c.age;
    EXPECT_NEAR(ch->BindHeightMm(), c.height_mm, 0.02 * c.height_mm);
    // The chin stays above the shoulders and the eyes in the head.
    EXPECT_GT(k.chin_M_mm.z(), 0.80 * c.height_mm - 40);
    EXPECT_GT(k.left_eye_M_mm.z(), k.mouth_M_mm.z());
    std::filesystem::remove(path);
  }
}

TEST(HumanoidTest, HairStylesDifferInShape) {
  // The hair's bounding box in M: (lowest x, y, z), (highest x, y, z).
  auto hair_box = [](HairStyle style) {
    HumanoidParams p;
    p.hair = style;
    const std::string path = TempPath("hair.glb");
    WriteHumanoidGltf(p, path);
    const std::unique_ptr<Character> ch = Character::Load(path);
    std::filesystem::remove(path);
    std::vector<Mesh> meshes;
    ch->Pose(CharacterPose{}, &meshes, nullptr);
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9f), hi = -lo;
    for (std::size_t i = 0; i < meshes.size(); ++i) {
      if (ch->MeshNames()[i] != "hair") continue;
      for (const auto& v : meshes[i].positions_M_mm) {
        lo = lo.cwiseMin(v);
        hi = hi.cwiseMax(v);
      }
    }
    return std::make_pair(lo, hi);
  };
  const auto short_hair = hair_box(HairStyle::kShort), bun = hair_box(HairStyle::kBun),
             afro = hair_box(HairStyle::kAfro);
  const Eigen::Vector3f short_size = short_hair.second - short_hair.first;
  const Eigen::Vector3f afro_size = afro.second - afro.first;
  EXPECT_GT(afro_size.y(), short_size.y() * 1.15);          // wider
  EXPECT_GT(afro.second.z(), short_hair.second.z() + 10);   // higher
  EXPECT_LT(bun.first.x(), short_hair.first.x() - 15);      // the bun sticks out behind
  EXPECT_NEAR(bun.second.y(), short_hair.second.y(), 1.0);  // and not to the sides
}

TEST(HumanoidTest, HeightLimitsAreNamed) {
  HumanoidParams p;
  p.height_mm = kHumanoidMinHeightMm - 1;
  EXPECT_THROW(p.Validate(), std::invalid_argument);
  p.height_mm = kHumanoidMinHeightMm;
  EXPECT_NO_THROW(p.Validate());
  p.age_years = 0.5;
  try {
    p.Validate();
    FAIL() << "age 0.5 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("HumanoidParams.age_years"));
  }
}

}  // namespace humanoid_test
}  // namespace heed::sim
