#include "neatpilot/host/fc/fc_settings.hpp"

#include <chrono>
#include <cmath>
#include <vector>

#include "neatpilot/hil/fc/fc_tune.hpp"
#include "neatpilot/host/config/settings_binding.hpp"
#include "neatpilot/host/config/sim_config.hpp"

namespace host {
namespace {

constexpr FieldSetting<FcSettings> kFcSettingFields[] = {
    {"msp.timeout_ms", &FcSettings::msp_timeout_ms, 1, 10000, "ms",
     "how long to wait for each reply (a USB FC answers in 3..15 ms)"},
    {"msp.retries", &FcSettings::msp_retries, 0, 10, "",
     "extra attempts after a request got no reply"},
    {"msp.version", &FcSettings::msp_version, 1, 2, "",
     "MSP framing for commands below 255 (commands above always use v2)"},
    {"serial.baud", &FcSettings::serial_baud, 1200, 4000000, "baud",
     "serial line rate for serial: backends (USB VCP boards ignore it)"},
    {"hitl.gps", &FcSettings::hitl_gps,
     "a GPS fix from truth in every MSP_SIMULATOR frame (INAV's GPS modes need it; on by itself "
     "for an on-board pilot with position inputs)"},
    {"hitl.acc_lpf_hz", &FcSettings::hitl_acc_lpf_hz, 0, 500, "Hz",
     "real INAV: low-pass on the HITL accelerometer, as INAV's acc_lpf_hz applies to a board's own "
     "and skips for HITL (0 = off; the virtual FC filters its own)"},
    {"hitl.lockstep", &FcSettings::hitl_lockstep,
     "serial: and tcp: FCs run one loop per MSP_SIMULATOR frame and power up afresh for each "
     "episode (neatpilot vfc --lockstep only): a bench run equals the loopback's"},
    {"hitl.period_ms", &FcSettings::hitl_period_ms, 1, 100, "ms",
     "exchange period with a real-time FC (USB INAV, the vfc device): 10 ms = 100 Hz"},
    {"sitl.inav_period_ms", &FcSettings::sitl_inav_period_ms, 1, 100, "ms",
     "INAV SITL (--fc inav-sitl) exchange period: 2 ms = 500 Hz; INAV's rate loop runs on the HITL "
     "gyro as it arrives, and at 100 Hz an x500 wobbles by 10 degrees"},
    {"sitl.fresh_each_episode", &FcSettings::sitl_fresh_each_episode,
     "every episode meets a SITL fresh from power-on, as on the loopback: --fc inav-sitl reboots "
     "INAV over MSP, and a Betaflight SITL that neatpilot started is started again (INAV carries "
     "its estimator's state from one flight to the next)"},
    {"sitl.keep_eeprom", &FcSettings::sitl_keep_eeprom,
     "a started SITL keeps its eeprom between runs (under ~/.local/state/neatpilot) instead of a "
     "fresh one each time"},
    {"sitl.speed", &FcSettings::sitl_speed, 0.1, 50, "x real time",
     "Betaflight SITL: its clock follows our timestamps, so it can fly faster than real time when "
     "both processes keep up (see fly's x_realtime)"},
};

}  // namespace

void appendFcSettings(std::vector<SettingSpec>& out) {
  appendFieldSettings<FcSettings>(kFcSettingFields, out);
}

FcSettings fcSettingsFrom(const Config& c) {
  FcSettings s;
  bindFields<FcSettings>(c, kFcSettingFields, s);
  s.virtual_fc = fcConfigFrom(c);
  s.sitl_binary = c.getString("sitl.binary");
  return s;
}

msp::ClientOptions clientOptionsFrom(const FcSettings& s, const std::atomic<bool>* stop) {
  msp::ClientOptions o;
  o.stop = stop;
  o.timeout = std::chrono::milliseconds(s.msp_timeout_ms);
  o.retries = s.msp_retries;
  o.version = s.msp_version == 2 ? msp::Version::V2 : msp::Version::V1;
  return o;
}

hil::InavTune inavTuneFrom(const FcSettings& s) {
  hil::InavTune t;
  t.shared = hil::tuneOf(s.virtual_fc);
  t.gps = s.hitl_gps;
  // a pilot of INAV's angle mode meets the level loop it was trained on
  if (s.virtual_fc.model == hil::FcModel::Inav) {
    const auto& c = s.virtual_fc;
    // INAV's yaw curve only for a pilot trained on it (fc.inav_yaw_rate_dps above 0)
    const bool inav_yaw = c.inav_yaw_rate_dps > 0;
    t.level =
        hil::InavLevelTune{static_cast<int>(std::lround(c.inav_level_p)),
                           static_cast<int>(std::lround(c.inav_level_lpf_hz)),
                           static_cast<int>(std::lround(c.inav_rc_expo)),
                           static_cast<int>(std::lround(c.inav_max_rate_dps / 10)),
                           inav_yaw ? static_cast<int>(std::lround(c.inav_yaw_rate_dps / 10)) : -1,
                           inav_yaw ? static_cast<int>(std::lround(c.inav_rc_yaw_expo)) : -1};
  }
  return t;
}

}  // namespace host
