// The heed profile's search (head_search, search.h): closed loop on synthetic scenes whose people
// (a head on a neck and a torso) stand still in the world while a simulated pan/tilt turns.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include <gtest/gtest.h>

#include "heed/tracker/head_state.h"
#include "heed/tracker/search.h"
#include "heed/tracker/tracker.h"
#include "synthetic_scene.h"

namespace heed {
namespace search_test {

using testing::DepthSource;

constexpr double kDeg = M_PI / 180.0;

TrackerParams Seed() { return TrackerParams::ForProfile(TrackerProfile::kSeed); }
// The heed profile (its search on by default: tracker/README.md, "Profiles").
TrackerParams Heed() { return TrackerParams::ForProfile(TrackerProfile::kHeed); }

// A pan/tilt that runs to its target at a fixed speed per axis, clamped to its limits; with
// max_accel_rad_s2 > 0 it also speeds up and slows down at most that fast (a real unit's ramp).
struct Unit {
  PanTiltLimits limits;
  PanTiltState state;
  PanTiltAngles target;
  double max_accel_rad_s2 = 0.0;
  double last_pan = 0.0, last_tilt = 0.0;
  double pan_speed = 0.0, tilt_speed = 0.0;
  void Command(const PanTiltCommand& c) {
    if (!c.move) return;
    target = {std::clamp(c.pan_rad, limits.pan_min_rad, limits.pan_max_rad),
              std::clamp(c.tilt_rad, limits.tilt_min_rad, limits.tilt_max_rad)};
  }
  void Advance(double dt) {
    const double step = limits.max_speed_rad_s * dt;
    auto toward = [&](double a, double b, double* speed) {
      if (!(max_accel_rad_s2 > 0)) return a + std::clamp(b - a, -step, step);
      // The speed that still stops at b, reached at most max_accel_rad_s2 * dt per step.
      const double d = b - a;
      const double want = std::copysign(
          std::min(limits.max_speed_rad_s, std::sqrt(2 * max_accel_rad_s2 * std::abs(d))), d);
      *speed += std::clamp(want - *speed, -max_accel_rad_s2 * dt, max_accel_rad_s2 * dt);
      const double moved = *speed * dt;
      if (std::abs(moved) >= std::abs(d) || moved * d <= 0) {
        if (std::abs(moved) >= std::abs(d)) *speed = 0.0;
        return std::abs(moved) >= std::abs(d) ? b : a + moved;
      }
      return a + moved;
    };
    state.pan_rad = toward(state.pan_rad, target.pan_rad, &pan_speed);
    state.tilt_rad = toward(state.tilt_rad, target.tilt_rad, &tilt_speed);
    // Moving at the next capture when it moved since the last one or is not there yet.
    const bool moved = state.pan_rad != last_pan || state.tilt_rad != last_tilt;
    state.moving = moved || state.pan_rad != target.pan_rad || state.tilt_rad != target.tilt_rad;
    last_pan = state.pan_rad;
    last_tilt = state.tilt_rad;
  }
};

// A person whose head centre is at p_P (pan/tilt base frame: x right, y down, z forward), moving
// at v_P until stop_s.
struct Person {
  Eigen::Vector3d p_P_mm;
  Eigen::Vector3d v_P_mm_s = Eigen::Vector3d::Zero();
  double stop_s = 0.0;
  double faces_from_s = 0.0;  // the face shows (faces: true) from this time on
  // ... except in [hidden_from_s, hidden_until_s) (walking sideways: no frontal face)
  double hidden_from_s = 0.0, hidden_until_s = 0.0;
  double start_s = 0.0;  // it starts moving at this time
  Eigen::Vector3d At(double t) const {
    return p_P_mm + (std::clamp(t, start_s, std::max(start_s, stop_s)) - start_s) * v_P_mm_s;
  }
};

struct LoopRun {
  double found_s = -1.0;      // first time a head state lies within 250 mm of the person
  double centred_s = -1.0;    // first time that head is within 5 degrees of the optical axis
  double first_move_pan = 0;  // the first commanded pan (0: never commanded)
  double first_move_s = -1.0;
  double refound_s = -1.0;     // first time after the first move a head lies near the person
  double interested_s = -1.0;  // first time the interested head lies near the person
  double interested_after_stop_s = -1.0;  // the same, after the person stopped moving
  double max_abs_pan = 0.0, min_tilt = 0.0, max_tilt = 0.0;  // of every command issued
  double pan_at_s = 0.0;  // the unit's pan at the time asked for (pan_probe_s)
  double pan_probe_s = -1.0;
  int frames_moved = 0;
  std::vector<PanTiltAngles> targets;  // every commanded target that differs from the last one
};

// The frame of one person (a head with neck and torso, `head_P_mm` in the pan/tilt base frame)
// as the unit in `state` sees it, in front of a wall at background_z_mm; no face yet
// (known_faces empty: the caller adds it where it shows). *head_L_mm: the head in the camera's
// frame.
StereoFrame PersonFrame(const CameraModel& cam, const RigGeometry& rig, const PanTiltState& state,
                        const Eigen::Vector3d& head_P_mm, double background_z_mm, double t,
                        Eigen::Vector3d* head_L_mm) {
  const Eigen::Isometry3d X_LP = X_PL(rig, state.pan_rad, state.tilt_rad).inverse();
  testing::Scene scene;
  scene.background_z_mm = background_z_mm;
  testing::SceneHead h;
  h.centre_mm = X_LP * head_P_mm;
  h.body = true;
  scene.heads.push_back(h);
  *head_L_mm = h.centre_mm;
  StereoFrame f = testing::MakeFrame(cam, scene, t, DepthSource::kDepth, state);
  f.known_faces = std::vector<KnownFace>{};
  return f;
}

LoopRun RunLoop(const TrackerParams& p, const Person& person, double seconds,
                const PanTiltLimits& limits = PanTiltLimits(), bool faces = true,
                double pan_probe_s = -1.0, double max_accel_rad_s2 = 0.0) {
  RigGeometry rig;
  rig.base_height_mm = 1450.0;  // the scenarios' rig: pan/tilt axes at eye level
  Tracker tracker(p, rig);
  tracker.SetPanTiltLimits(limits);
  Unit unit;
  unit.limits = limits;
  unit.max_accel_rad_s2 = max_accel_rad_s2;
  const CameraModel cam;
  const double dt = 1 / 15.0;
  LoopRun r;
  r.pan_probe_s = pan_probe_s;
  for (int i = 0; i * dt < seconds; ++i) {
    const double t = i * dt;
    Eigen::Vector3d head_L_mm;
    StereoFrame f = PersonFrame(cam, rig, unit.state, person.At(t), 4000, t, &head_L_mm);
    // The person's face where the head is wholly in the image (faces: false, a disc without a
    // face, as a skin-coloured patch of wall).
    const auto box = FaceRect(cam, head_L_mm, 140, 168);
    const bool hidden = t >= person.hidden_from_s && t < person.hidden_until_s;
    if (faces && t >= person.faces_from_s && !hidden && box &&
        InsideImage(*box, cam.width_px, cam.height_px))
      f.known_faces->push_back({*box});
    const TrackerOutput out = tracker.Step(f);
    if (out.command.move) {
      if (r.first_move_s < 0 && (std::abs(out.command.pan_rad - unit.state.pan_rad) > 1e-6 ||
                                 std::abs(out.command.tilt_rad - unit.state.tilt_rad) > 1e-6)) {
        r.first_move_s = t;
        r.first_move_pan = out.command.pan_rad;
      }
      if (r.targets.empty() || std::abs(r.targets.back().pan_rad - out.command.pan_rad) > 1e-6 ||
          std::abs(r.targets.back().tilt_rad - out.command.tilt_rad) > 1e-6)
        r.targets.push_back({out.command.pan_rad, out.command.tilt_rad});
      r.max_abs_pan = std::max(r.max_abs_pan, std::abs(out.command.pan_rad));
      r.min_tilt = std::min(r.min_tilt, out.command.tilt_rad);
      r.max_tilt = std::max(r.max_tilt, out.command.tilt_rad);
    }
    if (unit.state.moving) ++r.frames_moved;
    if (r.pan_probe_s >= 0 && t <= r.pan_probe_s) r.pan_at_s = unit.state.pan_rad;
    for (const HeadReport& hr : out.heads) {
      // report_head_centre may be on or off: compare in the camera frame with 250 mm slack.
      if ((hr.p_LoH_L_mm - head_L_mm).norm() > 250) continue;
      if (r.found_s < 0) r.found_s = t;
      if (r.refound_s < 0 && r.first_move_s >= 0 && t > r.first_move_s) r.refound_s = t;
      const double off =
          std::atan2(std::hypot(hr.p_LoH_L_mm.x(), hr.p_LoH_L_mm.y()), hr.p_LoH_L_mm.z());
      if (r.centred_s < 0 && off < 5 * kDeg) r.centred_s = t;
      if (r.interested_s < 0 && out.interested_id && *out.interested_id == hr.id)
        r.interested_s = t;
      if (r.interested_after_stop_s < 0 && t > person.stop_s && out.interested_id &&
          *out.interested_id == hr.id)
        r.interested_after_stop_s = t;
    }
    unit.Command(out.command);
    unit.Advance(dt);
  }
  return r;
}

// At 2 m, 50 degrees to the left: outside the 31-degree view at pan 0.
Person Beside() {
  Person q;
  q.p_P_mm = Eigen::Vector3d(-2000 * std::sin(50 * kDeg), 0, 2000 * std::cos(50 * kDeg));
  return q;
}

TEST(HeadSearch, FindsAPersonOutsideTheViewWhereTheSeedNeverLooks) {
  const LoopRun seed = RunLoop(Seed(), Beside(), 20);
  EXPECT_LT(seed.found_s, 0) << "the seed has no search";
  EXPECT_EQ(seed.frames_moved, 0);
  const LoopRun heed = RunLoop(Heed(), Beside(), 20);
  std::printf("beside: found %.2f s, centred %.2f s, first move %.2f s to pan %.1f deg\n",
              heed.found_s, heed.centred_s, heed.first_move_s, heed.first_move_pan / kDeg);
  ASSERT_GE(heed.found_s, 0) << "the search never found the person";
  // At start-up the current view is watched one exploration cycle first (search_startup_cycle:
  // 39 depths at 8 a step, 5 frames); without it, search_idle_s.
  EXPECT_GE(heed.first_move_s, 4 / 15.0 - 1e-9);
  EXPECT_LT(heed.first_move_s, 0.5);
  TrackerParams idle = Heed();
  idle.search_startup_cycle = false;
  EXPECT_GE(RunLoop(idle, Beside(), 3).first_move_s, idle.search_idle_s - 1e-9);
  EXPECT_LT(heed.found_s, 12.0);
  ASSERT_GE(heed.centred_s, 0) << "the found head is centred";
  EXPECT_GE(heed.centred_s, heed.found_s);
}

TEST(HeadSearch, FindsAChildBelowTheViewNearTheRobot) {
  // A child's head 1.05 m above the floor, 1 m in front of a rig at 1.45 m: 22 degrees below the
  // axis, out of the view at tilt 0 (11.7 degrees half-height).
  Person child;
  child.p_P_mm = Eigen::Vector3d(0, 400, 1000);
  EXPECT_LT(RunLoop(Seed(), child, 15).found_s, 0);
  const LoopRun heed = RunLoop(Heed(), child, 15);
  std::printf("child: found %.2f s, centred %.2f s, interested %.2f s\n", heed.found_s,
              heed.centred_s, heed.interested_s);
  ASSERT_GE(heed.found_s, 0);
  EXPECT_LT(heed.min_tilt, -10 * kDeg) << "found by tilting down";
  EXPECT_GE(heed.centred_s, 0);
  // The first view below comes after one exploration cycle of the first view
  // (search_startup_cycle; search_idle_s, 1.5 s, without it): found within 1.5 s, interested
  // within 2 s (a person who faces the robot expects it to look at them soon).
  EXPECT_LT(heed.found_s, 1.5);
  ASSERT_GE(heed.interested_s, 0);
  EXPECT_LT(heed.interested_s, 2.0);
  TrackerParams idle = Heed();
  idle.search_startup_cycle = false;
  const LoopRun later = RunLoop(idle, child, 15);
  std::printf("child without search_startup_cycle: found %.2f s, interested %.2f s\n",
              later.found_s, later.interested_s);
  ASSERT_GE(later.interested_s, 0);
  EXPECT_GT(later.interested_s, heed.interested_s + 1.0);
}

TEST(HeadSearch, AtStartUpTheFirstViewIsLeftAfterOneExplorationCycle) {
  const CameraModel cam;
  PanTiltState still;
  // The step of the first command; someone is in the view over [seen_from, seen_until).
  auto first_command = [&](const TrackerParams& p, int seen_from, int seen_until, bool activity) {
    HeadSearch s(p, PanTiltLimits());
    for (int i = 0; i < 300; ++i) {
      const bool seen = i >= seen_from && i < seen_until;
      // The tracker explores search_explore_depths_per_step depths a step while StartupWatch().
      const int explored = s.StartupWatch() ? p.search_explore_depths_per_step : 1;
      if (s.Step(i / 15.0, still, cam, seen, std::nullopt, 0.0, explored, 39, activity) && !seen)
        return i;
    }
    return -1;
  };
  const TrackerParams p = Heed();
  TrackerParams idle = p;
  idle.search_startup_cycle = false;
  EXPECT_EQ(first_command(p, -1, -1, false), 4);  // 5 steps of 8 depths cover the 39
  EXPECT_EQ(first_command(idle, -1, -1, false), static_cast<int>(std::ceil(15 * 1.5)));
  // Motion in the first view holds it as before (up to search_hold_max_s).
  EXPECT_EQ(first_command(p, -1, -1, true), static_cast<int>(std::ceil(15 * 4.0)));
  // Once someone was in the view, a view they left is watched search_idle_s again: the start-up
  // is over (here seen in steps 2 and 3, gone from step 4).
  const int after_seen = first_command(p, 2, 4, false);
  EXPECT_GE(after_seen, 4 + static_cast<int>(std::floor(15 * p.search_idle_s)));
}

TEST(HeadSearch, AtStartUpAFacelessPatchHoldsTheFirstViewOnlyForTwoFaceTries) {
  // A still skin-coloured disc in the first view that never shows a face: at start-up it holds
  // the view until it failed two face tries (0.27 s), not its whole search_grace_s.
  Person patch;
  patch.p_P_mm = Eigen::Vector3d(0, 0, 1800);
  const LoopRun heed = RunLoop(Heed(), patch, 3, PanTiltLimits(), /*faces=*/false);
  TrackerParams idle = Heed();
  idle.search_startup_cycle = false;
  const LoopRun later = RunLoop(idle, patch, 3, PanTiltLimits(), /*faces=*/false);
  std::printf("faceless patch at start-up: first move %.2f s (%.2f s without the switch)\n",
              heed.first_move_s, later.first_move_s);
  ASSERT_GE(heed.found_s, 0);
  EXPECT_GE(heed.first_move_s, 4 / 15.0 - 1e-9);
  EXPECT_LT(heed.first_move_s, Heed().search_grace_s);
  EXPECT_GE(later.first_move_s, idle.search_idle_s - 1e-9);
}

TEST(HeadSearch, DoesNotLookWhereAFacelessWalkerWent) {
  // Walks out of the view to the right at 0.8 m/s and stops 1 s later, 2.5 m away, never showing
  // a face: someone leaving, not someone who was talking to the robot (search_look_face_s). The
  // search does not turn after it; it watches the first view search_idle_s, then scans.
  Person walker;
  walker.p_P_mm = Eigen::Vector3d(0, 0, 2500);
  walker.v_P_mm_s = Eigen::Vector3d(800, 0, 0);
  walker.stop_s = 2.0;  // at x = 1.6 m, 33 degrees to the right
  const TrackerParams p = Heed();
  const LoopRun heed = RunLoop(p, walker, 8, PanTiltLimits(), /*faces=*/false);
  std::printf("faceless walker: first move %.2f s to pan %.1f deg\n", heed.first_move_s,
              heed.first_move_pan / kDeg);
  ASSERT_GE(heed.first_move_s, 0);
  EXPECT_GE(heed.first_move_s, p.search_idle_s) << "looked where it went";
  EXPECT_LT(heed.first_move_pan, 15 * kDeg) << "turned after the walker";
  const LoopRun seed = RunLoop(Seed(), walker, 8, PanTiltLimits(), /*faces=*/false);
  EXPECT_EQ(seed.frames_moved, 0);
}

TEST(HeadSearch, FindsAWalkerWhoFacedTheRobotAndStopsOutOfView) {
  // Faces the robot, then walks out of the view to the left at 1.4 m/s, face shown, and stops
  // 55 degrees to the side: followed, or looked for where the head went, and attended again.
  Person walker;
  walker.p_P_mm = Eigen::Vector3d(0, 0, 2000);
  walker.v_P_mm_s = Eigen::Vector3d(-1400, 0, -570);
  walker.start_s = 2.0;  // stands facing the robot first (found, attended)
  walker.stop_s = 3.3;   // at x = -1.82 m, z = 1.26 m: 55 degrees to the left
  walker.faces_from_s = 0.0;
  const LoopRun heed = RunLoop(Heed(), walker, 10, PanTiltLimits(), /*faces=*/true);
  std::printf("walk out and stop: interested %.2f s, again after the stop %.2f s, max pan %.1f\n",
              heed.interested_s, heed.interested_after_stop_s, heed.max_abs_pan / kDeg);
  ASSERT_GE(heed.interested_after_stop_s, 0) << "never attended again";
  EXPECT_LT(heed.interested_after_stop_s, walker.stop_s + 3.0);
  EXPECT_GT(heed.max_abs_pan, 40 * kDeg) << "the unit turned to where the person stopped";
}

TEST(HeadSearch, FollowsAWalkerWhoLeavesSidewaysAlongTheirPath) {
  // Faces the robot at 2 m, then walks out sideways to the left at 1.4 m/s without a frontal
  // face (hidden while walking), stops 58 degrees to the side (x = -1.9 m, z = 1.2 m) and faces
  // the robot 0.5 s later. The seed's controller does not follow a head that lost its interest,
  // so the head leaves the view; the look follows the walker's path (its velocity in the base
  // frame), takes the head states it finds on that path as the walker, and is at the person
  // before the face shows again, where a look at one predicted point and the scan were not.
  Person walker;
  walker.p_P_mm = Eigen::Vector3d(0, 0, 2000);
  const Eigen::Vector3d stop(-1900, 0, 1200);
  walker.start_s = 2.0;
  walker.stop_s = walker.start_s + (stop - walker.p_P_mm).norm() / 1400.0;
  walker.v_P_mm_s = (stop - walker.p_P_mm) / (walker.stop_s - walker.start_s);
  walker.hidden_from_s = walker.start_s;
  walker.hidden_until_s = walker.stop_s + 0.5;
  const double stop_deg = std::atan2(-stop.x(), stop.z()) / kDeg;  // 57.7
  const double kRamp = 3.0;  // rad/s^2: the unit starts late behind the walker
  // The head state is dropped as soon as it is lost (delta_inv 0.1 s instead of 1 s) and not
  // re-identified, so the walker is found again, while walking, only as a new head state
  // without a face (as on the skin-coloured shirt of walk_out_stop).
  TrackerParams p = Heed();
  p.invisible_timeout_s = 0.1;
  p.reidentify_heads = false;
  const LoopRun heed = RunLoop(p, walker, 10, PanTiltLimits(), true, walker.hidden_until_s, kRamp);
  std::printf(
      "sideways walker: stops %.2f s at %.1f deg, pan then %.1f deg, attended again %.2f s\n",
      walker.stop_s, -stop_deg, heed.pan_at_s / kDeg, heed.interested_after_stop_s);
  EXPECT_NEAR(heed.pan_at_s / kDeg, -stop_deg, 10.0) << "not at the walker when the face shows";
  ASSERT_GE(heed.interested_after_stop_s, 0) << "never attended again";
  EXPECT_LT(heed.interested_after_stop_s, walker.hidden_until_s + 2.0);
  // Without taking the head states on the path as the walker, the look stops where the path
  // was predicted from the last sighting, short of the person.
  TrackerParams blind = p;
  blind.search_follow_radius_mm = 0.0;
  const LoopRun open =
      RunLoop(blind, walker, 10, PanTiltLimits(), true, walker.hidden_until_s, kRamp);
  std::printf("  without re-measuring the path: pan %.1f deg\n", open.pan_at_s / kDeg);
  EXPECT_GT(std::abs(open.pan_at_s / kDeg + stop_deg), std::abs(heed.pan_at_s / kDeg + stop_deg));
}

TEST(WalkerPath, VelocityIsHorizontalBoundedAndFromTheWholeWindow) {
  TrackerParams p = Heed();
  WalkerPath path(p);
  EXPECT_TRUE(path.Empty());
  // A walker at (-1200, 0, -500) mm/s, the head bobbing 40 mm up and down, sampled at 15 Hz.
  const Eigen::Vector3d v(-1200, 0, -500), p0(0, -150, 2000);
  for (int i = 0; i <= 12; ++i) {
    const double t = i / 15.0;
    path.Add(t, p0 + t * v + Eigen::Vector3d(0, (i % 2 ? 40.0 : -40.0), 0));
  }
  // Only the last search_velocity_window_s is kept; the fit is exact on a straight walk.
  const Eigen::Vector3d fit = path.Velocity();
  EXPECT_NEAR(fit.x(), v.x(), 1.0);
  EXPECT_NEAR(fit.z(), v.z(), 1.0);
  EXPECT_EQ(fit.y(), 0.0) << "people walk on the floor";
  // Carried on for search_lookahead_s, then standing; at the head's last measured height.
  const double t_last = 12 / 15.0;
  const Eigen::Vector3d at_last = p0 + t_last * v;
  const Eigen::Vector3d half = path.At(t_last + 0.5);
  EXPECT_NEAR(half.x(), at_last.x() + 0.5 * v.x(), 1.0);
  EXPECT_NEAR(half.z(), at_last.z() + 0.5 * v.z(), 1.0);
  EXPECT_NEAR(half.y(), -150 - 40, 1e-9);  // the last sample's height (i = 12: -40)
  const Eigen::Vector3d end = path.At(t_last + p.search_lookahead_s);
  EXPECT_LT((path.At(t_last + 5.0) - end).norm(), 1e-9) << "the path ends at the lookahead";
  // Too fast (a relocation): bounded.
  WalkerPath jump(p);
  jump.Add(0.0, p0);
  jump.Add(0.1, p0 + Eigen::Vector3d(-500, 0, 0));
  EXPECT_NEAR(jump.Velocity().norm(), p.max_head_speed_mm_s, 1e-6);
  // One sample: no velocity, the path stands.
  WalkerPath one(p);
  one.Add(0.0, p0);
  EXPECT_EQ(one.Velocity().norm(), 0.0);
  EXPECT_LT((one.At(1.0) - p0).norm(), 1e-9);
}

TEST(WalkerPath, StopsShortOfTheRobot) {
  // Walking straight at the robot from 1 m at 1.5 m/s: after 1 s it would be 0.5 m behind it.
  TrackerParams p = Heed();
  WalkerPath path(p);
  path.Add(0.0, Eigen::Vector3d(0, 0, 1000));
  path.Add(0.2, Eigen::Vector3d(0, 0, 700));
  const Eigen::Vector3d q = path.At(0.2 + p.search_lookahead_s);
  EXPECT_NEAR(std::hypot(q.x(), q.z()), p.explore_min_depth_mm, 1e-6);
  EXPECT_GT(q.z(), 0.0);
}

TEST(WalkerPath, NearTakesHeadsAlongTheWalkOnlyWithinReach) {
  TrackerParams p = Heed();
  WalkerPath path(p);
  // Walking to the left (-x) at 1 m/s, 2 m in front; last measured at t = 0.4 s at x = -400.
  for (int i = 0; i <= 6; ++i) path.Add(i / 15.0, Eigen::Vector3d(-1000.0 * i / 15.0, -150, 2000));
  const double t_last = 6 / 15.0, x_last = -400;
  const double t = t_last + 1.0;  // 1 s later: predicted at x = -1400, reachable to -1900
  EXPECT_TRUE(path.Near(Eigen::Vector3d(-1400, -150, 2000), t));
  EXPECT_TRUE(path.Near(Eigen::Vector3d(-1850, -150, 2000), t)) << "faster than measured";
  EXPECT_TRUE(path.Near(Eigen::Vector3d(x_last - 200, -150, 2000), t)) << "stopped early";
  EXPECT_TRUE(path.Near(Eigen::Vector3d(-1400, 250, 2000), t)) << "on the shirt: any height";
  EXPECT_FALSE(path.Near(Eigen::Vector3d(-2400, -150, 2000), t)) << "beyond the reach";
  EXPECT_FALSE(path.Near(Eigen::Vector3d(-1400, -150, 2600), t)) << "off the path";
  EXPECT_FALSE(path.Near(Eigen::Vector3d(400, -150, 2000), t)) << "the other way";
  EXPECT_FALSE(path.Near(Eigen::Vector3d(-1400, -150, 2000), t_last + p.search_memory_s + 0.1));
  path.Reset();
  EXPECT_TRUE(path.Empty());
  EXPECT_FALSE(path.Near(Eigen::Vector3d(-1400, -150, 2000), t));
}

TEST(HeadSearch, FollowMovesTheLookOnlyWhileLooking) {
  const TrackerParams p = Heed();
  const CameraModel cam;
  HeadSearch s(p, PanTiltLimits());
  PanTiltState still;
  s.Follow({-0.5, 0.0});  // not looking: nothing
  EXPECT_EQ(s.phase(), HeadSearch::Phase::kOff);
  auto c = s.Step(0.0, still, cam, false, PanTiltAngles{-0.3, 0.0}, -1.0, 1, 39);
  ASSERT_TRUE(c);
  EXPECT_EQ(s.phase(), HeadSearch::Phase::kLook);
  EXPECT_NEAR(c->pan_rad, -0.3, 1e-12);
  s.Follow({-0.6, 0.0});
  c = s.Step(1.0 / 15, still, cam, false, std::nullopt, 0.0, 1, 39);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->pan_rad, -0.6, 1e-12);
  EXPECT_NEAR(s.home().pan_rad, -0.6, 1e-12) << "the scan's home is where the path ends";
  s.Follow({-3.0, 0.0});  // beyond the search range: clamped
  c = s.Step(2.0 / 15, still, cam, false, std::nullopt, 0.0, 1, 39);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->pan_rad, -p.search_pan_max_deg * kDeg, 1e-12);
  // Arrived and dwelt where the path ends: the scan starts there.
  PanTiltState there;
  there.pan_rad = -p.search_pan_max_deg * kDeg;
  double t = 3.0 / 15;
  for (; t < 5.0 && s.phase() == HeadSearch::Phase::kLook; t += 1.0 / 15)
    s.Step(t, there, cam, false, std::nullopt, 0.0, 39, 39);
  EXPECT_EQ(s.phase(), HeadSearch::Phase::kScan);
  EXPECT_NEAR(t, 3.0 / 15 + p.search_look_dwell_s, 0.15);
  s.Follow({0.2, 0.0});  // scanning: nothing
  EXPECT_NEAR(s.home().pan_rad, -p.search_pan_max_deg * kDeg, 1e-12);
}

TEST(HeadSearch, ComesBackToTheHomeViewRegularly) {
  // Nobody anywhere: the scan visits search_home_every views, then the view it started from.
  Person nobody;
  nobody.p_P_mm = Eigen::Vector3d(0, 0, -5000);  // behind the rig: never seen
  const TrackerParams p = Heed();
  const LoopRun heed = RunLoop(p, nobody, 40);
  ASSERT_GE(heed.targets.size(), 8u);
  int since_home = 0, homes = 0;
  for (const PanTiltAngles& a : heed.targets) {
    if (std::abs(a.pan_rad) < 1e-6 && std::abs(a.tilt_rad) < 1e-6) {
      ++homes;
      since_home = 0;
      continue;
    }
    ++since_home;
    EXPECT_LE(since_home, p.search_home_every) << "too long away from the home view";
  }
  EXPECT_GE(homes, 3);
  // Every view of the grid is still visited.
  const std::vector<PanTiltAngles> grid =
      SearchViews(p, CameraModel(), MakeSearchRange(p, PanTiltLimits()));
  for (const PanTiltAngles& v : grid) {
    const bool seen = std::any_of(heed.targets.begin(), heed.targets.end(), [&](const auto& a) {
      return std::abs(a.pan_rad - v.pan_rad) < 1e-6 && std::abs(a.tilt_rad - v.tilt_rad) < 1e-6;
    });
    if (!(std::abs(v.pan_rad) < 1e-6 && std::abs(v.tilt_rad) < 1e-6)) {
      EXPECT_TRUE(seen) << "view " << v.pan_rad / kDeg << ", " << v.tilt_rad / kDeg;
    }
  }
}

TEST(HeadSearch, StaysWhileTheStillViewShowsMotion) {
  const TrackerParams p = Heed();
  const CameraModel cam;
  auto first_command_s = [&](bool activity) {
    HeadSearch s(p, PanTiltLimits());
    PanTiltState still;
    for (int i = 0; i < 300; ++i) {
      const double t = i / 15.0;
      if (s.Step(t, still, cam, false, std::nullopt, 0.0, 8, 39, activity)) return t;
    }
    return -1.0;
  };
  const double idle = first_command_s(false);
  // search_startup_cycle: at start-up the first view is watched one exploration cycle (8 depths
  // a step of 39: 5 steps), not search_idle_s.
  EXPECT_NEAR(idle, 4 / 15.0, 0.01);
  // Motion in the view (someone walking in): the view is watched up to search_hold_max_s.
  const double held = first_command_s(true);
  EXPECT_NEAR(held, p.search_hold_max_s, 0.07);
  EXPECT_GT(held, idle + 1.0);
}

TEST(HeadSearch, StaysWithinTheUnitsLimitsAndTheSearchRange) {
  // Nobody anywhere: the scan runs through every view; limits narrower than the search range.
  Person nobody;
  nobody.p_P_mm = Eigen::Vector3d(0, 0, -5000);  // behind the rig: never seen
  PanTiltLimits limits;
  limits.pan_min_rad = -0.5;
  limits.pan_max_rad = 0.7;
  limits.tilt_min_rad = -0.2;
  limits.tilt_max_rad = 0.8;
  const LoopRun heed = RunLoop(Heed(), nobody, 30, limits);
  EXPECT_GT(heed.frames_moved, 0);
  EXPECT_LE(heed.max_abs_pan, 0.7 + 1e-9);
  EXPECT_GE(heed.min_tilt, -0.2 - 1e-9);
  EXPECT_LE(heed.max_tilt, Heed().search_tilt_max_deg * kDeg + 1e-9);
}

TEST(HeadSearch, NeverTurnsAwayFromAHeadInTheView) {
  Person ahead;
  ahead.p_P_mm = Eigen::Vector3d(0, 0, 1800);
  const LoopRun heed = RunLoop(Heed(), ahead, 10);
  EXPECT_GE(heed.found_s, 0);
  EXPECT_LT(heed.max_abs_pan, 3 * kDeg);
}

TEST(HeadSearch, AHeadWithoutFaceOrMotionDoesNotHoldTheSearch) {
  // A still skin-coloured disc that never shows a face (a patch of wall): after search_grace_s
  // it is no person, and the search scans on.
  Person patch;
  patch.p_P_mm = Eigen::Vector3d(0, 0, 1800);
  const LoopRun heed = RunLoop(Heed(), patch, 10, PanTiltLimits(), /*faces=*/false);
  EXPECT_GE(heed.found_s, 0);
  EXPECT_GT(heed.frames_moved, 0);
}

TEST(HeadSearch, ViewsCoverTheRangeNearestFirst) {
  const TrackerParams p = Heed();
  const CameraModel cam;
  const SearchRange range = MakeSearchRange(p, PanTiltLimits());
  const std::vector<PanTiltAngles> grid = SearchViews(p, cam, range);
  const double fov_x = 2 * std::atan(cam.width_px / (2 * cam.fx_px));
  // 0, +-20, +-40, +-60 degrees; rows 0 and -18.8 (the step is 0.8 of 23.5 degrees).
  ASSERT_EQ(grid.size(), 14u);
  for (const PanTiltAngles& v : grid) {
    EXPECT_LE(std::abs(v.pan_rad), 60 * kDeg + 1e-9);
    EXPECT_GE(v.tilt_rad, -20 * kDeg - 1e-9);
    EXPECT_LE(v.tilt_rad, 5 * kDeg + 1e-9);
    // Neighbours in a row are at most 0.8 of the field of view apart.
    double nearest = 1e9;
    for (const PanTiltAngles& w : grid)
      if (&w != &v && w.tilt_rad == v.tilt_rad)
        nearest = std::min(nearest, std::abs(w.pan_rad - v.pan_rad));
    EXPECT_LE(nearest, 0.8 * fov_x + 1e-9);
  }
  const auto ordered = OrderViews(grid, {0, 0}, 0.0);
  EXPECT_NEAR(ordered[0].pan_rad, 0, 1e-12);
  EXPECT_NEAR(ordered[0].tilt_rad, 0, 1e-12);
  EXPECT_LT(ordered[1].tilt_rad, 0);  // the view below (18.8) is nearer than the sides (20)
  EXPECT_LT(ordered[2].pan_rad, 0);   // equally far: the left first
  EXPECT_GT(ordered[3].pan_rad, 0);
  const auto right = OrderViews(grid, {0, 0}, 1.0);
  EXPECT_GT(right[2].pan_rad, 0);  // the side the head went first
}

// A pan/tilt like the scenarios' simulated one: 90 deg/s and 360 deg/s^2 per axis, so a move
// of a few degrees takes several frames.
struct AcceleratingUnit {
  PanTiltState state;
  PanTiltAngles target;
  double v_pan = 0.0, v_tilt = 0.0;
  void Command(const PanTiltCommand& c) {
    if (c.move) target = {c.pan_rad, c.tilt_rad};
  }
  void Advance(double dt) {
    const double vmax = 90 * kDeg, amax = 360 * kDeg;
    auto axis = [&](double* pos, double* vel, double goal) {
      // Brake in time: the speed that still stops at the goal, within the limits.
      const double d = goal - *pos;
      const double v_stop = std::copysign(std::sqrt(2 * amax * std::abs(d)), d);
      const double v_des = std::clamp(v_stop, -vmax, vmax);
      *vel += std::clamp(v_des - *vel, -amax * dt, amax * dt);
      *pos += *vel * dt;
      if ((goal - *pos) * d <= 0) *pos = goal, *vel = 0;  // arrived (or passed it)
    };
    const double pan0 = state.pan_rad, tilt0 = state.tilt_rad;
    axis(&state.pan_rad, &v_pan, target.pan_rad);
    axis(&state.tilt_rad, &v_tilt, target.tilt_rad);
    state.moving = state.pan_rad != pan0 || state.tilt_rad != tilt0 || v_pan != 0 || v_tilt != 0;
  }
};

// The pan/tilt rule in closed loop, heed profile without the search: from `from_s` on, the
// fraction of frames whose true head centre projects inside the centre band (10 % of the width
// and of the height from the image centre), and how many targets were commanded.
struct CentringRun {
  double centred_fraction = 0.0;
  int targets = 0;
};
CentringRun RunCentring(const TrackerParams& p, const Person& person, double from_s,
                        double seconds) {
  RigGeometry rig;
  rig.base_height_mm = 1450.0;
  Tracker tracker(p, rig);
  AcceleratingUnit unit;
  const CameraModel cam;
  const double dt = 1 / 15.0;
  CentringRun r;
  int frames = 0, centred = 0;
  std::optional<PanTiltAngles> last;
  for (int i = 0; i * dt < seconds; ++i) {
    const double t = i * dt;
    Eigen::Vector3d head_L_mm;
    StereoFrame f = PersonFrame(cam, rig, unit.state, person.At(t), 4500, t, &head_L_mm);
    const auto box = FaceRect(cam, head_L_mm, 140, 168);
    if (box && InsideImage(*box, cam.width_px, cam.height_px)) f.known_faces->push_back({*box});
    const TrackerOutput out = tracker.Step(f);
    if (t >= from_s) {
      ++frames;
      const Eigen::Vector2d uv = cam.Project(head_L_mm);
      if (std::abs(uv.x() - (cam.width_px - 1) / 2.0) <= 0.1 * cam.width_px &&
          std::abs(uv.y() - (cam.height_px - 1) / 2.0) <= 0.1 * cam.height_px)
        ++centred;
      if (out.command.move && (!last || std::abs(last->pan_rad - out.command.pan_rad) > 1e-6 ||
                               std::abs(last->tilt_rad - out.command.tilt_rad) > 1e-6)) {
        ++r.targets;
        last = PanTiltAngles{out.command.pan_rad, out.command.tilt_rad};
      }
    }
    unit.Command(out.command);
    unit.Advance(dt);
  }
  r.centred_fraction = frames > 0 ? static_cast<double>(centred) / frames : 0.0;
  return r;
}

TrackerParams HeedNoSearch() { return TrackerParams::ForProfile(TrackerProfile::kHeed); }

// centre_lead: a person who holds the interest while drifting sideways at 1.2 m, 90 mm/s (under
// the holder's relaxed eta_lat). Aiming at where the head will be moves the unit before the head
// leaves the band; aiming at where it is moves it after.
TEST(PanTiltRule, CentreLeadKeepsADriftingHeadInTheBand) {
  Person person;
  person.p_P_mm = Eigen::Vector3d(-100, -100, 1200);
  person.v_P_mm_s = Eigen::Vector3d(90, 0, 0);
  person.start_s = 2.0;
  person.stop_s = 7.0;
  TrackerParams off = HeedNoSearch();
  off.centre_lead = false;
  const CentringRun with = RunCentring(HeedNoSearch(), person, 2.0, 7.0);
  const CentringRun without = RunCentring(off, person, 2.0, 7.0);
  std::printf("drifting at 90 mm/s: centred %.2f, %d targets (lead off: %.2f, %d)\n",
              with.centred_fraction, with.targets, without.centred_fraction, without.targets);
  EXPECT_GT(with.centred_fraction, without.centred_fraction);
  EXPECT_GE(with.centred_fraction, 0.9);
}

// centre_lead_adapt: a walker crossing the view at 1.3 m/s, 2 m away (0.65 rad/s). A fixed lead
// of centre_lead_s (0.39 m, 0.2 rad) makes the unit, which runs to each target as fast as it
// can, overtake the head once it has caught up; the adapted lead keeps the head in the band.
TEST(PanTiltRule, AdaptedLeadKeepsAFastWalkerInTheBand) {
  Person person;
  person.p_P_mm = Eigen::Vector3d(-200, -100, 2000);
  person.v_P_mm_s = Eigen::Vector3d(1300, 0, 0);
  person.start_s = 2.0;
  person.stop_s = 3.4;
  // Followed under the fallback criterion, as a walker is: the synthetic frames show no motion,
  // so any m-hat above 0 meets it.
  TrackerParams adapted = HeedNoSearch();
  adapted.mu_motion = 0.0;
  TrackerParams fixed = adapted;
  fixed.centre_lead_adapt = false;
  // From 0.4 s into the walk (the unit's start) to its end.
  const CentringRun with = RunCentring(adapted, person, 2.4, 3.4);
  const CentringRun without = RunCentring(fixed, person, 2.4, 3.4);
  std::printf("walking across at 1.3 m/s: centred %.2f, %d targets (fixed lead: %.2f, %d)\n",
              with.centred_fraction, with.targets, without.centred_fraction, without.targets);
  EXPECT_GT(with.centred_fraction, without.centred_fraction);
  EXPECT_GE(with.centred_fraction, 0.8);
}

}  // namespace search_test
}  // namespace heed
