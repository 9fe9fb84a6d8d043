// detectFace(I, r) (seed 2.1.4): the Haar cascade on a real face photo from a Debian package
// (grace_hopper.jpg, python-matplotlib-data), restricted to a region and upscaled when small;
// and the selection among known faces. BlazeFace (blazeface_faces) on the same photo in colour.
#include <filesystem>

#include <opencv2/core/utility.hpp>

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
    // 512x600 scaled to 240 rows, as in a 320x240 frame.
    cv::resize(bgr, bgr_, cv::Size(), 0.4, 0.4, cv::INTER_AREA);
    cv::cvtColor(bgr_, grey_, cv::COLOR_BGR2GRAY);
  }
  // The portrait shrunk until the face `detector` finds at full size is `face_px` wide; that
  // face's box at full size in *big, the scale in *scale.
  cv::Mat ShrunkPortrait(FaceDetector& detector, double face_px, cv::Rect* big,
                         double* scale) const {
    const auto found =
        detector.Detect(grey_, cv::Rect(0, 0, grey_.cols, grey_.rows), cv::Rect(70, 40, 70, 80));
    if (!found) return cv::Mat();
    *big = *found;
    *scale = face_px / found->width;
    cv::Mat small;
    cv::resize(grey_, small, cv::Size(), *scale, *scale, cv::INTER_AREA);
    return small;
  }
  cv::Mat grey_, bgr_;
};

double Iou(const cv::Rect& a, const cv::Rect& b) {
  const double inter = (a & b).area();
  return inter / (a.area() + b.area() - inter);
}

// The portrait's face, marked by hand on the 204x240 image: from ear to ear, from the eyebrows
// to the chin.
const cv::Rect kPortraitFace(68, 60, 76, 76);

TrackerParams BlazeFaceParams() {
  TrackerParams p;
  p.blazeface_faces = true;
  return p;
}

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
  // Shrink so the face is ~17 px: below the cascade's 20 px window.
  cv::Rect big;
  double s = 0;
  const cv::Mat small = ShrunkPortrait(d, 17.0, &big, &s);
  ASSERT_FALSE(small.empty()) << "no face at full size";
  const cv::Rect expected(cvRound(big.x * s), cvRound(big.y * s), cvRound(big.width * s),
                          cvRound(big.height * s));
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

// face_resolution_limit: the portrait shrunk until its face box is about 12 px (a face at 7 m).
// With the switch off the upscaled cascade finds it where the expected face is 9 px; with it on no
// face is looked for there (frontal or profile), and one 11 px wide is looked for and found.
TEST_F(FaceDetectorTest, NoFaceLookedForBelowTheResolutionLimit) {
  TrackerParams p;
  p.face_resolution_limit = false;
  FaceDetector off{p};
  cv::Rect big;
  double s = 0;
  const cv::Mat small = ShrunkPortrait(off, 12.0, &big, &s);
  ASSERT_FALSE(small.empty()) << "no face at full size";
  const cv::Point c(cvRound((big.x + big.width / 2.0) * s),
                    cvRound((big.y + big.height / 2.0) * s));
  const cv::Rect region(c.x - 12, c.y - 12, 24, 24);
  const cv::Rect expected9(c.x - 4, c.y - 5, 9, 11), expected11(c.x - 5, c.y - 6, 11, 13);
  ASSERT_TRUE(off.Detect(small, region, expected9)) << "the 12 px face is not found at all";
  TrackerParams q;  // heed: on
  ASSERT_TRUE(q.face_resolution_limit);
  q.profile_faces = true;
  FaceDetector on{q};
  EXPECT_TRUE(on.BelowResolution(expected9));
  EXPECT_FALSE(on.Detect(small, region, expected9));
  EXPECT_FALSE(on.DetectProfile(small, region, expected9));
  EXPECT_FALSE(on.BelowResolution(expected11));
  EXPECT_TRUE(on.Detect(small, region, expected11));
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

// blazeface_faces: the shipped model decodes to one box on the face (anchors, offsets, sigmoid
// threshold and suppression right), through Detect's size check and choice as well.
TEST_F(FaceDetectorTest, BlazeFaceBoxLiesOnTheFace) {
  FaceDetector d{BlazeFaceParams()};
  ASSERT_TRUE(d.UsesBlazeFace()) << FaceDetector::ShippedBlazeFaceModel();
  const cv::Rect region(0, 0, bgr_.cols, bgr_.rows), expected(70, 40, 70, 80);
  const std::vector<cv::Rect> boxes = d.BlazeFaceBoxes(bgr_, region, expected);
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_GT(Iou(boxes[0], kPortraitFace), 0.5) << boxes[0];
  const auto face = d.Detect(grey_, region, expected, bgr_);
  ASSERT_TRUE(face);
  EXPECT_GT(Iou(*face, kPortraitFace), 0.5) << *face;
  // A small region around the face (one square scaled up) finds it too.
  const auto near = d.Detect(grey_, cv::Rect(50, 40, 110, 110), expected, bgr_);
  ASSERT_TRUE(near);
  EXPECT_GT(Iou(*near, kPortraitFace), 0.5) << *near;
  // Grey only (no colour image given): the grey image as colour.
  const auto grey_face = d.Detect(grey_, region, expected);
  ASSERT_TRUE(grey_face);
  EXPECT_GT(Iou(*grey_face, kPortraitFace), 0.5) << *grey_face;
  // The size check applies: an expected 30 px head rejects the 80 px face.
  EXPECT_FALSE(d.Detect(grey_, region, cv::Rect(100, 70, 30, 36), bgr_));
}

// No face where there is none: a blank patch, noise, a chequerboard, and the portrait's uniform
// below the face.
TEST_F(FaceDetectorTest, BlazeFaceFindsNothingOnBlankOrTexturedPatches) {
  FaceDetector d{BlazeFaceParams()};
  ASSERT_TRUE(d.UsesBlazeFace());
  const cv::Rect all(0, 0, 160, 160), expected(50, 50, 60, 60);
  cv::Mat blank(160, 160, CV_8UC3, cv::Scalar(120, 140, 170));
  EXPECT_TRUE(d.BlazeFaceBoxes(blank, all, expected).empty());
  cv::Mat noise(160, 160, CV_8UC3);
  cv::RNG rng(7);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
  EXPECT_TRUE(d.BlazeFaceBoxes(noise, all, expected).empty());
  cv::Mat chequer(160, 160, CV_8UC3);
  for (int y = 0; y < 160; ++y)
    for (int x = 0; x < 160; ++x)
      chequer.at<cv::Vec3b>(y, x) =
          ((x / 10 + y / 10) % 2) ? cv::Vec3b(230, 230, 230) : cv::Vec3b(20, 20, 20);
  EXPECT_TRUE(d.BlazeFaceBoxes(chequer, all, expected).empty());
  EXPECT_TRUE(d.BlazeFaceBoxes(bgr_, cv::Rect(0, 150, 204, 90), cv::Rect(60, 160, 70, 80)).empty());
}

TEST(FaceDetector, BadBlazeFaceModelPathIsAnErrorNamingIt) {
  TrackerParams p = BlazeFaceParams();
  p.blazeface_model_path = "/no/such/dir/blazeface.onnx";
  try {
    FaceDetector d{p};
    FAIL() << "a model path that cannot be loaded must not fall back";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("/no/such/dir/blazeface.onnx"));
  }
  // A file that is no ONNX model names the path too.
  p.blazeface_model_path = TrackerParams().face_cascade_path;
  EXPECT_THROW(FaceDetector{p}, std::runtime_error);
}

// Without the shipped model file (blazeface_model_path empty), the cascade finds the faces.
TEST_F(FaceDetectorTest, BlazeFaceFallsBackToTheCascadeWhenTheShippedModelIsAbsent) {
  FaceDetector d{BlazeFaceParams(), "/no/such/dir/shipped.onnx"};
  EXPECT_FALSE(d.UsesBlazeFace());
  FaceDetector haar{TrackerParams()};
  const cv::Rect region(40, 10, 140, 140), expected(70, 40, 70, 80);
  const auto a = d.Detect(grey_, region, expected, bgr_);
  const auto b = haar.Detect(grey_, region, expected);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(*a, *b);
  EXPECT_TRUE(d.BlazeFaceBoxes(bgr_, region, expected).empty());
}

// The same image gives the same boxes whatever OpenCV's thread count.
TEST_F(FaceDetectorTest, BlazeFaceIsTheSameOnOneOrTwoThreads) {
  const int threads = cv::getNumThreads();
  FaceDetector d{BlazeFaceParams()};
  const cv::Rect region(0, 0, bgr_.cols, bgr_.rows), expected(70, 40, 70, 80);
  cv::setNumThreads(1);
  const std::vector<cv::Rect> one = d.BlazeFaceBoxes(bgr_, region, expected);
  cv::setNumThreads(2);
  const std::vector<cv::Rect> two = d.BlazeFaceBoxes(bgr_, region, expected);
  FaceDetector fresh{BlazeFaceParams()};
  const std::vector<cv::Rect> again = fresh.BlazeFaceBoxes(bgr_, region, expected);
  cv::setNumThreads(threads);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one, two);
  EXPECT_EQ(one, again);
}

}  // namespace face_detector_test
}  // namespace heed
