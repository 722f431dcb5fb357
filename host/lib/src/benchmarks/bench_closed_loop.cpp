#include "neatpilot/host/benchmarks/bench_closed_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "neatpilot/hil/pilots/baseline_pilot.hpp"
#include "neatpilot/host/episode/episode.hpp"
#include "neatpilot/host/fc/fc_address.hpp"
#include "neatpilot/host/fc/fc_connection.hpp"

namespace host {

ClosedLoopBenchResult benchClosedLoop(const Config& config, double sim_seconds) {
  const auto conditions = episodeConditionsFrom(config);
  const auto& model = conditions.model;
  const auto& spec = conditions.session;
  const auto conn = openFc(parseFcAddress("loopback"), config, false);
  EpisodeFlier flier(conditions, *conn);
  hil::BaselinePilot pilot(conn->loopback->runtime().config, model);
  const int episodes = std::max(1, static_cast<int>(std::lround(sim_seconds / spec.duration_s)));
  ClosedLoopBenchResult r;
  r.sim_seconds = episodes * spec.duration_s;
  double best = 1e300;
  std::uint64_t exchanges = 0;
  for (int round = 0; round < 3; ++round) {
    exchanges = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (int e = 0; e < episodes; ++e) {
      const auto seed = static_cast<std::uint64_t>(e + 1);
      exchanges += flier.fly(pilot, seed, nullptr, nullptr, nullptr).session.fc_exchanges;
    }
    best = std::min(best,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  r.x_realtime = r.sim_seconds / best;
  r.step_ns = best * 1e9 / (r.sim_seconds / model.dt_s);
  r.fc_exchanges_per_s = static_cast<double>(exchanges) / best;
  r.episodes_per_s = episodes / best;
  return r;
}

nlohmann::json toJson(const ClosedLoopBenchResult& r) {
  return {{"closed_loop_x_realtime", r.x_realtime},
          {"closed_loop_step_ns", r.step_ns},
          {"closed_loop_fc_exchanges_per_s", r.fc_exchanges_per_s},
          {"closed_loop_sim_seconds", r.sim_seconds},
          {"closed_loop_episodes_per_s_per_core", r.episodes_per_s}};
}

}  // namespace host
