// The virtual stereo head: disparity ground truth, the right camera, sensor effects, and the
// per-person ground truth (boxes, visible fraction, face angles).
#include "heed/sim/stereo_head.h"

#include <cmath>
#include <memory>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "heed/sim/stand_in_person.h"
#include "heed/tracker/geometry.h"
#include "sim_test_util.h"

namespace heed::sim {
namespace stereo_head_test {

using testing::Flat;
using ::testing::HasSubstr;
using testing::QuadFacingCamera;

StereoHead& SharedHead() {
  static StereoHead head;
  return head;
}

// A textured fronto-parallel wall at depth z in front of a camera at the world origin looking
// along +z_W (X_WL = identity; the world's axes need not be upright for these checks).
void AddWall(World* w, double z_mm) {
  Material m = Flat(1, 1, 1);
  m.texture_rgb = MakeCarpetTexture(11, 256);
  w->AddObject("wall", ObjectKind::kProp, {MakeQuad(4000, 3000, m, 300)},
               QuadFacingCamera({0, 0, z_mm}));
  w->SetAmbient(Eigen::Vector3f::Ones());
}

TEST(StereoHead, DisparityIsSixteenFBOverZ) {
  World w;
  AddWall(&w, 1500.0);
  const CameraModel cam = SharedHead().Camera();
  const StereoImages im = SharedHead().Render(w, 0.0, Eigen::Isometry3d::Identity());
  ASSERT_EQ(im.disparity_px16.type(), CV_16S);
  const auto expected =
      static_cast<short>(std::lround(16.0 * cam.fx_px * cam.baseline_mm / 1500.0));
  EXPECT_EQ(expected, 554);
  EXPECT_EQ(im.disparity_px16.at<short>(120, 160), expected);
  for (int v = 0; v < im.depth_mm.rows; v += 9)
    for (int u = 0; u < im.depth_mm.cols; u += 7) {
      const float z = im.depth_mm.at<float>(v, u);
      EXPECT_EQ(im.disparity_px16.at<short>(v, u), std::lround(16.0 * 577.0 * 90.0 / z));
    }
  World empty;
  const StereoImages none = SharedHead().Render(empty, 0.0, Eigen::Isometry3d::Identity());
  EXPECT_EQ(cv::countNonZero(none.disparity_px16 > 0), 0);  // <= 0 where no surface
}

// The right camera sees the wall shifted left by the disparity: right(u - d) == left(u).
TEST(StereoHead, RightImageIsLeftShiftedByDisparity) {
  const CameraModel cam = SharedHead().Camera();
  const int d = 30;
  const double z = cam.fx_px * cam.baseline_mm / d;  // 1731 mm
  World w;
  AddWall(&w, z);
  const StereoImages im = SharedHead().Render(w, 0.0, Eigen::Isometry3d::Identity());
  cv::Mat gl, gr;
  cv::cvtColor(im.left_bgr, gl, cv::COLOR_BGR2GRAY);
  cv::cvtColor(im.right_bgr, gr, cv::COLOR_BGR2GRAY);
  auto mean_abs_diff = [&](int shift) {
    const cv::Rect rl(40, 20, 240, 200), rr(40 - shift, 20, 240, 200);
    cv::Mat diff;
    cv::absdiff(gl(rl), gr(rr), diff);
    return cv::mean(diff)[0];
  };
  EXPECT_LT(mean_abs_diff(d), 0.5);
  EXPECT_GT(mean_abs_diff(d - 1), 4 * mean_abs_diff(d) + 1.0);
  EXPECT_GT(mean_abs_diff(d + 1), 4 * mean_abs_diff(d) + 1.0);
}

TEST(StereoHead, NoiseIsSeededByConfigAndTime) {
  StereoHeadConfig c;
  c.sensor.noise_sigma = 4.0;
  c.seed = 7;
  StereoHead a(c);
  World w;
  AddWall(&w, 2000.0);
  const StereoImages i1 = a.Render(w, 0.5, Eigen::Isometry3d::Identity());
  const StereoImages i2 = a.Render(w, 0.7, Eigen::Isometry3d::Identity());
  const StereoImages i3 = a.Render(w, 0.5, Eigen::Isometry3d::Identity());
  EXPECT_EQ(testing::Hash(i1.left_bgr), testing::Hash(i3.left_bgr));
  EXPECT_EQ(testing::Hash(i1.right_bgr), testing::Hash(i3.right_bgr));
  EXPECT_NE(testing::Hash(i1.left_bgr), testing::Hash(i2.left_bgr));
  c.seed = 8;
  StereoHead b(c);
  EXPECT_NE(testing::Hash(b.Render(w, 0.5, Eigen::Isometry3d::Identity()).left_bgr),
            testing::Hash(i1.left_bgr));
  // The noise has the configured spread.
  const StereoImages clean = SharedHead().Render(w, 0.5, Eigen::Isometry3d::Identity());
  cv::Mat diff;
  cv::subtract(i1.left_bgr, clean.left_bgr, diff, cv::noArray(), CV_32FC3);
  cv::Scalar mean, sd;
  cv::meanStdDev(diff.reshape(1), mean, sd);
  EXPECT_NEAR(sd[0], 4.0, 0.4);
}

TEST(StereoHead, GainScalesTheImage) {
  StereoHeadConfig c;
  c.sensor.gain_db = 20.0 * std::log10(1.5);
  StereoHead h(c);
  World w;
  w.AddObject("grey", ObjectKind::kProp, {MakeQuad(4000, 3000, Flat(0.4f, 0.4f, 0.4f))},
              QuadFacingCamera({0, 0, 1000}));
  w.SetAmbient(Eigen::Vector3f::Ones());
  const double plain =
      SharedHead().Render(w, 0, Eigen::Isometry3d::Identity()).left_bgr.at<cv::Vec3b>(100, 100)[0];
  const double gained =
      h.Render(w, 0, Eigen::Isometry3d::Identity()).left_bgr.at<cv::Vec3b>(100, 100)[0];
  EXPECT_NEAR(plain, 102, 1);
  EXPECT_NEAR(gained, 1.5 * plain, 1.0);
}

TEST(StereoHead, AutoExposureSettingsSplitExposureThenGain) {
  AutoExposureConfig c;
  c.enabled = true;
  c.speed = 1.0;  // the whole error in one frame
  AutoExposure ae(c);
  SensorConfig base;
  base.noise_sigma = 2;
  EXPECT_DOUBLE_EQ(ae.Settings(base).exposure, 1.0);
  ae.Update(55.0);  // half the target: twice the light, all of it exposure
  EXPECT_NEAR(ae.Scale(), 2.0, 1e-12);
  EXPECT_NEAR(ae.Settings(base).exposure, 2.0, 1e-12);
  EXPECT_NEAR(ae.Settings(base).gain_db, 0.0, 1e-12);
  ae.Update(27.5);  // a quarter: exposure at its limit (2), the rest as gain (+6 dB)
  EXPECT_NEAR(ae.Settings(base).exposure, 2.0, 1e-12);
  EXPECT_NEAR(ae.Settings(base).gain_db, 20.0 * std::log10(2.0), 1e-9);
  ae.Update(0.0);  // black: capped at max exposure and max gain
  EXPECT_NEAR(ae.Settings(base).gain_db, 24.0, 1e-9);
  ae.Update(254.0);  // too bright: a shorter exposure, no gain
  EXPECT_NEAR(ae.Settings(base).exposure, 110.0 / 254.0, 1e-12);
  EXPECT_NEAR(ae.Settings(base).gain_db, 0.0, 1e-12);
  ae.Update(254.0 * 4);  // (a mean the image cannot have) floors at the shortest exposure
  EXPECT_NEAR(ae.Settings(base).exposure, 0.25, 1e-12);
  // A slower control moves a fraction of the (log) way per frame.
  c.speed = 0.5;
  AutoExposure slow(c);
  slow.Update(27.5);
  EXPECT_NEAR(slow.Scale(), 2.0, 1e-12);  // sqrt(4)
  c.speed = 0;
  EXPECT_THROW(AutoExposure{c}, std::invalid_argument);
}

TEST(StereoHead, AutoExposureBrightensADimSceneOverFramesDeterministically) {
  StereoHeadConfig c;
  c.sensor.auto_exposure.enabled = true;
  c.sensor.noise_sigma = 1.0;
  World w;
  w.AddObject("grey", ObjectKind::kProp, {MakeQuad(4000, 3000, Flat(0.3f, 0.3f, 0.3f))},
              QuadFacingCamera({0, 0, 1000}));
  w.SetAmbient(Eigen::Vector3f::Constant(0.5f));  // renders at about 38 grey levels
  auto run = [&](std::vector<double>* means, std::vector<double>* gains) {
    StereoHead h(c);
    std::vector<cv::Mat> images;
    for (int i = 0; i < 12; ++i) {
      const StereoImages im = h.Render(w, i / 15.0, Eigen::Isometry3d::Identity());
      means->push_back(cv::mean(im.left_bgr)[0]);
      gains->push_back(im.gain_db);
      images.push_back(im.left_bgr.clone());
    }
    return images;
  };
  std::vector<double> m1, g1, m2, g2;
  const std::vector<cv::Mat> a = run(&m1, &g1), b = run(&m2, &g2);
  EXPECT_NEAR(m1.front(), 38, 2);  // the first frame as rendered
  EXPECT_NEAR(m1.back(), 110, 6);  // converged on the target: exposure 2, then gain
  EXPECT_GT(g1.back(), 2.0);
  for (std::size_t i = 1; i < m1.size(); ++i) EXPECT_GE(m1[i], m1[i - 1] - 1.0) << i;
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(cv::norm(a[i], b[i], cv::NORM_INF), 0.0);
}

// Head shadows: a light from above the head darkens the neck under the chin and leaves the
// face as it was; off, the image is the same as ever.
TEST(StereoHead, HeadShadowsDarkenTheNeckNotTheFace) {
  World w;
  Light lamp;
  lamp.kind = Light::Kind::kPoint;
  lamp.position_W_mm = Eigen::Vector3d(1500, 0, 2900);  // above and in front of the person
  lamp.intensity = 0.9f;
  w.AddLight(lamp);
  w.SetAmbient(Eigen::Vector3f::Constant(0.15f));
  PersonState ps;
  ps.X_WM.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  ps.X_WM.translation() = Eigen::Vector3d(1500, 0, 0);
  w.AddPerson(1, std::make_shared<const StandInPerson>(StandInPersonParams{}), ps);
  RigGeometry rig;
  const Eigen::Isometry3d X_WL = heed::X_WP(0, 0, 1450, 0) * heed::X_PL(rig, 0, 0.05);
  StereoHeadConfig with;
  with.head_shadows = true;
  StereoHead shadowed(with);
  FrameGroundTruth gt;
  const StereoImages a = SharedHead().Render(w, 0, X_WL, {}, &gt);
  const StereoImages b = shadowed.Render(w, 0, X_WL);
  ASSERT_EQ(gt.people.size(), 1u);
  const cv::Rect2d head = gt.people[0].head_box_px;
  // The face (the box's middle) is unchanged; the neck just under the box is darker.
  const cv::Point face(cvRound(head.x + head.width / 2), cvRound(head.y + head.height * 0.45));
  // The neck: the first body pixel (2 px in) below the head in the box's middle column.
  cv::Point neck(face.x, -1);
  for (int v = cvRound(head.y + head.height * 0.8); v < a.ids.rows && neck.y < 0; ++v) {
    if (a.ids.at<int>(v, face.x) == static_cast<int>(kPersonInstanceBase)) neck.y = v + 2;
  }
  ASSERT_GE(neck.y, 0) << "no body under the head";
  EXPECT_EQ(a.left_bgr.at<cv::Vec3b>(face), b.left_bgr.at<cv::Vec3b>(face));
  EXPECT_LT(b.left_bgr.at<cv::Vec3b>(neck)[1] + 20, a.left_bgr.at<cv::Vec3b>(neck)[1]);
}

// Radial distortion moves an off-centre dot outwards by (1 + k1 r^2).
TEST(StereoHead, LensDistortionMovesPointsRadially) {
  StereoHeadConfig c;
  c.sensor.k1 = 0.3;
  StereoHead h(c);
  const CameraModel cam = h.Camera();
  const double u = 260, v = 40, z = 1500;
  World w;
  const double side = 5 * z / cam.fx_px;  // an odd number of pixels: centroid on (u, v)
  w.AddObject("dot", ObjectKind::kProp, {MakeQuad(side, side, Flat(1, 1, 1))},
              QuadFacingCamera(cam.BackProject(u, v, z)));
  w.SetAmbient(Eigen::Vector3f::Ones());
  const StereoImages im = h.Render(w, 0, Eigen::Isometry3d::Identity());
  cv::Mat g;
  cv::cvtColor(im.left_bgr, g, cv::COLOR_BGR2GRAY);
  const cv::Moments m = cv::moments(g);
  const double xu = (u - cam.cx_px) / cam.fx_px, yu = (v - cam.cy_px) / cam.fy_px;
  const double k = 1 + 0.3 * (xu * xu + yu * yu);
  EXPECT_NEAR(m.m10 / m.m00, cam.cx_px + cam.fx_px * xu * k, 0.3);
  EXPECT_NEAR(m.m01 / m.m00, cam.cy_px + cam.fy_px * yu * k, 0.3);
  EXPECT_GT(std::fabs(m.m10 / m.m00 - u), 1.2);  // it did move
  // Ground truth stays ideal.
  EXPECT_EQ(im.ids.at<int>(static_cast<int>(v), static_cast<int>(u)), 1);
}

// A stand-in person 2 m in front of a camera on the rig; GT boxes, visibility and angles.
struct PersonScene {
  World world;
  Eigen::Isometry3d X_WL;
  PersonScene() {
    RigGeometry rig;
    X_WL = heed::X_WP(0, 0, rig.base_height_mm, 0) * heed::X_PL(rig, 0, 0);
    StandInPersonParams p;
    p.height_mm = 1380;  // head centre near the optical axis
    PersonState s;
    s.X_WM.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    s.X_WM.translation() = Eigen::Vector3d(2000, X_WL.translation().y(), 0);
    s.intent = true;
    world.AddPerson(42, std::make_shared<StandInPerson>(p), s);
    world.SetAmbient(Eigen::Vector3f(0.6f, 0.6f, 0.6f));
  }
};

TEST(StereoHead, GroundTruthOfAnUnoccludedHead) {
  PersonScene sc;
  FrameGroundTruth gt;
  const StereoImages im = SharedHead().Render(sc.world, 1.25, sc.X_WL, {}, &gt);
  ASSERT_EQ(gt.people.size(), 1u);
  const PersonGroundTruth& p = gt.people[0];
  EXPECT_EQ(p.id, 42);
  EXPECT_TRUE(p.intent);
  EXPECT_DOUBLE_EQ(gt.time_s, 1.25);
  EXPECT_TRUE(p.in_front);
  EXPECT_NEAR(p.p_LoH_L_mm.z(), 2000 - 30, 1e-6);
  EXPECT_NEAR(p.p_WoH_W_mm.z(), 1380 - 115, 1e-6);
  // The head box is the head's silhouette: compare with the head pixels' bounding box.
  const cv::Rect px = cv::boundingRect(im.ids == static_cast<int>(p.head_instance_id));
  EXPECT_NEAR(p.head_box_px.x, px.x - 0.5, 1.0);
  EXPECT_NEAR(p.head_box_px.x + p.head_box_px.width, px.x + px.width - 0.5, 1.0);
  EXPECT_NEAR(p.head_box_px.y, px.y - 0.5, 1.0);
  EXPECT_NEAR(p.head_box_px.y + p.head_box_px.height, px.y + px.height - 0.5, 1.0);
  EXPECT_NEAR(p.head_box_px.width, 577.0 * 150 / (1970 - 0), 2.0);
  EXPECT_NEAR(p.visible_fraction, 1.0, 0.01);
  EXPECT_GT(p.head_pixels_visible, 1000);
  EXPECT_NEAR(p.face_yaw_deg, 0.0, 1.0);
  EXPECT_TRUE(p.face_visible);
  EXPECT_TRUE((p.head_box_px & p.face_box_px).area() > 0.8 * p.face_box_px.area());
}

TEST(StereoHead, VisibleFractionCountsOccludersAndTheImageEdge) {
  PersonScene sc;
  const Eigen::Vector3d head_W = sc.world.People()[0].state.X_WM * Eigen::Vector3d(0, 0, 1265);
  // A board at 1.5 m covering the half of the head on the image's left (+y_W side).
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = Eigen::Vector3d(1500, head_W.y() + 500 * 0.75, head_W.z());
  sc.world.AddBox("board", ObjectKind::kDistractor, {10, 1000 * 0.75, 600}, Flat(0.2f, 0.2f, 0.2f),
                  X_WB);
  FrameGroundTruth gt;
  const StereoImages im = SharedHead().Render(sc.world, 0, sc.X_WL, {}, &gt);
  EXPECT_NEAR(gt.people[0].visible_fraction, 0.5, 0.08);
  ASSERT_EQ(gt.objects.size(), 1u);
  EXPECT_EQ(gt.objects[0].name, "board");
  EXPECT_GT(gt.objects[0].pixels_visible, 100);
  // Counts and boxes are exactly those of the id image's pixels.
  const cv::Mat board = im.ids == gt.objects[0].id;
  EXPECT_EQ(gt.objects[0].pixels_visible, cv::countNonZero(board));
  EXPECT_EQ(gt.objects[0].visible_box_pixels, cv::boundingRect(board));
  const cv::Mat head = im.ids == static_cast<int>(gt.people[0].head_instance_id);
  EXPECT_EQ(gt.people[0].head_pixels_visible, cv::countNonZero(head));
  // Now half out of the image: pan the camera so the head sits on the image's left edge.
  World w2;
  PersonScene sc2;
  const CameraModel cam = SharedHead().Camera();
  const double pan = std::atan((cam.cx_px + 0.5) / cam.fx_px);  // left edge onto the head centre
  RigGeometry rig;
  const Eigen::Isometry3d X_WL = heed::X_WP(0, 0, rig.base_height_mm, 0) * heed::X_PL(rig, pan, 0);
  SharedHead().Render(sc2.world, 0, X_WL, {}, &gt);
  EXPECT_NEAR(gt.people[0].visible_fraction, 0.5, 0.1);
  EXPECT_LT(gt.people[0].head_box_px.x, 0.0);    // boxes are not clipped
  EXPECT_EQ(gt.people[0].head_box_pixels.x, 0);  // pixel boxes are
}

// A picture in front of the head is wholly in view; panned so the image's left edge cuts it, it
// is visible but not wholly in view (what `pictures.in_view_s` counts).
TEST(StereoHead, WhollyInViewMeansNoVisiblePixelOnTheImageBorder) {
  PersonScene sc;
  const Eigen::Vector3d head_W = sc.world.People()[0].state.X_WM * Eigen::Vector3d(0, 0, 1265);
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = Eigen::Vector3d(1500, head_W.y(), head_W.z());
  sc.world.AddBox("poster", ObjectKind::kPicture, {10, 300, 300}, Flat(0.8f, 0.8f, 0.8f), X_WB);
  FrameGroundTruth gt;
  SharedHead().Render(sc.world, 0, sc.X_WL, {}, &gt);
  ASSERT_EQ(gt.objects.size(), 1u);
  EXPECT_GT(gt.objects[0].pixels_visible, 1000);
  EXPECT_TRUE(gt.objects[0].wholly_in_view);
  const CameraModel cam = SharedHead().Camera();
  const double pan = std::atan((cam.cx_px + 0.5) / cam.fx_px);  // left edge onto the poster
  RigGeometry rig;
  const Eigen::Isometry3d X_WL = heed::X_WP(0, 0, rig.base_height_mm, 0) * heed::X_PL(rig, pan, 0);
  SharedHead().Render(sc.world, 0, X_WL, {}, &gt);
  ASSERT_EQ(gt.objects.size(), 1u);
  EXPECT_GT(gt.objects[0].pixels_visible, 100);
  EXPECT_EQ(gt.objects[0].visible_box_pixels.x, 0);
  EXPECT_FALSE(gt.objects[0].wholly_in_view);
}

TEST(StereoHead, FaceYawAndPitchAreRelativeToTheLineOfSight) {
  PersonScene sc;
  PersonState s = sc.world.GetPersonState(42);
  s.pose.look = HeadLook{20.0 * M_PI / 180, 0.0, 1.0};  // turns to the person's left
  sc.world.SetPersonState(42, s);
  FrameGroundTruth gt;
  SharedHead().Render(sc.world, 0, sc.X_WL, {}, &gt);
  EXPECT_NEAR(gt.people[0].face_yaw_deg, 20.0, 0.5);  // the person's left = the image's right
  EXPECT_TRUE(gt.people[0].face_visible);
  s.pose.look = HeadLook{0.0, 40.0 * M_PI / 180, 1.0};  // tips down 40 degrees
  sc.world.SetPersonState(42, s);
  SharedHead().Render(sc.world, 0, sc.X_WL, {}, &gt);
  EXPECT_NEAR(gt.people[0].face_pitch_deg, -40.0, 1.5);
  EXPECT_FALSE(gt.people[0].face_visible);  // beyond 30 degrees
  s.present = false;
  sc.world.SetPersonState(42, s);
  SharedHead().Render(sc.world, 0, sc.X_WL, {}, &gt);
  EXPECT_TRUE(gt.people.empty());
}

TEST(StereoHead, BadConfigNamesTheField) {
  StereoHeadConfig c;
  c.camera.baseline_mm = -90;
  EXPECT_THAT([&] { StereoHead h(c); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("baseline_mm")));
  c = StereoHeadConfig{};
  c.sensor.noise_sigma = -1;
  EXPECT_THAT([&] { StereoHead h(c); }, ::testing::ThrowsMessage<std::invalid_argument>(
                                            HasSubstr("SensorConfig.noise_sigma")));
  c = StereoHeadConfig{};
  c.camera.width_px = 4000;
  c.camera.cx_px = 2000;
  EXPECT_THAT([&] { StereoHead h(c); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("1280x1024")));
}

}  // namespace stereo_head_test
}  // namespace heed::sim
