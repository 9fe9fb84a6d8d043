// The simulated pan/tilt: limits, speed, acceleration, latency, quantisation, moving flag.
#include "heed/sim/pantilt.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace heed::sim {
namespace pantilt_test {

using ::testing::HasSubstr;

SimulatedPanTiltConfig Config() {
  SimulatedPanTiltConfig c;
  c.limits.max_speed_rad_s = 1.0;
  c.max_accel_rad_s2 = 4.0;
  c.latency_s = 0.05;
  c.step_rad = 0.001;
  return c;
}

TEST(SimulatedPanTilt, ClampsToTheRangeAndReportsIt) {
  SimulatedPanTilt pt(Config());
  MoveResult r = pt.MoveTo(5.0, -3.0);
  EXPECT_TRUE(r.clamped);
  EXPECT_LE(r.pan_rad, 1.2);
  EXPECT_NEAR(r.pan_rad, 1.2, 1e-3);
  EXPECT_GE(r.tilt_rad, -0.8);
  EXPECT_NEAR(r.tilt_rad, -0.8, 1e-3);
  pt.AdvanceTo(10.0);
  const PanTiltState s = pt.TrueState();
  EXPECT_DOUBLE_EQ(s.pan_rad, r.pan_rad);
  EXPECT_DOUBLE_EQ(s.tilt_rad, r.tilt_rad);
  EXPECT_FALSE(s.moving);
  r = pt.MoveTo(0.3, 0.2);
  EXPECT_FALSE(r.clamped);
}

// Sampled every integration step: |v| <= vmax and |dv/dt| <= amax; the move takes the
// trapezoid's time d / v + v / a after the latency.
TEST(SimulatedPanTilt, RespectsSpeedAccelerationAndLatency) {
  const SimulatedPanTiltConfig c = Config();
  SimulatedPanTilt pt(c);
  pt.MoveTo(1.0, 0.25);
  double last_v = 0.0, max_v = 0.0, max_a = 0.0, t_start = -1, t_end = -1;
  const double dt = c.sim_step_s;
  for (int i = 1; i <= 3000; ++i) {
    pt.AdvanceTo(i * dt);
    const double v = pt.PanSpeedRadS();
    max_v = std::max(max_v, std::fabs(v));
    max_a = std::max(max_a, std::fabs(v - last_v) / dt);
    last_v = v;
    if (t_start < 0 && pt.TrueState().pan_rad != 0.0) t_start = pt.TimeS();
    if (t_end < 0 && t_start > 0 && !pt.TrueState().moving) t_end = pt.TimeS();
    EXPECT_LE(pt.TrueState().pan_rad, 1.0 + 1e-9);  // no overshoot
  }
  EXPECT_LE(max_v, c.limits.max_speed_rad_s + 1e-9);
  EXPECT_GT(max_v, 0.99 * c.limits.max_speed_rad_s);
  EXPECT_LE(max_a, c.max_accel_rad_s2 + 1e-6);
  EXPECT_NEAR(t_start, c.latency_s + dt, 1e-9);  // nothing moves before the latency has passed
  const double trapezoid = 1.0 / 1.0 + 1.0 / 4.0;
  EXPECT_NEAR(t_end - c.latency_s, trapezoid, 0.01);
  EXPECT_DOUBLE_EQ(pt.TrueState().pan_rad, 1.0);
  EXPECT_DOUBLE_EQ(pt.TrueState().tilt_rad, 0.25);
}

TEST(SimulatedPanTilt, MovingFlagFollowsTheMotion) {
  SimulatedPanTilt pt(Config());
  EXPECT_FALSE(pt.Read().moving);
  pt.MoveTo(0.2, 0.0);
  pt.AdvanceTo(0.04);  // inside the latency: the device has not started
  EXPECT_FALSE(pt.Read().moving);
  pt.AdvanceTo(0.1);
  EXPECT_TRUE(pt.Read().moving);
  pt.AdvanceTo(2.0);
  EXPECT_FALSE(pt.Read().moving);
}

TEST(SimulatedPanTilt, QuantisesTargetsAndReadings) {
  SimulatedPanTiltConfig c = Config();
  c.step_rad = 0.01;
  SimulatedPanTilt pt(c);
  const MoveResult r = pt.MoveTo(0.1234, -0.0567);
  EXPECT_NEAR(r.pan_rad, 0.12, 1e-12);
  EXPECT_NEAR(r.tilt_rad, -0.06, 1e-12);
  pt.AdvanceTo(0.2);  // mid-move: the reading is on the step grid, the true angle is not
  const double truth = pt.TrueState().pan_rad, read = pt.Read().pan_rad;
  EXPECT_NEAR(read / 0.01, std::round(read / 0.01), 1e-9);
  EXPECT_LE(std::fabs(read - truth), 0.005 + 1e-12);
  pt.AdvanceTo(3.0);
  EXPECT_NEAR(pt.Read().pan_rad, 0.12, 1e-12);
  // A limit that is not on the grid: the target stays inside it.
  c.limits.pan_max_rad = 0.555;
  SimulatedPanTilt pt2(c);
  EXPECT_LE(pt2.MoveTo(9.0, 0).pan_rad, 0.555);
  EXPECT_NEAR(pt2.MoveTo(9.0, 0).pan_rad, 0.55, 1e-12);
}

TEST(SimulatedPanTilt, LaterCommandReplacesEarlierAndStopHalts) {
  SimulatedPanTilt pt(Config());
  pt.MoveTo(1.0, 0.0);
  pt.AdvanceTo(0.5);
  pt.MoveTo(-0.5, 0.0);  // reverses after the latency, within the acceleration limit
  pt.AdvanceTo(4.0);
  EXPECT_NEAR(pt.TrueState().pan_rad, -0.5, 1e-12);
  pt.MoveTo(0.5, 0.5);
  pt.AdvanceTo(4.3);
  pt.Stop();
  const PanTiltState s = pt.TrueState();
  EXPECT_FALSE(s.moving);
  pt.AdvanceTo(6.0);
  EXPECT_DOUBLE_EQ(pt.TrueState().pan_rad, s.pan_rad);  // stays where it stopped
}

TEST(SimulatedPanTilt, CameraPoseUsesGeometryH) {
  SimulatedPanTiltConfig c = Config();
  c.initial_pan_rad = 0.3;
  c.initial_tilt_rad = -0.2;
  SimulatedPanTilt pt(c);
  RigGeometry rig;
  const Eigen::Isometry3d expected = heed::X_PL(rig, 0.3, -0.2);
  EXPECT_TRUE(pt.X_PL(rig).isApprox(expected, 1e-12));
}

TEST(SimulatedPanTilt, BadInputNamesTheField) {
  SimulatedPanTiltConfig c = Config();
  c.max_accel_rad_s2 = 0;
  EXPECT_THAT([&] { SimulatedPanTilt p(c); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("max_accel_rad_s2 = 0")));
  c = Config();
  c.limits.pan_max_rad = c.limits.pan_min_rad - 1;
  EXPECT_THAT([&] { SimulatedPanTilt p(c); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("limits.pan_max_rad")));
  c = Config();
  c.initial_tilt_rad = 2.0;
  EXPECT_THAT([&] { SimulatedPanTilt p(c); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("initial_tilt_rad")));
  SimulatedPanTilt pt(Config());
  EXPECT_THAT([&] { pt.MoveTo(NAN, 0); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("pan_rad")));
  pt.AdvanceTo(1.0);
  EXPECT_THAT([&] { pt.AdvanceTo(0.5); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("t_s = 0.5")));
}

}  // namespace pantilt_test
}  // namespace heed::sim
