#include "neatpilot/host/fc/fc_connection.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <spdlog/spdlog.h>

#include "neatpilot/host/config/sim_config.hpp"
#include "neatpilot/host/fc/inav_sitl.hpp"

namespace host {

namespace {
constexpr std::chrono::milliseconds kLockstepReplyTimeout{10000};
}  // namespace

std::unique_ptr<FcConnection> openFc(const FcAddress& address, const Config& config, bool provision,
                                     const std::atomic<bool>* stop) {
  auto c = std::make_unique<FcConnection>();
  if (const auto managed = managedSitlFor(address, config, stop)) {
    c->sitl = std::make_unique<ManagedSitl>(*managed);
  }
  hil::InavHitlOptions o;
  o.provision = provision;
  o.client = clientOptionsFrom(config, stop);
  o.send_gps = config.getBool("hitl.gps");
  o.inav_acc_lpf_hz = config.getDouble("hitl.acc_lpf_hz");
  o.tune = inavTuneFrom(config);
  o.notice = [](const std::string& text) { spdlog::info("{}", text); };
  switch (address.kind) {
    case FcAddress::Kind::Loopback: {
      auto loopback = std::make_unique<hil::LoopbackBackend>(fcConfigFrom(config), o);
      c->loopback = loopback.get();
      c->backend = std::move(loopback);
      return c;
    }
    case FcAddress::Kind::InavSitl:
      c->provisioned = prepareInavSitl(address, config, stop);
      c->transport = openMspTransport(address, config);
      o.lockstep = false;
      o.period_s = config.getDouble("sitl.inav_period_ms") / 1000.0;
      break;
    case FcAddress::Kind::Serial:
    case FcAddress::Kind::Tcp:
      c->transport = openMspTransport(address, config);
      o.lockstep = config.getBool("hitl.lockstep");
      if (o.lockstep) {
        // as the loopback: one exchange per FC loop, no clock, a fresh FC each episode
        o.reboot_each_start = true;
        o.period_s = 1.0 / config.getDouble("fc.loop_hz");
        o.client.measure_rtt = false;
        // a resent MSP_SIMULATOR would run the device's FC loop twice and fork the flight from
        // the loopback's, so wait instead of retrying: with no clock, a late answer costs only
        // time (a device starved by a loaded machine answers late, not never)
        o.client.retries = 0;
        o.client.timeout = std::max(o.client.timeout, kLockstepReplyTimeout);
      } else {
        o.period_s = config.getDouble("hitl.period_ms") / 1000.0;
      }
      break;
    case FcAddress::Kind::BetaflightSitl: {
      hil::BetaflightSitlOptions b;
      b.host = address.host;
      b.client = o.client;
      b.speed = config.getDouble("sitl.speed");
      // the pilot was trained with the virtual FC's angle limit; Betaflight's default is 60
      b.angle_limit_deg = static_cast<int>(std::lround(config.getDouble("fc.angle_limit_deg")));
      b.notice = o.notice;
      if (c->sitl) b.restart_sitl = [sitl = c->sitl.get()] { sitl->restart(); };
      c->backend = std::make_unique<hil::BetaflightSitlBackend>(b);
      return c;
    }
  }
  c->backend = std::make_unique<hil::InavHitlBackend>(*c->transport, o);
  return c;
}

}  // namespace host
