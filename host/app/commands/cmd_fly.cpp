#include <spdlog/spdlog.h>

#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "cli_common.hpp"
#include "interrupt.hpp"
#include "neatpilot/host/config/sim_config.hpp"
#include "neatpilot/host/episode/episode.hpp"
#include "neatpilot/host/episode/telemetry_csv.hpp"
#include "neatpilot/host/fc/fc_address.hpp"
#include "neatpilot/host/fc/fc_connection.hpp"
#include "neatpilot/host/tasks/task_spec.hpp"
#include "pilots/pilot_choice.hpp"
#include "pilots/pilot_config.hpp"

namespace cli {
namespace {

nlohmann::json summary(const host::EpisodeOutcome& o, const std::string& fc,
                       const std::string& airframe, const msp::ClientStats& link,
                       std::uint64_t missed_replies) {
  const auto& r = o.session;
  const auto& e = r.events;
  return {{"fc", fc},
          {"airframe", airframe},
          {"end", hil::sessionEndName(r.end)},
          {"reason", r.reason},
          {"flown_s", r.flown_s},
          {"wall_s", r.wall_s},
          {"x_realtime", r.wall_s > 0 ? r.flown_s / r.wall_s : 0.0},
          {"armed", r.was_armed},
          {"events",
           {{"ground_touchdowns", e.ground_touchdowns},
            {"boundary_exits", e.boundary_exits},
            {"deflection_events", e.deflection_events},
            {"alignment_events", e.alignment_events},
            {"max_tilt_deg", e.max_tilt_deg},
            {"max_impact_speed_mps", e.max_impact_speed_mps},
            {"mean_distance_after_takeoff_m", o.fitness.mean_distance_m},
            {"max_distance_after_takeoff_m", o.fitness.max_distance_m},
            {"final_distance_m", o.fitness.final_distance_m}}},
          {"link",
           {{"exchanges", r.fc_exchanges},
            {"exchange_hz", r.exchange_hz},
            {"latency_ms", r.exchange_latency_ms},
            {"jitter_ms", r.exchange_jitter_ms},
            {"requests", link.requests},
            {"timeouts", link.timeouts},
            {"error_replies", link.error_replies},
            {"missed_replies", missed_replies}}}};
}

// the FC's attitude and altitude estimates against the truth, for a backend that reads them
nlohmann::json estimatesJson(const hil::EstimateAgreement& a, double banked_deg) {
  nlohmann::json j;
  if (a.attitude_samples) {
    j["attitude"] = {{"samples", a.attitude_samples},
                     {"error_mean_deg", a.attitude_error_mean_deg},
                     {"error_max_deg", a.attitude_error_max_deg},
                     {"max_true_tilt_deg", a.max_true_tilt_deg},
                     {"banked_deg", banked_deg},
                     {"banked_samples", a.banked_samples},
                     {"banked_error_max_deg", a.banked_error_max_deg}};
  }
  if (a.altitude_samples) {
    j["altitude"] = {{"samples", a.altitude_samples},
                     {"error_mean_m", a.altitude_error_mean_m},
                     {"error_max_m", a.altitude_error_max_m}};
  }
  return j;
}

}  // namespace

int runFly(int argc, char** argv) {
  CommonOptions common;
  std::string fc = "loopback", pilot_name = "baseline", telemetry_path;
  double duration = 0;
  // read as text: episode seeds span all 64 bits, and the number parser would wrap "-1"
  std::string seed_text = "1";
  bool provision = false, props_off = false, accept_edited = false;
  ProfileOptions profile;
  po::options_description desc("fly options");
  addCommonOptions(desc, common);
  addSitlOption(desc, common);
  addProfileOptions(desc, profile);
  desc.add_options()("fc", po::value(&fc)->default_value("loopback"), host::kFcForms)(
      "pilot", po::value(&pilot_name)->default_value("baseline"),
      "baseline, genome:FILE (a champion.json of train), exported:DIR (neatpilot export) or "
      "firmware (the network built into the FC by neatpilot firmware build)")(
      "duration", po::value(&duration), "seconds to fly (default scenario.duration_s)")(
      "seed", po::value(&seed_text)->default_value("1"),
      "seed of the episode's randomness, 0 .. 2^64 - 1")("telemetry", po::value(&telemetry_path),
                                                         "write telemetry rows to this CSV file")(
      "provision", po::bool_switch(&provision), "set a missing ARM range on the FC over MSP")(
      "props-off", po::bool_switch(&props_off),
      "confirm the propellers are off: needed to arm a real FC")(
      "accept-edited-export", po::bool_switch(&accept_edited),
      "fly an exported:DIR whose C differs from what export wrote (you changed it on purpose)");
  const auto vm = parse(argc, argv, desc);
  if (common.help) {
    printHelp(
        "usage: neatpilot fly [--fc BACKEND] [--pilot baseline|genome:FILE|exported:DIR] "
        "[--duration S] [--seed N] [--telemetry FILE] [--json]",
        desc);
    return 0;
  }
  // the arm switch goes up 0.8 s after the start: a shorter flight could never arm
  requireGiven(vm, "duration", std::isfinite(duration) && duration >= 1,
               "a number of seconds, at least 1 (arming takes about a second)");
  const std::uint64_t seed = parseSeed(seed_text);
  auto config = setUpForPilot(common, profile, pilotFileOf(pilot_name));
  if (duration > 0) config.set("scenario.duration_s", shortest(duration), "--duration");
  auto choice = choosePilot(pilot_name, fc, config, accept_edited);
  auto conditions = host::episodeConditionsFrom(config);
  conditions.session.compare_estimates = true;
  const auto& spec = conditions.session;
  const auto address = host::parseFcAddress(fc);
  auto conn = host::openFc(address, config, provision, &interruptFlag());
  refuseFirmwarePilotOnVirtualFc(choice, *conn, config);
  host::EpisodeFlier flier(conditions, *conn);
  flier.setOnboardPilot(choice.onboard.get(), choice.onboard_every);
  auto& backend = flier.backend();
  std::unique_ptr<host::TelemetryCsv> telemetry;
  if (!telemetry_path.empty()) telemetry = std::make_unique<host::TelemetryCsv>(telemetry_path);
  auto pilot = choice.make();
  spdlog::info("fly: {} with the {} pilot on {}, {} s", conditions.model.spec.name, pilot_name,
               backend.describe(), spec.duration_s);
  const auto outcome =
      flier.fly(*pilot, seed, telemetry.get(), &interruptFlag(),
                props_off ? nullptr : "remove the propellers, then run again with --props-off");
  const auto& result = outcome.session;
  if (telemetry) telemetry->finish();
  const auto& fitness = outcome.fitness;
  const auto& model = flier.lastModel();
  auto j = summary(outcome, backend.describe(), model.spec.name, backend.linkStats(),
                   backend.missedReplies());
  j["pilot"] = pilot_name;
  if (const auto est = estimatesJson(result.estimates, spec.banked_deg); !est.is_null()) {
    j["fc_estimates"] = est;
  }
  if (const double x = j["x_realtime"].get<double>();
      !backend.lockstep() && result.flown_s > 1 && x < 0.95 * backend.speed()) {
    // only a SITL runs faster than real time; a board or a vfc device at 1x fell behind because
    // this machine or the link was too slow
    if (backend.speed() > 1) {
      spdlog::warn(
          "fly: the host kept {:.2f}x real time of the {:.2f}x asked, so the FC's clock ran "
          "ahead of the physics; lower sitl.speed",
          x, backend.speed());
    } else {
      spdlog::warn(
          "fly: the host kept {:.2f}x real time, so the FC's clock ran ahead of the physics; "
          "a busy machine or a slow link (see the round trip in link)",
          x);
    }
  }
  if (result.end == hil::SessionEnd::FcDisarmed) j["fc_disarm_reason"] = result.reason;
  nlohmann::json terms;
  for (std::size_t k = 0; k < fitness.term_names.size(); ++k) {
    terms[std::string(fitness.term_names[k])] = fitness.terms[k];
  }
  nlohmann::json task_measures;
  for (const auto& m : flier.task().measures()) task_measures[std::string(m.name)] = m.value;
  j["task"] = {{"kind", host::taskName(conditions.task)},
               {"succeeded", fitness.succeeded},
               {"measures", task_measures}};
  j["fitness"] = {{"total", fitness.total}, {"succeeded", fitness.succeeded}, {"terms", terms}};
  if (common.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    const auto& e = result.events;
    std::cout << "flight     " << j["end"].get<std::string>() << " after " << result.flown_s
              << " s (" << j["x_realtime"].get<double>() << "x real time)"
              << (result.was_armed ? "" : ", never armed") << "\n"
              << "task       " << host::taskName(conditions.task)
              << (fitness.succeeded ? ", succeeded" : ", not succeeded") << ";";
    for (const auto& m : flier.task().measures()) std::cout << " " << m.name << " " << m.value;
    std::cout << "\n"
              << "target     mean " << fitness.mean_distance_m << " m, max "
              << fitness.max_distance_m << " m from the target after takeoff\n"
              << "events     " << e.ground_touchdowns << " touchdowns, " << e.boundary_exits
              << " boundary exits, " << e.deflection_events << " deflections, "
              << e.alignment_events << " alignment, max tilt " << e.max_tilt_deg << " deg\n";
    if (!backend.lockstep()) {
      std::cout << "link       " << result.exchange_hz << " Hz exchanges, "
                << result.exchange_latency_ms << " ms latency, " << result.exchange_jitter_ms
                << " ms jitter\n";
    }
    if (const auto& a = result.estimates; a.attitude_samples) {
      std::cout << "estimates  FC attitude off the truth by " << a.attitude_error_mean_deg
                << " deg on average, " << a.attitude_error_max_deg << " at most (true tilt up to "
                << a.max_true_tilt_deg << " deg)";
      if (a.altitude_samples)
        std::cout << "; altitude by " << a.altitude_error_max_m << " m at most";
      std::cout << "\n";
    }
    std::cout << "fitness    " << fitness.total << " =";
    for (std::size_t k = 0; k < fitness.term_names.size(); ++k) {
      std::cout << (k ? " + " : " ") << fitness.terms[k];
    }
    std::cout << "\n";
    if (telemetry)
      std::cout << "telemetry  " << telemetry_path << " (" << telemetry->rows() << " rows)\n";
  }
  const bool failed = result.end == hil::SessionEnd::LinkLost ||
                      result.end == hil::SessionEnd::NotArmed ||
                      result.end == hil::SessionEnd::FcDisarmed;
  if (failed && conn->sitl) conn->sitl->keepLog();
  if (result.end == hil::SessionEnd::LinkLost) {
    std::cerr << "neatpilot fly: " << result.reason << (telemetry ? " (telemetry kept)" : "")
              << "\n";
    return 1;
  }
  if (result.end == hil::SessionEnd::NotArmed) {
    std::cerr << "neatpilot fly: " << backend.describe() << ": " << result.reason
              << " (run fc-info to see what blocks arming)\n";
    return 1;
  }
  if (result.end == hil::SessionEnd::FcDisarmed) {
    std::cerr << "neatpilot fly: " << backend.describe() << " disarmed during the flight after "
              << result.flown_s << " s: " << result.reason << "\n";
    return 1;
  }
  if (result.end == hil::SessionEnd::Interrupted) return 130;
  return 0;
}

}  // namespace cli
