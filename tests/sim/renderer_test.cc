// The renderer's geometry to the pixel, its depth and id images, caches and determinism.
#include "heed/sim/renderer.h"

#include <cmath>
#include <cstdio>
#include <memory>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "heed/sim/shapes.h"
#include "heed/sim/stereo_head.h"
#include "heed/sim/textures.h"
#include "sim_test_util.h"
#ifdef HEED_SIM_HAVE_HUMANS
#include <filesystem>

#include "heed/sim/humans/character.h"
#include "heed/sim/humans/humanoid.h"
#endif

namespace heed::sim {
namespace renderer_test {

using testing::Flat;
using ::testing::HasSubstr;
using testing::QuadFacingCamera;

// Full ambient, no lights: a surface shows its albedo exactly.
Lighting FlatLight() {
  Lighting l;
  l.ambient_rgb = Eigen::Vector3f::Ones();
  return l;
}

Renderer& SharedRenderer() {
  static Renderer r;  // one context for the file (creation costs ~0.1 s)
  return r;
}

TEST(Renderer, CreatesCoreProfileLlvmpipeContext) {
  const std::string d = SharedRenderer().GlDescription();
  EXPECT_THAT(d, HasSubstr("Core Profile"));
  EXPECT_THAT(d, HasSubstr("llvmpipe"));
}

// A quad 0.6 px wide centred on CameraModel::Project(p) lights exactly that one pixel.
TEST(Renderer, PointRendersAtTheProjectedPixel) {
  Renderer& r = SharedRenderer();
  for (const CameraModel cam :
       {CameraModel::MegaDcs320x240(), [] {
          CameraModel c;  // off-centre principal point, non-square pixels, 640x480
          c.width_px = 640, c.height_px = 480, c.fx_px = 700.0, c.fy_px = 690.0;
          c.cx_px = 301.25, c.cy_px = 250.75;
          return c;
        }()}) {
    for (const auto& [u, v, z] : std::vector<std::tuple<int, int, double>>{
             {100, 60, 1500.0},
             {3, 4, 800.0},
             {cam.width_px - 2, cam.height_px - 1, 3000.0},
             {static_cast<int>(cam.cx_px), static_cast<int>(cam.cy_px), 2000.0}}) {
      const Eigen::Vector3d p = cam.BackProject(u, v, z);
      const Eigen::Vector2d uv = cam.Project(p);
      ASSERT_NEAR(uv.x(), u, 1e-9);
      const double side = 0.6 * z / cam.fx_px;
      auto quad = std::make_shared<const Mesh>(MakeQuad(side, side, Flat(1, 1, 1)));
      r.BeginFrame(FlatLight());
      r.DrawStatic(quad, QuadFacingCamera(p), 7);
      const RenderedView view = r.Render(cam, Eigen::Isometry3d::Identity());
      ASSERT_EQ(view.ids.size(), cv::Size(cam.width_px, cam.height_px));
      EXPECT_EQ(cv::countNonZero(view.ids), 1) << "u " << u << " v " << v;
      EXPECT_EQ(view.ids.at<int>(v, u), 7) << "u " << u << " v " << v;
      EXPECT_EQ(view.bgr.at<cv::Vec3b>(v, u), cv::Vec3b(255, 255, 255));
      EXPECT_NEAR(view.depth_mm.at<float>(v, u), z, 1e-3 * z * 1e-3);
    }
  }
}

// A plane's left edge at a fractional u: the first covered column is the first pixel centre
// right of the edge (no half-pixel shift).
TEST(Renderer, SharpEdgeFallsBetweenPixelCentres) {
  Renderer& r = SharedRenderer();
  const CameraModel cam = CameraModel::MegaDcs320x240();
  const double z = 2000.0;
  for (double edge_u : {100.3, 100.7, 99.8}) {
    const double x_edge = (edge_u - cam.cx_px) * z / cam.fx_px;
    const double width = 1000.0;  // extends far to the right
    auto plane = std::make_shared<const Mesh>(MakeQuad(width, 3000.0, Flat(1, 1, 1)));
    r.BeginFrame(FlatLight());
    r.DrawStatic(plane, QuadFacingCamera({x_edge + width / 2, 0, z}), 1);
    const RenderedView view = r.Render(cam, Eigen::Isometry3d::Identity());
    const int first = static_cast<int>(std::ceil(edge_u));
    EXPECT_EQ(view.ids.at<int>(120, first - 1), 0) << edge_u;
    EXPECT_EQ(view.ids.at<int>(120, first), 1) << edge_u;
  }
}

// Depth of a plane tilted about the vertical: z = z0 + a x, so at pixel (u, v)
// z = z0 / (1 - a (u - cx) / fx). Tolerance 1e-5 relative (float attachment).
TEST(Renderer, DepthOfTiltedPlaneIsAnalytic) {
  Renderer& r = SharedRenderer();
  const CameraModel cam = CameraModel::MegaDcs320x240();
  const double z0 = 2000.0, a = 0.5;                                 // 26.6 degrees
  const Eigen::Vector3d n = Eigen::Vector3d(-a, 0, 1).normalized();  // plane normal
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().col(0) = -n;  // faces the camera
  X.linear().col(2) = -Eigen::Vector3d::UnitY();
  X.linear().col(1) = X.linear().col(2).cross(X.linear().col(0));
  X.translation() = Eigen::Vector3d(0, 0, z0);
  auto plane = std::make_shared<const Mesh>(MakeQuad(3000, 3000, Flat(0.5, 0.5, 0.5)));
  r.BeginFrame(FlatLight());
  r.DrawStatic(plane, X, 3);
  const RenderedView view = r.Render(cam, Eigen::Isometry3d::Identity());
  double worst = 0;
  for (int v = 0; v < cam.height_px; v += 7)
    for (int u = 0; u < cam.width_px; u += 5) {
      const double expected = z0 / (1.0 - a * (u - cam.cx_px) / cam.fx_px);
      ASSERT_EQ(view.ids.at<int>(v, u), 3);
      worst = std::max(worst, std::fabs(view.depth_mm.at<float>(v, u) - expected) / expected);
    }
  EXPECT_LT(worst, 1e-5);
}

TEST(Renderer, BackgroundHasZeroDepthAndIdAndBackgroundColour) {
  RendererConfig rc;
  rc.background_rgb = Eigen::Vector3f(0.0f, 0.5f, 1.0f);
  Renderer r(rc);
  r.BeginFrame(FlatLight());
  const RenderedView view = r.Render(CameraModel::MegaDcs320x240(), Eigen::Isometry3d::Identity());
  EXPECT_EQ(cv::countNonZero(view.ids), 0);
  EXPECT_EQ(cv::countNonZero(view.depth_mm), 0);
  EXPECT_EQ(view.bgr.at<cv::Vec3b>(10, 10), cv::Vec3b(255, 128, 0));  // BGR
}

// The texture's top-left (uv 0,0) shows at the picture's top-left; rows are not flipped.
TEST(Renderer, TextureIsUprightAndNotMirrored) {
  Renderer& r = SharedRenderer();
  const CameraModel cam = CameraModel::MegaDcs320x240();
  cv::Mat img(64, 64, CV_8UC3, cv::Scalar(0, 0, 0));
  img(cv::Rect(0, 0, 32, 32)).setTo(cv::Scalar(255, 0, 0));    // top-left red (RGB)
  img(cv::Rect(32, 32, 32, 32)).setTo(cv::Scalar(0, 0, 255));  // bottom-right blue
  Material m = Flat(1, 1, 1);
  m.texture_rgb = std::make_shared<const cv::Mat>(img);
  auto quad = std::make_shared<const Mesh>(MakeQuad(400, 400, m));
  r.BeginFrame(FlatLight());
  r.DrawStatic(quad, QuadFacingCamera({0, 0, 1000}), 1);
  const RenderedView view = r.Render(cam, Eigen::Isometry3d::Identity());
  const cv::Vec3b tl = view.bgr.at<cv::Vec3b>(80, 120), br = view.bgr.at<cv::Vec3b>(160, 200);
  EXPECT_GT(tl[2], 200);  // red in BGR's third channel
  EXPECT_LT(tl[0], 50);
  EXPECT_GT(br[0], 200);  // blue
  EXPECT_LT(br[2], 50);
}

TEST(Renderer, LambertFollowsTheLightAngle) {
  Renderer& r = SharedRenderer();
  const CameraModel cam = CameraModel::MegaDcs320x240();
  auto quad = std::make_shared<const Mesh>(MakeQuad(2000, 2000, Flat(1, 1, 1)));
  auto grey_at = [&](double angle_rad) {
    Lighting l;
    l.ambient_rgb = Eigen::Vector3f::Zero();
    Light d;
    d.kind = Light::Kind::kDirectional;
    d.direction_W = Eigen::Vector3d(std::sin(angle_rad), 0, std::cos(angle_rad));  // into the plane
    d.intensity = 0.8f;
    l.lights.push_back(d);
    r.BeginFrame(l);
    r.DrawStatic(quad, QuadFacingCamera({0, 0, 1500}), 1);
    return r.Render(cam, Eigen::Isometry3d::Identity()).bgr.at<cv::Vec3b>(120, 160)[1];
  };
  EXPECT_NEAR(grey_at(0.0), 0.8 * 255, 1.0);
  EXPECT_NEAR(grey_at(M_PI / 3), 0.4 * 255, 1.0);
}

// A shadow sphere between a point light and a plane darkens the plane behind it (to the
// ambient) and nowhere else; its own draw (skip_id) and draws under the receivers' id are lit.
TEST(Renderer, ShadowSpheresBlockDirectLight) {
  Renderer& r = SharedRenderer();
  const CameraModel cam = CameraModel::MegaDcs320x240();
  auto quad = std::make_shared<const Mesh>(MakeQuad(3000, 3000, Flat(1, 1, 1)));
  auto render = [&](const std::vector<ShadowSphere>& spheres, std::uint32_t id,
                    std::uint32_t receivers_from) {
    Lighting l;
    l.ambient_rgb = Eigen::Vector3f::Constant(0.1f);
    Light p;
    p.kind = Light::Kind::kPoint;
    p.position_W_mm = Eigen::Vector3d(0, 0, 0);  // at the camera
    p.intensity = 0.8f;
    l.lights.push_back(p);
    l.shadow_spheres = spheres;
    l.shadow_receivers_from_id = receivers_from;
    r.BeginFrame(l);
    r.DrawStatic(quad, QuadFacingCamera({0, 0, 2000}), id);
    return r.Render(cam, Eigen::Isometry3d::Identity()).bgr;
  };
  // A 100 mm sphere half way, on the axis: a disc of shadow at the centre of the image.
  const std::vector<ShadowSphere> one = {{Eigen::Vector3d(0, 0, 1000), 100.0, 99}};
  const cv::Mat lit = render({}, 5, 0), shadowed = render(one, 5, 0);
  EXPECT_NEAR(lit.at<cv::Vec3b>(120, 160)[1], 0.9 * 255, 2);
  EXPECT_NEAR(shadowed.at<cv::Vec3b>(120, 160)[1], 0.1 * 255, 2);  // ambient only
  // The shadow's radius on the plane is twice the sphere's (similar triangles): 200 mm at 2 m is
  // 58 px; 80 px off the centre the plane is lit as without the sphere.
  EXPECT_EQ(shadowed.at<cv::Vec3b>(120, 240), lit.at<cv::Vec3b>(120, 240));
  EXPECT_EQ(shadowed.at<cv::Vec3b>(120, 160 + 40)[1], shadowed.at<cv::Vec3b>(120, 160)[1]);
  // The sphere's own draw is not shadowed by it, nor a draw below the receivers' id.
  EXPECT_EQ(cv::norm(render({{Eigen::Vector3d(0, 0, 1000), 100.0, 5}}, 5, 0), lit, cv::NORM_INF),
            0.0);
  EXPECT_EQ(cv::norm(render(one, 5, 6), lit, cv::NORM_INF), 0.0);
  // Too many spheres are named.
  Lighting bad;
  bad.shadow_spheres.resize(Renderer::kMaxShadowSpheres + 1, one[0]);
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
}

TEST(Renderer, StaticMeshesAndTexturesAreCachedDynamicOnesReuploaded) {
  Renderer r;
  Material m = Flat(1, 1, 1);
  m.texture_rgb = MakeWoodTexture(3, 64);
  auto box = std::make_shared<const Mesh>(MakeBox({100, 100, 100}, m));
  const Mesh dyn = MakeEllipsoid({50, 50, 50}, 16, m);
  for (int i = 0; i < 3; ++i) {
    r.BeginFrame(FlatLight());
    r.DrawStatic(box, QuadFacingCamera({0, 0, 1000}), 1);
    r.DrawDynamic(dyn, QuadFacingCamera({200, 0, 1000}), 2);
    r.Render(CameraModel::MegaDcs320x240(), Eigen::Isometry3d::Identity());
  }
  EXPECT_EQ(r.CachedStaticMeshes(), 1);
  EXPECT_EQ(r.CachedTextures(), 1);
  // Vertices every frame, the (unchanged) indices once.
  const std::int64_t per_frame =
      static_cast<std::int64_t>(dyn.positions_M_mm.size() * 24 + dyn.uvs.size() * 8);
  EXPECT_EQ(r.DynamicBytesUploaded(),
            3 * per_frame + static_cast<std::int64_t>(dyn.indices.size() * 4));
  box.reset();  // the owner lets go: the GPU copy goes at the next frame
  r.BeginFrame(FlatLight());
  EXPECT_EQ(r.CachedStaticMeshes(), 0);
}

TEST(Renderer, SameDrawsGiveIdenticalBytes) {
  auto draw = [](Renderer* r) {
    Lighting l;
    Light p;
    p.position_W_mm = Eigen::Vector3d(300, -500, 0);
    l.lights.push_back(p);
    r->BeginFrame(l);
    Material m = Flat(1, 1, 1, 0.3f);
    m.texture_rgb = MakeCarpetTexture(5, 128);
    static auto sphere = std::make_shared<const Mesh>(MakeEllipsoid({300, 300, 300}, 48, m));
    r->DrawStatic(sphere, QuadFacingCamera({100, 50, 1800}), 1);
    return r->Render(CameraModel::MegaDcs320x240(), Eigen::Isometry3d::Identity());
  };
  Renderer a, b;
  const RenderedView va = draw(&a), vb = draw(&b), va2 = draw(&a);
  EXPECT_EQ(testing::Hash(va.bgr), testing::Hash(vb.bgr));
  EXPECT_EQ(testing::Hash(va.bgr), testing::Hash(va2.bgr));
  EXPECT_EQ(testing::Hash(va.depth_mm), testing::Hash(vb.depth_mm));
  EXPECT_GT(cv::countNonZero(va.ids), 1000);
}

// A point light at the camera with a range: at a pixel whose ray makes angle a with the plane's
// normal, distance d: grey = I / (1 + (d / range)^2) * (albedo cos a + specular cos^32 a) (the
// half vector is the light direction). Checks the specialised per-light shader code, together
// with a directional light and an unattenuated point light in the same frame (light sums add).
TEST(Renderer, PointLightFallsOffAndLightsAdd) {
  Renderer& r = SharedRenderer();
  const CameraModel cam = CameraModel::MegaDcs320x240();
  const double z = 1500, range = 1500, albedo = 0.5, spec = 0.3, I = 0.6;
  auto quad = std::make_shared<const Mesh>(MakeQuad(4000, 4000, Flat(0.5f, 0.5f, 0.5f, 0.3f)));
  Light point;
  point.position_W_mm = Eigen::Vector3d::Zero();
  point.intensity = static_cast<float>(I);
  point.range_mm = range;
  Light sun;
  sun.kind = Light::Kind::kDirectional;
  sun.direction_W = Eigen::Vector3d(0.3, 0.2, 1.0);
  sun.intensity = 0.3f;
  Light bulb;
  bulb.position_W_mm = Eigen::Vector3d(-400, 300, 200);
  bulb.intensity = 0.25f;
  auto render = [&](const std::vector<Light>& lights) {
    Lighting l;
    l.ambient_rgb = Eigen::Vector3f::Zero();
    l.lights = lights;
    r.BeginFrame(l);
    r.DrawStatic(quad, QuadFacingCamera({0, 0, z}), 1);
    cv::Mat grey;
    r.Render(cam, Eigen::Isometry3d::Identity()).bgr.convertTo(grey, CV_32FC3);
    return grey;
  };
  const cv::Mat p = render({point});
  for (const auto& [u, v] : std::vector<std::pair<int, int>>{{160, 120}, {260, 120}, {60, 200}}) {
    const Eigen::Vector3d ray = cam.BackProject(u, v, z);
    const double c = z / ray.norm();
    const double want =
        255 * I / (1 + ray.squaredNorm() / (range * range)) * (albedo * c + spec * std::pow(c, 32));
    EXPECT_NEAR(p.at<cv::Vec3f>(v, u)[1], want, 1.0) << "pixel " << u << "," << v;
  }
  const cv::Mat s = render({sun}), b = render({bulb}), all = render({point, sun, bulb});
  double worst = 0;
  for (int v = 0; v < cam.height_px; v += 9)
    for (int u = 0; u < cam.width_px; u += 7) {
      const float sum =
          p.at<cv::Vec3f>(v, u)[1] + s.at<cv::Vec3f>(v, u)[1] + b.at<cv::Vec3f>(v, u)[1];
      ASSERT_LT(sum, 250.0f);  // no saturation, so the sum is comparable
      worst = std::max(worst, std::fabs(double{all.at<cv::Vec3f>(v, u)[1]} - sum));
    }
  EXPECT_LE(worst, 1.5);             // three roundings
  EXPECT_GT(cv::norm(s, b), 100.0);  // the lights differ
}

// A square in O's plane x = 0 facing +x_O (as MakeQuad) made of cells x cells squares, so that
// per-vertex lighting (RendererConfig::vertex_lighting_dynamic) has vertices to light.
Mesh Grid(double size_mm, int cells, const Material& material) {
  Mesh m;
  m.material = material;
  for (int j = 0; j <= cells; ++j)
    for (int i = 0; i <= cells; ++i) {
      const float y = static_cast<float>(size_mm * (static_cast<double>(i) / cells - 0.5));
      const float z = static_cast<float>(size_mm * (0.5 - static_cast<double>(j) / cells));
      m.positions_M_mm.emplace_back(0.0f, y, z);
      m.normals_M.emplace_back(1.0f, 0.0f, 0.0f);
      m.uvs.emplace_back(static_cast<float>(i) / cells, static_cast<float>(j) / cells);
    }
  const auto at = [cells](int i, int j) { return static_cast<std::uint32_t>(j * (cells + 1) + i); };
  for (int j = 0; j < cells; ++j)
    for (int i = 0; i < cells; ++i)
      m.indices.insert(m.indices.end(), {at(i, j + 1), at(i + 1, j + 1), at(i + 1, j), at(i, j + 1),
                                         at(i + 1, j), at(i, j)});
  return m;
}

RendererConfig PerPixelOnly() {
  RendererConfig rc;
  rc.vertex_lighting_dynamic = false;
  return rc;
}

Renderer& VertexLitRenderer() {
  static Renderer r([] {
    RendererConfig rc;
    rc.vertex_lighting_dynamic = true;
    return rc;
  }());
  return r;
}

// Dynamic meshes are lit per vertex: a two-triangle quad 300 mm behind a point light shows the
// light of its corners (cos 0.728) also at its centre, where the light per pixel has cos 1; the
// texture stays per pixel; depth and ids are those of the per-pixel program. Switched off, a
// dynamic mesh gives the bytes of the same static one.
TEST(Renderer, DynamicMeshesAreLitPerVertexTheTexturePerPixel) {
  const CameraModel cam = CameraModel::MegaDcs320x240();
  cv::Mat img(64, 64, CV_8UC3, cv::Scalar(255, 255, 255));
  img(cv::Rect(0, 0, 32, 64)).setTo(cv::Scalar(255, 0, 0));  // left half red (RGB)
  Material m = Flat(0.5f, 0.5f, 0.5f);
  m.texture_rgb = std::make_shared<const cv::Mat>(img);
  auto quad = std::make_shared<const Mesh>(MakeQuad(400, 400, m));
  Lighting l;
  l.ambient_rgb = Eigen::Vector3f::Zero();
  Light p;
  p.position_W_mm = Eigen::Vector3d(0, 0, 1200);
  l.lights.push_back(p);
  auto render = [&](Renderer* r, bool dynamic) {
    r->BeginFrame(l);
    if (dynamic)
      r->DrawDynamic(*quad, QuadFacingCamera({0, 0, 1500}), 4);
    else
      r->DrawStatic(quad, QuadFacingCamera({0, 0, 1500}), 4);
    return r->Render(cam, Eigen::Isometry3d::Identity());
  };
  Renderer per_pixel(PerPixelOnly());
  Renderer& r = VertexLitRenderer();
  const RenderedView vertex = render(&r, true), pixel = render(&r, false);
  const RenderedView off = render(&per_pixel, true), off_static = render(&per_pixel, false);
  const double corner_cos = 300.0 / std::sqrt(300.0 * 300.0 + 2 * 200.0 * 200.0);
  // Right of the centre: white texture; left: red. Per pixel the centre has cos ~1.
  EXPECT_NEAR(pixel.bgr.at<cv::Vec3b>(120, 170)[1], 0.5 * 255, 2.0);
  for (const cv::Point q : {cv::Point(170, 120), cv::Point(200, 90), cv::Point(215, 170)})
    EXPECT_NEAR(vertex.bgr.at<cv::Vec3b>(q)[1], 0.5 * 255 * corner_cos, 1.0) << q;
  const cv::Vec3b red = vertex.bgr.at<cv::Vec3b>(120, 140);  // BGR
  EXPECT_NEAR(red[2], 0.5 * 255 * corner_cos, 1.0);
  EXPECT_EQ(red[1], 0);
  EXPECT_EQ(testing::Hash(vertex.depth_mm), testing::Hash(pixel.depth_mm));
  EXPECT_EQ(testing::Hash(vertex.ids), testing::Hash(pixel.ids));
  EXPECT_EQ(testing::Hash(off.bgr), testing::Hash(off_static.bgr));
  EXPECT_EQ(testing::Hash(off.bgr), testing::Hash(pixel.bgr));
}

// On a fine mesh (cells of 3.8 px) the lights per vertex give the image of the lights per pixel
// within two levels: a point light with a range 300 mm in front, a directional light and a
// second point light, with specular.
TEST(Renderer, VertexLightingOnSmallTrianglesMatchesThePerPixelImage) {
  const CameraModel cam = CameraModel::MegaDcs320x240();
  const Mesh grid = Grid(400, 40, Flat(0.5f, 0.45f, 0.4f, 0.3f));
  Lighting l;
  l.ambient_rgb = Eigen::Vector3f::Constant(0.1f);
  Light point;
  point.position_W_mm = Eigen::Vector3d(30, -20, 1200);
  point.intensity = 0.6f;
  point.range_mm = 500;
  Light sun;
  sun.kind = Light::Kind::kDirectional;
  sun.direction_W = Eigen::Vector3d(0.3, 0.2, 1.0);
  sun.intensity = 0.3f;
  Light bulb;
  bulb.position_W_mm = Eigen::Vector3d(-400, 300, 200);
  bulb.intensity = 0.25f;
  l.lights = {point, sun, bulb};
  auto render = [&](Renderer* r) {
    r->BeginFrame(l);
    r->DrawDynamic(grid, QuadFacingCamera({0, 0, 1500}), 2);
    return r->Render(cam, Eigen::Isometry3d::Identity());
  };
  Renderer per_pixel(PerPixelOnly());
  const RenderedView vertex = render(&VertexLitRenderer()), pixel = render(&per_pixel);
  ASSERT_GT(cv::countNonZero(pixel.ids), 20000);
  EXPECT_NE(testing::Hash(vertex.bgr), testing::Hash(pixel.bgr));  // not the same program
  EXPECT_LE(cv::norm(vertex.bgr, pixel.bgr, cv::NORM_INF), 2.0);
  EXPECT_EQ(testing::Hash(vertex.depth_mm), testing::Hash(pixel.depth_mm));
}

// Shadow spheres act per vertex on vertex-lit draws: as in ShadowSpheresBlockDirectLight, on a
// fine dynamic mesh, the centre behind the sphere shows the ambient only, 80 px off the light
// is unchanged, and the sphere's own draw is not shadowed.
TEST(Renderer, ShadowSpheresBlockDirectLightPerVertex) {
  Renderer& r = VertexLitRenderer();
  const CameraModel cam = CameraModel::MegaDcs320x240();
  const Mesh grid = Grid(1200, 120, Flat(1, 1, 1));
  auto render = [&](const std::vector<ShadowSphere>& spheres, std::uint32_t id) {
    Lighting l;
    l.ambient_rgb = Eigen::Vector3f::Constant(0.1f);
    Light p;
    p.position_W_mm = Eigen::Vector3d(0, 0, 0);  // at the camera
    p.intensity = 0.8f;
    l.lights.push_back(p);
    l.shadow_spheres = spheres;
    r.BeginFrame(l);
    r.DrawDynamic(grid, QuadFacingCamera({0, 0, 2000}), id);
    return r.Render(cam, Eigen::Isometry3d::Identity()).bgr;
  };
  const std::vector<ShadowSphere> one = {{Eigen::Vector3d(0, 0, 1000), 100.0, 99}};
  const cv::Mat lit = render({}, 5), shadowed = render(one, 5);
  EXPECT_NEAR(lit.at<cv::Vec3b>(120, 160)[1], 0.9 * 255, 2);
  EXPECT_NEAR(shadowed.at<cv::Vec3b>(120, 160)[1], 0.1 * 255, 2);
  EXPECT_EQ(shadowed.at<cv::Vec3b>(120, 240), lit.at<cv::Vec3b>(120, 240));
  EXPECT_EQ(cv::norm(render({{Eigen::Vector3d(0, 0, 1000), 100.0, 5}}, 5), lit, cv::NORM_INF), 0.0);
}

// Closed shapes skip their back faces (Material::double_sided false, shapes.h), also under a
// mirroring pose; the images equal those drawn double-sided. A single-sided quad is seen from
// its front only.
TEST(Renderer, BackFaceCullingLeavesClosedShapesUnchanged) {
  Renderer& r = SharedRenderer();
  const CameraModel cam = CameraModel::MegaDcs320x240();
  Material m = Flat(0.7f, 0.6f, 0.5f, 0.2f);
  m.texture_rgb = MakeWoodTexture(2, 64);
  const std::vector<Mesh> shapes = {MakeBox({300, 200, 250}, m),
                                    MakeEllipsoid({150, 100, 200}, 24, m),
                                    MakeCylinder(120, 300, 16, m)};
  Eigen::Isometry3d mirrored = Eigen::Isometry3d::Identity();
  mirrored.linear() = Eigen::Vector3d(1, -1, 1).asDiagonal();
  const Eigen::Isometry3d tilt(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 0.5).normalized()));
  Lighting light;
  light.lights.push_back(Light{});
  auto render = [&](bool double_sided) {
    r.BeginFrame(light);
    for (size_t i = 0; i < shapes.size(); ++i) {
      for (int k = 0; k < 2; ++k) {
        Mesh mesh = shapes[i];
        EXPECT_FALSE(mesh.material.double_sided);
        mesh.material.double_sided = double_sided;
        Eigen::Isometry3d X = tilt * (k == 1 ? mirrored : Eigen::Isometry3d::Identity());
        X.translation() = Eigen::Vector3d(-500.0 + 500 * i, k == 0 ? -250 : 250, 2000);
        r.DrawDynamic(mesh, X, static_cast<std::uint32_t>(1 + 2 * i + k));
      }
    }
    return r.Render(cam, Eigen::Isometry3d::Identity());
  };
  const RenderedView culled = render(false), both = render(true);
  EXPECT_GT(cv::countNonZero(culled.ids), 10000);
  EXPECT_EQ(testing::Hash(culled.bgr), testing::Hash(both.bgr));
  EXPECT_EQ(testing::Hash(culled.depth_mm), testing::Hash(both.depth_mm));
  EXPECT_EQ(testing::Hash(culled.ids), testing::Hash(both.ids));

  Material one_sided = Flat(1, 1, 1);
  one_sided.double_sided = false;
  const Mesh quad = MakeQuad(500, 500, one_sided);
  auto ids_seen = [&](const Eigen::Isometry3d& X) {
    r.BeginFrame(FlatLight());
    r.DrawDynamic(quad, X, 7);
    return cv::countNonZero(r.Render(cam, Eigen::Isometry3d::Identity()).ids);
  };
  Eigen::Isometry3d back = QuadFacingCamera({0, 0, 1500});
  back.linear().col(0) *= -1;  // facing away
  back.linear().col(1) *= -1;
  EXPECT_GT(ids_seen(QuadFacingCamera({0, 0, 1500})), 10000);
  EXPECT_EQ(ids_seen(back), 0);
}

// A draw whose bounding sphere is wholly outside the view is skipped; one reaching a pixel edge
// is drawn (its pixels show). Near, far and the four sides.
TEST(Renderer, DrawsOutsideTheViewAreSkipped) {
  Renderer& r = SharedRenderer();
  const CameraModel cam = CameraModel::MegaDcs320x240();
  const Mesh ball = MakeEllipsoid({100, 100, 100}, 16, Flat(1, 1, 1));
  const double z = 2000, half_w = (cam.width_px / 2.0) * z / cam.fx_px;  // ~555 mm at 2 m
  auto render = [&](const Eigen::Vector3d& centre_C) {
    r.BeginFrame(FlatLight());
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = centre_C;
    r.DrawDynamic(ball, X, 5);
    return cv::countNonZero(r.Render(cam, Eigen::Isometry3d::Identity()).ids);
  };
  for (const Eigen::Vector3d& c :
       {Eigen::Vector3d(half_w + 250, 0, z), Eigen::Vector3d(-half_w - 250, 0, z),
        Eigen::Vector3d(0, 700, z), Eigen::Vector3d(0, -700, z), Eigen::Vector3d(0, 0, -150),
        Eigen::Vector3d(0, 0, 30200)}) {  // bounding sphere radius 173 mm (the box's corner)
    EXPECT_EQ(render(c), 0) << c.transpose();
    EXPECT_EQ(r.LastViewCulledDraws(), 1) << c.transpose();
  }
  // Its edge 40 mm inside the image's right edge: drawn.
  EXPECT_GT(render(Eigen::Vector3d(half_w + 60, 0, z)), 0);
  EXPECT_EQ(r.LastViewCulledDraws(), 0);
  EXPECT_GT(render(Eigen::Vector3d(0, 0, z)), 1000);
  EXPECT_EQ(r.LastViewCulledDraws(), 0);
}

// A view started from the kept static tail (RendererConfig::reuse_static_tail) has the bytes of
// a full render: a wall (static, last in the order) with a moving ball and a box before it, and a
// moving smaller quad in the wall's very plane (facing the camera: one depth all over), which
// comes before the wall in the order, so that every pixel of it ties with the wall in depth (the
// quad, drawn first, must show). The camera stays for five frames, moves
// for three and comes back.
TEST(Renderer, KeptStaticTailGivesTheBytesOfAFullRender) {
  RendererConfig full_config;
  full_config.reuse_static_tail = false;
  Renderer kept, full(full_config);
  Lighting l;
  Light p;
  p.position_W_mm = Eigen::Vector3d(300, -500, 0);
  l.lights.push_back(p);
  Material wall_m = Flat(0.8f, 0.7f, 0.6f, 0.1f);
  wall_m.texture_rgb = MakeWoodTexture(4, 128);
  auto wall = std::make_shared<const Mesh>(MakeQuad(4000, 3000, wall_m, 600));
  auto box = std::make_shared<const Mesh>(MakeBox({300, 300, 300}, Flat(0.3f, 0.9f, 0.2f)));
  const Mesh copy = MakeQuad(2000, 2000, Flat(0.2f, 0.3f, 0.9f));
  const Mesh ball = MakeEllipsoid({200, 200, 200}, 24, Flat(0.9f, 0.2f, 0.2f, 0.4f));
  const CameraModel cam = CameraModel::MegaDcs320x240();
  Eigen::Isometry3d X_box = Eigen::Isometry3d::Identity();
  X_box.translation() = Eigen::Vector3d(-300, 200, 3500);
  for (int frame = 0; frame < 9; ++frame) {
    Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
    if (frame >= 5 && frame <= 7) X_WC.translation().x() = 40;
    Eigen::Isometry3d X_ball = Eigen::Isometry3d::Identity();
    X_ball.translation() = Eigen::Vector3d(-400 + 100 * frame, 50, 2500);
    RenderedView v[2];
    for (int k = 0; k < 2; ++k) {
      Renderer& r = k == 0 ? kept : full;
      r.BeginFrame(l);
      r.DrawDynamic(copy, QuadFacingCamera({-600, 0, 4000}), 7);
      r.DrawStatic(wall, QuadFacingCamera({0, 0, 4000}), 1);
      r.DrawStatic(box, X_box, 2);
      r.DrawDynamic(ball, X_ball, 3);
      v[k] = r.Render(cam, X_WC);
    }
    EXPECT_EQ(testing::Hash(v[0].bgr), testing::Hash(v[1].bgr)) << "frame " << frame;
    EXPECT_EQ(testing::Hash(v[0].depth_mm), testing::Hash(v[1].depth_mm)) << "frame " << frame;
    EXPECT_EQ(testing::Hash(v[0].ids), testing::Hash(v[1].ids)) << "frame " << frame;
    if (frame == 0) {
      // The quad covers the wall's left part; the ball and the box are in view.
      EXPECT_GT(cv::countNonZero(v[0].ids == 7), 5000);
      EXPECT_GT(cv::countNonZero(v[0].ids == 1), 5000);
      EXPECT_GT(cv::countNonZero(v[0].ids == 2), 500);
      EXPECT_GT(cv::countNonZero(v[0].ids == 3), 500);
    }
  }
  // Kept at frames 1 and 6 (the second sight of a camera pose), used at 2, 3, 4, 7 and 8 (two
  // tails are kept).
  EXPECT_EQ(kept.StaticTailsKept(), 2);
  EXPECT_EQ(kept.StaticTailHits(), 5);
  EXPECT_EQ(full.StaticTailsKept(), 0);
  EXPECT_EQ(full.StaticTailHits(), 0);
}

#ifdef HEED_SIM_HAVE_HUMANS
// The generated humanoid is single-sided (glTF doubleSided false) but for its open hair cap;
// culling its back faces changes no pixel of it.
TEST(Renderer, GeneratedHumanoidIsCulledWithoutChangingItsImage) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "heed_sim_renderer_test_humanoid.glb").string();
  WriteHumanoidGltf(HumanoidParams{}, path);
  const std::shared_ptr<const Character> c = Character::Load(path);
  std::filesystem::remove(path);
  std::vector<Mesh> meshes;
  CharacterPose pose;
  pose.clips = {{"walk", 0.3, 1.0}};
  c->Pose(pose, &meshes, nullptr);
  const std::vector<std::string>& names = c->MeshNames();
  ASSERT_EQ(names.size(), meshes.size());
  int single = 0;
  for (size_t i = 0; i < meshes.size(); ++i) {
    EXPECT_EQ(meshes[i].material.double_sided, names[i] == "hair") << names[i];
    single += !meshes[i].material.double_sided;
  }
  EXPECT_GE(single, 5);
  Renderer& r = SharedRenderer();
  const CameraModel cam = CameraModel::MegaDcs320x240();
  // Camera 1.5 m in front of the character (which faces +x_M), looking at its chest.
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear().col(0) = Eigen::Vector3d::UnitY();  // x right, y down, z forward
  X_WC.linear().col(1) = -Eigen::Vector3d::UnitZ();
  X_WC.linear().col(2) = -Eigen::Vector3d::UnitX();
  X_WC.translation() = Eigen::Vector3d(1500, 0, 1300);
  Lighting light;
  light.lights.push_back(Light{});
  auto render = [&](bool force_double) {
    r.BeginFrame(light);
    for (size_t i = 0; i < meshes.size(); ++i) {
      Mesh m = meshes[i];
      if (force_double) m.material.double_sided = true;
      r.DrawDynamic(m, Eigen::Isometry3d::Identity(), static_cast<std::uint32_t>(i + 1));
    }
    return r.Render(cam, X_WC);
  };
  const RenderedView culled = render(false), both = render(true);
  EXPECT_GT(cv::countNonZero(culled.ids), 15000);
  EXPECT_EQ(testing::Hash(culled.bgr), testing::Hash(both.bgr));
  EXPECT_EQ(testing::Hash(culled.ids), testing::Hash(both.ids));
}
#endif

#ifdef HEED_SIM_HAVE_HUMANS
// The generated humanoid walking at 2 m and 4 m under the room's kind of lights (a point light
// above with a range, a directional fill): lit per vertex its pixels differ from the per-pixel
// image by about a grey level on average (sim/README.md, Renderer, gives the figures); depth
// and ids are the same bytes.
TEST(Renderer, GeneratedHumanoidLitPerVertexBarelyChanges) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "heed_sim_renderer_test_humanoid_v.glb").string();
  WriteHumanoidGltf(HumanoidParams{}, path);
  const std::shared_ptr<const Character> c = Character::Load(path);
  std::filesystem::remove(path);
  std::vector<Mesh> meshes;
  CharacterPose pose;
  pose.clips = {{"walk", 0.3, 1.0}};
  c->Pose(pose, &meshes, nullptr);
  const CameraModel cam = CameraModel::MegaDcs320x240();
  Lighting light;
  light.ambient_rgb = Eigen::Vector3f::Constant(0.3f);
  Light lamp;
  lamp.position_W_mm = Eigen::Vector3d(1000, 800, 2600);
  lamp.intensity = 0.8f;
  lamp.range_mm = 3000;
  Light fill;
  fill.kind = Light::Kind::kDirectional;
  fill.direction_W = Eigen::Vector3d(-1, 0.3, -0.5);
  fill.intensity = 0.3f;
  light.lights = {lamp, fill};
  Renderer per_pixel(PerPixelOnly());
  for (const double distance : {2000.0, 4000.0}) {
    // The camera in front of the character (which faces +x_M), at head height.
    Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
    X_WC.linear().col(0) = Eigen::Vector3d::UnitY();
    X_WC.linear().col(1) = -Eigen::Vector3d::UnitZ();
    X_WC.linear().col(2) = -Eigen::Vector3d::UnitX();
    X_WC.translation() = Eigen::Vector3d(distance, 0, 1300);
    auto render = [&](Renderer* r) {
      r->BeginFrame(light);
      for (size_t i = 0; i < meshes.size(); ++i)
        r->DrawDynamic(meshes[i], Eigen::Isometry3d::Identity(), static_cast<std::uint32_t>(i + 1));
      return r->Render(cam, X_WC);
    };
    const RenderedView vertex = render(&VertexLitRenderer()), pixel = render(&per_pixel);
    ASSERT_EQ(testing::Hash(vertex.ids), testing::Hash(pixel.ids));
    EXPECT_EQ(testing::Hash(vertex.depth_mm), testing::Hash(pixel.depth_mm));
    cv::Mat grey_v, grey_p, diff;
    cv::cvtColor(vertex.bgr, grey_v, cv::COLOR_BGR2GRAY);
    cv::cvtColor(pixel.bgr, grey_p, cv::COLOR_BGR2GRAY);
    cv::absdiff(grey_v, grey_p, diff);
    const cv::Mat person = vertex.ids > 0;
    const int n = cv::countNonZero(person);
    ASSERT_GT(n, 1000);
    double max_diff = 0;
    cv::minMaxLoc(diff, nullptr, &max_diff, nullptr, nullptr, person);
    const double mean_diff = cv::mean(diff, person)[0];
    std::printf("humanoid at %.0f mm: %d px, grey difference mean %.3f, max %.0f, > 4: %d px\n",
                distance, n, mean_diff, max_diff, cv::countNonZero((diff > 4) & person));
    EXPECT_LT(mean_diff, 1.5) << distance;
    EXPECT_LE(max_diff, 48) << distance;  // a few silhouette pixels
  }
}
#endif

TEST(Renderer, BadInputNamesTheField) {
  Renderer& r = SharedRenderer();
  r.BeginFrame(FlatLight());
  Mesh bad = MakeBox({10, 10, 10}, Flat(1, 1, 1));
  bad.indices.push_back(999);
  bad.indices.push_back(0);
  bad.indices.push_back(1);
  try {
    r.DrawDynamic(bad, Eigen::Isometry3d::Identity(), 1);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("indices"));
  }
  Mesh no_normals = MakeBox({10, 10, 10}, Flat(1, 1, 1));
  no_normals.normals_M.pop_back();
  EXPECT_THAT([&] { r.DrawDynamic(no_normals, Eigen::Isometry3d::Identity(), 1); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("normals_M")));
  RendererConfig rc;
  rc.near_mm = -1;
  EXPECT_THAT([&] { Renderer bad_r(rc); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("near_mm")));
  Lighting l;
  l.lights.resize(Renderer::kMaxLights + 1);
  EXPECT_THAT([&] { r.BeginFrame(l); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("lights.size()")));
  CameraModel cam;
  cam.fx_px = 0;
  EXPECT_THAT([&] { r.Render(cam, Eigen::Isometry3d::Identity()); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("fx_px")));
}

}  // namespace renderer_test
}  // namespace heed::sim
