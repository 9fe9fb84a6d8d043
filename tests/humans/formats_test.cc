// Loading other formats and bad input: BCN_Epileptic.X (assimp-testmodels), FBX, a static OBJ,
// missing / unsupported / corrupt files, missing textures, bad options.

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>
#include <Eigen/Geometry>

#include "heed/sim/humans/character.h"

namespace heed::sim {
namespace formats_test {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

constexpr const char* kBcn = "/usr/share/assimp/models/X/BCN_Epileptic.X";
constexpr const char* kFbx = "/usr/share/assimp/models/FBX/animation_with_skeleton.fbx";
constexpr const char* kCollada = "/usr/share/assimp/models/Collada/box_nested_animation.dae";

std::string TempPath(const std::string& name) {
  return (fs::path(::testing::TempDir()) /
          ("humans_formats_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

std::string LoadError(const std::string& path, const CharacterLoadOptions& o = {}) {
  try {
    Character::Load(path, o);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no error";
}

double MaxDiff(const std::vector<Mesh>& a, const std::vector<Mesh>& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t v = 0; v < a[i].positions_M_mm.size(); ++v) {
      d = std::max(d, double((a[i].positions_M_mm[v] - b[i].positions_M_mm[v]).norm()));
    }
  }
  return d;
}

TEST(FormatsTest, BcnEpilepticDirectXLoadsWithBonesAndClipAndPoses) {
  ASSERT_TRUE(fs::exists(kBcn)) << kBcn << " missing: tools/setup.sh installs assimp-testmodels";
  CharacterLoadOptions o;
  o.target_height_mm = 1750;  // .X has no units
  const auto c = Character::Load(kBcn, o);
  EXPECT_TRUE(c->HasSkeleton());
  EXPECT_EQ(c->JointNames().size(), 54u);  // docs/notes.md, "People to render"
  ASSERT_EQ(c->ClipNames().size(), 1u);
  const std::string clip = c->ClipNames()[0];
  const double duration = c->ClipDurationS(clip);
  EXPECT_GT(duration, 1.0);
  EXPECT_NEAR(c->BindHeightMm(), 1750, 1e-6);
  EXPECT_EQ(c->BindMeshes().size(), 3u);  // lower body, upper body, head
  // The head mesh is found through the deepest neck bone (the file has no "head" joint).
  EXPECT_EQ(std::count(c->MeshParts().begin(), c->MeshParts().end(), MeshPart::kHead), 1);
  HeadKeypoints rest;
  std::vector<Mesh> m0, m1;
  c->Pose(CharacterPose{}, &m0, &rest);
  EXPECT_GT(rest.head_centre_M_mm.z(), 1500);
  EXPECT_LT(MaxDiff(m0, c->BindMeshes()), 1e-3);
  // Poses through the clip; the jumping clip moves the body.
  double moved = 0;
  for (double t = 0; t <= duration; t += duration / 8) {
    CharacterPose p;
    p.clips = {{clip, t, 1.0}};
    HeadKeypoints k;
    ASSERT_NO_THROW(c->Pose(p, &m1, &k));
    for (const Mesh& m : m1) {
      for (const auto& v : m.positions_M_mm) ASSERT_TRUE(v.allFinite());
      for (const auto& n : m.normals_M) ASSERT_NEAR(n.norm(), 1.0f, 1e-3f);
    }
    EXPECT_NEAR(k.face_forward_M.norm(), 1.0, 1e-9);
    moved = std::max(moved, MaxDiff(m0, m1));
  }
  EXPECT_GT(moved, 50.0);
  // Head look works on its skeleton too.
  CharacterPose p;
  p.look = {30 * M_PI / 180, 0, 1};
  HeadKeypoints k;
  c->Pose(p, nullptr, &k);
  EXPECT_NEAR(std::acos(k.face_forward_M.dot(rest.face_forward_M)), 30 * M_PI / 180, 1e-6);
}

TEST(FormatsTest, FbxWithSkeletonLoadsAndPoses) {
  ASSERT_TRUE(fs::exists(kFbx)) << kFbx << " missing: tools/setup.sh installs assimp-testmodels";
  const auto c = Character::Load(kFbx);
  EXPECT_TRUE(c->HasSkeleton());
  EXPECT_GE(c->JointNames().size(), 13u);
  ASSERT_EQ(c->ClipNames().size(), 1u);
  const std::string clip = c->ClipNames()[0];
  std::vector<Mesh> m0, m1;
  c->Pose(CharacterPose{}, &m0, nullptr);
  CharacterPose p;
  p.clips = {{clip, 0.5 * c->ClipDurationS(clip), 1.0}};
  c->Pose(p, &m1, nullptr);
  EXPECT_GT(MaxDiff(m0, m1), 1.0);
  for (const auto& v : m1[0].positions_M_mm) ASSERT_TRUE(v.allFinite());
}

TEST(FormatsTest, ColladaWithBoneAndAnimationLoadsAndPoses) {
  ASSERT_TRUE(fs::exists(kCollada))
      << kCollada << " missing: tools/setup.sh installs assimp-testmodels";
  const auto c = Character::Load(kCollada);
  EXPECT_TRUE(c->HasSkeleton());
  EXPECT_GE(c->JointNames().size(), 1u);
  ASSERT_EQ(c->ClipNames().size(), 1u);
  const std::string clip = c->ClipNames()[0];
  EXPECT_GT(c->ClipDurationS(clip), 0.0);
  std::vector<Mesh> m0;
  c->Pose(CharacterPose{}, &m0, nullptr);
  double moved = 0;
  for (int k = 1; k <= 8; ++k) {
    std::vector<Mesh> m1;
    CharacterPose p;
    p.clips = {{clip, k * c->ClipDurationS(clip) / 8, 1.0}};
    c->Pose(p, &m1, nullptr);
    for (const auto& v : m1[0].positions_M_mm) ASSERT_TRUE(v.allFinite());
    moved = std::max(moved, MaxDiff(m0, m1));
  }
  EXPECT_GT(moved, 1.0);  // the animated bone carries the box
}

TEST(FormatsTest, StaticModelWithoutSkeletonIsAllowed) {
  const std::string path = TempPath("box.obj");
  WriteText(path,
            "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
            "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\n"
            "f 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n");
  CharacterLoadOptions o;
  o.scale_to_mm = 1000;  // a 1 m cube
  o.up_axis = FileAxis::kPosZ;
  o.forward_axis = FileAxis::kPosX;
  const auto c = Character::Load(path, o);
  EXPECT_FALSE(c->HasSkeleton());
  EXPECT_TRUE(c->ClipNames().empty());
  EXPECT_TRUE(c->JointNames().empty());
  EXPECT_NEAR(c->BindHeightMm(), 1000, 1e-3);
  std::vector<Mesh> m;
  HeadKeypoints k;
  CharacterPose p;
  p.look = {0.5, 0.0, 1.0};  // no effect without a head
  c->Pose(p, &m, &k);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_LT(MaxDiff(m, c->BindMeshes()), 1e-6);
  EXPECT_EQ(c->MeshParts()[0], MeshPart::kBody);
  // Centred on the floor.
  Eigen::AlignedBox3f box;
  for (const auto& v : m[0].positions_M_mm) box.extend(v);
  EXPECT_NEAR(box.min().z(), 0, 1e-3);
  EXPECT_NEAR(box.center().x(), 0, 1e-3);
  EXPECT_NEAR(box.center().y(), 0, 1e-3);
  p.clips = {{"walk", 0.0, 1.0}};
  EXPECT_THAT(
      [&] {
        try {
          c->Pose(p, &m, &k);
        } catch (const std::invalid_argument& e) {
          return std::string(e.what());
        }
        return std::string();
      }(),
      HasSubstr("no clip 'walk' (clips: none)"));
  fs::remove(path);
}

TEST(FormatsTest, MissingFileIsNamed) {
  const std::string err = LoadError("/nonexistent/person.glb");
  EXPECT_THAT(err, HasSubstr("/nonexistent/person.glb"));
  EXPECT_THAT(err, HasSubstr("no such file"));
}

TEST(FormatsTest, DirectoryIsNamed) {
  EXPECT_THAT(LoadError(::testing::TempDir()), HasSubstr("is a directory"));
}

TEST(FormatsTest, UnsupportedFormatIsNamed) {
  const std::string path = TempPath("person.xyz123");
  WriteText(path, "hello");
  const std::string err = LoadError(path);
  EXPECT_THAT(err, HasSubstr(path));
  EXPECT_THAT(err, HasSubstr("unsupported format '.xyz123'"));
  fs::remove(path);
}

TEST(FormatsTest, CorruptFileIsNamed) {
  const std::string path = TempPath("corrupt.glb");
  WriteText(path, "glTF this is not a binary glTF");
  const std::string err = LoadError(path);
  EXPECT_THAT(err, HasSubstr("assimp could not read '" + path + "'"));
  fs::remove(path);
}

TEST(FormatsTest, MissingTextureIsNamed) {
  const std::string obj = TempPath("textured.obj"), mtl = TempPath("textured.mtl");
  WriteText(mtl, "newmtl skin\nKd 1 1 1\nmap_Kd no_such_face.png\n");
  WriteText(obj, "mtllib " + fs::path(mtl).filename().string() +
                     "\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl skin\n"
                     "f 1/1 2/2 3/3\n");
  const std::string err = LoadError(obj);
  EXPECT_THAT(err, HasSubstr("cannot read texture"));
  EXPECT_THAT(err, HasSubstr("no_such_face.png"));
  EXPECT_THAT(err, HasSubstr(obj));
  fs::remove(obj);
  fs::remove(mtl);
}

TEST(FormatsTest, BadOptionsAreNamed) {
  CharacterLoadOptions o;
  o.scale_to_mm = -2;
  EXPECT_THAT(LoadError(kBcn, o), HasSubstr("CharacterLoadOptions.scale_to_mm"));
  o = CharacterLoadOptions{};
  o.target_height_mm = std::nan("");
  EXPECT_THAT(LoadError(kBcn, o), HasSubstr("CharacterLoadOptions.target_height_mm"));
  o = CharacterLoadOptions{};
  o.up_axis = FileAxis::kPosY;
  o.forward_axis = FileAxis::kNegY;
  EXPECT_THAT(LoadError(kBcn, o), HasSubstr("CharacterLoadOptions.up_axis/forward_axis"));
  if (!fs::exists(kBcn)) return;
  o = CharacterLoadOptions{};
  o.head_joint = "B_NoSuchBone";
  const std::string err = LoadError(kBcn, o);
  EXPECT_THAT(err, HasSubstr("CharacterLoadOptions.head_joint: no joint 'B_NoSuchBone'"));
}

}  // namespace formats_test
}  // namespace heed::sim
