#include "neatpilot/hil/backends/loopback_backend.hpp"

#include <cmath>
#include <string>

#include "neatpilot/sim/units.hpp"

namespace hil {

InavHitlOptions LoopbackBackend::loopbackOptions(InavHitlOptions o, double period_s) {
  o.lockstep = true;
  o.period_s = period_s;
  o.client.measure_rtt = false;  // no clock reads: in lockstep time is the step count
  o.client.stop = nullptr;
  return o;
}

LoopbackBackend::LoopbackBackend(const VirtualFcConfig& config, InavHitlOptions options)
    : runtime_(compileFcConfig(config)),
      fc_(runtime_, true),
      link_(fc_),
      inav_(link_, loopbackOptions(std::move(options), runtime_.dt_s)) {}

void LoopbackBackend::start() {
  fc_.reboot();
  inav_.start();
}

FcFirmware LoopbackBackend::firmwareIdentity() const {
  const auto& c = runtime_.config;
  const auto i = [](double v) { return std::to_string(std::lround(v)); };
  const auto axes = [&](auto&& part) { return i(part(0)) + "," + i(part(1)) + "," + i(part(2)); };
  FcFirmware f;
  // the version Betaflight's readers key their units on: the release the virtual FC models
  f.revision = "Betaflight 2025.12.0 (neatpilot) VIRTUAL_FC";
  f.board = std::string("neatpilot virtual FC, ") +
            (c.model == FcModel::Inav ? "INAV 9 model" : "Betaflight 2025.12 model");
  auto& s = f.settings;
  s.emplace_back("rollPID", i(c.pid[0].p) + "," + i(c.pid[0].i) + "," + i(c.pid[0].d));
  s.emplace_back("pitchPID", i(c.pid[1].p) + "," + i(c.pid[1].i) + "," + i(c.pid[1].d));
  s.emplace_back("yawPID", i(c.pid[2].p) + "," + i(c.pid[2].i) + "," + i(c.pid[2].d));
  s.emplace_back("levelPID", i(c.level_p) + ",0,0");
  s.emplace_back("ff_weight", axes([&](int a) { return c.pid[a].f; }));
  s.emplace_back("d_max", axes([&](int a) { return c.d_max[a]; }));
  s.emplace_back("rates_type", "3");  // ACTUAL
  s.emplace_back("rc_rates", axes([&](int a) { return c.rates[a].rc_rate; }));
  s.emplace_back("rc_expo", axes([&](int a) { return c.rates[a].expo; }));
  s.emplace_back("rates", axes([&](int a) { return c.rates[a].super_rate; }));
  s.emplace_back("gyro_lpf1_static_hz", i(c.gyro_lpf_hz));
  s.emplace_back("gyro_lpf1_dyn_hz", i(c.gyro_lpf_hz) + "," + i(c.gyro_lpf_dyn_max_hz));
  s.emplace_back("gyro_lpf2_static_hz", i(c.gyro_lpf2_hz));
  s.emplace_back("dterm_lpf1_static_hz", i(c.dterm_lpf_hz));
  s.emplace_back("dterm_lpf1_dyn_hz", i(c.dterm_lpf_hz) + "," + i(c.dterm_lpf_dyn_max_hz));
  s.emplace_back("dterm_lpf2_static_hz", i(c.dterm_lpf2_hz));
  s.emplace_back("tpa_rate", i(c.tpa_rate));
  s.emplace_back("tpa_breakpoint", std::to_string(c.tpa_breakpoint_us));
  s.emplace_back("pidsum_limit", i(c.pidsum_limit));
  s.emplace_back("pidsum_limit_yaw", i(c.pidsum_limit_yaw));
  s.emplace_back("dshot_idle_value", i(c.motor_idle * 10000));
  s.emplace_back("angle_limit", i(c.angle_limit_deg));
  return f;
}

const FcLoopDetail* LoopbackBackend::loopDetail() {
  const auto& core = fc_.core();
  const auto& st = core.state();
  const auto& ch = core.channels();
  detail_.rc_aetr_us = {ch[kRoll], ch[kPitch], ch[kThrottle], ch[kYaw]};
  detail_.setpoint_dps = st.setpoint_dps;
  detail_.mixer_throttle = st.mixer_in.throttle;
  const bool inav = runtime_.inav_rate_loop;
  for (std::size_t a = 0; a < 3; ++a) {
    detail_.pid[a] =
        inav ? std::array<double, 4>{st.inav_pid[a].p, st.inav_pid[a].iterm, st.inav_pid[a].d,
                                     st.inav_pid[a].cd}
             : std::array<double, 4>{st.pid[a].p, st.pid[a].iterm, st.pid[a].d, st.pid[a].f};
  }
  detail_.gyro_filtered_radps =
      inav ? sim::Vec3{st.inav_gyro[0].main, st.inav_gyro[1].main, st.inav_gyro[2].main} *
                 sim::kDegToRad
           : st.gyro_lpf[1];
  return &detail_;
}

}  // namespace hil
