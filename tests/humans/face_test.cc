// Face textures: the Haar cascade finds the photo-based and procedural faces drawn flat at
// ~60 px and ~30 px head width (CPU only); determinism; errors.

#include "heed/sim/humans/face.h"

#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

namespace heed::sim {
namespace face_test {

using ::testing::HasSubstr;
constexpr const char* kCascade = "/usr/share/opencv4/haarcascades/haarcascade_frontalface_alt.xml";

// The texture as a renderer shows the head from the front: through the head ellipse, onto a
// plain background, `width_px` wide.
cv::Mat DrawFlat(const cv::Mat& tex_rgb, int width_px) {
  const int h = cvRound(width_px * double(tex_rgb.rows) / tex_rgb.cols);
  cv::Mat small;
  cv::resize(tex_rgb, small, cv::Size(width_px, h), 0, 0, cv::INTER_AREA);
  cv::Mat img(3 * h, 3 * width_px, CV_8UC3, cv::Scalar(90, 100, 110));
  cv::Mat mask(h, width_px, CV_8U, cv::Scalar(0));
  cv::ellipse(mask, cv::Point(width_px / 2, h / 2), cv::Size(width_px / 2, h / 2), 0, 0, 360,
              cv::Scalar(255), cv::FILLED);
  small.copyTo(img(cv::Rect(width_px, h, width_px, h)), mask);
  return img;
}

class FaceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(std::filesystem::exists(kCascade))
        << kCascade << " missing: tools/setup.sh installs opencv-data";
    ASSERT_TRUE(cascade_.load(kCascade));
  }
  // Faces found; each must overlap the drawn head (centre of the image).
  int Detect(const cv::Mat& tex, int width_px) {
    const cv::Mat img = DrawFlat(tex, width_px);
    cv::Mat grey;
    cv::cvtColor(img, grey, cv::COLOR_RGB2GRAY);
    std::vector<cv::Rect> faces;
    cascade_.detectMultiScale(grey, faces, 1.1, 3, 0, cv::Size(20, 20));
    const cv::Point centre(img.cols / 2, img.rows / 2);
    int hits = 0;
    for (const cv::Rect& r : faces) {
      EXPECT_TRUE(r.contains(centre)) << r;
      hits += r.contains(centre);
    }
    return hits;
  }
  cv::CascadeClassifier cascade_;
};

TEST_F(FaceTest, PhotoFaceIsDetectedAt60And30Px) {
  ASSERT_TRUE(std::filesystem::exists(kGraceHopperPath))
      << kGraceHopperPath << " missing: tools/setup.sh installs python-matplotlib-data";
  const cv::Mat tex = MakeFaceTexture(FaceParams::GraceHopper());
  EXPECT_EQ(Detect(tex, 60), 1);
  EXPECT_EQ(Detect(tex, 30), 1);
}

TEST_F(FaceTest, ProceduralFacesAreDetectedAt60And30Px) {
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    FaceParams p;
    p.seed = seed;
    const cv::Mat tex = MakeFaceTexture(p);
    EXPECT_EQ(Detect(tex, 60), 1) << "seed " << seed;
    EXPECT_EQ(Detect(tex, 30), 1) << "seed " << seed;
  }
  // Also with a dark skin tone set explicitly.
  FaceParams dark;
  dark.seed = 4;
  dark.skin_rgb = Eigen::Vector3f(0.40f, 0.27f, 0.20f);
  EXPECT_EQ(Detect(MakeFaceTexture(dark), 60), 1);
}

TEST_F(FaceTest, PhotoRecolouredToASkinToneAndGlassesDrawn) {
  if (!std::filesystem::exists(kGraceHopperPath)) GTEST_SKIP() << kGraceHopperPath << " missing";
  FaceParams p = FaceParams::GraceHopper();
  const cv::Mat own = MakeFaceTexture(p);
  p.skin_rgb = Eigen::Vector3f(0x3a / 255.0f, 0x31 / 255.0f, 0x2a / 255.0f);  // Monk tone 9
  const cv::Mat dark = MakeFaceTexture(p);
  // The cheek below the right eye takes the tone's colour (RGB order), within a few levels.
  const Eigen::Vector2d eye = FaceTextureRightEyePx(p);
  const double px_per_mm = p.width_px / p.head_width_mm;
  const cv::Rect cheek(cvRound(eye.x() - 5 * px_per_mm), cvRound(eye.y() + 23 * px_per_mm),
                       cvRound(10 * px_per_mm), cvRound(10 * px_per_mm));
  const cv::Scalar m = cv::mean(dark(cheek));
  EXPECT_NEAR(m[0], 0x3a, 6);
  EXPECT_NEAR(m[1], 0x31, 6);
  EXPECT_NEAR(m[2], 0x2a, 6);
  EXPECT_GT(cv::mean(own(cheek))[0], 120);
  // Glasses: dark rims on the eye line's sides, the rest of the face unchanged.
  p.skin_rgb.reset();
  p.glasses = true;
  const cv::Mat glasses = MakeFaceTexture(p);
  cv::Mat diff;
  cv::absdiff(own, glasses, diff);
  cv::Mat grey;
  cv::cvtColor(diff, grey, cv::COLOR_RGB2GRAY);
  const int rows_top = cvRound(eye.y() - 20 * px_per_mm),
            rows_bottom = cvRound(eye.y() + 20 * px_per_mm);
  EXPECT_GT(cv::countNonZero(grey.rowRange(rows_top, rows_bottom) > 40), 300);
  EXPECT_EQ(cv::countNonZero(grey.rowRange(rows_bottom, grey.rows) > 0), 0);
}

TEST_F(FaceTest, FeaturelessHeadIsNotDetected) {
  // Control: the same head ellipse without the face features.
  FaceParams p;
  const cv::Mat plain(FaceTextureHeightPx(p), p.width_px, CV_8UC3, cv::Scalar(205, 160, 130));
  EXPECT_EQ(Detect(plain, 60), 0);
}

TEST(FaceTextureTest, SizeLayoutAndDeterminism) {
  FaceParams p;
  p.seed = 11;
  const cv::Mat a = MakeFaceTexture(p), b = MakeFaceTexture(p);
  EXPECT_EQ(a.type(), CV_8UC3);
  EXPECT_EQ(a.cols, 256);
  EXPECT_EQ(a.rows, FaceTextureHeightPx(p));
  EXPECT_EQ(a.rows, 379);  // 256 * 228 / 154
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  p.seed = 12;
  EXPECT_GT(cv::norm(a, MakeFaceTexture(p), cv::NORM_L1), 1000.0);
  // Eyes on the eye line (45 % from the top), eye_spacing_mm apart, darker than the forehead.
  p.eye_spacing_mm = 62.0;
  const cv::Mat t = MakeFaceTexture(p);
  const Eigen::Vector2d le = FaceTextureLeftEyePx(p), re = FaceTextureRightEyePx(p);
  EXPECT_NEAR(le.y(), 0.45 * t.rows, 1e-9);
  EXPECT_NEAR((le - re).norm(), 62.0 * 256 / 154, 1e-9);
  EXPECT_GT(le.x(), re.x());  // the subject's left eye is on the image's right
  auto grey = [&](double x, double y) {
    const cv::Vec3b c = t.at<cv::Vec3b>(cvRound(y), cvRound(x));
    return (c[0] + c[1] + c[2]) / 3.0;
  };
  EXPECT_LT(grey(le.x(), le.y()) + 60, grey(t.cols / 2.0, 0.22 * t.rows));
  EXPECT_LT(grey(re.x(), re.y()) + 60, grey(t.cols / 2.0, 0.22 * t.rows));
  // Outside the head ellipse: plain skin (the back of the head maps there).
  const cv::Vec3b corner = t.at<cv::Vec3b>(t.rows - 2, 1);
  EXPECT_EQ(corner, t.at<cv::Vec3b>(1, t.cols - 2));
}

TEST(FaceTextureTest, PhotoTextureIsDeterministicAndAlignedOnTheEyes) {
  ASSERT_TRUE(std::filesystem::exists(kGraceHopperPath))
      << kGraceHopperPath << " missing: tools/setup.sh installs python-matplotlib-data";
  const FaceParams p = FaceParams::GraceHopper();
  const cv::Mat a = MakeFaceTexture(p), b = MakeFaceTexture(p);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  // Her pupils land on the texture's eye positions: darker than the skin between the eyes.
  const Eigen::Vector2d le = FaceTextureLeftEyePx(p), re = FaceTextureRightEyePx(p);
  auto grey = [&](const Eigen::Vector2d& q) {
    const cv::Vec3b c = a.at<cv::Vec3b>(cvRound(q.y()), cvRound(q.x()));
    return (c[0] + c[1] + c[2]) / 3.0;
  };
  const Eigen::Vector2d nose_bridge = 0.5 * (le + re) + Eigen::Vector2d(0, 0.08 * a.rows);
  EXPECT_LT(grey(le) + 40, grey(nose_bridge));
  EXPECT_LT(grey(re) + 40, grey(nose_bridge));
}

TEST(FaceTextureTest, ErrorsNameTheFieldOrFile) {
  auto message = [](const FaceParams& p) {
    try {
      MakeFaceTexture(p);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  FaceParams p;
  p.width_px = 4;
  EXPECT_THAT(message(p), HasSubstr("FaceParams.width_px"));
  p = FaceParams{};
  p.eye_spacing_mm = 200;
  EXPECT_THAT(message(p), HasSubstr("FaceParams.eye_spacing_mm"));
  p = FaceParams{};
  p.skin_rgb = Eigen::Vector3f(2, 0, 0);
  EXPECT_THAT(message(p), HasSubstr("FaceParams.skin_rgb"));
  p = FaceParams{};
  p.source = FaceSource::kPhoto;
  EXPECT_THAT(message(p), HasSubstr("FaceParams.photo_path"));
  p = FaceParams::GraceHopper();
  p.photo_right_eye_px = p.photo_left_eye_px;
  EXPECT_THAT(message(p), HasSubstr("photo_left_eye_px/photo_right_eye_px"));
  p = FaceParams::GraceHopper();
  p.photo_path = "/nonexistent/face.jpg";
  EXPECT_THAT(message(p), HasSubstr("cannot read the photo '/nonexistent/face.jpg'"));
  if (std::filesystem::exists(kGraceHopperPath)) {
    p = FaceParams::GraceHopper();
    p.photo_left_eye_px = Eigen::Vector2d(5000, 100);
    EXPECT_THAT(message(p), HasSubstr("outside the 512x600 photo"));
  }
}

}  // namespace face_test
}  // namespace heed::sim
