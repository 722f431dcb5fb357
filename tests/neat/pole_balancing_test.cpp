// Double-pole balancing as the library's benchmark task: the cart's physics (an unpushed pole
// falls, mirrored starts fly mirrored), the fitness and generalisation tests on a network that
// does nothing, and evolution solving the task with velocities (the counts deterministic).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "neatpilot/neat/operators.hpp"
#include "neatpilot/neat/pole_balancing.hpp"

namespace {

TEST(DoublePole, AnUnpushedCartLetsAPoleFall) {
  neat::DoublePoleCart cart(neat::standardStart());
  int pushes = 0;
  while (!cart.failed() && pushes < 1000) {
    cart.push(0.5);
    ++pushes;
  }
  // within about a second (0.02 s a push) a pole is past 36 degrees: the short one, tipped by
  // the cart the falling long pole pushes; the cart itself stays on the track
  EXPECT_LT(pushes, 100);
  EXPECT_GT(pushes, 10);
  EXPECT_GT(std::abs(cart.state()[2]), 0.07) << "the long pole falls";
  EXPECT_GT(std::max(std::abs(cart.state()[2]), std::abs(cart.state()[4])), 0.628);
  EXPECT_LT(std::abs(cart.state()[0]), 2.4);
}

TEST(DoublePole, AMirroredStartPushedTheOtherWayFliesMirrored) {
  const neat::CartState start{0.1, 0.2, 0.05, -0.1, -0.02, 0.3};
  neat::CartState mirrored;
  for (std::size_t i = 0; i < start.size(); ++i) mirrored[i] = -start[i];
  neat::DoublePoleCart a(start), b(mirrored);
  for (int k = 0; k < 40; ++k) {
    const double action = 0.5 + 0.4 * std::sin(0.3 * k);
    a.push(action);
    b.push(1 - action);
    for (std::size_t i = 0; i < start.size(); ++i) {
      ASSERT_NEAR(a.state()[i], -b.state()[i], 1e-12) << "push " << k << ", state " << i;
    }
  }
  // and the push moves the cart its way: full right accelerates it right
  neat::DoublePoleCart right(neat::CartState{}), left(neat::CartState{});
  right.push(1.0);
  left.push(0.0);
  EXPECT_GT(right.state()[1], 0.1);
  EXPECT_LT(left.state()[1], -0.1);
}

// weights all zero: the output is the sigmoid's 0.5, no force; the poles fall before 100 steps,
// so Gruau's jiggle term is 0 and the fitness a tenth of the steps' share. Of the 625 start
// states only the five at rest upright (the equilibrium, at each cart position) stay balanced
TEST(DoublePole, ANetworkThatDoesNothingScoresOnlyItsSteps) {
  for (const auto task : {neat::PoleTask::WithVelocities, neat::PoleTask::WithoutVelocities}) {
    const auto p = neat::poleParams(task);
    neat::Rng rng(1);
    auto g = neat::initialGenome(p, 0, rng);
    for (auto& c : g.connections) c.weight = 0;
    const int steps = neat::balanceSteps(g, task, neat::standardStart(), 100000);
    EXPECT_GT(steps, 10);
    EXPECT_LT(steps, 100);
    EXPECT_EQ(neat::generalisationScore(g, task), 5);
    if (task == neat::PoleTask::WithoutVelocities) {
      EXPECT_DOUBLE_EQ(neat::gruauFitness(g), 0.1 * steps / 1000.0);
    }
  }
  EXPECT_EQ(neat::poleParams(neat::PoleTask::WithVelocities).population_size, 150);
  EXPECT_EQ(neat::poleParams(neat::PoleTask::WithoutVelocities).population_size, 1000);
  EXPECT_TRUE(neat::poleParams(neat::PoleTask::WithoutVelocities).recurrent);
}

// With velocities, the library's defaults solve the first seeds well within 200 generations
// (bench reports the mean over 20); the same seed gives the same count
TEST(DoublePole, EvolutionBalancesThePolesWithVelocities) {
  const auto p = neat::poleParams(neat::PoleTask::WithVelocities);
  std::int64_t first = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    SCOPED_TRACE(seed);
    const auto run = neat::runDoublePole(neat::PoleTask::WithVelocities, p, seed, 200);
    ASSERT_TRUE(run.solved);
    EXPECT_GT(run.evaluations, 0);
    EXPECT_LT(run.evaluations, 150 * 200);
    // solved within its last generation: more than the generations before it scored
    EXPECT_GT(run.evaluations, 150 * (run.generations - 1));
    if (seed == 1) first = run.evaluations;
  }
  EXPECT_EQ(neat::runDoublePole(neat::PoleTask::WithVelocities, p, 1, 200).evaluations, first);
}

// Without velocities an unsolved run counts every genome it scored
TEST(DoublePole, AnUnsolvedRunCountsEveryEvaluation) {
  const auto p = neat::poleParams(neat::PoleTask::WithoutVelocities);
  const auto run = neat::runDoublePole(neat::PoleTask::WithoutVelocities, p, 1, 2);
  EXPECT_FALSE(run.solved);
  EXPECT_EQ(run.evaluations, 2000);
  EXPECT_EQ(run.generations, 2);
}

}  // namespace
