#include "neatpilot/host/evaluation/evaluation.hpp"

#include <algorithm>
#include <memory>
#include <mutex>

#include "neatpilot/host/episode/worker_threads.hpp"
#include "neatpilot/host/fc/fc_connection.hpp"

namespace host {

int RobustnessRow::completed() const {
  return static_cast<int>(std::count_if(episodes.begin(), episodes.end(),
                                        [](const EpisodeRecord& e) { return e.completed; }));
}

int RobustnessRow::succeeded() const {
  return static_cast<int>(std::count_if(episodes.begin(), episodes.end(),
                                        [](const EpisodeRecord& e) { return e.succeeded; }));
}

int RobustnessRow::count(hil::SessionEnd end) const {
  return static_cast<int>(std::count_if(episodes.begin(), episodes.end(),
                                        [&](const EpisodeRecord& e) { return e.end == end; }));
}

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const double pos = std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(pos);
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (pos - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

EpisodeRecord recordOf(std::uint64_t seed, const EpisodeOutcome& o) {
  const auto& s = o.session;
  EpisodeRecord r;
  r.seed = seed;
  r.end = s.end;
  r.reason = s.reason;
  r.completed = o.fitness.completed && s.end == hil::SessionEnd::Completed;
  r.succeeded = o.fitness.succeeded && r.completed;
  r.fitness = o.fitness.total;
  r.mean_distance_m = o.fitness.mean_distance_m;
  r.max_distance_m = o.fitness.max_distance_m;
  r.max_tilt_deg = s.events.max_tilt_deg;
  r.flown_s = s.flown_s;
  r.touchdowns = s.events.ground_touchdowns;
  r.boundary_exits = s.events.boundary_exits;
  r.deflections = s.events.deflection_events;
  r.alignment = s.events.alignment_events;
  return r;
}

std::vector<EpisodeRecord> evaluateEpisodes(const EpisodeConditions& conditions,
                                            const PilotFactory& make,
                                            const std::vector<std::uint64_t>& seeds,
                                            const EvaluationPlan& plan) {
  const bool parallel = plan.fc.kind == FcAddress::Kind::Loopback && !plan.onboard;
  const auto workers = static_cast<std::size_t>(
      parallel ? std::max(1, std::min(plan.threads, static_cast<int>(seeds.size()))) : 1);
  // each worker's own FC and flier, opened at its first episode and kept for the rest
  const FcSettings fc_settings = fcSettingsFrom(*plan.config);
  std::vector<std::unique_ptr<FcConnection>> fcs(workers);
  std::vector<std::unique_ptr<EpisodeFlier>> fliers(workers);
  std::vector<EpisodeRecord> out(seeds.size());
  std::vector<char> flown(seeds.size(), 0);
  std::mutex report;
  WorkerThreads threads(workers);
  threads.run(seeds.size(), [&](std::size_t w, std::size_t i) {
    if (plan.stop && plan.stop->load()) return;
    if (!fliers[w]) {
      fcs[w] = openFc(plan.fc, fc_settings, plan.provision, plan.stop);
      fliers[w] = std::make_unique<EpisodeFlier>(conditions, *fcs[w]);
      fliers[w]->setOnboardPilot(plan.onboard, plan.onboard_every);
    }
    auto pilot = make();
    const auto o = fliers[w]->fly(*pilot, seeds[i], nullptr, plan.stop,
                                  plan.props_off ? nullptr
                                                 : "remove the propellers, then run again "
                                                   "with --props-off");
    if (o.session.end == hil::SessionEnd::Interrupted) return;
    out[i] = recordOf(seeds[i], o);
    flown[i] = 1;
    if (plan.on_episode) {
      std::lock_guard lock(report);
      plan.on_episode(out[i]);
    }
  });
  // a stopped evaluation keeps the episodes that were flown, in seed order
  std::vector<EpisodeRecord> done;
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    if (flown[i]) done.push_back(out[i]);
  }
  return done;
}

}  // namespace host
