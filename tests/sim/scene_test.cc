// Textures, static models, the room, lights over time, and the World API.
#include <filesystem>
#include <fstream>
#include <memory>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "heed/sim/room.h"
#include "heed/sim/stereo_head.h"
#include "heed/sim/textures.h"
#include "heed/tracker/geometry.h"
#include "sim_test_util.h"

namespace heed::sim {
namespace scene_test {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("heed_sim_scene_test_" + name);
  fs::create_directories(d);
  return d;
}

TEST(Textures, SkinFloorIsSkinPerTheSeedsBounds) {
  for (std::uint64_t seed : {1u, 2u, 99u}) {
    const Texture t = MakeSkinFloorTexture(seed, 128);
    int skin = 0;
    for (int y = 0; y < t->rows; ++y)
      for (int x = 0; x < t->cols; ++x) {
        const cv::Vec3b p = t->at<cv::Vec3b>(y, x);
        skin += IsSeedSkin(p[0], p[1], p[2]);
      }
    EXPECT_EQ(skin, t->rows * t->cols) << "seed " << seed;
  }
  EXPECT_FALSE(IsSeedSkin(128, 128, 128));  // grey
  EXPECT_FALSE(IsSeedSkin(40, 60, 200));    // blue
  EXPECT_TRUE(IsSeedSkin(220, 160, 120));   // a skin tone
}

TEST(Textures, RenderedSkinFloorStaysSkinUnderTheRoomLights) {
  World w;
  RoomConfig rc;
  rc.floor = SurfaceTexture::kSkin;
  rc.furniture = false;
  AddRoom(rc, &w);
  RigGeometry rig;
  StereoHead head;
  const StereoImages im =
      head.Render(w, 0, heed::X_WP(0, 0, rig.base_height_mm, 0) * heed::X_PL(rig, 0, -0.5));
  int floor = 0, skin = 0;
  for (int v = 0; v < im.ids.rows; ++v)
    for (int u = 0; u < im.ids.cols; ++u) {
      if (im.ids.at<int>(v, u) != 1) continue;  // the floor is object 1
      ++floor;
      const cv::Vec3b p = im.left_bgr.at<cv::Vec3b>(v, u);
      skin += IsSeedSkin(p[2], p[1], p[0]);
    }
  ASSERT_GT(floor, 10000);
  EXPECT_GT(skin, 0.95 * floor);
}

TEST(Textures, SameSeedSameBytesOtherSeedOtherBytes) {
  using Maker = Texture (*)(std::uint64_t, int);
  for (Maker make : {Maker(&MakeWoodTexture), Maker(&MakeCarpetTexture), Maker(&MakeTilesTexture),
                     Maker(&MakePlasterTexture), Maker(&MakeSkinFloorTexture)}) {
    EXPECT_EQ(testing::Hash(*make(5, 64)), testing::Hash(*make(5, 64)));
    EXPECT_NE(testing::Hash(*make(5, 64)), testing::Hash(*make(6, 64)));
  }
  EXPECT_THAT([] { MakeWoodTexture(1, 8); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("size_px = 8")));
}

TEST(Textures, UnreadableFilesAreNamed) {
  EXPECT_THAT([] { LoadImageTexture("/nonexistent/wood.png"); },
              ThrowsMessage<std::runtime_error>(HasSubstr("/nonexistent/wood.png: no such file")));
  const fs::path bad = TempDir("tex") / "not_an_image.png";
  std::ofstream(bad) << "this is not a PNG";
  EXPECT_THAT([&] { LoadImageTexture(bad.string()); },
              ThrowsMessage<std::runtime_error>(HasSubstr(bad.string())));
}

TEST(StaticModel, ObjWithTextureLoadsScaledAndRenders) {
  const fs::path d = TempDir("obj");
  cv::Mat tex(8, 8, CV_8UC3, cv::Scalar(0, 0, 255));  // red in BGR on disk
  cv::imwrite((d / "red.png").string(), tex);
  std::ofstream(d / "m.mtl") << "newmtl red\nKd 1 1 1\nmap_Kd red.png\n";
  std::ofstream(d / "quad.obj") << "mtllib m.mtl\nusemtl red\n"
                                   "v -0.5 -0.5 0\nv 0.5 -0.5 0\nv 0.5 0.5 0\nv -0.5 0.5 0\n"
                                   "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n"
                                   "f 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\n";
  ModelLoadOptions o;
  o.scale_to_mm = 1000;
  const std::vector<Mesh> meshes = LoadStaticModel((d / "quad.obj").string(), o);
  ASSERT_EQ(meshes.size(), 1u);
  EXPECT_EQ(meshes[0].indices.size(), 6u);
  EXPECT_NEAR(meshes[0].positions_M_mm[0].cwiseAbs().maxCoeff(), 500.0f, 1e-3);
  ASSERT_TRUE(meshes[0].material.texture_rgb);
  EXPECT_EQ(meshes[0].material.texture_rgb->at<cv::Vec3b>(0, 0), cv::Vec3b(255, 0, 0));  // RGB
  // Placed in a World facing the camera, it shows red.
  World w;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0, 0, 1500);
  X.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();  // its +z towards the camera
  w.AddModel("quad", (d / "quad.obj").string(), X, o);
  w.SetAmbient(Eigen::Vector3f::Ones());
  StereoHead head;
  const StereoImages im = head.Render(w, 0, Eigen::Isometry3d::Identity());
  EXPECT_EQ(im.left_bgr.at<cv::Vec3b>(120, 160), cv::Vec3b(0, 0, 255));
  EXPECT_EQ(im.ids.at<int>(120, 160), 1);
}

TEST(StaticModel, ErrorsNameTheFile) {
  EXPECT_THAT([] { LoadStaticModel("/nonexistent/chair.obj"); },
              ThrowsMessage<std::runtime_error>(HasSubstr("/nonexistent/chair.obj: no such file")));
  const fs::path d = TempDir("bad");
  std::ofstream(d / "junk.xyz123") << "\x01\x02 definitely not a model";
  EXPECT_THAT([&] { LoadStaticModel((d / "junk.xyz123").string()); },
              ThrowsMessage<std::runtime_error>(HasSubstr("junk.xyz123: assimp cannot read it")));
  std::ofstream(d / "m.mtl") << "newmtl a\nmap_Kd missing_texture.png\n";
  std::ofstream(d / "tri.obj") << "mtllib m.mtl\nusemtl a\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                  "vt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n";
  EXPECT_THAT([&] { LoadStaticModel((d / "tri.obj").string()); },
              ThrowsMessage<std::runtime_error>(HasSubstr("missing_texture.png")));
  ModelLoadOptions o;
  o.scale_to_mm = 0;
  EXPECT_THAT([&] { LoadStaticModel((d / "tri.obj").string(), o); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("scale_to_mm = 0")));
}

TEST(World, LightKeyframesInterpolateAndChangeTheImage) {
  World w;
  Light a;
  a.kind = Light::Kind::kDirectional;
  a.direction_W = Eigen::Vector3d(0, 0, 1);
  a.intensity = 0.0f;
  Light b = a;
  b.intensity = 1.0f;
  b.colour_rgb = Eigen::Vector3f(1.0f, 0.5f, 0.0f);
  w.AddLightKeyframes({{0.0, a}, {2.0, b}});
  EXPECT_FLOAT_EQ(w.LightingAt(-1.0).lights[0].intensity, 0.0f);
  EXPECT_FLOAT_EQ(w.LightingAt(1.0).lights[0].intensity, 0.5f);
  EXPECT_FLOAT_EQ(w.LightingAt(1.0).lights[0].colour_rgb.y(), 0.75f);
  EXPECT_FLOAT_EQ(w.LightingAt(5.0).lights[0].intensity, 1.0f);
  w.AddLight([](double t) {
    Light l;
    l.intensity = static_cast<float>(0.1 * t);
    return l;
  });
  EXPECT_FLOAT_EQ(w.LightingAt(3.0).lights[1].intensity, 0.3f);
  w.SetAmbient(Eigen::Vector3f::Zero());
  w.AddObject("wall", ObjectKind::kProp, {MakeQuad(3000, 3000, testing::Flat(1, 1, 1))},
              testing::QuadFacingCamera({0, 0, 2000}));
  StereoHead head;
  const cv::Vec3b dark =
      head.Render(w, 0.0, Eigen::Isometry3d::Identity()).left_bgr.at<cv::Vec3b>(120, 160);
  const cv::Vec3b lit =
      head.Render(w, 2.0, Eigen::Isometry3d::Identity()).left_bgr.at<cv::Vec3b>(120, 160);
  EXPECT_LT(dark[2], 5);
  EXPECT_NEAR(lit[2], 255, 1);  // red channel full
  EXPECT_NEAR(lit[1], 128, 2);  // green half
  EXPECT_THAT(
      [&] {
        w.AddLightKeyframes({{1.0, a}, {1.0, b}});
      },
      ThrowsMessage<std::invalid_argument>(HasSubstr("keyframes[1].t_s")));
}

TEST(World, ObjectsPeopleAndIdsAreNamed) {
  World w;
  const int door = w.AddBox("door", ObjectKind::kDistractor, {40, 900, 2000},
                            testing::Flat(1, 1, 1), Eigen::Isometry3d::Identity());
  EXPECT_EQ(door, 1);
  EXPECT_EQ(w.DescribeInstance(1), "object 'door' (distractor)");
  EXPECT_EQ(w.DescribeInstance(0), "background");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(1, 2, 3);
  w.SetObjectPose(door, X);
  EXPECT_TRUE(w.GetObject(door).X_WO.isApprox(X));
  EXPECT_THAT([&] { w.SetObjectPose(7, X); },
              ThrowsMessage<std::out_of_range>(HasSubstr("object id 7")));
  EXPECT_THAT([&] { w.AddObject("", ObjectKind::kProp, {}, X); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("name")));
  EXPECT_THAT([&] { w.SetPersonState(3, {}); },
              ThrowsMessage<std::out_of_range>(HasSubstr("person id 3")));
  EXPECT_THAT([&] { w.AddPerson(3, std::shared_ptr<const PersonModel>()); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("model")));
  RoomConfig rc;
  rc.height_mm = 100;
  EXPECT_THAT([&] { AddRoom(rc, &w); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("RoomConfig.height_mm = 100")));
}

}  // namespace scene_test
}  // namespace heed::sim
