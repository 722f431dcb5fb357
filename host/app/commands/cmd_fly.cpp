#include <spdlog/spdlog.h>

#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "cli_common.hpp"
#include "interrupt.hpp"
#include "neatpilot/host/config/sim_config.hpp"
#include "neatpilot/host/episode/episode.hpp"
#include "neatpilot/host/episode/flight_log.hpp"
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

struct FlyArgs {
  CommonOptions common;
  FcTargetOptions target;
  std::string pilot_name = "baseline", telemetry_path, blackbox_path, blackbox_csv_path;
  double duration = 0;
  bool accept_edited = false;
  ProfileOptions profile;
};

FlyArgs parseFlyArgs(int argc, char** argv) {
  FlyArgs a;
  po::options_description desc("fly options");
  addFlightOptions(desc, a.common, a.target, "seed of the episode's randomness, 0 .. 2^64 - 1");
  addProfileOptions(desc, a.profile);
  desc.add_options()(
      "pilot", po::value(&a.pilot_name)->default_value("baseline"),
      "baseline, genome:FILE (a champion.json of train), exported:DIR (neatpilot export) or "
      "firmware (the network built into the FC by neatpilot firmware build)")(
      "duration", po::value(&a.duration), "seconds to fly (default scenario.duration_s)")(
      "telemetry", po::value(&a.telemetry_path), "write telemetry rows to this CSV file")(
      "blackbox", po::value(&a.blackbox_path),
      "write the flight as a Betaflight blackbox log (.bbl) that Blackbox Explorer and "
      "blackbox_decode read: every FC loop (blackbox.rate_denom)")(
      "blackbox-csv", po::value(&a.blackbox_csv_path),
      "with --blackbox: also the CSV blackbox_decode would print for it, before rounding")(
      "accept-edited-export", po::bool_switch(&a.accept_edited),
      "fly an exported:DIR whose C differs from what export wrote (you changed it on purpose)");
  const auto vm = parse(argc, argv, desc);
  if (helpShown(a.common,
                "usage: neatpilot fly [--fc BACKEND] [--pilot baseline|genome:FILE|exported:DIR] "
                "[--duration S] [--seed N] [--telemetry FILE] [--blackbox FILE.bbl "
                "[--blackbox-csv FILE]] [--json]",
                desc))
    return a;
  // the arm switch goes up 0.8 s after the start: a shorter flight could never arm
  requireGiven(vm, "duration", std::isfinite(a.duration) && a.duration >= 1,
               "a number of seconds, at least 1 (arming takes about a second)");
  if (!a.blackbox_csv_path.empty() && a.blackbox_path.empty()) {
    throw host::UsageError("--blackbox-csv goes with --blackbox FILE (the log it describes)");
  }
  return a;
}

// a real-time flight whose host could not keep up: the FC's clock ran ahead of the physics
void warnIfBehind(const hil::SessionResult& result, hil::FcBackend& backend) {
  const double x = result.wall_s > 0 ? result.flown_s / result.wall_s : 0.0;
  if (backend.lockstep() || result.flown_s <= 1 || x >= 0.95 * backend.speed()) return;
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

// the flight's summary, the task's measures and the fitness terms: what --json prints
nlohmann::json flightJson(const host::EpisodeOutcome& outcome, host::EpisodeFlier& flier,
                          const host::EpisodeConditions& conditions, const FlyArgs& a) {
  auto& backend = flier.backend();
  const auto& result = outcome.session;
  const auto& fitness = outcome.fitness;
  auto j = summary(outcome, backend.describe(), flier.lastModel().spec.name, backend.linkStats(),
                   backend.missedReplies());
  j["pilot"] = a.pilot_name;
  const auto est = estimatesJson(result.estimates, conditions.session.banked_deg);
  if (!est.is_null()) j["fc_estimates"] = est;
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
  return j;
}

void printFlight(const nlohmann::json& j, const host::EpisodeOutcome& outcome,
                 host::EpisodeFlier& flier, const host::EpisodeConditions& conditions) {
  const auto& result = outcome.session;
  const auto& fitness = outcome.fitness;
  const auto& e = result.events;
  std::cout << "flight     " << j["end"].get<std::string>() << " after " << result.flown_s << " s ("
            << j["x_realtime"].get<double>() << "x real time)"
            << (result.was_armed ? "" : ", never armed") << "\n"
            << "task       " << host::taskName(conditions.task)
            << (fitness.succeeded ? ", succeeded" : ", not succeeded") << ";";
  for (const auto& m : flier.task().measures()) std::cout << " " << m.name << " " << m.value;
  std::cout << "\n"
            << "target     mean " << fitness.mean_distance_m << " m, max " << fitness.max_distance_m
            << " m from the target after takeoff\n"
            << "events     " << e.ground_touchdowns << " touchdowns, " << e.boundary_exits
            << " boundary exits, " << e.deflection_events << " deflections, " << e.alignment_events
            << " alignment, max tilt " << e.max_tilt_deg << " deg\n";
  if (!flier.backend().lockstep()) {
    std::cout << "link       " << result.exchange_hz << " Hz exchanges, "
              << result.exchange_latency_ms << " ms latency, " << result.exchange_jitter_ms
              << " ms jitter\n";
  }
  if (const auto& a = result.estimates; a.attitude_samples) {
    std::cout << "estimates  FC attitude off the truth by " << a.attitude_error_mean_deg
              << " deg on average, " << a.attitude_error_max_deg << " at most (true tilt up to "
              << a.max_true_tilt_deg << " deg)";
    if (a.altitude_samples) std::cout << "; altitude by " << a.altitude_error_max_m << " m at most";
    std::cout << "\n";
  }
  std::cout << "fitness    " << fitness.total << " =";
  for (std::size_t k = 0; k < fitness.term_names.size(); ++k) {
    std::cout << (k ? " + " : " ") << fitness.terms[k];
  }
  std::cout << "\n";
}

// what the flight's end means for the exit code, said on stderr when it failed
int exitCodeOf(const hil::SessionResult& result, host::FcConnection& conn, bool telemetry) {
  const auto& backend = *conn.backend;
  const bool failed = result.end == hil::SessionEnd::LinkLost ||
                      result.end == hil::SessionEnd::NotArmed ||
                      result.end == hil::SessionEnd::FcDisarmed;
  if (failed && conn.sitl) conn.sitl->keepLog();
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
  return result.end == hil::SessionEnd::Interrupted ? 130 : 0;
}

}  // namespace

int runFly(int argc, char** argv) {
  const auto a = parseFlyArgs(argc, argv);
  if (a.common.help) return 0;
  auto config = setUpForPilot(a.common, a.profile, pilotFileOf(a.pilot_name));
  if (a.duration > 0)
    config.set("scenario.duration_s", host::shortestText(a.duration), "--duration");
  const auto address = host::parseFcAddress(a.target.fc);
  host::resolveFcModel(config, {address});
  auto choice = choosePilot(a.pilot_name, a.target.fc, config, a.accept_edited);
  auto conditions = host::episodeConditionsFrom(config);
  conditions.session.compare_estimates = true;
  auto conn = host::openFc(address, config, a.target.provision, &interruptFlag());
  refuseFirmwarePilotOnVirtualFc(choice, *conn, config);
  host::EpisodeFlier flier(conditions, *conn);
  flier.setOnboardPilot(choice.onboard.get(), choice.onboard_every);
  std::unique_ptr<host::TelemetryCsv> telemetry;
  if (!a.telemetry_path.empty()) {
    telemetry = std::make_unique<host::TelemetryCsv>(a.telemetry_path);
  }
  std::unique_ptr<host::BlackboxFiles> blackbox;
  if (!a.blackbox_path.empty()) {
    blackbox = std::make_unique<host::BlackboxFiles>(
        a.blackbox_path, a.blackbox_csv_path, host::blackboxSpecFor(config, flier.backend()));
  }
  host::TelemetryTee sinks(telemetry.get(), blackbox ? &blackbox->sink() : nullptr);
  auto pilot = choice.make();
  spdlog::info("fly: {} with the {} pilot on {}, {} s", conditions.model.spec.name, a.pilot_name,
               flier.backend().describe(), conditions.session.duration_s);
  const auto outcome =
      flier.fly(*pilot, a.target.seed, &sinks, &interruptFlag(), a.target.armRefusal());
  if (telemetry) telemetry->finish();
  if (blackbox) blackbox->finish();
  const auto j = flightJson(outcome, flier, conditions, a);
  warnIfBehind(outcome.session, flier.backend());
  if (a.common.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    printFlight(j, outcome, flier, conditions);
    if (telemetry) {
      std::cout << "telemetry  " << a.telemetry_path << " (" << telemetry->rows() << " rows)\n";
    }
    if (blackbox) {
      std::cout << "blackbox   " << a.blackbox_path << " (" << blackbox->frames() << " frames)"
                << (a.blackbox_csv_path.empty() ? "" : ", " + a.blackbox_csv_path) << "\n";
    }
  }
  return exitCodeOf(outcome.session, *conn, telemetry != nullptr || blackbox != nullptr);
}

}  // namespace cli
