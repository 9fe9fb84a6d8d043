// detectFace(I, r) (seed 2.1.4): the Haar cascade on a real face photo from a Debian package
// (grace_hopper.jpg, python-matplotlib-data), restricted to a region and upscaled when small;
// and the selection among known faces.
#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "heed/tracker/face_detector.h"

namespace heed {
namespace face_detector_test {

std::string PhotoPath() {
  for (const char* p : {"/usr/share/matplotlib/mpl-data/sample_data/grace_hopper.jpg",
                        "/usr/share/matplotlib/sample_data/grace_hopper.jpg"})
    if (std::filesystem::exists(p)) return p;
  return "";
}

class FaceDetectorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string path = PhotoPath();
    ASSERT_FALSE(path.empty())
        << "grace_hopper.jpg missing: tools/setup.sh installs python-matplotlib-data";
    const cv::Mat bgr = cv::imread(path);
    ASSERT_FALSE(bgr.empty()) << path;
    cv::cvtColor(bgr, grey_, cv::COLOR_BGR2GRAY);
    // 512x600 scaled to 240 rows, as in a 320x240 frame.
    cv::resize(grey_, grey_, cv::Size(), 0.4, 0.4, cv::INTER_AREA);
  }
  cv::Mat grey_;
};

TEST_F(FaceDetectorTest, FindsTheFaceInARegionAndNotOutside) {
  FaceDetector d{TrackerParams()};
  // The face is roughly in the upper middle of the portrait; a head box guess there.
  const cv::Rect expected(70, 40, 70, 80);
  const cv::Rect region(40, 10, 140, 140);
  const auto face = d.Detect(grey_, region, expected);
  ASSERT_TRUE(face) << "no face in " << region;
  EXPECT_TRUE(region.contains((face->tl() + face->br()) / 2));
  EXPECT_GT(face->width, 35);
  EXPECT_LT(face->width, 140);
  // A region off the face finds nothing.
  EXPECT_FALSE(d.Detect(grey_, cv::Rect(0, 150, 204, 90), cv::Rect(60, 160, 70, 80)));
  // The size check: the face (~89 px here) is far larger than an expected 30 px head: rejected.
  EXPECT_FALSE(d.Detect(grey_, region, cv::Rect(100, 70, 30, 36)));
}

TEST_F(FaceDetectorTest, UpscalesASmallFace) {
  TrackerParams p;
  FaceDetector d{p};
  // Locate the face at full size first.
  const auto big =
      d.Detect(grey_, cv::Rect(0, 0, grey_.cols, grey_.rows), cv::Rect(70, 40, 70, 80));
  ASSERT_TRUE(big);
  // Shrink so the face is ~17 px: below the cascade's 20 px window.
  const double s = 17.0 / big->width;
  cv::Mat small;
  cv::resize(grey_, small, cv::Size(), s, s, cv::INTER_AREA);
  const cv::Rect expected(cvRound(big->x * s), cvRound(big->y * s), cvRound(big->width * s),
                          cvRound(big->height * s));
  const cv::Rect region(expected.x - 12, expected.y - 12, expected.width + 24,
                        expected.height + 24);
  EXPECT_GT(d.UpscaleFor(expected.width), 1.5);
  const auto face = d.Detect(small, region, expected);
  ASSERT_TRUE(face) << "small face not found with upscaling " << d.UpscaleFor(expected.width);
  EXPECT_NEAR(face->x + face->width / 2.0, expected.x + expected.width / 2.0, 5);
  // Without upscaling the cascade cannot see it.
  p.face_max_upscale = 1.0;
  FaceDetector no_upscale{p};
  EXPECT_EQ(no_upscale.UpscaleFor(expected.width), 1.0);
  EXPECT_FALSE(no_upscale.Detect(small, region, expected));
}

// profile_faces: the profile cascade's region is upscaled until the expected face is
// profile_face_min_size_px wide (a turned face at 3 m is 27 px, near its 20 px window), while the
// frontal cascade keeps face_min_size_px; both are bounded by face_max_upscale.
TEST(FaceDetector, ProfileUpscaleHasItsOwnMinimum) {
  TrackerParams p;
  p.face_min_size_px = 24;
  p.profile_face_min_size_px = 40;
  FaceDetector d{p};
  EXPECT_EQ(d.UpscaleFor(27), 1.0);                       // frontal: 27 >= 24
  EXPECT_DOUBLE_EQ(d.UpscaleFor(27, 40), 40 * 1.5 / 27);  // profile: up to 1.5 x 40 px
  EXPECT_EQ(d.UpscaleFor(40, 40), 1.0);
  EXPECT_DOUBLE_EQ(d.UpscaleFor(5, 40), p.face_max_upscale);
  EXPECT_DOUBLE_EQ(d.UpscaleFor(12), 24 * 1.5 / 12);  // the default is face_min_size_px
}

TEST(FaceDetector, KnownFacesSelection) {
  FaceDetector d{TrackerParams()};
  const std::vector<KnownFace> faces = {{cv::Rect(10, 10, 40, 40)},
                                        {cv::Rect(100, 100, 40, 40)},
                                        {cv::Rect(120, 100, 10, 10)},
                                        {cv::Rect(160, 100, 40, 40)}};
  const cv::Rect region(80, 80, 140, 80);
  // Two candidates of the right size lie in the region; the nearer to the expected centre wins.
  auto f = d.SelectKnown(faces, region, cv::Rect(150, 95, 44, 48));
  ASSERT_TRUE(f);
  EXPECT_EQ(*f, cv::Rect(160, 100, 40, 40));
  f = d.SelectKnown(faces, region, cv::Rect(95, 95, 44, 48));
  ASSERT_TRUE(f);
  EXPECT_EQ(*f, cv::Rect(100, 100, 40, 40));
  // The 10 px face fails the size check; nothing lies in a far region.
  EXPECT_FALSE(d.SelectKnown({{cv::Rect(120, 100, 10, 10)}}, region, cv::Rect(100, 90, 44, 48)));
  EXPECT_FALSE(d.SelectKnown(faces, cv::Rect(250, 0, 50, 50), cv::Rect(250, 0, 44, 48)));
}

TEST(FaceDetector, MissingCascadeNamesThePath) {
  TrackerParams p;
  p.face_cascade_path = "/no/such/dir/face.xml";
  try {
    FaceDetector d{p};
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("/no/such/dir/face.xml"));
  }
}

// profile_faces: the profile cascade is loaded only when the switch is on (a missing file names
// its field), and DetectProfile finds nothing while it is off. On the frontal portrait it finds
// the same face in the image and in its mirror image (both turns are looked for).
TEST_F(FaceDetectorTest, ProfileFacesOnlyWhenOn) {
  TrackerParams p;
  p.profile_faces = false;
  p.profile_cascade_path = "/no/such/dir/profile.xml";
  FaceDetector off{p};  // not loaded
  const cv::Rect region(0, 0, grey_.cols, grey_.rows), expected(70, 40, 70, 80);
  EXPECT_FALSE(off.DetectProfile(grey_, region, expected));
  p.profile_faces = true;
  try {
    FaceDetector d{p};
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("profile_cascade_path"));
  }
  TrackerParams q;
  q.profile_faces = true;
  FaceDetector d{q};
  const auto a = d.DetectProfile(grey_, region, expected);
  cv::Mat mirrored;
  cv::flip(grey_, mirrored, 1);
  const cv::Rect expected_m(grey_.cols - expected.x - expected.width, expected.y, expected.width,
                            expected.height);
  const auto b = d.DetectProfile(mirrored, region, expected_m);
  ASSERT_EQ(a.has_value(), b.has_value());
  if (a) {
    EXPECT_NEAR(a->x + a->width / 2.0, grey_.cols - (b->x + b->width / 2.0), 6.0);
  }
}

}  // namespace face_detector_test
}  // namespace heed
