// The controlling process (seed 2.2.4): interest, tracking choice, pan/tilt command,
// compensation, and the horopter offset (2.1.3).
#include "heed/tracker/control.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace heed {

bool MeetsInterest(const HeadState& head, const TrackerParams& p, bool relaxed) {
  const double k = relaxed ? p.interest_hysteresis : 1.0;
  const Eigen::Vector3d vh = head.VHat();
  double lateral = std::hypot(vh.x(), vh.y());
  // interest_fit_velocity: moving across only when T's slope over the last window says so too.
  if (p.interest_fit_velocity && head.V_fit_mm_s)
    lateral = std::min(lateral, std::hypot(head.V_fit_mm_s->x(), head.V_fit_mm_s->y()));
  double front = p.interest_front_abs ? std::abs(vh.z()) : vh.z();
  // interest_fit_front: moving to or from the robot only when T's depth slope says so too.
  if (p.interest_fit_front && head.V_fit_front_mm_s)
    front = std::min(
        front, p.interest_front_abs ? std::abs(*head.V_fit_front_mm_s) : *head.V_fit_front_mm_s);
  // seed 2.2.4: sqrt(Vhx^2 + Vhy^2) < eta_lat, Vhz < eta_front, f-hat > theta_face (printed "<").
  // interest_evidence: a head state too young to have accumulated evidence is never interested.
  if (p.interest_evidence && !relaxed && head.age_s < p.interest_min_age_s) return false;
  // busy_motion: hands at work below the head (a drink under way): neither gained nor kept.
  if (p.busy_motion && head.since_busy_s <= p.busy_hold_s) return false;
  return lateral < k * p.eta_lat_mm_s && front < k * p.eta_front_mm_s &&
         head.FHat() > p.theta_face / k;
}

bool WithinVelocityBounds(const Eigen::Vector3d& v, const TrackerParams& p, double k) {
  return std::hypot(v.x(), v.y()) < k * p.eta_lat_mm_s && std::abs(v.z()) < k * p.eta_front_mm_s;
}

bool ResettleIfStopped(HeadState* head, const TrackerParams& p) {
  if (!head->V_hat_mm_s.initialised || head->recent.samples.empty() ||
      WithinVelocityBounds(head->V_hat_mm_s.value, p, 1.0))
    return false;
  // A stop: still over the last window (the strict bounds), after a walk: the last window's
  // median position lies beyond the relaxed bounds from the oldest positions kept (up to two
  // windows back; a head found shortly before it stopped has less). A head that sways in place
  // (drinking, turning) has not walked.
  const double t = head->recent.samples.back().t_s, w = p.stop_window_s;
  const std::optional<Eigen::Vector3d> now = head->recent.RobustVelocity(t, w);
  if (!now || !WithinVelocityBounds(*now, p, 1.0)) return false;
  const std::optional<Eigen::Vector3d> walked = head->recent.VelocitySinceOldest(t, w);
  if (!walked || WithinVelocityBounds(*walked, p, p.interest_hysteresis)) return false;
  head->V_hat_mm_s.value = *now;
  return true;
}

bool MayGainInterest(const HeadState& head, const TrackerParams& p) {
  if (p.interest_face_current && !head.frontal_at_last_try) return false;
  // A head seen with a face since its first face try (found walking up, or entering the view
  // facing the robot) needs only interest_min_age_s; a face that appears on a head seen without
  // one (a turn towards the robot) must be held for interest_face_hold_s.
  const bool face_since_found =
      head.face_run_s >= 0 && head.face_run_s + p.face_try_interval_s >= head.age_s;
  // busy_resume: the face of a person whose interest the busy took, back as the busy ended.
  const bool back_from_busy = p.busy_resume && head.interest_taken_by_busy &&
                              head.face_run_s >= 0 &&
                              head.face_run_s >= head.since_busy_s - p.busy_hold_s - 1e-9;
  if (p.interest_face_hold && !face_since_found && !back_from_busy &&
      !(head.face_run_s >= p.interest_face_hold_s - 1e-9))
    return false;
  // A walker who stopped: no sooner than interest_face_hold_s after the walk ended.
  if (p.interest_stop_hold && head.since_stop_s < p.interest_face_hold_s - 1e-9) return false;
  return true;
}

bool MeetsFallback(const HeadState& head, const TrackerParams& p) {
  return head.MHat() > p.mu_motion && head.FHat() > p.mu_face;
}

bool UnderAPersonsHead(const HeadState& head, const std::vector<HeadState>& heads,
                       const TrackerParams& p) {
  for (const HeadState& k : heads) {
    if (k.id == head.id || !(k.since_face_s < p.gamma_face_s)) continue;
    if (std::abs(k.T_mm.x() - head.T_mm.x()) < 1.5 * p.head_width_mm &&
        std::abs(k.T_mm.z() - head.T_mm.z()) < p.skin_depth_band_mm &&
        k.T_mm.y() < head.T_mm.y() - p.head_height_mm)  // y points down
      return true;
  }
  return false;
}

Selection SelectHeads(const std::vector<const HeadState*>& ordered,
                      std::optional<int> previous_interested_id, const TrackerParams& params,
                      std::optional<int> previous_tracked_id) {
  Selection s;
  // The holder keeps the status under the relaxed criterion.
  if (previous_interested_id) {
    for (const HeadState* h : ordered) {
      if (h->id == *previous_interested_id && MeetsInterest(*h, params, /*relaxed=*/true)) {
        s.interested_id = h->id;
        break;
      }
    }
  }
  // Otherwise the first head in the order meeting the strict criterion.
  if (!s.interested_id) {
    for (const HeadState* h : ordered) {
      if (MeetsInterest(*h, params, /*relaxed=*/false) && MayGainInterest(*h, params)) {
        s.interested_id = h->id;
        break;
      }
    }
  }
  if (s.interested_id) {
    s.tracked_id = s.interested_id;
    s.reason = TrackReason::kInterested;
    return s;
  }
  // follow_hold: the head followed before keeps being followed while it meets the criterion.
  if (params.follow_hold && previous_tracked_id) {
    for (const HeadState* h : ordered) {
      if (h->id == *previous_tracked_id && MeetsFallback(*h, params)) {
        s.tracked_id = h->id;
        s.reason = TrackReason::kFallback;
        return s;
      }
    }
  }
  for (const HeadState* h : ordered) {
    if (MeetsFallback(*h, params)) {
      s.tracked_id = h->id;
      s.reason = TrackReason::kFallback;
      break;
    }
  }
  return s;
}

std::optional<Eigen::Vector3d> GroupAimPoint(const std::vector<HeadState>& heads,
                                             const CameraModel& camera, const TrackerParams& p) {
  int n = 0;
  double x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0, z_sum = 0;
  for (const HeadState& h : heads) {
    if (!(h.since_face_s < p.gamma_face_s) || !(h.T_mm.z() > 0)) continue;
    const double ax = std::atan2(h.T_mm.x(), h.T_mm.z());
    const double ay = std::atan2(h.T_mm.y(), h.T_mm.z());
    x_lo = n ? std::min(x_lo, ax) : ax;
    x_hi = n ? std::max(x_hi, ax) : ax;
    y_lo = n ? std::min(y_lo, ay) : ay;
    y_hi = n ? std::max(y_hi, ay) : ay;
    z_sum += h.T_mm.z();
    ++n;
  }
  if (n < 2) return std::nullopt;
  const double fov_x = 2 * std::atan(0.5 * camera.width_px / camera.fx_px);
  const double fov_y = 2 * std::atan(0.5 * camera.height_px / camera.fy_px);
  const double keep = 1 - 2 * p.group_view_margin_fraction;
  if (x_hi - x_lo > keep * fov_x || y_hi - y_lo > keep * fov_y) return std::nullopt;
  const double z = z_sum / n;
  return Eigen::Vector3d(z * std::tan(0.5 * (x_lo + x_hi)), z * std::tan(0.5 * (y_lo + y_hi)), z);
}

Eigen::Vector3d AimPoint(const HeadState& head, const TrackerParams& p, double lead_s) {
  if (!p.centre_lead) return head.T_mm;
  Eigen::Vector3d v = head.VHat();
  if (!(v.norm() > p.eta_lat_mm_s)) return head.T_mm;  // standing still: as it is
  if (v.norm() > p.max_head_speed_mm_s) v *= p.max_head_speed_mm_s / v.norm();
  return head.T_mm + (lead_s < 0 ? p.centre_lead_s : lead_s) * v;
}

double AdaptLead(double lead_s, const HeadState& head, const CameraModel& camera,
                 const TrackerParams& p, bool unit_moving) {
  if (!p.centre_lead || !p.centre_lead_adapt) return p.centre_lead_s;
  const Eigen::Vector3d v = head.VHat();
  if (!(v.norm() > p.eta_lat_mm_s)) return p.centre_lead_s;  // standing still: start again
  const double across = std::hypot(v.x(), v.y());
  if (!unit_moving || !(head.T_mm.z() > 0) || !(across > 0)) return lead_s;
  const double omega = across / head.T_mm.z();
  if (!(omega >= p.centre_lead_adapt_min_rad_s)) return lead_s;
  // The head's offset along its motion across the view: > 0 ahead of the centre (the unit
  // lags, the lead is too short), < 0 behind it (the unit has overtaken the head).
  const Eigen::Vector2d uv = camera.Project(head.T_mm);
  const double du = uv.x() - (camera.width_px - 1) / 2.0;
  const double dv = uv.y() - (camera.height_px - 1) / 2.0;
  const double d_rad = std::atan((du * v.x() + dv * v.y()) / across / camera.fx_px);
  return std::clamp(lead_s + p.centre_lead_gain * d_rad / omega, 0.0, p.centre_lead_s);
}

PanTiltCommand CentreTarget(const RigGeometry& rig, const PanTiltState& current,
                            const Eigen::Vector3d& p_LoH_L_mm) {
  const Eigen::Vector3d p_PoH_P = X_PL(rig, current.pan_rad, current.tilt_rad) * p_LoH_L_mm;
  double pan = current.pan_rad, tilt = current.tilt_rad;
  // Fixed-point iteration: turn by the head's angular offset as seen from the camera until it
  // lies on the optical axis (the camera sits off the axes, so one step is not exact).
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d p_L = X_PL(rig, pan, tilt).inverse() * p_PoH_P;
    if (!(p_L.z() > 0)) break;
    const double ex = std::atan2(p_L.x(), p_L.z());                       // > 0: head to the right
    const double ey = std::atan2(p_L.y(), std::hypot(p_L.x(), p_L.z()));  // > 0: head below
    pan += ex;                                                            // pan > 0 turns right
    tilt -= ey;                                                           // tilt > 0 turns up
    if (std::abs(ex) < 1e-10 && std::abs(ey) < 1e-10) break;
  }
  PanTiltCommand c;
  c.move = true;
  c.pan_rad = pan;
  c.tilt_rad = tilt;
  return c;
}

PanTiltCommand PanTiltCommandFor(const CameraModel& camera, const RigGeometry& rig,
                                 const TrackerParams& params, const PanTiltState& current,
                                 const Eigen::Vector3d& p_LoH_L_mm) {
  PanTiltCommand none;
  none.pan_rad = current.pan_rad;
  none.tilt_rad = current.tilt_rad;
  if (!(p_LoH_L_mm.z() > 0)) return none;
  const Eigen::Vector2d uv = camera.Project(p_LoH_L_mm);
  // seed 2.2.4: move when x or y deviates more than 10 % of the image size from the centre.
  const double du = std::abs(uv.x() - (camera.width_px - 1) / 2.0);
  const double dv = std::abs(uv.y() - (camera.height_px - 1) / 2.0);
  if (du <= params.centre_band_fraction * camera.width_px &&
      dv <= params.centre_band_fraction * camera.height_px)
    return none;
  return CentreTarget(rig, current, p_LoH_L_mm);
}

Eigen::Isometry3d CameraMotion(const RigGeometry& rig, const PanTiltState& old_pt,
                               const PanTiltState& new_pt) {
  return X_PL(rig, new_pt.pan_rad, new_pt.tilt_rad).inverse() *
         X_PL(rig, old_pt.pan_rad, old_pt.tilt_rad);
}

void CompensateHead(const Eigen::Isometry3d& X_L1L0, HeadState* head) {
  const Eigen::Matrix3d R = X_L1L0.linear();
  head->T_mm = X_L1L0 * head->T_mm;
  // V and V-hat: orientation only, not the pan/tilt's own speed (seed 2.2.4).
  head->V_mm_s = R * head->V_mm_s;
  if (head->V_hat_mm_s.initialised) head->V_hat_mm_s.value = R * head->V_hat_mm_s.value;
  for (RecentPositions::Sample& s : head->recent.samples) s.T_mm = X_L1L0 * s.T_mm;
  if (head->V_fit_mm_s) head->V_fit_mm_s = R * *head->V_fit_mm_s;
  head->V_fit_front_mm_s.reset();  // a depth slope in the old frame: the next update refits
  for (HeadState::Placed& s : head->placed) s.T_mm = X_L1L0 * s.T_mm;
  head->face_gap_at_mm = X_L1L0 * head->face_gap_at_mm;
}

int ChooseHoropterOffset(std::optional<double> target_disparity_px,
                         const std::vector<double>& other_disparities_px, int current_offset,
                         int disparities, const TrackerParams& params) {
  if (!target_disparity_px || !std::isfinite(*target_disparity_px))
    return params.horopter_default_offset_px;
  const double d = *target_disparity_px;
  const int m = params.horopter_margin_px;
  // Keep d inside [o + m, o + disparities - m].
  int lo = static_cast<int>(std::ceil(d - (disparities - m)));
  int hi = static_cast<int>(std::floor(d - m));
  lo = std::max(lo, 0);
  if (hi < lo) return lo;  // the target is nearer than margin px of disparity: offset 0
  int best = lo, best_count = -1;
  int best_dist = std::numeric_limits<int>::max();
  for (int o = lo; o <= hi; ++o) {
    int count = 0;
    for (double od : other_disparities_px)
      if (od >= o && od < o + disparities) ++count;
    const int dist = std::abs(o - current_offset);
    if (count > best_count || (count == best_count && dist < best_dist)) {
      best = o;
      best_count = count;
      best_dist = dist;
    }
  }
  return best;
}

}  // namespace heed
