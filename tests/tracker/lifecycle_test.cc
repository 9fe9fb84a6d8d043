// A head state's life as reported: hide_unmeasured_heads (a head state not measured lately is not
// reported, but kept under its id), explore_fast_unseen (off by default: a person already in
// view is found in the first frames while nobody counts as a person) and explore_motion_depth (a
// person walking in is found at once at the depth of their moving skin), each against its switch
// turned off, on synthetic people (a head on a neck and a torso, their faces supplied).
#include <cmath>
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include "heed/tracker/head_state.h"
#include "heed/tracker/tracker.h"
#include "synthetic_scene.h"

namespace heed {
namespace lifecycle_test {

using testing::DepthSource;

TrackerParams Heed() {
  TrackerParams p;
  p.report_head_centre = false;
  return p;
}

testing::SceneHead Person(const Eigen::Vector3d& head_mm) {
  testing::SceneHead h;
  h.centre_mm = head_mm;
  h.body = true;
  return h;
}

// One step of a scene holding `people` (faces supplied), pan/tilt still.
TrackerOutput StepWith(Tracker* tracker, const std::vector<testing::SceneHead>& people, double t_s,
                       bool with_faces = true) {
  const CameraModel cam;
  testing::Scene scene;
  scene.background_z_mm = 3500;
  std::vector<KnownFace> faces;
  for (const testing::SceneHead& h : people) {
    scene.heads.push_back(h);
    if (with_faces) faces.push_back({*FaceRect(cam, h.centre_mm, 140, 168)});
  }
  StereoFrame f = testing::MakeFrame(cam, scene, t_s, DepthSource::kDepth);
  f.known_faces = faces;
  return tracker->Step(f);
}

struct Reported {
  std::optional<int> id_before;  // the id reported just before the person left
  double last_reported_s = -1;   // the last time a head was reported while the person was away
  std::optional<int> id_after;   // the id reported once the person is back
  bool only_measured_or_held = true;
  double last_followed_unmeasured_s =
      -1;  // the last time the followed head was reported unmeasured
};

// A person stands at 2 m from 0 to 3 s, is away for `away_s`, and stands there again until 5 s.
Reported LeaveAndReturn(const TrackerParams& p, double away_s, bool with_faces = true,
                        double sway_mm = 0) {
  Tracker tracker(p, RigGeometry());
  testing::SceneHead person = Person({-100, -150, 2000});
  const double dt = 1 / 15.0;
  Reported r;
  for (int i = 0; i * dt < 5.0; ++i) {
    const double t = i * dt;
    const bool away = t >= 3.0 && t < 3.0 + away_s;
    person.centre_mm.x() = -100 + sway_mm * std::sin(2 * M_PI * t);  // side to side, 1 Hz
    const TrackerOutput out = StepWith(
        &tracker, away ? std::vector<testing::SceneHead>{} : std::vector{person}, t, with_faces);
    for (const HeadReport& h : out.heads) {
      const bool held =
          h.id == out.interested_id || (!p.hide_unmeasured_followed && h.id == out.tracked_id);
      if (h.id == out.tracked_id && h.invisible_s > p.report_invisible_max_s)
        r.last_followed_unmeasured_s = t;

      if (h.invisible_s > p.report_invisible_max_s && !held) r.only_measured_or_held = false;
      if (t < 3.0) r.id_before = h.id;
      if (away) r.last_reported_s = t;
      if (t >= 3.0 + away_s + 0.5 && !r.id_after) r.id_after = h.id;
    }
  }
  return r;
}

TEST(HideUnmeasuredHeads, APersonWhoLeftIsNoLongerReportedWhereTheyWere) {
  TrackerParams on = Heed();
  on.head_search = false;  // the unit stays: the state stays predicted in the view
  TrackerParams off = on;
  off.hide_unmeasured_heads = false;
  const Reported a = LeaveAndReturn(on, 1.5);
  const Reported b = LeaveAndReturn(off, 1.5);
  ASSERT_TRUE(a.id_before && b.id_before);
  // Off: the state is reported where the person was until it is removed (delta_inv, 1 s), or as
  // long as it holds the interest status. On: at most report_invisible_max_s after the last
  // measurement, unless it is the held or followed head.
  EXPECT_GT(b.last_reported_s, 3.0 + 0.5);
  EXPECT_TRUE(a.only_measured_or_held);
  EXPECT_FALSE(b.only_measured_or_held);
}

// hide_unmeasured_followed: a person who faces the robot but is never judged interested (the
// face criterion theta_face set out of reach) is followed, then leaves; their state, still
// followed while kept, is no longer reported where they were.
TEST(HideUnmeasuredHeads, TheFollowedHeadIsNotReportedUnmeasuredWithoutInterest) {
  TrackerParams on = Heed();  // the search on: it follows the state where its head went
  on.theta_face = 1.0;
  TrackerParams off = on;
  off.hide_unmeasured_followed = false;
  // Swaying, so they move (the fallback criterion: m-hat > mu_motion and f-hat > mu_face).
  const Reported a = LeaveAndReturn(on, 1.5, true, 60);
  const Reported b = LeaveAndReturn(off, 1.5, true, 60);
  ASSERT_TRUE(a.id_before && b.id_before);
  EXPECT_GT(b.last_followed_unmeasured_s, 3.5) << "off: the followed state is reported";
  EXPECT_LT(a.last_followed_unmeasured_s, 0.0) << "on: never reported unmeasured";
  EXPECT_TRUE(a.only_measured_or_held);
}

TEST(HideUnmeasuredHeads, AKeptStateIsReportedAgainUnderItsIdWhenMeasured) {
  // Away for 0.4 s: longer than report_invisible_max_s, shorter than delta_inv. The state is
  // kept, measured again when the person is back, and reported under the same id.
  TrackerParams on = Heed();
  on.head_search = false;
  on.reidentify_heads = false;  // the id comes from the kept state, not from a dormant record
  const Reported a = LeaveAndReturn(on, 0.4);
  ASSERT_TRUE(a.id_before && a.id_after);
  EXPECT_EQ(*a.id_before, *a.id_after);
  EXPECT_TRUE(a.only_measured_or_held);
}

// The first step at which a head state stands within 300 mm of a person at `head_mm`, and the
// explored depths of the steps after the person counts (a face seen).
struct Found {
  std::optional<int> first_step;
  std::vector<double> depths_after_face;
};
Found FindPerson(const TrackerParams& p, const Eigen::Vector3d& head_mm) {
  Tracker tracker(p, RigGeometry());
  const testing::SceneHead person = Person(head_mm);
  Found r;
  const double dt = 1 / 15.0;
  for (int i = 0; i < 60; ++i) {
    const TrackerOutput out = StepWith(&tracker, {person}, i * dt);
    bool counted = false;
    for (const HeadReport& h : out.heads) {
      if ((h.p_LoH_L_mm - head_mm).norm() < 300 && !r.first_step) r.first_step = i;
      counted = counted || h.since_face_s < p.gamma_face_s;
    }
    if (counted) r.depths_after_face.push_back(out.explored_depth_mm);
  }
  return r;
}

TEST(ExploreFastUnseen, APersonInViewIsFoundInTheFirstSteps) {
  TrackerParams on = Heed();
  on.head_search = false;         // the first view only: the search explores faster when it turns
  on.explore_fast_unseen = true;  // off by default (params.h)
  TrackerParams off = on;
  off.explore_fast_unseen = false;
  const Eigen::Vector3d head(100, -150, 3000);  // the 11th of the 39 depths (400, 650, ...)
  const Found a = FindPerson(on, head);
  const Found b = FindPerson(off, head);
  ASSERT_TRUE(a.first_step && b.first_step);
  EXPECT_LE(*a.first_step, 2);
  EXPECT_GE(*b.first_step, 9);
  // Once the person counts, one depth a step again (the cycle's step, or its wrap).
  ASSERT_GT(a.depths_after_face.size(), 10u);
  for (std::size_t k = 1; k < a.depths_after_face.size(); ++k) {
    const double step = a.depths_after_face[k] - a.depths_after_face[k - 1];
    EXPECT_TRUE(std::abs(step - on.explore_step_mm) < 1e-6 || step < 0)
        << "step " << k << ": " << step << " mm";
  }
}

// The first step at which a head state stands within 300 mm of a person walking across the view
// at depth z_mm (from x0_mm at v_mm_s, no face supplied: seen from the side), and the first step
// at which the person's faceRect lies inside the image.
struct Crossing {
  std::optional<int> found_step;
  std::optional<int> inside_step;
};
Crossing WalkAcross(const TrackerParams& p, double z_mm, double x0_mm, double v_mm_s, int steps,
                    DepthSource source) {
  Tracker tracker(p, RigGeometry());
  const CameraModel cam;
  const double dt = 1 / 15.0;
  Crossing r;
  for (int i = 0; i < steps; ++i) {
    const Eigen::Vector3d head(x0_mm + v_mm_s * i * dt, -150, z_mm);
    testing::Scene scene;
    scene.background_z_mm = 3500;
    scene.heads.push_back(Person(head));
    const TrackerOutput out = tracker.Step(testing::MakeFrame(cam, scene, i * dt, source));
    const auto fr = FaceRect(cam, head, 140, 168);
    if (fr && InsideImage(*fr, cam.width_px, cam.height_px) && !r.inside_step) r.inside_step = i;
    for (const HeadReport& h : out.heads)
      if ((h.p_LoH_L_mm - head).norm() < 300 && !r.found_step) r.found_step = i;
  }
  return r;
}

TEST(ExploreMotionDepth, AWalkerIsFoundWhenTheyEnterNotWhenTheCycleReachesTheirDepth) {
  TrackerParams on = Heed();
  on.head_search = false;  // the first view only: the search explores faster at start-up
  ASSERT_TRUE(on.explore_motion_depth);  // heed: on
  TrackerParams off = on;
  off.explore_motion_depth = false;
  // At 1.4 m (the 5th of the 39 depths, which the cycle scans at step 4), walking in from the
  // left at 0.7 m/s: the head enters at about step 5, is inside the image from step 8 and leaves
  // at about step 25, long before the cycle comes back to 1.4 m (step 43).
  // D given with the frame, and our matcher's (the moving skin's D then from the half-resolution
  // map).
  for (const DepthSource source : {DepthSource::kDepth, DepthSource::kStereo}) {
    const Crossing a = WalkAcross(on, 1400, -700, 700, 30, source);
    const Crossing b = WalkAcross(off, 1400, -700, 700, 30, source);
    ASSERT_TRUE(a.inside_step && b.inside_step);
    ASSERT_TRUE(a.found_step);
    EXPECT_LE(*a.found_step, *a.inside_step + 1);
    EXPECT_FALSE(b.found_step) << "found at step " << *b.found_step;
  }
}

}  // namespace lifecycle_test
}  // namespace heed
