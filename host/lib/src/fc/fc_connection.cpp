#include "neatpilot/host/fc/fc_connection.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <spdlog/spdlog.h>

#include "neatpilot/host/fc/inav_sitl.hpp"

namespace host {

namespace {
constexpr std::chrono::milliseconds kLockstepReplyTimeout{10000};
}  // namespace

std::unique_ptr<FcConnection> openFc(const FcAddress& address, const Config& config, bool provision,
                                     const std::atomic<bool>* stop) {
  return openFc(address, fcSettingsFrom(config), provision, stop);
}

std::unique_ptr<FcConnection> openFc(const FcAddress& address, const FcSettings& settings,
                                     bool provision, const std::atomic<bool>* stop) {
  auto c = std::make_unique<FcConnection>();
  if (const auto managed = managedSitlFor(address, settings, stop)) {
    c->sitl = std::make_unique<ManagedSitl>(*managed);
  }
  hil::InavHitlOptions o;
  o.provision = provision;
  o.client = clientOptionsFrom(settings, stop);
  o.send_gps = settings.hitl_gps;
  o.inav_acc_lpf_hz = settings.hitl_acc_lpf_hz;
  o.tune = inavTuneFrom(settings);
  o.notice = [](const std::string& text) { spdlog::info("{}", text); };
  switch (address.kind) {
    case FcAddress::Kind::Loopback: {
      auto loopback = std::make_unique<hil::LoopbackBackend>(settings.virtual_fc, o);
      c->loopback = loopback.get();
      c->backend = std::move(loopback);
      return c;
    }
    case FcAddress::Kind::InavSitl:
      c->provisioned = prepareInavSitl(address, settings, stop);
      if (!c->provisioned.empty()) {
        std::string list;
        for (const auto& item : c->provisioned) list += (list.empty() ? "" : ", ") + item;
        spdlog::info("{}: set {} and saved; the SITL rebooted with them", address.text, list);
      }
      c->transport = openMspTransport(address, settings);
      o.lockstep = false;
      o.reboot_sitl_each_start = settings.sitl_fresh_each_episode;
      o.period_s = settings.sitl_inav_period_ms / 1000.0;
      break;
    case FcAddress::Kind::Serial:
    case FcAddress::Kind::Tcp:
      c->transport = openMspTransport(address, settings);
      o.lockstep = settings.hitl_lockstep;
      if (o.lockstep) {
        // as the loopback: one exchange per FC loop, no clock, a fresh FC each episode
        o.reboot_each_start = true;
        o.period_s = 1.0 / settings.virtual_fc.loop_hz;
        o.client.measure_rtt = false;
        // a resent MSP_SIMULATOR would run the device's FC loop twice and fork the flight from
        // the loopback's, so wait instead of retrying: with no clock, a late answer costs only
        // time (a device starved by a loaded machine answers late, not never)
        o.client.retries = 0;
        o.client.timeout = std::max(o.client.timeout, kLockstepReplyTimeout);
      } else {
        o.period_s = settings.hitl_period_ms / 1000.0;
      }
      break;
    case FcAddress::Kind::BetaflightSitl: {
      hil::BetaflightSitlOptions b;
      b.host = address.host;
      b.client = o.client;
      b.speed = settings.sitl_speed;
      // the pilot was trained with the virtual FC's angle limit; Betaflight's default is 60
      b.tune = o.tune.shared;
      b.notice = o.notice;
      if (c->sitl) b.restart_sitl = [sitl = c->sitl.get()] { sitl->restart(); };
      b.restart_each_start = settings.sitl_fresh_each_episode;
      c->backend = std::make_unique<hil::BetaflightSitlBackend>(b);
      return c;
    }
  }
  c->backend = std::make_unique<hil::InavHitlBackend>(*c->transport, o);
  return c;
}

}  // namespace host
