// heed's search behaviour (search.h): look where the last head went, then scan.
#include "heed/tracker/search.h"

#include <algorithm>
#include <cmath>

namespace heed {

namespace {

constexpr double kDeg = M_PI / 180.0;

// Stops 0, +-s, +-2s, ... within [lo, hi] (lo <= 0 <= hi after clamping), s <= step.
std::vector<double> Stops(double lo, double hi, double step) {
  std::vector<double> out;
  const double reach = std::max(-lo, hi);
  const int n = std::max(1, static_cast<int>(std::ceil(reach / step - 1e-9)));
  const double s = reach > 0 ? reach / n : step;
  for (int k = -n; k <= n; ++k) {
    const double a = k * s;
    if (a >= lo - 1e-9 && a <= hi + 1e-9) out.push_back(std::clamp(a, lo, hi));
  }
  if (out.empty()) out.push_back(std::clamp(0.0, lo, hi));
  return out;
}

}  // namespace

FieldOfView FieldOfViewOf(const CameraModel& camera) {
  return {2.0 * std::atan(camera.width_px / (2.0 * camera.fx_px)),
          2.0 * std::atan(camera.height_px / (2.0 * camera.fy_px))};
}

PanTiltAngles SearchRange::Clamp(const PanTiltAngles& a) const {
  return {std::clamp(a.pan_rad, pan_min_rad, pan_max_rad),
          std::clamp(a.tilt_rad, tilt_min_rad, tilt_max_rad)};
}

SearchRange MakeSearchRange(const TrackerParams& p, const PanTiltLimits& l) {
  SearchRange r;
  r.pan_min_rad = std::max(l.pan_min_rad, -p.search_pan_max_deg * kDeg);
  r.pan_max_rad = std::min(l.pan_max_rad, p.search_pan_max_deg * kDeg);
  r.tilt_min_rad = std::max(l.tilt_min_rad, p.search_tilt_min_deg * kDeg);
  r.tilt_max_rad = std::min(l.tilt_max_rad, p.search_tilt_max_deg * kDeg);
  // Limits that exclude the search range: stay at the nearest limit.
  if (r.pan_min_rad > r.pan_max_rad)
    r.pan_min_rad = r.pan_max_rad = std::clamp(0.0, l.pan_min_rad, l.pan_max_rad);
  if (r.tilt_min_rad > r.tilt_max_rad)
    r.tilt_min_rad = r.tilt_max_rad = std::clamp(0.0, l.tilt_min_rad, l.tilt_max_rad);
  return r;
}

std::vector<PanTiltAngles> SearchViews(const TrackerParams& p, const CameraModel& camera,
                                       const SearchRange& range) {
  const FieldOfView fov = FieldOfViewOf(camera);
  const std::vector<double> pans =
      Stops(range.pan_min_rad, range.pan_max_rad, p.search_step_fraction * fov.x_rad);
  // Rows: 0, then down and up in steps of the vertical step while within half a step.
  const double sy = p.search_step_fraction * fov.y_rad;
  std::vector<double> tilts = {std::clamp(0.0, range.tilt_min_rad, range.tilt_max_rad)};
  for (double t = -sy; t > range.tilt_min_rad - sy / 2; t -= sy)
    tilts.push_back(std::max(t, range.tilt_min_rad));
  for (double t = sy; t < range.tilt_max_rad + sy / 2; t += sy)
    tilts.push_back(std::min(t, range.tilt_max_rad));
  std::vector<PanTiltAngles> views;
  for (double t : tilts)
    for (double a : pans) {
      const PanTiltAngles v{a, t};
      const bool dup = std::any_of(views.begin(), views.end(), [&](const PanTiltAngles& w) {
        return std::abs(w.pan_rad - v.pan_rad) < 1e-9 && std::abs(w.tilt_rad - v.tilt_rad) < 1e-9;
      });
      if (!dup) views.push_back(v);
    }
  return views;
}

std::vector<PanTiltAngles> OrderViews(std::vector<PanTiltAngles> views, const PanTiltAngles& centre,
                                      double pan_direction) {
  const double side = pan_direction > 0 ? 1.0 : -1.0;  // no direction: the left first
  auto key = [&](const PanTiltAngles& v) {
    const double dp = v.pan_rad - centre.pan_rad, dt = v.tilt_rad - centre.tilt_rad;
    // Distance rounded to 1e-6 rad, so that mirror-image views tie exactly.
    const double d = std::round(std::hypot(dp, dt) * 1e6);
    return std::make_tuple(d, -side * dp, -dt);
  };
  std::stable_sort(views.begin(), views.end(),
                   [&](const PanTiltAngles& a, const PanTiltAngles& b) { return key(a) < key(b); });
  return views;
}

void WalkerPath::Add(double t_s, const Eigen::Vector3d& p_P_mm, bool head_height) {
  if (head_height || !height_mm_) height_mm_ = p_P_mm.y();
  samples_.push_back({t_s, p_P_mm});
  while (samples_.size() > 1 && t_s - samples_.front().t_s > params_.search_velocity_window_s)
    samples_.pop_front();
}

void WalkerPath::Fit(Eigen::Vector3d* at_last, Eigen::Vector3d* slope) const {
  const double n = static_cast<double>(samples_.size());
  double mt = 0.0;
  Eigen::Vector3d mp = Eigen::Vector3d::Zero();
  for (const Sample& s : samples_) {
    mt += s.t_s / n;
    mp += s.p / n;
  }
  double stt = 0.0;
  Eigen::Vector3d stp = Eigen::Vector3d::Zero();
  for (const Sample& s : samples_) {
    stt += (s.t_s - mt) * (s.t_s - mt);
    stp += (s.t_s - mt) * (s.p - mp);
  }
  *slope = stt > 1e-12 ? Eigen::Vector3d(stp / stt) : Eigen::Vector3d::Zero();
  *at_last = mp + (samples_.back().t_s - mt) * *slope;
}

void WalkerPath::Line(Eigen::Vector3d* at_last, Eigen::Vector3d* velocity) const {
  Eigen::Vector3d& v = *velocity;
  Fit(at_last, &v);
  v.y() = 0.0;
  const double n = v.norm();
  if (n > params_.max_head_speed_mm_s) v *= params_.max_head_speed_mm_s / n;
}

Eigen::Vector3d WalkerPath::Velocity() const {
  if (samples_.empty()) return Eigen::Vector3d::Zero();
  Eigen::Vector3d at_last, v;
  Line(&at_last, &v);
  return v;
}

Eigen::Vector3d WalkerPath::At(double t_s) const {
  if (samples_.empty()) return Eigen::Vector3d::Zero();
  Eigen::Vector3d p, v;  // v: the slope, horizontal and bounded
  Line(&p, &v);
  double dt = std::clamp(t_s - samples_.back().t_s, 0.0, params_.search_lookahead_s);
  // Stop where the horizontal range first falls to explore_min_depth_mm:
  // |p_h + s v|^2 = r^2, a s^2 + b s + c = 0 (v is horizontal).
  const double r = params_.explore_min_depth_mm;
  const double a = v.squaredNorm(), b = 2.0 * (p.x() * v.x() + p.z() * v.z());
  const double c = p.x() * p.x() + p.z() * p.z() - r * r;
  if (c <= 0.0) {
    dt = 0.0;
  } else if (a > 0.0 && b * b - 4 * a * c >= 0.0) {
    const double s1 = (-b - std::sqrt(b * b - 4 * a * c)) / (2 * a);
    if (s1 >= 0.0) dt = std::min(dt, s1);
  }
  Eigen::Vector3d q = p + dt * v;
  q.y() = *height_mm_;
  return q;
}

bool WalkerPath::Near(const Eigen::Vector3d& q, double t_s) const {
  if (samples_.empty() || t_s - samples_.back().t_s > params_.search_memory_s) return false;
  // a: At(the last sample), whose height does not count below.
  Eigen::Vector3d a, v;
  Line(&a, &v);
  // The farthest they can have walked on in the direction they walked (the velocity measured
  // over a short window, and on a head leaving the image, is low rather than high).
  const double speed = v.norm();
  const double reach = params_.max_head_speed_mm_s * std::max(0.0, t_s - samples_.back().t_s);
  const Eigen::Vector3d ab =
      speed > 1e-9 ? Eigen::Vector3d(v * (reach / speed)) : Eigen::Vector3d::Zero();
  const double l2 = ab.squaredNorm();
  Eigen::Vector3d d = q - a;
  d.y() = 0.0;  // compared horizontally (ab is horizontal): any height
  const double s = l2 > 0.0 ? std::clamp(d.dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (d - s * ab).norm() <= params_.search_follow_radius_mm;
}

HeadSearch::HeadSearch(const TrackerParams& params, const PanTiltLimits& limits)
    : params_(params), range_(MakeSearchRange(params, limits)) {}

void HeadSearch::SetLimits(const PanTiltLimits& limits) {
  range_ = MakeSearchRange(params_, limits);
  grid_valid_ = false;
}

void HeadSearch::Aim(const PanTiltAngles& target, double t_s) {
  target_ = range_.Clamp(target);
  since_s_ = t_s;
  arrived_ = false;
  explored_since_arrival_ = 0;
}

void HeadSearch::Arrive(double t_s, const PanTiltState& pt, int explored) {
  if (arrived_) {
    explored_since_arrival_ += explored;
    return;
  }
  const double tol = params_.search_arrive_deg * kDeg;
  const bool there = !pt.moving && std::abs(pt.pan_rad - target_.pan_rad) <= tol &&
                     std::abs(pt.tilt_rad - target_.tilt_rad) <= tol;
  if (there || t_s - since_s_ >= params_.search_travel_timeout_s) {
    arrived_ = true;
    arrived_s_ = t_s;
    arrived_at_ = target_;
    explored_since_arrival_ = there ? explored : 0;  // this frame was seen from the target
  }
}

bool HeadSearch::Dwelt(double t_s, double dwell_s) const {
  if (!arrived_ || t_s - arrived_s_ < dwell_s || explored_since_arrival_ < depth_cycle_)
    return false;
  // Activity in the view (someone may be walking in): stay, for at most search_hold_max_s.
  return !activity_ || t_s - arrived_s_ >= params_.search_hold_max_s;
}

void HeadSearch::Follow(const PanTiltAngles& target) {
  if (phase_ != Phase::kLook) return;
  const PanTiltAngles c = range_.Clamp(target);
  const double tol = params_.search_arrive_deg * kDeg;
  if (arrived_ && (std::abs(c.pan_rad - arrived_at_.pan_rad) > tol ||
                   std::abs(c.tilt_rad - arrived_at_.tilt_rad) > tol)) {
    arrived_ = false;  // the dwell starts again where the path ends
    explored_since_arrival_ = 0;
  }
  target_ = home_ = c;
}

void HeadSearch::StartScan(const PanTiltAngles& from, double pan_direction, double t_s) {
  home_ = range_.Clamp(from);
  views_ = OrderViews(grid_, from, pan_direction);
  // Views about where the scan starts are the home view, watched already and again later.
  const double near = 0.5 * params_.search_step_fraction * FieldOfViewOf(grid_camera_).x_rad;
  auto at_home = [&](const PanTiltAngles& v) {
    return std::hypot(v.pan_rad - from.pan_rad, v.tilt_rad - from.tilt_rad) < near;
  };
  views_.erase(std::remove_if(views_.begin(), views_.end(), at_home), views_.end());
  // A head that went to one side: the views on that side first (nearest first), then the rest.
  if (pan_direction != 0.0) {
    std::stable_partition(views_.begin(), views_.end(), [&](const PanTiltAngles& v) {
      return (v.pan_rad - from.pan_rad) * pan_direction > 1e-9;
    });
  }
  if (views_.empty()) views_.push_back(home_);
  index_ = 0;
  since_home_ = 0;
  phase_ = Phase::kScan;
  Aim(views_[index_], t_s);
}

void HeadSearch::NextView(double t_s) {
  index_ = (index_ + 1) % views_.size();
  phase_ = Phase::kScan;
  Aim(views_[index_], t_s);
}

// One step of the phases that move the unit: arrive, dwell, then the next target.
void HeadSearch::Advance(double t_s, const PanTiltState& pt, int explored) {
  Arrive(t_s, pt, explored);
  switch (phase_) {
    case Phase::kLook:
      if (Dwelt(t_s, params_.search_look_dwell_s)) StartScan(target_, look_direction_, t_s);
      break;
    case Phase::kScan:
      if (!Dwelt(t_s, params_.search_dwell_s)) break;
      if (++since_home_ >= params_.search_home_every) {
        since_home_ = 0;
        phase_ = Phase::kHome;
        Aim(home_, t_s);
      } else {
        NextView(t_s);
      }
      break;
    case Phase::kHome:
      if (Dwelt(t_s, params_.search_home_dwell_s)) NextView(t_s);
      break;
    default:
      break;
  }
}

std::optional<PanTiltCommand> HeadSearch::Step(double t_s, const PanTiltState& pt,
                                               const CameraModel& camera, bool someone_in_view,
                                               const std::optional<PanTiltAngles>& went_to,
                                               double went_pan_direction, int explored,
                                               int depth_cycle, bool activity) {
  found_ = false;
  activity_ = activity;
  depth_cycle_ = std::max(1, depth_cycle);
  if (someone_in_view || went_to) seen_ = true;
  if (someone_in_view) {
    if (phase_ != Phase::kOff) {
      found_ = phase_ != Phase::kWait;
      last_active_s_ = t_s;
      phase_ = Phase::kOff;
    }
    return std::nullopt;
  }
  if (!grid_valid_ || camera.width_px != grid_camera_.width_px ||
      camera.height_px != grid_camera_.height_px || camera.fx_px != grid_camera_.fx_px ||
      camera.fy_px != grid_camera_.fy_px) {
    grid_camera_ = camera;
    grid_ = SearchViews(params_, camera, range_);
    grid_valid_ = true;
    if (phase_ == Phase::kScan || phase_ == Phase::kHome) phase_ = Phase::kOff;  // new grid
  }
  const PanTiltAngles here{pt.pan_rad, pt.tilt_rad};
  if (went_to) {
    phase_ = Phase::kLook;
    look_direction_ = went_pan_direction;
    Aim(*went_to, t_s);
    home_ = target_;
  } else if (phase_ == Phase::kOff) {
    if (t_s - last_active_s_ <= params_.search_idle_s && !views_.empty()) {
      phase_ = Phase::kHome;  // a short break (a head seen for a moment): home, then on
      Aim(home_, t_s);
    } else {
      phase_ = Phase::kWait;
      target_ = home_ = range_.Clamp(here);
      arrived_ = true;
      arrived_s_ = t_s;
      explored_since_arrival_ = explored;
      return std::nullopt;
    }
  }
  last_active_s_ = t_s;
  if (phase_ == Phase::kWait) {
    // The first view is watched search_idle_s (longer while it shows activity), at the
    // exploration's own rate: it is watched again, faster, each time the scan comes home.
    const double waited = t_s - arrived_s_;
    // search_startup_cycle: at start-up the first view is watched one exploration cycle (at the
    // search's rate), not search_idle_s.
    bool watched = waited >= params_.search_idle_s;
    if (StartupWatch()) {
      explored_since_arrival_ += explored;
      watched = explored_since_arrival_ >= depth_cycle_;
    }
    if (!watched || pt.moving || (activity_ && waited < params_.search_hold_max_s))
      return std::nullopt;
    left_first_view_ = true;
    StartScan(here, 0.0, t_s);
  } else {
    Advance(t_s, pt, explored);
  }
  PanTiltCommand c;
  c.move = true;
  c.pan_rad = target_.pan_rad;
  c.tilt_rad = target_.tilt_rad;
  return c;
}

}  // namespace heed
