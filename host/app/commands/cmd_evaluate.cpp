// neatpilot evaluate: one pilot over many fresh episodes (and sweeps), as a robustness table,
// with the baseline pilot's row beside it as the reference.
#include <spdlog/spdlog.h>

#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "cli_common.hpp"
#include "interrupt.hpp"
#include "neatpilot/host/evaluation/evaluation.hpp"
#include "neatpilot/host/fc/fc_address.hpp"
#include "pilots/pilot_choice.hpp"
#include "pilots/pilot_config.hpp"

namespace cli {
namespace {

struct Sweep {
  std::string key;
  std::vector<std::string> values;
};

Sweep parseSweep(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    throw host::UsageError("--sweep " + text + ": use section.key=v1,v2,...");
  }
  Sweep s{text.substr(0, eq), {}};
  std::stringstream values(text.substr(eq + 1));
  std::string v;
  while (std::getline(values, v, ',')) {
    if (v.empty()) throw host::UsageError("--sweep " + text + ": an empty value");
    s.values.push_back(v);
  }
  return s;
}

nlohmann::json rowJson(const host::RobustnessRow& row) {
  std::vector<double> mean_d, max_d, tilt, fitness;
  int touchdowns = 0, exits = 0, deflections = 0;
  nlohmann::json episodes = nlohmann::json::array();
  for (const auto& e : row.episodes) {
    mean_d.push_back(e.mean_distance_m);
    max_d.push_back(e.max_distance_m);
    tilt.push_back(e.max_tilt_deg);
    fitness.push_back(e.fitness);
    touchdowns += static_cast<int>(e.touchdowns);
    exits += static_cast<int>(e.boundary_exits);
    deflections += static_cast<int>(e.deflections);
    episodes.push_back({{"seed", e.seed},
                        {"end", hil::sessionEndName(e.end)},
                        {"reason", e.reason},
                        {"completed", e.completed},
                        {"succeeded", e.succeeded},
                        {"fitness", e.fitness},
                        {"mean_distance_m", e.mean_distance_m},
                        {"max_distance_m", e.max_distance_m},
                        {"max_tilt_deg", e.max_tilt_deg},
                        {"flown_s", e.flown_s}});
  }
  double fitness_mean = 0;
  for (const double f : fitness) fitness_mean += f;
  if (!fitness.empty()) fitness_mean /= static_cast<double>(fitness.size());
  return {
      {"pilot", row.pilot},
      {"variant", row.variant},
      {"flights", row.episodes.size()},
      {"completed", row.completed()},
      {"succeeded", row.succeeded()},
      {"fc_disarmed", row.count(hil::SessionEnd::FcDisarmed)},
      {"not_armed", row.count(hil::SessionEnd::NotArmed)},
      {"link_lost", row.count(hil::SessionEnd::LinkLost)},
      {"mean_distance_m",
       {{"p50", host::quantile(mean_d, 0.5)},
        {"p90", host::quantile(mean_d, 0.9)},
        {"max", host::quantile(mean_d, 1)}}},
      {"max_distance_m", {{"p50", host::quantile(max_d, 0.5)}, {"max", host::quantile(max_d, 1)}}},
      {"max_tilt_deg", {{"p50", host::quantile(tilt, 0.5)}, {"max", host::quantile(tilt, 1)}}},
      {"touchdowns", touchdowns},
      {"boundary_exits", exits},
      {"deflection_events", deflections},
      {"fitness", {{"mean", fitness_mean}, {"min", host::quantile(fitness, 0)}}},
      {"episodes", episodes}};
}

void printTable(const nlohmann::json& rows, const std::string& success_rule) {
  std::printf("%-34s %-26s %7s %9s %9s %7s %13s %13s %13s %6s %15s\n", "pilot", "variant",
              "flights", "completed", "succeeded", "disarms", "mean d p50/90", "max d p50/max",
              "tilt p50/max", "events", "fitness mean/min");
  for (const auto& r : rows) {
    std::string pilot = r["pilot"].get<std::string>();
    if (pilot.size() > 34) {  // keep the kind and the file's name
      const auto colon = pilot.find(':'), slash = pilot.rfind('/');
      if (colon != std::string::npos && slash != std::string::npos && slash > colon) {
        pilot = pilot.substr(0, colon + 1) + "..." + pilot.substr(slash);
      }
      if (pilot.size() > 34) pilot = "..." + pilot.substr(pilot.size() - 31);
    }
    const auto& md = r["mean_distance_m"];
    const auto& xd = r["max_distance_m"];
    const auto& tl = r["max_tilt_deg"];
    std::printf(
        "%-34s %-26s %7d %9d %9d %7d %6.2f/%-6.2f %6.2f/%-6.2f %6.1f/%-6.1f %6d %7.0f/%.0f\n",
        pilot.c_str(), r["variant"].get<std::string>().c_str(), r["flights"].get<int>(),
        r["completed"].get<int>(), r["succeeded"].get<int>(), r["fc_disarmed"].get<int>(),
        md["p50"].get<double>(), md["p90"].get<double>(), xd["p50"].get<double>(),
        xd["max"].get<double>(), tl["p50"].get<double>(), tl["max"].get<double>(),
        r["touchdowns"].get<int>() + r["boundary_exits"].get<int>() +
            r["deflection_events"].get<int>(),
        r["fitness"]["mean"].get<double>(), r["fitness"]["min"].get<double>());
  }
  std::printf(
      "%s; distances in m to the task's target from 5 s after "
      "arming on; events: touchdowns + box exits + tilt limit crossings\n",
      success_rule.c_str());
}

struct EvaluateArgs {
  CommonOptions common;
  FcTargetOptions target;
  std::string pilot_name;
  std::vector<std::string> sweeps;
  int episodes = 20, threads = 0;
  std::int64_t first_seed = 101;
  bool no_reference = false, accept_edited = false;
  ProfileOptions profile;
};

EvaluateArgs parseEvaluateArgs(int argc, char** argv) {
  EvaluateArgs a;
  po::options_description desc("evaluate options");
  addFlightOptions(desc, a.common, a.target);
  addProfileOptions(desc, a.profile);
  desc.add_options()(
      "pilot", po::value(&a.pilot_name),
      "baseline, genome:FILE (a champion.json of train), exported:DIR or firmware (the "
      "network built into the FC by neatpilot firmware build)")(
      "episodes", po::value(&a.episodes)->default_value(20), "episodes per row")(
      "first-seed", po::value(&a.first_seed)->default_value(101),
      "episode seeds are first-seed, first-seed + 1, ... (training never uses small seeds)")(
      "sweep", po::value(&a.sweeps)->composing(),
      "section.key=v1,v2,...: one row per value (repeatable: one sweep after another)")(
      "threads", po::value(&a.threads), "loopback worker threads (default: all cores)")(
      "no-reference", po::bool_switch(&a.no_reference), "leave out the baseline pilot's rows")(
      "accept-edited-export", po::bool_switch(&a.accept_edited),
      "evaluate an exported:DIR whose C differs from what export wrote");
  po::positional_options_description positional;
  positional.add("pilot", 1);
  const auto vm = parse(argc, argv, desc, &positional);
  if (helpShown(
          a.common,
          "usage: neatpilot evaluate [--pilot] genome:FILE|exported:DIR|baseline [--episodes N] "
          "[--first-seed S] [--sweep key=v1,v2] [--fc BACKEND] [--json]",
          desc))
    return a;
  if (a.pilot_name.empty()) throw host::UsageError("give the pilot: --pilot genome:FILE");
  if (a.episodes < 1 || a.episodes > 100000) {
    throw host::UsageError("--episodes must be 1..100000");
  }
  if (a.first_seed < 0) throw host::UsageError("--first-seed must be 0 or more");
  requireGiven(vm, "threads", a.threads >= 1 && a.threads <= kMaxThreads, "1 .. 1024");
  return a;
}

// one row per swept value, one sweep after another; without a sweep one row as configured
std::vector<std::pair<std::string, std::string>> variantsOf(
    const std::vector<std::string>& sweeps) {
  std::vector<std::pair<std::string, std::string>> variants;
  for (const auto& text : sweeps) {
    const auto s = parseSweep(text);
    for (const auto& v : s.values) variants.emplace_back(s.key, v);
  }
  if (sweeps.empty()) variants.emplace_back("", "");
  return variants;
}

// one pilot over the seeds in one variant's configuration
nlohmann::json evaluateRow(const EvaluateArgs& a, const std::string& name, host::Config& config,
                           const std::string& variant, const std::vector<std::uint64_t>& seeds,
                           std::string& success_rule) {
  auto choice = choosePilot(name, a.target.fc, config, a.accept_edited);
  const auto conditions = host::episodeConditionsFrom(config);
  success_rule = host::successRule(conditions.task);
  const unsigned cores = std::thread::hardware_concurrency();
  host::EvaluationPlan plan;
  plan.config = &config;
  plan.fc = host::parseFcAddress(a.target.fc);
  plan.provision = a.target.provision;
  plan.props_off = a.target.props_off;
  plan.threads = a.threads > 0 ? a.threads : static_cast<int>(cores > 0 ? cores : 1);
  plan.onboard = choice.onboard.get();
  plan.onboard_every = choice.onboard_every;
  plan.stop = &interruptFlag();
  plan.on_episode = [&](const host::EpisodeRecord& e) {
    spdlog::debug("evaluate: {} {} seed {}: {}{}", name, variant, e.seed,
                  hil::sessionEndName(e.end), e.succeeded ? ", succeeded" : "");
  };
  spdlog::info("evaluate: {} over {} episodes{}{}", name, seeds.size(),
               variant.empty() ? "" : " with ", variant);
  const host::RobustnessRow row{name, variant,
                                host::evaluateEpisodes(conditions, choice.make, seeds, plan)};
  return rowJson(row);
}

}  // namespace

int runEvaluate(int argc, char** argv) {
  const auto a = parseEvaluateArgs(argc, argv);
  if (a.common.help) return 0;
  auto base = setUpForPilot(a.common, a.profile, pilotFileOf(a.pilot_name));
  // a bad --fc is refused before any flight
  host::resolveFcModel(base, {host::parseFcAddress(a.target.fc)});
  const auto variants = variantsOf(a.sweeps);
  std::vector<std::string> pilots{a.pilot_name};
  if (!a.no_reference && a.pilot_name != "baseline") pilots.push_back("baseline");
  std::vector<std::uint64_t> seeds;
  for (int i = 0; i < a.episodes; ++i) {
    seeds.push_back(static_cast<std::uint64_t>(a.first_seed + i));
  }
  const auto& interrupted = interruptFlag();
  nlohmann::json rows = nlohmann::json::array();
  std::string success_rule;
  for (const auto& [key, value] : variants) {
    auto config = base;
    if (!key.empty()) config.set(key, value, "--sweep");
    const std::string variant = key.empty() ? "" : key + "=" + value;
    for (const auto& name : pilots) {
      rows.push_back(evaluateRow(a, name, config, variant, seeds, success_rule));
      if (interrupted.load()) break;
    }
    if (interrupted.load()) break;
  }
  if (a.common.json) {
    std::cout
        << nlohmann::json{{"fc", a.target.fc}, {"first_seed", a.first_seed}, {"rows", rows}}.dump(2)
        << "\n";
  } else {
    printTable(rows, success_rule);
  }
  if (interrupted.load()) return 130;
  for (const auto& r : rows) {
    if (r["link_lost"].get<int>() > 0) {
      std::cerr << "neatpilot evaluate: the link to the FC was lost in "
                << r["link_lost"].get<int>() << " flights\n";
      return 1;
    }
  }
  return 0;
}

}  // namespace cli
