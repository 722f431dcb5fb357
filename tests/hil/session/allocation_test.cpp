// The closed loop allocates nothing per step: a replaced global operator new counts every
// allocation, and a 20 s flight must make exactly as many as a 10 s one.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "../../sim/sim_fixtures.hpp"
#include "neatpilot/hil/backends/inav_hitl_backend.hpp"
#include "neatpilot/hil/backends/loopback_link.hpp"
#include "neatpilot/hil/pilots/baseline_pilot.hpp"
#include "neatpilot/hil/session/session.hpp"

namespace {
std::atomic<std::uint64_t> g_allocations{0};
}

// the replacements below pair malloc with free themselves; GCC cannot see that
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}

namespace {

std::uint64_t allocationsForFlight(double seconds) {
  const auto model = sim::compileAirframe(simtest::x500Spec(), 0.001);
  auto env = simtest::quietEnvironment();
  env.imu.gyro_noise_density = 0.0003394;
  env.wind.gust_sigma_mps = 1.0;
  const auto rt = hil::compileFcConfig({});
  hil::VirtualFc fc(rt, true);
  hil::LoopbackLink link(fc);
  hil::InavHitlOptions o;
  o.lockstep = true;
  o.period_s = rt.dt_s;
  o.client.measure_rtt = false;
  hil::InavHitlBackend backend(link, o);
  sim::Simulator sim(model, env);
  hil::BaselinePilot pilot(rt.config, model);
  sim::InitialPose ground;
  ground.position_m = {0, 0, 0.1};
  sim.reset(ground, 5);
  fc.reboot();
  backend.start();
  hil::SessionSpec spec;
  spec.duration_s = seconds;
  hil::HoldPoint task({0, 0, 1.5});
  const auto before = g_allocations.load();
  const auto r = hil::runSession(sim, backend, pilot, task, spec, nullptr, nullptr);
  const auto used = g_allocations.load() - before;
  EXPECT_EQ(r.end, hil::SessionEnd::Completed);
  EXPECT_TRUE(r.was_armed);
  backend.stop();
  return used;
}

TEST(Allocation, ClosedLoopStepsAllocateNothing) {
  const auto short_flight = allocationsForFlight(10);
  const auto long_flight = allocationsForFlight(20);
  EXPECT_EQ(long_flight, short_flight)
      << "10 000 more steps allocated " << (long_flight - short_flight) << " times";
  EXPECT_EQ(short_flight, 0u);
}

TEST(Allocation, TheCounterCounts) {
  const auto before = g_allocations.load();
  void* p = ::operator new(16);  // a direct call cannot be elided as a new-expression can
  ::operator delete(p);
  std::vector<int> v(100, 1);  // and containers go through it too
  EXPECT_EQ(g_allocations.load() - before, 2u);
  EXPECT_EQ(v[99], 1);
}

}  // namespace
