// Robotnik limitCommand shaping (Robotnik summit_xl_controller): acceleration on the linear norm, speed on the norm,
// yaw rate
// separately, exact zeros applied at once, wheel-speed rescale, watchdog.
#include <gtest/gtest.h>

#include <cmath>

#include "wbl/sim/base_shaper.hpp"

namespace wbl::sim {
namespace {

hal::BaseCommand cmd(double vx, double vy, double wz) {
  hal::BaseCommand c{};
  c.vx = vx;
  c.vy = vy;
  c.wz = wz;
  return c;
}

TEST(BaseShaper, LinearAccelerationIsClippedOnTheNormAt3MetresPerSecondSquared) {
  BaseShaper s;
  ASSERT_EQ(s.configure(BaseShaperConfig{}), Status::kOk);
  s.command(cmd(1.0, 1.0, 0.0), 0);
  const BaseTwist& o = s.update(0, 1e-3);
  EXPECT_NEAR(std::hypot(o.vx, o.vy), 3e-3, 1e-15);
  EXPECT_NEAR(o.vx, o.vy, 1e-15);  // direction kept
  EXPECT_TRUE(s.faults().accel_limited);
}

TEST(BaseShaper, SpeedIsClippedOnTheNormAt1p5MetresPerSecond) {
  BaseShaper s;
  ASSERT_EQ(s.configure(BaseShaperConfig{}), Status::kOk);
  BaseTwist o;
  for (int k = 0; k < 2000; ++k) {
    s.command(cmd(3.0, 3.0, 0.0), hal::TimeUs(k) * 1000);
    o = s.update(hal::TimeUs(k) * 1000, 1e-3);
  }
  EXPECT_NEAR(std::hypot(o.vx, o.vy), 1.5, 1e-12);
  EXPECT_TRUE(s.faults().speed_limited);
}

TEST(BaseShaper, YawRateIsLimitedSeparatelyTo3RadPerSecondAnd3RadPerSecondSquared) {
  BaseShaper s;
  ASSERT_EQ(s.configure(BaseShaperConfig{}), Status::kOk);
  s.command(cmd(0.5, 0.0, 10.0), 0);
  const BaseTwist o1 = s.update(0, 1e-3);
  EXPECT_NEAR(o1.wz, 3e-3, 1e-15);
  BaseTwist o;
  for (int k = 1; k < 3000; ++k) {
    s.command(cmd(0.5, 0.0, 10.0), hal::TimeUs(k) * 1000);
    o = s.update(hal::TimeUs(k) * 1000, 1e-3);
  }
  EXPECT_NEAR(o.wz, 3.0, 1e-12);
}

TEST(BaseShaper, ExactlyZeroComponentIsAppliedAtOnceWithoutRamp) {
  BaseShaper s;
  ASSERT_EQ(s.configure(BaseShaperConfig{}), Status::kOk);
  for (int k = 0; k < 1000; ++k) {
    s.command(cmd(1.0, 0.5, 1.0), hal::TimeUs(k) * 1000);
    (void)s.update(hal::TimeUs(k) * 1000, 1e-3);
  }
  ASSERT_GT(s.output().vx, 0.9);
  s.command(cmd(0.0, 0.5, 1.0), 1000000);
  const BaseTwist o = s.update(1000000, 1e-3);
  EXPECT_EQ(o.vx, 0.0);  // limitCommand quirk: no deceleration ramp for an exact zero
  EXPECT_NEAR(o.vy, 0.5, 1e-12);
  // A tiny non-zero command ramps down instead.
  s.command(cmd(1e-9, 0.5, 1.0), 1001000);
  (void)s.update(1001000, 1e-3);
  EXPECT_NEAR(s.output().vx, 1e-9, 1e-12);
}

TEST(BaseShaper, WheelSpeedLimitScalesAllComponentsByTheSameFactor) {
  BaseShaperConfig c;
  c.max_wheel_speed = 10.0;  // rad/s; r = 0.125 -> 1.25 m/s rim
  BaseShaper s;
  ASSERT_EQ(s.configure(c), Status::kOk);
  BaseTwist o;
  for (int k = 0; k < 2000; ++k) {
    s.command(cmd(1.0, 0.0, 1.0), hal::TimeUs(k) * 1000);
    o = s.update(hal::TimeUs(k) * 1000, 1e-3);
  }
  const double w = (std::abs(o.vx) + c.lab * std::abs(o.wz)) / c.wheel_radius;
  EXPECT_NEAR(w, 10.0, 1e-9);
  EXPECT_NEAR(o.vx / o.wz, 1.0, 1e-9);  // ratio preserved
}

TEST(BaseShaper, WatchdogStopsTheBaseHalfASecondAfterTheLastCommand) {
  BaseShaper s;
  ASSERT_EQ(s.configure(BaseShaperConfig{}), Status::kOk);
  s.command(cmd(0.5, 0.0, 0.0), 0);
  for (int k = 0; k <= 500; ++k) (void)s.update(hal::TimeUs(k) * 1000, 1e-3);
  EXPECT_FALSE(s.faults().watchdog);
  EXPECT_GT(s.output().vx, 0.4);
  (void)s.update(501000, 1e-3);
  EXPECT_TRUE(s.faults().watchdog);
  EXPECT_EQ(s.output().vx, 0.0);
}

TEST(BaseShaper, NoCommandYetMeansStopped) {
  BaseShaper s;
  ASSERT_EQ(s.configure(BaseShaperConfig{}), Status::kOk);
  const BaseTwist o = s.update(0, 1e-3);
  EXPECT_TRUE(s.faults().watchdog);
  EXPECT_EQ(o.vx, 0.0);
}

TEST(BaseShaper, InvalidConfigIsRejected) {
  BaseShaperConfig c;
  c.max_linear_accel = -1.0;
  BaseShaper s;
  EXPECT_EQ(s.configure(c), Status::kInvalidConfig);
}

}  // namespace
}  // namespace wbl::sim
