// neatpilot fc-response: the standard stick programme on one backend, the FC's step and
// frequency response per axis (docs/fc-response.md).
#include <spdlog/spdlog.h>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "cli_common.hpp"
#include "interrupt.hpp"
#include "neatpilot/host/config/sim_config.hpp"
#include "neatpilot/host/episode/episode.hpp"
#include "neatpilot/host/fc/fc_connection.hpp"
#include "neatpilot/host/response/fc_response.hpp"

namespace cli {
namespace {

struct ResponseArgs {
  CommonOptions common;
  FcTargetOptions target;
  std::string mode = "angle";
  std::string axes = "roll,pitch,yaw";
  int repeat = 1;
};

std::vector<host::ResponseAxis> axesFrom(const std::string& text) {
  std::vector<host::ResponseAxis> out;
  std::stringstream in(text);
  std::string name;
  while (std::getline(in, name, ',')) {
    const auto axis = host::responseAxisFromName(name);
    if (!axis) {
      throw host::UsageError("--axes: '" + name + "' is not one of roll, pitch, yaw, throttle");
    }
    if (std::find(out.begin(), out.end(), *axis) != out.end()) {
      throw host::UsageError("--axes: " + name + " is given twice");
    }
    out.push_back(*axis);
  }
  if (out.empty())
    throw host::UsageError("--axes: name at least one of roll, pitch, yaw, throttle");
  return out;
}

ResponseArgs parseResponseArgs(int argc, char** argv) {
  ResponseArgs a;
  po::options_description desc("fc-response options");
  addFlightOptions(desc, a.common, a.target, "seed of the flight's sensor noise, 0 .. 2^64 - 1");
  desc.add_options()("mode", po::value(&a.mode)->default_value("angle"),
                     "the FC's flight mode: angle, or acro (roll and pitch as rates; the pilot "
                     "levels the quad between the parts)")(
      "axes", po::value(&a.axes)->default_value("roll,pitch,yaw"),
      "comma-separated: roll, pitch, yaw, throttle (the stick's share to the motors' mean)")(
      "repeat", po::value(&a.repeat)->default_value(1),
      "play each axis's steps and chirp this many times (1 .. 20) and measure over all of "
      "them: firmware in real time answers a little differently each time");
  parse(argc, argv, desc);
  if (helpShown(a.common,
                "usage: neatpilot fc-response [--fc BACKEND] [--mode angle|acro] [--axes "
                "roll,pitch,yaw,throttle] "
                "[--repeat N] [--seed N] [--json]",
                desc))
    return a;
  if (a.mode != "angle" && a.mode != "acro") {
    throw host::UsageError("--mode: '" + a.mode + "' is neither angle nor acro");
  }
  if (a.repeat < 1 || a.repeat > 20) {
    throw host::UsageError("--repeat: " + std::to_string(a.repeat) + " is not within 1 .. 20");
  }
  return a;
}

void printResponse(const nlohmann::json& j) {
  std::cout << "fc-response on " << j["fc"].get<std::string>() << ", "
            << j["mode"].get<std::string>() << " mode\n";
  for (const auto& [axis, r] : j["axes"].items()) {
    const auto& s = r["step"];
    std::cout << std::fixed << std::setprecision(1) << "\n"
              << axis << " (" << r["unit"].get<std::string>() << ")  step: delay "
              << s["delay_ms"].get<double>() << " ms, rise " << s["rise_ms"].get<double>()
              << " ms, overshoot " << s["overshoot_pct"].get<double>() << " %, settle "
              << s["settle_ms"].get<double>() << " ms\n"
              << "     Hz   gain dB  phase deg  coherence\n";
    for (const auto& p : r["frequency_response"]) {
      std::cout << std::setw(7) << std::setprecision(1) << p["hz"].get<double>() << std::setw(10)
                << std::setprecision(2) << p["gain_db"].get<double>() << std::setw(11)
                << std::setprecision(1) << p["phase_deg"].get<double>() << std::setw(11)
                << std::setprecision(3) << p["coherence"].get<double>() << "\n";
    }
  }
}

}  // namespace

int runFcResponse(int argc, char** argv) {
  const auto a = parseResponseArgs(argc, argv);
  if (a.common.help) return 0;
  auto config = setUp(a.common);
  config.set("fc.mode", a.mode, "--mode");
  const auto address = host::parseFcAddress(a.target.fc);
  // the programme's sticks go through the curve of the FC it measures
  host::resolveFcModel(config, {address});
  host::StickProgrammeSpec spec;
  spec.axes = axesFrom(a.axes);
  spec.repeats = a.repeat;
  spec.acro = a.mode == "acro";
  const host::StickProgramme programme(spec);
  // a hover held at the start pose until armed, no airframe spread: the FC alone is measured;
  // a row every physics step, or every few where that is above telemetry's 1 kHz
  const double dt_s = config.getDouble("sim.dt_s");
  const double rate_hz = 1.0 / (dt_s * std::ceil(0.001 / dt_s - 1e-9));
  for (const auto& [key, value] :
       {std::pair<const char*, std::string>{"task.kind", "hover"},
        {"scenario.start_z_m", "1.5"},
        {"scenario.target_x_m", "0"},
        {"scenario.target_y_m", "0"},
        {"scenario.target_z_m", "1.5"},
        {"randomize.enabled", "false"},
        {"scenario.duration_s", host::shortestText(programme.duration_s())},
        {"scenario.telemetry_hz", host::shortestText(rate_hz)}}) {
    config.set(key, value, "fc-response");
  }
  const auto conditions = host::episodeConditionsFrom(config);
  const auto fc = host::fcConfigFrom(config);
  auto conn = host::openFc(address, config, a.target.provision, &interruptFlag());
  host::EpisodeFlier flier(conditions, *conn);
  host::ProgrammePilot pilot(programme, fc, conditions.model);
  host::ResponseRecorder recorder(
      fc, pilot, static_cast<std::size_t>(std::ceil(programme.duration_s() * rate_hz)) + 16);
  spdlog::info("fc-response: {} s of stick programme on {}", programme.duration_s(),
               flier.backend().describe());
  const auto outcome =
      flier.fly(pilot, a.target.seed, &recorder, &interruptFlag(), a.target.armRefusal());
  const auto& session = outcome.session;
  if (session.end == hil::SessionEnd::Interrupted) return 130;
  if (session.end != hil::SessionEnd::Completed) {
    std::cerr << "neatpilot fc-response: the flight ended after " << session.flown_s << " s ("
              << hil::sessionEndName(session.end)
              << (session.reason.empty() ? "" : ": " + session.reason) << ")\n";
    return 1;
  }
  if (recorder.otherMode() != hil::FcMode::Unknown) {
    std::cerr << "neatpilot fc-response: the FC flew in " << hil::fcModeName(recorder.otherMode())
              << " mode, not " << a.mode
              << " (a mode range on a switch neatpilot does not move? ANGLE belongs on AUX1 "
                 "1700..2100 us for angle mode, nowhere for acro)\n";
    return 1;
  }
  const auto axes = host::analyseResponse(programme, recorder.samples());
  const auto j = host::responseJson(flier.backend().describe(), a.mode, axes);
  if (a.common.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    printResponse(j);
  }
  return 0;
}

}  // namespace cli
