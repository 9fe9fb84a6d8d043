#include "heed/hardware/pantilt_limits.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "heed/hardware/options.h"

namespace heed::hw {
namespace pantilt_limits_test {

using ::testing::HasSubstr;

TEST(PanTiltLimits, ClampReportsAndNeverExceeds) {
  const PanTiltLimits l;  // +-1.2, +-0.8
  MoveResult r = ClampToLimits(l, 0.3, -0.2);
  EXPECT_FALSE(r.clamped);
  EXPECT_DOUBLE_EQ(r.pan_rad, 0.3);
  r = ClampToLimits(l, -5.0, 0.9);
  EXPECT_TRUE(r.clamped);
  EXPECT_DOUBLE_EQ(r.pan_rad, -1.2);
  EXPECT_DOUBLE_EQ(r.tilt_rad, 0.8);
  EXPECT_THAT([&] { ClampToLimits(l, INFINITY, 0); },
              testing::ThrowsMessage<std::invalid_argument>(HasSubstr("not finite")));
}

TEST(PanTiltLimits, StepsStayInsideAfterRounding) {
  // 1.2 rad at 0.1 rad/step is 12 steps; 1.25 would round to 13 = 1.3 rad: one step back.
  EXPECT_EQ(AngleToStepsWithin(1.2, 0.1, 1, -1.25, 1.25), 12);
  EXPECT_EQ(AngleToStepsWithin(1.25, 0.1, 1, -1.25, 1.25), 12);
  EXPECT_EQ(AngleToStepsWithin(-1.25, 0.1, 1, -1.25, 1.25), -12);
  EXPECT_EQ(AngleToStepsWithin(1.25, 0.1, -1, -1.25, 1.25), -12);  // reversed axis
  EXPECT_EQ(AngleToStepsWithin(0.04, 0.1, 1, -1.0, 1.0), 0);
  // Sweep: the angle of the steps never leaves the limits.
  for (double a = -0.77; a <= 0.77; a += 0.0013) {
    const int s = AngleToStepsWithin(a, 0.0173, 1, -0.77, 0.77);
    ASSERT_LE(s * 0.0173, 0.77);
    ASSERT_GE(s * 0.0173, -0.77);
    ASSERT_LE(std::abs(s * 0.0173 - a), 0.0173);
  }
}

TEST(PanTiltLimits, ValidationNamesTheField) {
  PanTiltLimits l;
  l.pan_min_rad = 1.5;
  EXPECT_THAT([&] { ValidateLimits(l, "Opts"); },
              testing::ThrowsMessage<std::invalid_argument>(
                  HasSubstr("Opts.limits.pan_min_rad = 1.5: expected less than pan_max_rad")));
  l = PanTiltLimits{};
  l.max_speed_rad_s = 0;
  EXPECT_THAT([&] { ValidateLimits(l, "Opts"); },
              testing::ThrowsMessage<std::invalid_argument>(HasSubstr("max_speed_rad_s = 0")));
  PanTiltLimits device;
  device.tilt_max_rad = 0.5;
  EXPECT_THAT(
      [&] { CheckLimitsWithin(PanTiltLimits{}, device, "Opts"); },
      testing::ThrowsMessage<std::invalid_argument>(HasSubstr("limits.tilt_max_rad = 0.8")));
}

TEST(Options, ValidateNamesFieldAndValue) {
  PanTiltOptions p;
  p.pan_sign = 0;
  EXPECT_THAT([&] { p.Validate(); }, testing::ThrowsMessage<std::invalid_argument>(HasSubstr(
                                         "PanTiltOptions.pan_sign = 0: expected +1 or -1")));
  p = PanTiltOptions{};
  p.trackerpod.step_size = 9;
  EXPECT_THAT([&] { p.Validate(); },
              testing::ThrowsMessage<std::invalid_argument>(HasSubstr("trackerpod.step_size = 9")));
  StereoCameraOptions c;
  c.width_px = 321;
  EXPECT_THAT([&] { c.Validate(); },
              testing::ThrowsMessage<std::invalid_argument>(
                  HasSubstr("StereoCameraOptions.width_px = 321: expected an even size")));
  c = StereoCameraOptions{};
  c.megadcs.dma_buffers = 1;
  EXPECT_THAT([&] { c.Validate(); },
              testing::ThrowsMessage<std::invalid_argument>(HasSubstr("megadcs.dma_buffers = 1")));
  EXPECT_NO_THROW(StereoCameraOptions{}.Validate());
  EXPECT_NO_THROW(PanTiltOptions{}.Validate());
}

}  // namespace pantilt_limits_test
}  // namespace heed::hw
