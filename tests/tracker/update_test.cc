// The updating process (seed 2.2.2) end to end on synthetic frames: a skin-coloured head moving
// at a known velocity in front of a textured plane; depth supplied, disparity supplied, and a
// right image so StereoBM runs. Removal after delta_inv invisible; dropped frames; known faces.
#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "heed/tracker/tracker.h"
#include "synthetic_scene.h"

namespace heed {
namespace update_test {

using testing::DepthSource;

struct RunResult {
  TrackerOutput last;
  int ids_seen = 0;
  std::vector<Eigen::Vector3d> v_recent;
};

// The head starts at p0 and moves at v (mm/s); frames at the given times.
RunResult RunScene(DepthSource source, const Eigen::Vector3d& p0, const Eigen::Vector3d& v,
                   const std::vector<double>& times, double tol_mm) {
  Tracker tracker{testing::ParamsReportingT(), RigGeometry()};
  const CameraModel cam;
  testing::Scene scene;
  scene.background_z_mm = 3500;
  scene.heads.push_back({});
  RunResult r;
  std::set<int> ids;
  for (std::size_t i = 0; i < times.size(); ++i) {
    const Eigen::Vector3d truth = p0 + v * times[i];
    scene.heads[0].centre_mm = truth;
    r.last = tracker.Step(testing::MakeFrame(cam, scene, times[i], source));
    for (const HeadReport& h : r.last.heads) {
      ids.insert(h.id);
      // Once found, the head state follows the head.
      EXPECT_LT((h.p_LoH_L_mm - truth).norm(), tol_mm) << "frame " << i << " t " << times[i];
      if (i + 10 >= times.size()) r.v_recent.push_back(h.v_L_mm_s);
    }
  }
  r.ids_seen = static_cast<int>(ids.size());
  return r;
}

std::vector<double> Times(int n, double dt) {
  std::vector<double> t;
  for (int i = 0; i < n; ++i) t.push_back(i * dt);
  return t;
}

void ExpectVelocity(const RunResult& r, const Eigen::Vector3d& v, double tol_mm_s) {
  ASSERT_EQ(r.last.heads.size(), 1u);
  EXPECT_EQ(r.ids_seen, 1);
  ASSERT_FALSE(r.v_recent.empty());
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& x : r.v_recent) mean += x;
  mean /= r.v_recent.size();
  EXPECT_LT((mean - v).norm(), tol_mm_s) << mean.transpose();
  EXPECT_TRUE(r.last.heads[0].updated);
}

TEST(Update, FollowsAMovingHeadWithDepthSupplied) {
  const Eigen::Vector3d p0(-150, 0, 1600), v(120, 0, -100);
  const RunResult r = RunScene(DepthSource::kDepth, p0, v, Times(75, 1 / 30.0), 25.0);
  ExpectVelocity(r, v, 25.0);
  const HeadReport& h = r.last.heads[0];
  EXPECT_NEAR((h.p_LoH_L_mm - (p0 + v * 74 / 30.0)).norm(), 0.0, 10.0);
  // V-hat converges towards V (alpha_v = 0.05; started at 0 at creation).
  EXPECT_GT(h.v_hat_L_mm_s.x(), 60);
  EXPECT_LT(h.v_hat_L_mm_s.x(), 140);
  EXPECT_GT(h.age_s, 1.5);
  EXPECT_EQ(h.invisible_s, 0.0);
  EXPECT_TRUE(h.face_rect_px.area() > 0);
  EXPECT_TRUE(h.search_rect_px.contains(h.face_rect_px.tl()));
  // Base-frame position and height are consistent with geometry.h.
  const RigGeometry rig;
  EXPECT_NEAR((h.p_PoH_P_mm - X_PL(rig, 0, 0) * h.p_LoH_L_mm).norm(), 0.0, 1e-9);
  EXPECT_NEAR(h.height_above_floor_mm, rig.base_height_mm - h.p_PoH_P_mm.y(), 1e-9);
}

TEST(Update, FollowsAMovingHeadWithDisparitySupplied) {
  const Eigen::Vector3d p0(100, -50, 2000), v(0, 120, 150);
  const RunResult r = RunScene(DepthSource::kDisparity, p0, v, Times(70, 1 / 30.0), 30.0);
  ExpectVelocity(r, v, 40.0);
}

TEST(Update, FollowsAMovingHeadWithStereoMatching) {
  const Eigen::Vector3d p0(-100, 0, 1500), v(150, 0, 0);
  const RunResult r = RunScene(DepthSource::kStereo, p0, v, Times(60, 1 / 30.0), 40.0);
  ExpectVelocity(r, v, 60.0);
}

TEST(Update, VelocityUsesRealTimeAcrossDroppedFrames) {
  // 30 Hz with every third frame dropped: Delta varies, V must not.
  std::vector<double> t;
  for (int i = 0; i < 90; ++i)
    if (i % 3 != 2) t.push_back(i / 30.0);
  const Eigen::Vector3d p0(-250, 0, 1600), v(120, 0, 0);
  const RunResult r = RunScene(DepthSource::kDepth, p0, v, t, 25.0);
  ExpectVelocity(r, v, 25.0);
}

TEST(Update, RemovedAfterOneSecondInvisible) {
  // The state's lifecycle as reported: hide_unmeasured_heads (lifecycle_test) would leave the
  // kept, unmeasured state out of the report.
  TrackerParams p = testing::ParamsReportingT();
  p.hide_unmeasured_heads = false;
  Tracker tracker{p, RigGeometry()};
  const CameraModel cam;
  testing::Scene with, without;
  with.heads.push_back({});
  double t = 0;
  int id = 0;
  for (int i = 0; i < 15; ++i, t += 0.05) {
    const TrackerOutput out = tracker.Step(testing::MakeFrame(cam, with, t, DepthSource::kDepth));
    if (!out.heads.empty()) id = out.heads[0].id;
  }
  ASSERT_NE(id, 0);
  const double gone_at = t;
  int removed = 0;
  bool seen_invisible = false;
  for (; t < gone_at + 1.5; t += 0.05) {
    const TrackerOutput out =
        tracker.Step(testing::MakeFrame(cam, without, t, DepthSource::kDepth));
    removed += out.removed_heads;
    const bool present = !out.heads.empty() && out.heads[0].id == id;
    if (t - gone_at < 0.95) {
      ASSERT_TRUE(present) << "removed too early at " << t - gone_at;
      EXPECT_FALSE(out.heads[0].updated);
      EXPECT_NEAR(out.heads[0].invisible_s, t - gone_at + 0.05, 1e-9);
      seen_invisible = true;
    }
    if (t - gone_at > 1.0) {
      EXPECT_FALSE(present) << "still there at " << t - gone_at;
    }
  }
  EXPECT_TRUE(seen_invisible);
  EXPECT_EQ(removed, 1);
}

TEST(Update, KnownFacesFeedTheFaceRate) {
  Tracker tracker{testing::ParamsReportingT(), RigGeometry()};
  const CameraModel cam;
  testing::Scene scene;
  scene.heads.push_back({});
  scene.heads[0].centre_mm = Eigen::Vector3d(0, 0, 1500);
  const cv::Rect face(cvRound(159.5 - 27), cvRound(119.5 - 32), 54, 64);
  int tried = 0, found = 0;
  TrackerOutput out;
  for (int i = 0; i < 40; ++i) {
    StereoFrame f = testing::MakeFrame(cam, scene, i / 30.0, DepthSource::kDepth);
    f.known_faces = std::vector<KnownFace>{{face}};
    out = tracker.Step(f);
    for (const HeadReport& h : out.heads) {
      tried += h.face_tried;
      found += h.face_found;
    }
  }
  ASSERT_EQ(out.heads.size(), 1u);
  EXPECT_GE(tried, 5);  // every 0.2 s
  EXPECT_EQ(found, tried);
  // f-hat after `found` successes: 1 - 0.7^found from heed's f-hat_0 = 0 (interest_evidence).
  EXPECT_NEAR(out.heads[0].f_hat, 1 - std::pow(0.7, found), 1e-9);
  EXPECT_GT(out.heads[0].f_hat, 0.8);
  EXPECT_LT(out.heads[0].since_face_s, 0.21);
  // Still, looking at the camera, showing a face: interested and tracked.
  ASSERT_TRUE(out.interested_id);
  EXPECT_EQ(*out.interested_id, out.heads[0].id);
  EXPECT_EQ(out.tracked_reason, TrackReason::kInterested);
  // The same without faces: f-hat stays 0, nobody interested.
  Tracker t2{testing::ParamsReportingT(), RigGeometry()};
  for (int i = 0; i < 40; ++i) {
    StereoFrame f = testing::MakeFrame(cam, scene, i / 30.0, DepthSource::kDepth);
    f.known_faces = std::vector<KnownFace>{};
    out = t2.Step(f);
  }
  ASSERT_EQ(out.heads.size(), 1u);
  EXPECT_EQ(out.heads[0].f_hat, 0.0);
  EXPECT_FALSE(out.interested_id);
}

TEST(Update, DebugImagesAndIds) {
  Tracker tracker{testing::ParamsReportingT(), RigGeometry()};
  const CameraModel cam;
  testing::Scene scene;
  scene.heads.push_back({});
  scene.heads.push_back({});
  scene.heads[0].centre_mm = Eigen::Vector3d(-400, 0, 1800);
  scene.heads[1].centre_mm = Eigen::Vector3d(400, 0, 2300);
  TrackerOutput out;
  std::set<int> ids;
  for (int i = 0; i < 40; ++i) {
    out = tracker.Step(testing::MakeFrame(cam, scene, i / 30.0, DepthSource::kStereo));
    for (const auto& h : out.heads) ids.insert(h.id);
  }
  EXPECT_EQ(out.heads.size(), 2u);
  EXPECT_EQ(ids.size(), 2u);
  const TrackerDebugImages& d = tracker.LastDebugImages();
  EXPECT_EQ(d.skin_mask.type(), CV_8U);
  EXPECT_EQ(d.disparity_px16.type(), CV_16S);
  EXPECT_EQ(d.depth_mm.type(), CV_32F);
  EXPECT_EQ(d.motion_mask.type(), CV_8U);
  EXPECT_GT(cv::countNonZero(d.skin_mask), 2000);
  // Ids are never reused: a new tracker's ids continue from 1; this one's are unique.
  EXPECT_EQ(*ids.begin(), 1);
}

}  // namespace update_test
}  // namespace heed
