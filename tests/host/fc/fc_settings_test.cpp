// What provisioning asks of an INAV FC follows the pilot's [fc] profile.
#include "neatpilot/host/fc/fc_settings.hpp"

#include <gtest/gtest.h>

#include "neatpilot/host/config/config.hpp"

namespace {

hil::InavLevelTune levelOf(const std::vector<std::pair<std::string, std::string>>& sets) {
  host::Config c;
  for (const auto& [key, value] : sets) c.set(key, value, "test");
  const auto tune = host::inavTuneFrom(host::fcSettingsFrom(c));
  EXPECT_TRUE(tune.level.has_value());
  return tune.level.value_or(hil::InavLevelTune{});
}

TEST(InavTuneFrom, AnInavModelPilotAsksForItsYawCurveUnlessItFliesBetaflights) {
  const auto inav = levelOf(
      {{"fc.model", "inav"}, {"fc.inav_yaw_rate_dps", "350"}, {"fc.inav_rc_yaw_expo", "45"}});
  EXPECT_EQ(inav.yaw_rate_decadps, 35);
  EXPECT_EQ(inav.rc_yaw_expo, 45);
  // trained before INAV's yaw curve (the history value 0): the FC's yaw is left alone
  const auto betaflight_yaw = levelOf({{"fc.model", "inav"}, {"fc.inav_yaw_rate_dps", "0"}});
  EXPECT_LT(betaflight_yaw.yaw_rate_decadps, 0);
  EXPECT_LT(betaflight_yaw.rc_yaw_expo, 0);
  EXPECT_EQ(betaflight_yaw.rate_decadps, inav.rate_decadps);
  // a pilot of Betaflight's model sets no level loop on an INAV at all
  host::Config c;
  EXPECT_FALSE(host::inavTuneFrom(host::fcSettingsFrom(c)).level.has_value());
}

}  // namespace
