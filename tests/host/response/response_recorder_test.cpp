// The recorder's check of the FC's mode: a backend that polls the mode reports the one before
// for a few rows after arming (INAV SITL: 8 of 88 rows of a 5 s flight), which is no reason to
// refuse; an FC that flies another mode in most of its armed rows is.
#include <gtest/gtest.h>

#include "../../sim/sim_fixtures.hpp"
#include "neatpilot/host/response/fc_response.hpp"

namespace {

hil::FcMode otherModeAfter(int acro_rows, int angle_rows) {
  const auto model = sim::compileAirframe(simtest::x500Spec(), 0.001);
  const host::StickProgramme programme(host::StickProgrammeSpec{});
  const hil::VirtualFcConfig fc;  // angle mode
  const host::ProgrammePilot pilot(programme, fc, model);
  host::ResponseRecorder recorder(fc, pilot, 256);
  hil::TelemetryRow row{};
  row.armed = true;
  row.mode = hil::FcMode::Acro;
  for (int i = 0; i < acro_rows; ++i) recorder.record(row);
  row.mode = hil::FcMode::Angle;
  for (int i = 0; i < angle_rows; ++i) recorder.record(row);
  return recorder.otherMode();
}

TEST(ResponseRecorder, AFewRowsOfTheModeBeforeDoNotCountMostRowsDo) {
  EXPECT_EQ(otherModeAfter(8, 80), hil::FcMode::Unknown);
  EXPECT_EQ(otherModeAfter(0, 80), hil::FcMode::Unknown);
  EXPECT_EQ(otherModeAfter(81, 80), hil::FcMode::Acro);
  EXPECT_EQ(otherModeAfter(100, 0), hil::FcMode::Acro);
}

}  // namespace
