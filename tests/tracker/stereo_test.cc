// The disparity channel (seed 2.1.3): StereoBM with 48 disparities and a moving x offset.
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "heed/tracker/channels.h"
#include "heed/tracker/stereo_matcher.h"
#include "synthetic_scene.h"

namespace heed {
namespace stereo_test {

struct Pair {
  cv::Mat left, right;
  testing::RenderedFrame r;
};

Pair MakePair(double head_z_mm, double background_z_mm) {
  testing::Scene scene;
  scene.background_z_mm = background_z_mm;
  scene.heads.push_back({});
  scene.heads[0].centre_mm = Eigen::Vector3d(0, 0, head_z_mm);
  Pair p;
  p.r = testing::Render(CameraModel(), scene);
  cv::cvtColor(p.r.left_bgr, p.left, cv::COLOR_BGR2GRAY);
  cv::cvtColor(p.r.right_bgr, p.right, cv::COLOR_BGR2GRAY);
  return p;
}

// Fraction of pixels in rect whose matched disparity is within 1 px of the truth.
double Correct(const cv::Mat& d, const cv::Mat& truth, const cv::Rect& rect) {
  int ok = 0;
  for (int y = rect.y; y < rect.y + rect.height; ++y)
    for (int x = rect.x; x < rect.x + rect.width; ++x)
      if (d.at<short>(y, x) > 0 && std::abs(d.at<short>(y, x) - truth.at<short>(y, x)) <= 16) ++ok;
  return static_cast<double>(ok) / rect.area();
}

TEST(Stereo, MatchesTheRenderedDisparities) {
  const Pair p = MakePair(1500, 3500);  // head 34.6 px, background 14.8 px
  StereoMatcher m{StereoMatcherConfig{}};
  EXPECT_EQ(m.disparities(), 48);
  cv::Mat d;
  m.Compute(p.left, p.right, 0, &d);
  ASSERT_EQ(d.type(), CV_16S);
  EXPECT_GT(Correct(d, p.r.disparity_px16, cv::Rect(145, 105, 30, 30)), 0.9);  // head
  EXPECT_GT(Correct(d, p.r.disparity_px16, cv::Rect(230, 20, 60, 60)), 0.8);   // background
  // Padding: the left columns get results too (but not u < offset).
  EXPECT_GT(Correct(d, p.r.disparity_px16, cv::Rect(16, 20, 30, 60)), 0.8);
  StereoMatcherConfig no_pad;
  no_pad.pad_left = false;
  StereoMatcher m2{no_pad};
  cv::Mat d2;
  m2.Compute(p.left, p.right, 0, &d2);
  EXPECT_EQ(cv::countNonZero(d2(cv::Rect(0, 0, 40, 240))), 0);
  // Depth from the matched disparity: within 3 % on the head.
  cv::Mat z;
  DepthFromDisparity(d, CameraModel(), &z);
  EXPECT_NEAR(cv::mean(z(cv::Rect(150, 110, 20, 20)))[0], 1500, 45);
}

TEST(Stereo, TheOffsetMovesTheHoropter) {
  const Pair p = MakePair(700, 3000);  // head 74.2 px, background 17.3 px
  StereoMatcher m{StereoMatcherConfig{}};
  cv::Mat d0, d40;
  m.Compute(p.left, p.right, 0, &d0);
  m.Compute(p.left, p.right, 40, &d40);  // [40, 88)
  const cv::Rect head(140, 100, 40, 40);
  EXPECT_LT(Correct(d0, p.r.disparity_px16, head), 0.1);   // outside [0, 48)
  EXPECT_GT(Correct(d40, p.r.disparity_px16, head), 0.9);  // inside [40, 88)
  // With the offset at 40 the background (17 px) is out of range: invalid (0), never a positive
  // StereoBM marker of (offset - 1) * 16.
  const cv::Rect bg(250, 10, 50, 50);
  EXPECT_LT(Correct(d40, p.r.disparity_px16, bg), 0.05);
  double mn, mx;
  cv::minMaxLoc(d40, &mn, &mx);
  EXPECT_GE(mn, 0);
  for (int y = 0; y < d40.rows; ++y)
    for (int x = 0; x < d40.cols; ++x) {
      const short v = d40.at<short>(y, x);
      ASSERT_TRUE(v == 0 || v >= 40 * 16) << v;
    }
}

// Matching in regions (Begin + Ensure) gives, inside each requested rectangle, exactly the
// whole-frame result: random rectangles (at the borders too), offsets from 0 to 60, with and
// without left padding, at 320x240 and at an odd size.
TEST(Stereo, RegionsMatchExactlyLikeTheWholeFrame) {
  const Pair p = MakePair(900, 3000);
  std::mt19937 rng(7);
  for (const bool pad : {true, false}) {
    for (const cv::Size size : {cv::Size(320, 240), cv::Size(301, 227)}) {
      const cv::Mat left = p.left(cv::Rect(cv::Point(0, 0), size));
      const cv::Mat right = p.right(cv::Rect(cv::Point(0, 0), size));
      StereoMatcherConfig config;
      config.pad_left = pad;
      StereoMatcher whole{config}, regions{config};
      for (const int offset : {0, 1, 13, 30, 60}) {
        cv::Mat full;
        whole.Compute(left, right, offset, &full);
        ASSERT_GT(cv::countNonZero(full), 1000);
        regions.Begin(left, right, offset);
        std::uniform_int_distribution<int> ux(-20, size.width), uy(-20, size.height), us(1, 120);
        std::vector<cv::Rect> asked;
        for (int k = 0; k < 24; ++k) {
          const cv::Rect r(ux(rng), uy(rng), us(rng), us(rng));
          std::vector<cv::Rect> written;
          regions.Ensure(r, &written);
          asked.push_back(r & cv::Rect(cv::Point(0, 0), size));
          for (const cv::Rect& a : asked) {
            cv::Mat diff;
            cv::compare(regions.disparity()(a), full(a), diff, cv::CMP_NE);
            ASSERT_EQ(cv::countNonZero(diff), 0)
                << "pad " << pad << " size " << size << " offset " << offset << " rect " << a;
          }
        }
        // The whole frame in regions is the whole frame.
        regions.Ensure(cv::Rect(cv::Point(0, 0), size), nullptr);
        cv::Mat diff;
        cv::compare(regions.disparity(), full, diff, cv::CMP_NE);
        EXPECT_EQ(cv::countNonZero(diff), 0) << "offset " << offset;
        EXPECT_GE(regions.matched_pixels(), size.area());
      }
    }
  }
}

// StereoBM with a minimum disparity m > 0 writes each row's last m results past the row's end:
// those of its last matched row land in the first bottom border row (h - window/2), columns
// 0..m-1, and depend on what lies at the right edge of the matched image. The matcher clears
// everything outside StereoBM's valid rectangle, so that row is 0 in the whole frame, and a
// region at the bottom-left corner (matched in a crop with another right edge) equals it.
TEST(Stereo, NothingIsLeftOutsideStereoBMsValidRectangle) {
  const Pair p = MakePair(900, 3000);
  for (const bool pad : {false, true}) {
    StereoMatcherConfig config;
    config.pad_left = pad;
    const int half = config.window_px / 2;
    for (const int offset : {30, 60}) {
      StereoMatcher whole{config}, regions{config};
      cv::Mat full;
      whole.Compute(p.left, p.right, offset, &full);
      // The bottom border rows, and (without padding) every column left of the first match.
      EXPECT_EQ(cv::countNonZero(full.rowRange(full.rows - half, full.rows)), 0)
          << "pad " << pad << " offset " << offset;
      if (!pad) {
        EXPECT_EQ(cv::countNonZero(full.colRange(0, offset + whole.disparities() - 1 + half)), 0)
            << "offset " << offset;
      }
      for (const cv::Rect& r : {cv::Rect(0, 224, 16, 16), cv::Rect(0, 208, 96, 32),
                                cv::Rect(0, 216, 89, 24), cv::Rect(48, 200, 40, 40)}) {
        regions.Begin(p.left, p.right, offset);
        regions.Ensure(r, nullptr);
        cv::Mat diff;
        cv::compare(regions.disparity()(r), full(r), diff, cv::CMP_NE);
        EXPECT_EQ(cv::countNonZero(diff), 0) << "pad " << pad << " offset " << offset << " " << r;
      }
    }
  }
}

// What is matched is not matched again, and nothing outside what was asked (whole tiles).
TEST(Stereo, RegionsMatchOnlyTheTilesAsked) {
  const Pair p = MakePair(900, 3000);
  StereoMatcher m{StereoMatcherConfig{}};
  m.Begin(p.left, p.right, 10);
  std::vector<cv::Rect> written;
  constexpr int kT = StereoMatcher::kTilePx;
  m.Ensure(cv::Rect(101, 101, 18, 18), &written);
  const int x0 = 101 / kT * kT, x1 = (119 + kT - 1) / kT * kT;
  ASSERT_EQ(written.size(), 1u);
  EXPECT_EQ(written[0], cv::Rect(x0, x0, x1 - x0, x1 - x0));
  EXPECT_EQ(m.matched_pixels(), (x1 - x0) * (x1 - x0));
  written.clear();
  m.Ensure(cv::Rect(x0 + 1, x0 + 1, x1 - x0 - 2, x1 - x0 - 2), &written);  // already matched
  EXPECT_TRUE(written.empty());
  EXPECT_EQ(cv::countNonZero(m.disparity()(cv::Rect(0, 0, x0, 240))), 0);
}

// A rectangle around one already matched is matched as the ring of tiles around it (when that
// is less work than matching the whole rectangle again), never the matched part twice; the
// values equal the whole frame's, at offset 0 and with an offset.
TEST(Stereo, ARingAroundAMatchedPartIsMatchedWithoutIt) {
  const Pair p = MakePair(900, 3000);
  for (const int offset : {0, 20}) {
    StereoMatcher whole{StereoMatcherConfig{}}, m{StereoMatcherConfig{}};
    cv::Mat full;
    whole.Compute(p.left, p.right, offset, &full);
    m.Begin(p.left, p.right, offset);
    const cv::Rect inner(120, 80, 80, 80), outer(112, 72, 96, 96);
    m.Ensure(inner, nullptr);
    std::vector<cv::Rect> written;
    m.Ensure(outer, &written);
    ASSERT_GT(written.size(), 1u) << offset;
    int area = 0;
    for (const cv::Rect& w : written) {
      EXPECT_EQ((w & inner).area(), 0) << w;
      area += w.area();
    }
    EXPECT_EQ(area, outer.area() - inner.area());
    EXPECT_EQ(m.matched_pixels(), outer.area());
    cv::Mat diff;
    cv::compare(m.disparity()(outer), full(outer), diff, cv::CMP_NE);
    EXPECT_EQ(cv::countNonZero(diff), 0) << offset;
  }
}

// The exploration's coarse map (half resolution, the coarse window, an offset centring the
// explored depth's slice) is matched in regions too: each region equals the whole frame's
// result, for random rectangles and for the tiles of a mask, at every offset the exploration
// uses (0 when the slice's disparity is small, up to the far side of the main map's range).
TEST(Stereo, CoarseRegionsMatchExactlyLikeTheWholeFrame) {
  for (const double head_z_mm : {600.0, 900.0, 2500.0}) {
    const Pair p = MakePair(head_z_mm, 3000);
    cv::Mat left, right;
    cv::resize(p.left, left, cv::Size(160, 120), 0, 0, cv::INTER_AREA);
    cv::resize(p.right, right, left.size(), 0, 0, cv::INTER_AREA);
    StereoMatcherConfig config;
    config.window_px = 7;
    config.pad_left = true;
    StereoMatcher whole{config}, regions{config};
    std::mt19937 rng(11);
    for (const int offset : {0, 3, 8, 17, 25, 40}) {
      cv::Mat full;
      whole.Compute(left, right, offset, &full);
      regions.Begin(left, right, offset);
      std::uniform_int_distribution<int> ux(-10, 160), uy(-10, 120), us(1, 60);
      std::vector<cv::Rect> asked;
      for (int k = 0; k < 16; ++k) {
        const cv::Rect r(ux(rng), uy(rng), us(rng), us(rng));
        regions.Ensure(r, nullptr);
        asked.push_back(r & cv::Rect(0, 0, 160, 120));
        for (const cv::Rect& a : asked) {
          cv::Mat diff;
          cv::compare(regions.disparity()(a), full(a), diff, cv::CMP_NE);
          ASSERT_EQ(cv::countNonZero(diff), 0)
              << "head " << head_z_mm << " offset " << offset << " rect " << a;
        }
      }
      regions.Ensure(cv::Rect(0, 0, 160, 120), nullptr);
      cv::Mat diff;
      cv::compare(regions.disparity(), full, diff, cv::CMP_NE);
      EXPECT_EQ(cv::countNonZero(diff), 0) << "head " << head_z_mm << " offset " << offset;
      EXPECT_GT(cv::countNonZero(full), 0) << "head " << head_z_mm << " offset " << offset;
    }
  }
}

}  // namespace stereo_test
}  // namespace heed
