#include <gtest/gtest.h>

#include "neatpilot/msp/fc_flags.hpp"

namespace {

using Names = std::vector<std::string>;

TEST(FcFlags, FamilyFromVariant) {
  EXPECT_EQ(msp::familyFromVariant("BTFL"), msp::FcFamily::Betaflight);
  EXPECT_EQ(msp::familyFromVariant("INAV"), msp::FcFamily::Inav);
  EXPECT_EQ(msp::familyFromVariant("ARDU"), msp::FcFamily::Unknown);
}

TEST(FcFlags, BetaflightMasterNames) {
  const std::uint32_t flags = (1u << 1) | (1u << 9) | (1u << 20) | (1u << 29);
  EXPECT_EQ(msp::betaflightArmingDisableNames(flags, 30),
            (Names{"FAILSAFE", "BOOT_GRACE_TIME", "DSHOT_TELEM", "ARM_SWITCH"}));
}

TEST(FcFlags, BetaflightOlderCountKeepsArmSwitchLast) {
  // 4.5 reports 26 flags: bit 25 is ARM_SWITCH there, not CRASHFLIP
  EXPECT_EQ(msp::betaflightArmingDisableNames((1u << 24) | (1u << 25), 26),
            (Names{"MOTOR_PROTOCOL", "ARM_SWITCH"}));
}

TEST(FcFlags, InavStateAndBlockers) {
  const std::uint32_t flags = msp::kInavSimulatorModeHitl | (1u << 9) | (1u << 18);
  EXPECT_EQ(msp::inavArmingFlagNames(flags),
            (Names{"SIMULATOR_MODE_HITL", "SENSORS_CALIBRATING", "RC_LINK"}));
  EXPECT_EQ(msp::inavArmingBlockers(flags), (1u << 9) | (1u << 18));
  EXPECT_EQ(msp::inavArmingBlockers(msp::kInavArmed), 0u);
}

TEST(FcFlags, SensorNamesDifferByFamily) {
  EXPECT_EQ(msp::sensorNames(msp::FcFamily::Betaflight, 0x21), (Names{"ACC", "GYRO"}));
  EXPECT_EQ(msp::sensorNames(msp::FcFamily::Inav, 0x21), (Names{"ACC", "OPFLOW"}));
}

}  // namespace
