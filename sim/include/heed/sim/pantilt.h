#pragma once
// A simulated pan/tilt unit (the PanTiltUnit port of heed/tracker/ports.h). Time advances only
// through AdvanceTo()/Advance(): nothing reads a clock (docs/notes.md, "Design rules").
//
// Model, per axis and independently:
//   - MoveTo(pan, tilt) at simulated time t clamps the request to the limits (MoveResult.clamped
//     says so), rounds it to the position step, and takes effect at t + latency_s (a later
//     command replaces an earlier target once it takes effect).
//   - The axis then runs a time-optimal profile to the target under |v| <= max_speed and
//     |a| <= max_accel (trapezoid or triangle), integrated in fixed steps of at most sim_step_s;
//     it lands exactly on the target and stops.
//   - Read() reports the true angles rounded to the position step (the encoder) and moving =
//     either axis has a non-zero speed or is not yet at its target. A command still inside its
//     latency does not count as moving (the device has not heard it yet).
//   - Stop() drops pending commands and halts at once where the axes are (motors released).
// Pan/tilt signs and frames: heed/tracker/frame.h and geometry.h.

#include <deque>
#include <string>

#include <Eigen/Geometry>

#include "heed/tracker/geometry.h"
#include "heed/tracker/ports.h"

namespace heed::sim {

struct SimulatedPanTiltConfig {
  PanTiltLimits limits;           ///< range (rad) and max speed (rad/s) per axis
  double max_accel_rad_s2 = 8.0;  ///< per axis
  double latency_s = 0.03;        ///< command to motion (USB + controller)
  /// Position quantisation (rad): targets are rounded to it and Read() reports multiples of it.
  /// 0 = continuous. Default 0.05 deg, about the PTU-D46's 185.1428 arc-second step.
  double step_rad = 0.05 * M_PI / 180.0;
  double initial_pan_rad = 0.0;
  double initial_tilt_rad = 0.0;
  double initial_time_s = 0.0;
  double sim_step_s = 0.001;  ///< integration step (s)

  void Validate() const;  ///< throws std::invalid_argument naming the field and value
};

class SimulatedPanTilt final : public PanTiltUnit {
 public:
  /// Throws std::invalid_argument for a bad config (initial angles must lie within the limits).
  explicit SimulatedPanTilt(const SimulatedPanTiltConfig& config = {});
  SimulatedPanTilt(const SimulatedPanTilt&) = default;
  SimulatedPanTilt& operator=(const SimulatedPanTilt&) = default;

  // PanTiltUnit
  PanTiltLimits Limits() const override { return config_.limits; }
  PanTiltState Read() override;  ///< quantised angles and the moving flag
  /// Throws std::invalid_argument for a non-finite angle; out-of-range angles are clamped.
  MoveResult MoveTo(double pan_rad, double tilt_rad) override;
  void Stop() noexcept override;
  std::string Describe() const override { return "sim-pantilt"; }

  /// Advances simulated time to t_s (>= TimeS(); throws std::invalid_argument otherwise).
  void AdvanceTo(double t_s);
  void Advance(double dt_s) { AdvanceTo(time_s_ + dt_s); }
  double TimeS() const { return time_s_; }

  /// The true (unquantised) angles and moving flag: what the renderer and ground truth use.
  PanTiltState TrueState() const;
  double PanSpeedRadS() const { return pan_.vel; }
  double TiltSpeedRadS() const { return tilt_.vel; }
  /// The target each axis is running to (after clamping, quantisation and latency).
  double PanTargetRad() const { return pan_.target; }
  double TiltTargetRad() const { return tilt_.target; }

  /// Left camera pose in the base P at the true angles: geometry.h's X_PL.
  Eigen::Isometry3d X_PL(const RigGeometry& rig) const;

  const SimulatedPanTiltConfig& Config() const { return config_; }

 private:
  struct Axis {
    double pos = 0.0, vel = 0.0, target = 0.0;
    bool AtRest() const { return vel == 0.0 && pos == target; }
    void Step(double dt, double vmax, double amax);
  };
  struct Command {
    double t_active_s;
    double pan_rad, tilt_rad;
  };
  double Quantise(double angle, double lo, double hi) const;

  SimulatedPanTiltConfig config_;
  double time_s_ = 0.0;
  Axis pan_, tilt_;
  std::deque<Command> pending_;
};

}  // namespace heed::sim
