#include "neatpilot/host/benchmarks/bench_physics.hpp"

#include <algorithm>
#include <chrono>
#include <thread>

namespace host {
namespace {

// returns a checksum so the work cannot be optimised away
double fly(const sim::AirframeModel& model, const sim::EnvironmentSpec& env, std::uint64_t steps,
           std::uint64_t seed) {
  sim::Simulator s(model, env);
  s.reset(sim::hoverPose(model, {0, 0, 5}), seed);
  const double h = model.hover_command;
  for (std::uint64_t k = 0; k < steps; ++k) {
    const double d = ((k / 100) % 2) ? 0.01 : -0.01;  // diagonal pairs: yaw only, stays level
    s.step({h + d, h - d, h - d, h + d});
  }
  return s.state().position_m.z() + s.state().imu.sample.gyro_radps.z();
}

// arithmetic only, no memory traffic: how well two cores scale here regardless of our code
double spin(std::uint64_t n) {
  double x = 1.0, y = 0.5;
  for (std::uint64_t i = 0; i < n; ++i) {
    x = x * 1.0000001 + y;
    y = y * 0.9999999 - 1e-9 * x;
  }
  return x + y;
}

double baselineScaling(double seconds_hint) {
  using clock = std::chrono::steady_clock;
  const auto n = static_cast<std::uint64_t>(2e8 * seconds_hint);
  auto t0 = clock::now();
  volatile double sink = spin(n);
  const std::chrono::duration<double> one = clock::now() - t0;
  double a = 0, b = 0;
  t0 = clock::now();
  std::thread ta([&] { a = spin(n); });
  std::thread tb([&] { b = spin(n); });
  ta.join();
  tb.join();
  const std::chrono::duration<double> two = clock::now() - t0;
  sink = a + b;
  (void)sink;
  return 2.0 * one.count() / two.count();
}

}  // namespace

PhysicsBenchResult benchPhysics(const sim::AirframeModel& model, const sim::EnvironmentSpec& env,
                                double sim_seconds) {
  using clock = std::chrono::steady_clock;
  const auto steps = static_cast<std::uint64_t>(sim_seconds / model.dt_s);
  PhysicsBenchResult r;
  r.sim_seconds_per_thread = sim_seconds;
  volatile double sink = fly(model, env, steps / 20, 1);  // warm caches and ODE's allocator
  // shared machines drift: interleave one-thread and two-thread rounds, keep each one's best
  double best_one = 1e300, best_two = 1e300;
  for (int round = 0; round < 3; ++round) {
    auto t0 = clock::now();
    sink = fly(model, env, steps, 2);
    best_one = std::min(best_one, std::chrono::duration<double>(clock::now() - t0).count());
    double a = 0, b = 0;
    t0 = clock::now();
    std::thread ta([&] { a = fly(model, env, steps, 3); });
    std::thread tb([&] { b = fly(model, env, steps, 4); });
    ta.join();
    tb.join();
    best_two = std::min(best_two, std::chrono::duration<double>(clock::now() - t0).count());
    sink = a + b;
  }
  (void)sink;
  r.step_ns = best_one * 1e9 / static_cast<double>(steps);
  r.x_realtime_1thread = sim_seconds / best_one;
  r.x_realtime_2threads = 2 * sim_seconds / best_two;
  r.thread_scaling = r.x_realtime_2threads / r.x_realtime_1thread;
  r.cpu_baseline_thread_scaling = baselineScaling(std::max(0.2, best_one / 4));
  return r;
}

nlohmann::json toJson(const PhysicsBenchResult& r) {
  return {{"physics_step_ns", r.step_ns},
          {"physics_x_realtime_1thread", r.x_realtime_1thread},
          {"physics_x_realtime_2threads", r.x_realtime_2threads},
          {"physics_thread_scaling", r.thread_scaling},
          {"cpu_baseline_thread_scaling", r.cpu_baseline_thread_scaling},
          {"physics_sim_seconds_per_thread", r.sim_seconds_per_thread}};
}

}  // namespace host
