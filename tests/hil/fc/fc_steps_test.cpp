// The flight core's receiver, arming and rate PID on their own: plain state in, plain state out,
// with no core to boot and arm first.
#include <gtest/gtest.h>

#include "neatpilot/hil/fc/fc_steps.hpp"

namespace {

using namespace hil;
namespace block = arming_block;

const VirtualFcRuntime& runtime() {
  static const VirtualFcRuntime rt = compileFcConfig({});
  return rt;
}

RatePidContext context(bool integrate, double sum_limit, bool feedforward = true) {
  RatePidContext ctx;
  ctx.integrate = integrate;
  ctx.sum_limit = sum_limit;
  ctx.feedforward = feedforward;
  ctx.dterm_alpha = runtime().dterm_alpha;
  return ctx;
}

TEST(RatePid, ProportionalIntegralAndLimits) {
  const auto& rt = runtime();
  const AxisCoefficients k{2.0, 100.0, 0.0, 0.0};
  RatePidAxis s;
  // P: gain times the error; I: ki * error * dt per loop while integrating
  EXPECT_DOUBLE_EQ(ratePidStep(k, s, 10, 0, context(false, 500), rt), 20);
  EXPECT_DOUBLE_EQ(s.iterm, 0);
  const double out = ratePidStep(k, s, 10, 0, context(true, 500), rt);
  EXPECT_DOUBLE_EQ(s.iterm, 100.0 * 10 * rt.dt_s);
  EXPECT_DOUBLE_EQ(out, 20 + s.iterm);
  // the I term stops at iterm_limit; not integrating resets it
  for (int i = 0; i < 100000; ++i) ratePidStep(k, s, 10, 0, context(true, 1e9), rt);
  EXPECT_DOUBLE_EQ(s.iterm, rt.config.iterm_limit);
  ratePidStep(k, s, 10, 0, context(false, 500), rt);
  EXPECT_DOUBLE_EQ(s.iterm, 0);
  // the sum is clamped
  EXPECT_DOUBLE_EQ(ratePidStep(k, s, 1e6, 0, context(false, 500), rt), 500);
  EXPECT_DOUBLE_EQ(ratePidStep(k, s, -1e6, 0, context(false, 400), rt), -400);
}

TEST(RatePid, DerivativeOnMeasurementAndFeedForwardOnTheSetpoint) {
  const auto& rt = runtime();
  RatePidAxis s;
  const AxisCoefficients d_only{0, 0, 0.5, 0};
  // a gyro step: D opposes the measurement's rise, through both D-term low-passes
  const double d = ratePidStep(d_only, s, 0, 100, context(false, 1e9), rt);
  EXPECT_DOUBLE_EQ(d, -0.5 * rt.dterm_alpha * rt.dterm_lpf2_alpha * 100 * rt.config.loop_hz);
  EXPECT_LT(d, 0);
  EXPECT_LT(rt.dterm_lpf2_alpha, 1);  // the second low-pass is on by default
  // TPA scales D
  RatePidAxis scaled;
  auto half = context(false, 1e9);
  half.d_scale = 0.5;
  EXPECT_DOUBLE_EQ(ratePidStep(d_only, scaled, 0, 100, half, rt), 0.5 * d);
  // a setpoint step alone moves no D term
  RatePidAxis t;
  EXPECT_DOUBLE_EQ(ratePidStep(d_only, t, 100, 0, context(false, 1e9), rt), 0);
  // F: gain times the setpoint's change per second, once; none where the axis takes it elsewhere
  const AxisCoefficients f_only{0, 0, 0, 0.01};
  RatePidAxis u;
  EXPECT_DOUBLE_EQ(ratePidStep(f_only, u, 50, 0, context(false, 1e9), rt),
                   0.01 * 50 * rt.config.loop_hz);
  EXPECT_DOUBLE_EQ(ratePidStep(f_only, u, 50, 0, context(false, 1e9), rt), 0);
  RatePidAxis v;
  EXPECT_DOUBLE_EQ(ratePidStep(f_only, v, 50, 0, context(false, 1e9, false), rt), 0);
}

TEST(RatePid, ItermRelaxHoldsTheITermWhileTheSetpointMovesFast) {
  const auto& rt = runtime();
  ASSERT_GT(rt.relax_alpha, 0);
  const AxisCoefficients i_only{0, 1.0, 0, 0};  // below the I limit throughout
  auto relaxed = context(true, 1e9);
  relaxed.relax_threshold_dps = 8;  // angle mode's
  RatePidAxis with_relax, without;
  // a 100 deg/s setpoint step: its high-pass is far above the threshold, so I rests at first
  for (int i = 0; i < 5; ++i) {
    ratePidStep(i_only, with_relax, 100, 0, relaxed, rt);
    ratePidStep(i_only, without, 100, 0, context(true, 1e9), rt);
  }
  EXPECT_DOUBLE_EQ(with_relax.iterm, 0);
  EXPECT_NEAR(without.iterm, 5 * 1.0 * 100 * rt.dt_s, 1e-9);
  // once the setpoint has settled (15 Hz PT1: a second is many time constants) I winds fully
  for (int i = 0; i < 1000; ++i) ratePidStep(i_only, with_relax, 100, 0, relaxed, rt);
  const double before = with_relax.iterm;
  ratePidStep(i_only, with_relax, 100, 0, relaxed, rt);
  EXPECT_NEAR(with_relax.iterm - before, 1.0 * 100 * rt.dt_s, 1e-6);
}

TEST(RatePid, DMaxRaisesDTowardItsMaximumOnFastGyroChanges) {
  const auto& rt = runtime();
  const AxisCoefficients d_only{0, 0, 0.5, 0};
  auto boosted = context(false, 1e9);
  boosted.d_max_ratio = 40.0 / 30.0;
  RatePidAxis s, plain;
  // a steep gyro ramp (20,000 deg/s^2): D's input is steady, the boost saturates at the ratio
  double d = 0, d_plain = 0;
  for (int i = 1; i <= 400; ++i) {
    d = ratePidStep(d_only, s, 0, 0.02 * i * i, boosted, rt);
    d_plain = ratePidStep(d_only, plain, 0, 0.02 * i * i, context(false, 1e9), rt);
  }
  EXPECT_NEAR(d / d_plain, 40.0 / 30.0, 1e-6);
  // a slow one (20 deg/s^2) leaves D near its base
  RatePidAxis slow, slow_plain;
  for (int i = 1; i <= 400; ++i) {
    d = ratePidStep(d_only, slow, 0, 0.00002 * i * i, boosted, rt);
    d_plain = ratePidStep(d_only, slow_plain, 0, 0.00002 * i * i, context(false, 1e9), rt);
  }
  EXPECT_NEAR(d / d_plain, 1.0, 0.001);
  EXPECT_GT(d / d_plain, 1.0);
}

std::array<std::uint16_t, 8> frame(std::uint16_t throttle, std::uint16_t aux1,
                                   std::uint16_t roll = 1500) {
  return {roll, 1500, throttle, 1500, aux1, 1000, 1000, 1000};
}

TEST(Receiver, InvalidChannelsHoldThenFailAndALostLinkDropsAnArmedQuad) {
  const auto& c = runtime().config;
  RxState rx;
  EXPECT_TRUE(rx.rx_lost);  // power-on: no RC yet
  double t = 1.0;
  auto f = frame(1300, 1800, 1600);
  receiveRcFrame(rx, f.data(), f.size(), t);
  EXPECT_FALSE(updateRx(c, rx, true, t));
  EXPECT_FALSE(rx.rx_lost);
  EXPECT_DOUBLE_EQ(rx.channels[kRoll], 1600);
  EXPECT_DOUBLE_EQ(rx.channels[kThrottle], 1300);  // AETR onto internal order
  // an out-of-range roll holds its last value for invalid_hold_s, then centres
  f = frame(1300, 1800, 2500);
  receiveRcFrame(rx, f.data(), f.size(), t);
  updateRx(c, rx, true, t);
  EXPECT_DOUBLE_EQ(rx.channels[kRoll], 1600);
  receiveRcFrame(rx, f.data(), f.size(), t + c.invalid_hold_s + 0.01);
  updateRx(c, rx, true, t + c.invalid_hold_s + 0.01);
  EXPECT_DOUBLE_EQ(rx.channels[kRoll], 1500);
  EXPECT_TRUE(rx.rx_lost);  // a flight channel failed
  // no frames: lost; throttle low, AUX held; stage 2 begins after the failsafe delay, once
  RxState quiet;
  f = frame(1300, 1800);
  receiveRcFrame(quiet, f.data(), f.size(), t);
  updateRx(c, quiet, true, t);
  const double lost_at = t + c.rx_loss_s + 0.001;
  EXPECT_FALSE(updateRx(c, quiet, true, lost_at));
  EXPECT_TRUE(quiet.rx_lost);
  EXPECT_DOUBLE_EQ(quiet.channels[kThrottle], c.rx_min_us);
  EXPECT_DOUBLE_EQ(quiet.channels[kAux1], 1800);
  EXPECT_FALSE(updateRx(c, quiet, true, lost_at + c.failsafe_delay_s - 0.01));
  EXPECT_TRUE(updateRx(c, quiet, true, lost_at + c.failsafe_delay_s));
  EXPECT_TRUE(quiet.failsafe_stage2);
  // frames again: stage 2 ends after failsafe_recovery_s of valid RC
  const double back = lost_at + 3;
  receiveRcFrame(quiet, f.data(), f.size(), back);
  updateRx(c, quiet, false, back);
  EXPECT_TRUE(quiet.failsafe_stage2);
  receiveRcFrame(quiet, f.data(), f.size(), back + c.failsafe_recovery_s);
  updateRx(c, quiet, false, back + c.failsafe_recovery_s);
  EXPECT_FALSE(quiet.failsafe_stage2);
}

TEST(Arming, BlockersAndTheSwitchLatch) {
  const auto& rt = runtime();
  const auto& c = rt.config;
  RxState rx;
  rx.rx_lost = false;
  rx.rx_good_since_s = 0;
  rx.channels[kThrottle] = 1000;
  ArmingState a;
  const double t = 2.0;
  EXPECT_EQ(armingBlockers(c, rx, a, 1.0, rt.small_angle_cos, t), 0u);
  EXPECT_TRUE(armingBlockers(c, rx, a, 1.0, rt.small_angle_cos, 0.0) & block::kCalibrating);
  EXPECT_TRUE(armingBlockers(c, rx, a, 0.5, rt.small_angle_cos, t) & block::kAngle);
  rx.channels[kThrottle] = 1500;
  EXPECT_TRUE(armingBlockers(c, rx, a, 1.0, rt.small_angle_cos, t) & block::kThrottle);
  a.msp_disabled = true;
  EXPECT_TRUE(armingBlockers(c, rx, a, 1.0, rt.small_angle_cos, t) & block::kMsp);

  ArmingState s;
  // raised while blocked: latched, and it stays latched until lowered
  EXPECT_FALSE(updateArmSwitch(s, block::kThrottle, true));
  EXPECT_TRUE(s.flags & block::kArmSwitch);
  EXPECT_FALSE(updateArmSwitch(s, 0, true));
  EXPECT_FALSE(s.armed);
  EXPECT_FALSE(updateArmSwitch(s, 0, false));
  EXPECT_EQ(s.flags, 0u);
  // a clean rise arms; lowering disarms; both report the change
  EXPECT_TRUE(updateArmSwitch(s, 0, true));
  EXPECT_TRUE(s.armed);
  EXPECT_FALSE(updateArmSwitch(s, block::kThrottle, true));  // armed: blockers do not disarm
  EXPECT_TRUE(s.armed);
  EXPECT_TRUE(updateArmSwitch(s, 0, false));
  EXPECT_FALSE(s.armed);
}

}  // namespace
