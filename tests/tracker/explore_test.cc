// The exploration process (seed 2.2.3): the template score on synthetic masks, the dense search
// with overlap suppression, and the tracker finding a head-shaped skin blob at a known depth but
// not a large skin-coloured floor.
#include <cmath>
#include <random>
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "heed/tracker/channels.h"
#include "heed/tracker/explore.h"
#include "heed/tracker/tracker.h"
#include "synthetic_scene.h"

namespace heed {
namespace explore_test {

double Score(const cv::Mat& mask, int x, int y, const ExploreTemplate& t) {
  cv::Mat ones, integral;
  cv::min(mask, 1, ones);
  cv::integral(ones, integral, CV_32S);
  return ExploreScore(integral, mask.cols, mask.rows, x, y, t);
}

ExploreTemplate T20x24() {
  ExploreTemplate t;
  t.inner_w_px = 20;
  t.inner_h_px = 24;
  t.side_margin_px = 10;
  t.top_margin_px = 6;
  return t;
}

TEST(Explore, TemplateSizeFollowsDepth) {
  const CameraModel cam;
  const TrackerParams p;
  const ExploreTemplate t = MakeExploreTemplate(cam, p, 2000);
  EXPECT_EQ(t.inner_w_px, 40);  // 577 * 140 / 2000 = 40.4
  EXPECT_EQ(t.inner_h_px, 48);  // 577 * 168 / 2000 = 48.5
  EXPECT_EQ(t.side_margin_px, 20);
  EXPECT_EQ(t.top_margin_px, 12);
  const ExploreTemplate far = MakeExploreTemplate(cam, p, 10000);
  EXPECT_EQ(far.inner_w_px, 8);
  EXPECT_GE(far.side_margin_px, 1);
  const auto depths = ExploreDepths(p);
  ASSERT_EQ(depths.size(), 39u);
  EXPECT_EQ(depths.front(), 400);
  EXPECT_EQ(depths[1], 650);
  EXPECT_EQ(depths.back(), 9900);
}

TEST(Explore, ScoreOnSyntheticMasks) {
  const ExploreTemplate t = T20x24();
  cv::Mat m(120, 160, CV_8U, cv::Scalar(0));
  // A head-sized blob on an empty background: 1.
  m(cv::Rect(60, 40, 20, 24)).setTo(255);
  EXPECT_DOUBLE_EQ(Score(m, 60, 40, t), 1.0);
  // Shifted by 5 px: inner 15/20 full, right strip 5/10 full -> 0.75 - 0.5.
  EXPECT_DOUBLE_EQ(Score(m, 55, 40, t), 0.25);
  // A half-filled inner rectangle with clean margins: 0.5.
  m.setTo(0);
  m(cv::Rect(60, 40, 20, 12)).setTo(255);
  EXPECT_DOUBLE_EQ(Score(m, 60, 40, t), 0.5);
  // A large skin region (a floor or wall): 0.
  m.setTo(255);
  EXPECT_DOUBLE_EQ(Score(m, 60, 40, t), 0.0);
  // A horizontal stripe as high as the head: inner and side strips full, top empty: 0.
  m.setTo(0);
  m(cv::Rect(0, 40, 160, 24)).setTo(255);
  EXPECT_DOUBLE_EQ(Score(m, 60, 40, t), 0.0);
  // A vertical stripe wider than the head (a door frame, a pole) fills the side strips: 0.
  m.setTo(0);
  m(cv::Rect(50, 0, 40, 120)).setTo(255);
  EXPECT_DOUBLE_EQ(Score(m, 60, 40, t), 0.0);
  // Below the inner rectangle nothing counts (neck, shoulders).
  m.setTo(0);
  m(cv::Rect(60, 40, 20, 24)).setTo(255);
  m(cv::Rect(20, 64, 100, 56)).setTo(255);
  EXPECT_DOUBLE_EQ(Score(m, 60, 40, t), 1.0);
  // Strips outside the image count as empty.
  m.setTo(0);
  m(cv::Rect(0, 0, 20, 24)).setTo(255);
  EXPECT_DOUBLE_EQ(Score(m, 0, 0, t), 1.0);
  // 30 % noise everywhere plus a 60 % dense head: about 0.3 > 0.15.
  std::mt19937 rng(5);
  std::bernoulli_distribution noise(0.3), head(0.6);
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < m.cols; ++x) m.at<uchar>(y, x) = noise(rng) ? 255 : 0;
  for (int y = 40; y < 64; ++y)
    for (int x = 60; x < 80; ++x) m.at<uchar>(y, x) = head(rng) ? 255 : 0;
  const double s = Score(m, 60, 40, t);
  EXPECT_GT(s, 0.15);
  EXPECT_LT(s, 0.45);
}

TEST(Explore, FindsBlobsKeepsTheBestOfOverlaps) {
  const ExploreTemplate t = T20x24();
  cv::Mat m(120, 200, CV_8U, cv::Scalar(0));
  m(cv::Rect(30, 30, 20, 24)).setTo(255);
  m(cv::Rect(120, 50, 20, 24)).setTo(255);
  m(cv::Rect(0, 100, 200, 20)).setTo(255);  // a floor stripe at the bottom
  const auto matches = FindHeadMatches(m, t, 0.15);
  ASSERT_EQ(matches.size(), 2u);
  EXPECT_EQ(matches[0].inner_px, cv::Rect(30, 30, 20, 24));  // equal scores: raster order
  EXPECT_EQ(matches[1].inner_px, cv::Rect(120, 50, 20, 24));
  EXPECT_DOUBLE_EQ(matches[0].score, 1.0);
  for (std::size_t i = 0; i < matches.size(); ++i)
    for (std::size_t j = i + 1; j < matches.size(); ++j)
      EXPECT_EQ((matches[i].inner_px & matches[j].inner_px).area(), 0);
  m.setTo(255);
  EXPECT_TRUE(FindHeadMatches(m, t, 0.15).empty());
}

// The whole pipeline: one exploration cycle over a scene with a head and a skin-coloured floor.
TEST(Explore, TrackerFindsTheHeadButNotTheFloor) {
  TrackerParams p = testing::ParamsReportingT();
  // A wide height band, so only the template can reject the floor.
  p.min_head_height_mm = -1e5;
  p.max_head_height_mm = 1e5;
  p.head_search = false;  // one depth per step (the search explores more while nobody is seen)
  Tracker tracker(p, RigGeometry());
  const CameraModel cam;
  testing::Scene scene;
  scene.background_z_mm = 6000;
  scene.floor = testing::SceneFloor{};
  scene.floor->y_mm = 600;
  scene.heads.push_back({});
  scene.heads[0].centre_mm = Eigen::Vector3d(250, -100, 2000);
  const StereoFrame frame = testing::MakeFrame(cam, scene, 0.0, testing::DepthSource::kDepth);
  // The floor really is skin-coloured in a large region.
  {
    cv::Mat skin;
    SkinClassifier(p).Compute(frame.left_bgr, &skin);
    EXPECT_GT(cv::countNonZero(skin(cv::Rect(0, 160, 320, 80))), 15000);
  }
  std::set<int> ids;
  std::vector<double> explored;
  TrackerOutput out;
  StereoFrame f = frame;
  for (int i = 0; i < 39; ++i) {
    f.timestamp_s = i / 30.0;
    out = tracker.Step(f);
    explored.push_back(out.explored_depth_mm);
    for (const HeadReport& h : out.heads) {
      ids.insert(h.id);
      EXPECT_LT((h.p_LoH_L_mm - scene.heads[0].centre_mm).norm(), 60.0)
          << "a head state away from the head at depth " << out.explored_depth_mm << ": "
          << h.p_LoH_L_mm.transpose();
    }
  }
  EXPECT_EQ(explored.front(), 400);
  EXPECT_EQ(explored.back(), 9900);
  ASSERT_EQ(out.heads.size(), 1u);
  EXPECT_EQ(ids.size(), 1u);  // found once, never duplicated
  EXPECT_NEAR(out.heads[0].p_LoH_L_mm.z(), 2000, 30);
}

TEST(Explore, FloorAloneCreatesNothing) {
  TrackerParams p = testing::ParamsReportingT();
  p.min_head_height_mm = -1e5;
  p.max_head_height_mm = 1e5;
  Tracker tracker(p, RigGeometry());
  testing::Scene scene;
  scene.floor = testing::SceneFloor{};
  scene.floor->y_mm = 600;
  StereoFrame f = testing::MakeFrame(CameraModel(), scene, 0.0, testing::DepthSource::kDepth);
  int created = 0;
  for (int i = 0; i < 39; ++i) {
    f.timestamp_s = i / 30.0;
    created += tracker.Step(f).new_heads;
  }
  EXPECT_EQ(created, 0);
}

// A head at 700 mm has a disparity of 74 px, outside the main matcher's range at offset 0: the
// coarse half-resolution matcher finds it, and the main offset then follows it.
TEST(Explore, NearHeadOutsideTheHoropterIsFoundWithStereo) {
  Tracker tracker{testing::ParamsReportingT(), RigGeometry()};
  const CameraModel cam;
  testing::Scene scene;
  scene.background_z_mm = 3000;
  scene.heads.push_back({});
  scene.heads[0].centre_mm = Eigen::Vector3d(40, 0, 700);
  const StereoFrame f0 = testing::MakeFrame(cam, scene, 0.0, testing::DepthSource::kStereo);
  StereoFrame f = f0;
  std::optional<int> found_at;
  TrackerOutput out;
  for (int i = 0; i < 12; ++i) {
    f.timestamp_s = i / 30.0;
    out = tracker.Step(f);
    if (!found_at && !out.heads.empty()) found_at = i;
  }
  ASSERT_TRUE(found_at) << "no head found";
  ASSERT_EQ(out.heads.size(), 1u);
  EXPECT_NEAR(out.heads[0].p_LoH_L_mm.z(), 700, 40);
  EXPECT_NEAR(out.heads[0].p_LoH_L_mm.x(), 40, 25);
  // The main horopter moved to the head's slice: 74 px inside [offset + 8, offset + 40].
  const double d = cam.DisparityPx(700);
  EXPECT_GE(d, out.horopter_offset_px + 8);
  EXPECT_LE(d, out.horopter_offset_px + 40);
  EXPECT_TRUE(out.heads[0].updated);
}

// FindHeadMatches looks only at windows that meet the mask's pixels: it finds what a scan of
// every window of its grid finds, in the same order, on random sparse masks and templates with
// a stride of 1 and of more.
TEST(Explore, FindHeadMatchesEqualsTheScanOfEveryWindow) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 12; ++trial) {
    cv::Mat m(120, 160, CV_8U, cv::Scalar(0));
    std::uniform_int_distribution<int> ux(-10, 150), uy(-10, 110), us(3, 40);
    for (int k = 0; k < 1 + trial % 4; ++k) {
      // Drawn one by one: the order in which a call's arguments are evaluated differs between
      // compilers, and so would the masks.
      const int h = us(rng), w = us(rng), y = uy(rng), x = ux(rng);
      m(cv::Rect(x, y, w, h) & cv::Rect(0, 0, 160, 120)).setTo(255);
    }
    ExploreTemplate t;
    t.inner_w_px = trial % 2 == 0 ? 12 : 34;  // stride 1, stride 2
    t.inner_h_px = t.inner_w_px + 4;
    t.side_margin_px = t.inner_w_px / 2;
    t.top_margin_px = t.inner_h_px / 4;
    cv::Mat ones, integral;
    cv::min(m, 1, ones);
    cv::integral(ones, integral, CV_32S);
    std::vector<ExploreMatch> all;
    const int stride = t.inner_w_px < 16 ? 1 : t.inner_w_px / 16;
    for (int y = 0; y + t.inner_h_px <= m.rows; y += stride)
      for (int x = 0; x + t.inner_w_px <= m.cols; x += stride) {
        const double score = ExploreScore(integral, m.cols, m.rows, x, y, t);
        if (score > 0.15) all.push_back({cv::Rect(x, y, t.inner_w_px, t.inner_h_px), score});
      }
    std::stable_sort(all.begin(), all.end(), [](const ExploreMatch& a, const ExploreMatch& b) {
      return a.score > b.score;
    });
    std::vector<ExploreMatch> kept;
    for (const ExploreMatch& a : all) {
      bool overlaps = false;
      for (const ExploreMatch& k : kept)
        overlaps = overlaps || (a.inner_px & k.inner_px).area() > 0;
      if (!overlaps) kept.push_back(a);
    }
    const std::vector<ExploreMatch> found = FindHeadMatches(m, t, 0.15);
    ASSERT_EQ(found.size(), kept.size()) << trial;
    for (std::size_t i = 0; i < kept.size(); ++i) {
      EXPECT_EQ(found[i].inner_px, kept[i].inner_px) << trial;
      EXPECT_DOUBLE_EQ(found[i].score, kept[i].score) << trial;
    }
    if (trial == 0) {
      EXPECT_FALSE(kept.empty());
    }
  }
  EXPECT_TRUE(
      FindHeadMatches(cv::Mat(50, 50, CV_8U, cv::Scalar(0)), ExploreTemplate{10, 12, 5, 3}, 0.15)
          .empty());
}

// FilterDepthMasked is FilterDepth over the whole image AND the mask, with cv::boundingRect's
// box, bit for bit: on random depth maps (invalid 0, values on and one float step beside the
// band's bounds, widths that are and are not a multiple of the SIMD lanes) and masks; and
// FindHeadMatches given that box finds what it finds without it.
TEST(Explore, FilterDepthMaskedEqualsFilterDepthAndTheMask) {
  std::mt19937 rng(11);
  const double lo = 1750.0, hi = 2250.0;
  const float edges[] = {static_cast<float>(lo),
                         static_cast<float>(hi),
                         std::nextafter(static_cast<float>(lo), 0.f),
                         std::nextafter(static_cast<float>(hi), 1e9f),
                         0.f,
                         2000.f};
  std::uniform_int_distribution<int> pick(0, 9);
  std::uniform_real_distribution<float> z(1000.f, 3000.f);
  for (int trial = 0; trial < 16; ++trial) {
    const int cols = trial % 2 == 0 ? 160 : 157, rows = 90 + trial;
    cv::Mat depth(rows, cols, CV_32F), mask(rows, cols, CV_8U, cv::Scalar(0));
    for (int y = 0; y < rows; ++y)
      for (int x = 0; x < cols; ++x) {
        const int k = pick(rng);
        depth.at<float>(y, x) = k < 6 ? edges[k] : z(rng);
      }
    // A few blobs of mask (none at all in the last trial).
    for (int k = 0; k < trial % 4 && trial < 15; ++k) {
      std::uniform_int_distribution<int> ux(-10, cols), uy(-10, rows), us(2, 50);
      const int w = us(rng), h = us(rng), y = uy(rng), x = ux(rng);
      mask(cv::Rect(x, y, w, h) & cv::Rect(0, 0, cols, rows)).setTo(trial % 3 == 0 ? 1 : 255);
    }
    cv::Mat want = FilterDepth(depth, cv::Rect(0, 0, cols, rows), lo, hi), got;
    cv::Mat m255;
    cv::compare(mask, 0, m255, cv::CMP_NE);
    cv::bitwise_and(want, m255, want);
    const cv::Rect box = FilterDepthMasked(depth, mask, lo, hi, &got);
    ASSERT_EQ(cv::countNonZero(want != got), 0) << trial;
    EXPECT_EQ(box, cv::boundingRect(want)) << trial;
    const ExploreTemplate t{12, 14, 6, 3};
    const std::vector<ExploreMatch> a = FindHeadMatches(got, t, 0.15);
    const std::vector<ExploreMatch> b = FindHeadMatches(got, t, 0.15, box);
    ASSERT_EQ(a.size(), b.size()) << trial;
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].inner_px, b[i].inner_px);
      EXPECT_EQ(a[i].score, b[i].score);
    }
  }
}

}  // namespace explore_test
}  // namespace heed
