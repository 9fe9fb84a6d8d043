#include "heed/sim/pantilt.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace heed::sim {

namespace {
[[noreturn]] void FailPanTiltConfig(const char* field, double value, const char* expected) {
  std::ostringstream os;
  os << "SimulatedPanTiltConfig." << field << " = " << value << ": expected " << expected;
  throw std::invalid_argument(os.str());
}
bool Finite(double v) { return std::isfinite(v); }
}  // namespace

void SimulatedPanTiltConfig::Validate() const {
  const PanTiltLimits& l = limits;
  if (!Finite(l.pan_min_rad) || l.pan_min_rad < -M_PI)
    FailPanTiltConfig("limits.pan_min_rad", l.pan_min_rad, ">= -pi");
  if (!Finite(l.pan_max_rad) || l.pan_max_rad > M_PI || !(l.pan_max_rad > l.pan_min_rad))
    FailPanTiltConfig("limits.pan_max_rad", l.pan_max_rad, "> pan_min_rad and <= pi");
  if (!Finite(l.tilt_min_rad) || l.tilt_min_rad < -M_PI / 2)
    FailPanTiltConfig("limits.tilt_min_rad", l.tilt_min_rad, ">= -pi/2");
  if (!Finite(l.tilt_max_rad) || l.tilt_max_rad > M_PI / 2 || !(l.tilt_max_rad > l.tilt_min_rad))
    FailPanTiltConfig("limits.tilt_max_rad", l.tilt_max_rad, "> tilt_min_rad and <= pi/2");
  if (!(l.max_speed_rad_s > 0) || l.max_speed_rad_s > 20)
    FailPanTiltConfig("limits.max_speed_rad_s", l.max_speed_rad_s, "0 < speed <= 20 rad/s");
  if (!(max_accel_rad_s2 > 0) || max_accel_rad_s2 > 1000)
    FailPanTiltConfig("max_accel_rad_s2", max_accel_rad_s2, "0 < acceleration <= 1000 rad/s^2");
  if (!(latency_s >= 0) || latency_s > 2) FailPanTiltConfig("latency_s", latency_s, "0..2 s");
  if (!(step_rad >= 0) || step_rad > 0.1)
    FailPanTiltConfig("step_rad", step_rad, "0..0.1 rad (0 = continuous)");
  if (!(initial_pan_rad >= l.pan_min_rad && initial_pan_rad <= l.pan_max_rad))
    FailPanTiltConfig("initial_pan_rad", initial_pan_rad, "within limits.pan_min_rad..pan_max_rad");
  if (!(initial_tilt_rad >= l.tilt_min_rad && initial_tilt_rad <= l.tilt_max_rad))
    FailPanTiltConfig("initial_tilt_rad", initial_tilt_rad,
                      "within limits.tilt_min_rad..tilt_max_rad");
  if (!Finite(initial_time_s)) FailPanTiltConfig("initial_time_s", initial_time_s, "a finite time");
  if (!(sim_step_s >= 1e-5 && sim_step_s <= 0.01))
    FailPanTiltConfig("sim_step_s", sim_step_s, "1e-5..0.01 s");
}

SimulatedPanTilt::SimulatedPanTilt(const SimulatedPanTiltConfig& config) : config_(config) {
  config_.Validate();
  time_s_ = config_.initial_time_s;
  pan_.pos = pan_.target = config_.initial_pan_rad;
  tilt_.pos = tilt_.target = config_.initial_tilt_rad;
}

double SimulatedPanTilt::Quantise(double angle, double lo, double hi) const {
  angle = std::clamp(angle, lo, hi);
  const double s = config_.step_rad;
  if (s <= 0) return angle;
  double q = std::round(angle / s) * s;
  if (q > hi) q -= s;  // stay inside the range on a whole step
  if (q < lo) q += s;
  return q;
}

void SimulatedPanTilt::Axis::Step(double dt, double vmax, double amax) {
  if (AtRest() || dt <= 0) return;
  const double e = target - pos;
  // Time-optimal approach in discrete steps (semi-implicit Euler): the fastest speed from which
  // the axis can still brake to the target shedding amax * dt per step, capped by the maximum
  // speed and by the speed that lands exactly in this step.
  const double e_steps = std::fabs(e) / (amax * dt * dt);
  const double v_brake = amax * dt * 0.5 * (std::sqrt(1.0 + 8.0 * e_steps) - 1.0);
  const double v_des = std::copysign(std::min({vmax, v_brake, std::fabs(e) / dt}), e);
  vel += std::clamp(v_des - vel, -amax * dt, amax * dt);  // |acceleration| <= amax
  pos += vel * dt;
  // Land: at the target (to rounding) at a speed the axis can shed in one step.
  if (std::fabs(target - pos) < 1e-9 && std::fabs(vel) <= amax * dt) {
    pos = target;
    vel = 0.0;
  }
}

void SimulatedPanTilt::AdvanceTo(double t_s) {
  if (!std::isfinite(t_s) || t_s < time_s_) {
    std::ostringstream os;
    os << "SimulatedPanTilt::AdvanceTo: t_s = " << t_s << ": expected a finite time >= " << time_s_
       << " s (time only moves forward)";
    throw std::invalid_argument(os.str());
  }
  const double vmax = config_.limits.max_speed_rad_s, amax = config_.max_accel_rad_s2;
  while (true) {
    // Commands whose latency has passed take effect now.
    while (!pending_.empty() && pending_.front().t_active_s <= time_s_) {
      pan_.target = pending_.front().pan_rad;
      tilt_.target = pending_.front().tilt_rad;
      pending_.pop_front();
    }
    if (time_s_ >= t_s) break;
    double next = std::min(t_s, time_s_ + config_.sim_step_s);
    if (!pending_.empty()) next = std::min(next, pending_.front().t_active_s);
    const double dt = next - time_s_;
    pan_.Step(dt, vmax, amax);
    tilt_.Step(dt, vmax, amax);
    time_s_ = next;
  }
}

MoveResult SimulatedPanTilt::MoveTo(double pan_rad, double tilt_rad) {
  if (!std::isfinite(pan_rad) || !std::isfinite(tilt_rad)) {
    std::ostringstream os;
    os << "SimulatedPanTilt::MoveTo: " << (std::isfinite(pan_rad) ? "tilt_rad = " : "pan_rad = ")
       << (std::isfinite(pan_rad) ? tilt_rad : pan_rad) << ": expected a finite angle";
    throw std::invalid_argument(os.str());
  }
  const PanTiltLimits& l = config_.limits;
  MoveResult r;
  r.clamped = pan_rad < l.pan_min_rad || pan_rad > l.pan_max_rad || tilt_rad < l.tilt_min_rad ||
              tilt_rad > l.tilt_max_rad;
  r.pan_rad = Quantise(pan_rad, l.pan_min_rad, l.pan_max_rad);
  r.tilt_rad = Quantise(tilt_rad, l.tilt_min_rad, l.tilt_max_rad);
  pending_.push_back(Command{time_s_ + config_.latency_s, r.pan_rad, r.tilt_rad});
  if (config_.latency_s == 0.0) AdvanceTo(time_s_);  // takes effect at once
  return r;
}

void SimulatedPanTilt::Stop() noexcept {
  pending_.clear();
  pan_.vel = tilt_.vel = 0.0;
  pan_.target = pan_.pos;
  tilt_.target = tilt_.pos;
}

PanTiltState SimulatedPanTilt::TrueState() const {
  PanTiltState s;
  s.pan_rad = pan_.pos;
  s.tilt_rad = tilt_.pos;
  s.moving = !pan_.AtRest() || !tilt_.AtRest();
  return s;
}

PanTiltState SimulatedPanTilt::Read() {
  PanTiltState s = TrueState();
  if (config_.step_rad > 0) {
    s.pan_rad = std::round(s.pan_rad / config_.step_rad) * config_.step_rad;
    s.tilt_rad = std::round(s.tilt_rad / config_.step_rad) * config_.step_rad;
  }
  return s;
}

Eigen::Isometry3d SimulatedPanTilt::X_PL(const RigGeometry& rig) const {
  return heed::X_PL(rig, pan_.pos, tilt_.pos);
}

}  // namespace heed::sim
