// The skin colour mask C_m (seed 2.1.2) against hand-computed pixels, incl. a wrapping interval.
#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "heed/tracker/channels.h"

namespace heed {
namespace skin_test {

// BGR order, as OpenCV stores pixels.
bool Skin(const SkinClassifier& c, int b, int g, int r) {
  cv::Mat img(1, 1, CV_8UC3, cv::Scalar(b, g, r)), mask;
  c.Compute(img, &mask);
  const bool image = mask.at<uchar>(0, 0) == 255;
  EXPECT_EQ(image, c.IsSkin(b, g, r)) << b << "," << g << "," << r;
  EXPECT_TRUE(mask.at<uchar>(0, 0) == 0 || mask.at<uchar>(0, 0) == 255);
  return image;
}

TEST(Skin, UsualHsvByHand) {
  Hsv h = ToHsv(100, 140, 200);  // R max: H = 60 (G - B) / (V - min) = 60 * 40 / 100
  EXPECT_DOUBLE_EQ(h.h_deg, 24.0);
  EXPECT_DOUBLE_EQ(h.s, 127.5);
  EXPECT_DOUBLE_EQ(h.v, 200.0);
  h = ToHsv(50, 200, 100);  // G max: H = 120 + 60 (B - R) / 150 = 100
  EXPECT_DOUBLE_EQ(h.h_deg, 100.0);
  h = ToHsv(200, 50, 100);  // B max: H = 240 + 60 (R - G) / 150 = 260
  EXPECT_DOUBLE_EQ(h.h_deg, 260.0);
  h = ToHsv(110, 100, 200);  // R max, G < B: H = 60 * (-10) / 100 + 360 = 354
  EXPECT_DOUBLE_EQ(h.h_deg, 354.0);
  h = ToHsv(128, 128, 128);
  EXPECT_DOUBLE_EQ(h.h_deg, 0.0);
  EXPECT_DOUBLE_EQ(h.s, 0.0);
  h = ToHsv(0, 0, 0);
  EXPECT_DOUBLE_EQ(h.s, 0.0);
}

TEST(Skin, SeedBoundsByHand) {
  const SkinClassifier c{TrackerParams()};
  EXPECT_TRUE(Skin(c, 100, 140, 200));   // H 24, S 127.5, V 200
  EXPECT_FALSE(Skin(c, 100, 100, 200));  // H 0 < 8
  EXPECT_TRUE(Skin(c, 50, 70, 200));     // H = 60 * 20 / 150 = 8 exactly: [8, 48[ includes 8
  EXPECT_FALSE(Skin(c, 50, 69, 200));    // H = 7.6
  EXPECT_FALSE(Skin(c, 100, 180, 200));  // H = 48 exactly: excluded
  EXPECT_TRUE(Skin(c, 100, 179, 200));   // H = 47.4
  EXPECT_TRUE(Skin(c, 50, 150, 255));    // S = 255 * 205 / 255 = 205: included
  EXPECT_FALSE(Skin(c, 49, 150, 255));   // S = 206
  EXPECT_TRUE(Skin(c, 190, 220, 255));   // S = 65: included, H = 27.7
  EXPECT_FALSE(Skin(c, 191, 220, 255));  // S = 64
  EXPECT_TRUE(Skin(c, 40, 60, 89));      // V = 89: included
  EXPECT_FALSE(Skin(c, 40, 60, 88));     // V = 88
  EXPECT_FALSE(Skin(c, 128, 128, 128));  // grey
  EXPECT_FALSE(Skin(c, 200, 140, 100));  // blue: H = 240 + 60 * (100 - 140) / 100 = 216
  EXPECT_TRUE(Skin(c, 150, 200, 255));   // V = 255 < v_u = 256: the upper bound never cuts
}

TEST(Skin, WrappingHueInterval) {
  TrackerParams p;
  p.skin_hue_low_deg = 340;  // Circ(340, 20) = [340, 360[ u [0, 20[
  p.skin_hue_high_deg = 20;
  const SkinClassifier c{p};
  EXPECT_TRUE(InCircularInterval(350, 340, 20));
  EXPECT_TRUE(InCircularInterval(0, 340, 20));
  EXPECT_FALSE(InCircularInterval(20, 340, 20));
  EXPECT_FALSE(InCircularInterval(339.9, 340, 20));
  EXPECT_TRUE(Skin(c, 110, 100, 200));   // H 354
  EXPECT_TRUE(Skin(c, 100, 100, 200));   // H 0
  EXPECT_TRUE(Skin(c, 100, 115, 200));   // H 9
  EXPECT_FALSE(Skin(c, 100, 134, 200));  // H 20.4
  EXPECT_FALSE(Skin(c, 100, 150, 200));  // H 30
  EXPECT_TRUE(Skin(c, 133, 100, 200));   // H = 360 - 60 * 33 / 100 = 340.2
  EXPECT_FALSE(Skin(c, 134, 100, 200));  // H = 339.6
  EXPECT_FALSE(Skin(c, 200, 140, 100));  // H 216
}

// The table must agree with the direct formula on every kind of colour, in Compute's 16-pixel
// lanes and in its scalar tail (250 = 15 x 16 + 10 columns). With set_value_low, the classifier
// is made with p.skin_val_low = 89 and then moved to p's bound by SetValueLow.
void CompareWithFormula(const TrackerParams& p, unsigned seed, bool set_value_low = false) {
  TrackerParams made = p;
  if (set_value_low) made.skin_val_low = 89;
  SkinClassifier c{made};
  if (set_value_low) c.SetValueLow(static_cast<int>(std::ceil(p.skin_val_low)));
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> d(0, 255);
  // Random colours, 200 x 250; then every (max, min) pair, row max and column min, with the
  // hue in the skin band where it can be (B = min, G a third of the way up, R = max), so each S
  // and V boundary is met exactly; a random colour where min > max.
  cv::Mat random(200, 250, CV_8UC3), pairs(256, 256, CV_8UC3);
  for (int y = 0; y < random.rows; ++y)
    for (int x = 0; x < random.cols; ++x)
      random.at<cv::Vec3b>(y, x) = cv::Vec3b(d(rng), d(rng), d(rng));
  for (int mx = 0; mx < 256; ++mx)
    for (int mn = 0; mn < 256; ++mn)
      pairs.at<cv::Vec3b>(mx, mn) =
          mn <= mx ? cv::Vec3b(mn, mn + (mx - mn) / 3, mx) : cv::Vec3b(d(rng), d(rng), d(rng));
  int skin = 0;
  for (const cv::Mat& img : {random, pairs}) {
    cv::Mat mask;
    c.Compute(img, &mask);
    for (int y = 0; y < img.rows; ++y) {
      for (int x = 0; x < img.cols; ++x) {
        const cv::Vec3b px = img.at<cv::Vec3b>(y, x);
        const Hsv h = ToHsv(px[0], px[1], px[2]);
        const bool expected =
            InCircularInterval(h.h_deg, p.skin_hue_low_deg, p.skin_hue_high_deg) &&
            h.s >= p.skin_sat_low && h.s <= p.skin_sat_high && h.v >= p.skin_val_low &&
            h.v <= p.skin_val_high;
        ASSERT_EQ(mask.at<uchar>(y, x) == 255, expected) << px;
        skin += expected;
      }
    }
  }
  EXPECT_GT(skin, 100);
}

TEST(Skin, TableAgreesWithTheFormula) {
  CompareWithFormula(TrackerParams(), 1);
  TrackerParams wrap;
  wrap.skin_hue_low_deg = 300;
  wrap.skin_hue_high_deg = 30.5;
  wrap.skin_val_high = 200;
  CompareWithFormula(wrap, 2);
  // Bounds whose S test is not integer cross-multiplication (Compute's lanes are then not used),
  // V from 0 (black passes V; S decides), and V's bound moved after construction.
  TrackerParams fractional;
  fractional.skin_sat_low = 65.5;
  fractional.skin_sat_high = 204.5;
  CompareWithFormula(fractional, 3);
  TrackerParams from_black;
  from_black.skin_val_low = 0;
  from_black.skin_sat_low = 0;
  CompareWithFormula(from_black, 4);
  TrackerParams dim;
  dim.skin_val_low = 40;
  CompareWithFormula(dim, 5, /*set_value_low=*/true);
}

// The skin candidate mask (skin_face_model) through its tables equals its formula (ToHsv's
// sectors, in doubles) on random and on grey and saturated pixels, and follows its bounds when
// they change between calls.
bool CandidateByFormula(int b, int g, int r, double hue_max, double sat_min, double val_min) {
  const int mx = std::max({b, g, r}), mn = std::min({b, g, r});
  if (!(mx > mn && mx >= val_min && 255.0 * (mx - mn) >= sat_min * mx && mx != b)) return false;
  const double h = mx == r ? 60.0 * (g - b) / (mx - mn) : 120.0 + 60.0 * (b - r) / (mx - mn);
  return h >= 0.0 && h < hue_max;
}

TEST(Skin, CandidateMaskAgreesWithTheFormula) {
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> u(0, 255);
  cv::Mat img(64, 256, CV_8UC3);
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      cv::Vec3b& p = img.at<cv::Vec3b>(y, x);
      if (y == 0) {
        p = cv::Vec3b(x, x, x);  // grey
      } else if (y == 1) {
        p = cv::Vec3b(0, x, 255);  // R largest, every hue of its sector
      } else if (y == 2) {
        p = cv::Vec3b(x, 255, 0);  // G largest
      } else {
        p = cv::Vec3b(u(rng), u(rng), u(rng));
      }
    }
  const double bounds[][3] = {{70.0, 8.0, 15.0}, {25.5, 40.0, 60.0}, {70.0, 8.0, 15.0}};
  for (const auto& b : bounds) {
    cv::Mat mask;
    SkinCandidateMask(img, b[0], b[1], b[2], &mask);
    int set = 0;
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x) {
        const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
        const bool expected = CandidateByFormula(p[0], p[1], p[2], b[0], b[1], b[2]);
        ASSERT_EQ(mask.at<uchar>(y, x), expected ? 255 : 0)
            << int(p[0]) << "," << int(p[1]) << "," << int(p[2]) << " hue max " << b[0];
        set += expected;
      }
    EXPECT_GT(set, 100) << b[0];
    EXPECT_LT(set, img.rows * img.cols - 100) << b[0];
  }
}

// The candidate mask tests 16 pixels at a time in 16-bit lanes when its integer form gives the
// tables' answer (the default bounds do): every colour, against the formula.
TEST(Skin, CandidateMaskAgreesWithTheFormulaOnEveryColour) {
  cv::Mat img(256 * 256, 256, CV_8UC3);  // row b * 256 + g, column r
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) img.at<cv::Vec3b>(y, x) = cv::Vec3b(y / 256, y % 256, x);
  cv::Mat mask;
  SkinCandidateMask(img, 70.0, 8.0, 15.0, &mask);
  long wrong = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const bool expected = CandidateByFormula(y / 256, y % 256, x, 70.0, 8.0, 15.0);
      wrong += mask.at<uchar>(y, x) != (expected ? 255 : 0);
    }
  EXPECT_EQ(wrong, 0);
}

}  // namespace skin_test
}  // namespace heed
