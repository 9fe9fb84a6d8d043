// Pictures and faces against the Haar cascade the tracker uses (seed 2.3 claim 5): a realistic
// photo on a wall is found at 1 m and 2 m, the cartoon face is not; a generated humanoid's face
// is found at 1 m and 2 m.
#include <cmath>
#include <filesystem>
#include <memory>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include "heed/sim/stereo_head.h"
#include "heed/sim/textures.h"
#include "heed/tracker/geometry.h"
#include "sim_test_util.h"
#ifdef HEED_SIM_HAVE_HUMANS
#include "heed/sim/humans/character.h"
#include "heed/sim/humans/humanoid.h"
#endif

namespace heed::sim {
namespace faces_test {

constexpr const char* kCascade = "/usr/share/opencv4/haarcascades/haarcascade_frontalface_alt.xml";

std::vector<cv::Rect> Faces(const cv::Mat& bgr) {
  static cv::CascadeClassifier cascade;
  if (cascade.empty() && !cascade.load(kCascade)) ADD_FAILURE() << "cannot load " << kCascade;
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  cv::equalizeHist(grey, grey);
  std::vector<cv::Rect> faces;
  cascade.detectMultiScale(grey, faces, 1.1, 3, 0, cv::Size(20, 20));
  return faces;
}

StereoHead& Head() {
  static StereoHead head;
  return head;
}

// The rig at the origin looking along +x_W, tilted to look at `target_W`.
Eigen::Isometry3d CameraLookingAt(const Eigen::Vector3d& target_W) {
  RigGeometry rig;
  const Eigen::Isometry3d X_WP = heed::X_WP(0, 0, rig.base_height_mm, 0);
  const Eigen::Vector3d p_P = X_WP.inverse() * target_W;
  const double pan = std::atan2(p_P.x(), p_P.z());
  const double tilt = std::atan2(-p_P.y(), std::hypot(p_P.x(), p_P.z()));
  return X_WP * heed::X_PL(rig, pan, tilt);
}

void LightWorld(World* w) {
  w->SetAmbient(Eigen::Vector3f(0.55f, 0.55f, 0.55f));
  Light l;
  l.position_W_mm = Eigen::Vector3d(200, 300, 2000);
  l.intensity = 0.5f;
  w->AddLight(l);
}

// A plaster wall at x = distance with a picture on it at the camera's height.
std::vector<cv::Rect> PictureFaces(const Texture& picture, double w_mm, double h_mm,
                                   double distance_mm) {
  World w;
  Material plaster;
  plaster.base_colour_rgb = Eigen::Vector3f::Ones();
  plaster.texture_rgb = MakePlasterTexture(1);
  const Eigen::Vector3d centre(distance_mm, 45, 1260);
  w.AddObject("wall", ObjectKind::kProp, {MakeQuad(6000, 3000, plaster, 600)},
              PictureFacing(centre + Eigen::Vector3d(2, 0, 0), -Eigen::Vector3d::UnitX()));
  w.AddPicture("picture", picture, w_mm, h_mm, PictureFacing(centre, -Eigen::Vector3d::UnitX()));
  LightWorld(&w);
  const cv::Mat img = Head().Render(w, 0, CameraLookingAt(centre)).left_bgr;
  return Faces(img);
}

TEST(Faces, GraceHopperPictureIsFoundAt1mAnd2m) {
  ASSERT_TRUE(std::filesystem::exists(kGraceHopperPath))
      << kGraceHopperPath << " missing: tools/setup.sh installs python-matplotlib-data";
  const Texture photo = LoadGraceHopperTexture();
  EXPECT_EQ(photo->size(), cv::Size(512, 600));
  for (double d : {1000.0, 2000.0}) {
    // A life-size portrait: the face (about a third of the photo's width) is ~150 mm wide.
    const auto faces = PictureFaces(photo, 450, 450 * 600.0 / 512, d);
    EXPECT_GE(faces.size(), 1u) << "at " << d << " mm";
  }
}

TEST(Faces, CartoonFacePictureIsNotFound) {
  const Texture cartoon = MakeCartoonFaceTexture();
  for (double d : {1000.0, 1500.0, 2000.0}) {
    EXPECT_EQ(PictureFaces(cartoon, 300, 300, d).size(), 0u) << "at " << d << " mm";
  }
  // The raw drawing too, at several sizes.
  cv::Mat bgr;
  cv::cvtColor(*cartoon, bgr, cv::COLOR_RGB2BGR);
  for (int s : {64, 128, 240}) {
    cv::Mat small;
    cv::resize(bgr, small, cv::Size(s, s), 0, 0, cv::INTER_AREA);
    EXPECT_EQ(Faces(small).size(), 0u) << s << " px";
  }
}

#ifdef HEED_SIM_HAVE_HUMANS
TEST(Faces, GeneratedHumanoidFaceIsFoundAt1mAnd2m) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "heed_sim_faces_test_humanoid.glb").string();
  WriteHumanoidGltf(HumanoidParams{}, path);
  std::shared_ptr<const Character> c = Character::Load(path);
  std::filesystem::remove(path);
  for (double d : {1000.0, 2000.0}) {
    World w;
    LightWorld(&w);
    PersonState s;
    s.X_WM.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    s.X_WM.translation() = Eigen::Vector3d(d, 45, 0);
    w.AddPerson(1, c, s);
    HeadKeypoints hk;
    c->Pose(s.pose, nullptr, &hk);
    FrameGroundTruth gt;
    const StereoImages im =
        Head().Render(w, 0, CameraLookingAt(s.X_WM * hk.head_centre_M_mm), {}, &gt);
    const auto faces = Faces(im.left_bgr);
    ASSERT_GE(faces.size(), 1u) << "at " << d << " mm";
    ASSERT_EQ(gt.people.size(), 1u);
    EXPECT_TRUE(gt.people[0].face_visible);
    const cv::Rect2d f(faces[0]), g = gt.people[0].face_box_px;
    const double iou = (f & g).area() / (f | g).area();
    EXPECT_GT(iou, 0.4) << "detected " << faces[0] << " ground truth " << g;
    std::printf("humanoid at %.0f mm: detected %dx%d at (%d,%d), GT face box IoU %.2f\n", d,
                faces[0].width, faces[0].height, faces[0].x, faces[0].y, iou);
  }
}
#endif

}  // namespace faces_test
}  // namespace heed::sim
