// Double-pole balancing, NEAT's 2002 benchmark of memory and control, as a task of the library
// (written on evolve(), as XOR is): a cart on a 4.8 m track with a 1 m and a 0.1 m pole hinged on
// it, pushed left or right by up to 10 N. Wieland's equations of motion, integrated by
// Runge-Kutta in 0.01 s steps, two per network decision, as Stanley's NEAT code does.
//
// - With velocities (DPV): the network sees the cart's and both poles' positions and speeds; a
//   genome that balances 100,000 steps solves the run. Population 150.
// - Without velocities (DPNV): it sees the positions only and must infer the speeds (recurrent
//   connections). Fitness is Gruau's over 1,000 steps (a tenth for the steps balanced, nine
//   tenths for little jiggle in the last 100); each generation's best must then balance 100,000
//   steps and, from 625 start states spread over the track, 1,000 steps from at least 200 of
//   them. Population 1,000.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "neatpilot/neat/genome.hpp"
#include "neatpilot/neat/network.hpp"
#include "neatpilot/neat/params.hpp"

namespace neat {

/// x (m), its speed, the long pole's angle from vertical (rad), its rate, the short pole's
/// angle, its rate.
using CartState = std::array<double, 6>;

class DoublePoleCart {
 public:
  explicit DoublePoleCart(const CartState& start) : s_(start) {}
  /// One network decision: `action` 0..1 pushes with (action - 0.5) * 20 N for two 0.01 s steps.
  void push(double action);
  /// The cart left the track or a pole fell past 36 degrees.
  bool failed() const;
  const CartState& state() const { return s_; }

 private:
  CartState s_;
};

/// The standard start: the long pole at 0.07 rad (4 degrees), everything else at rest.
CartState standardStart();

enum class PoleTask { WithVelocities, WithoutVelocities };

/// The published set-up of each task on the library's defaults: the inputs (6 or 3, plus the
/// bias), one output, and the population (150 or 1,000); recurrent connections allowed without
/// velocities.
NeatParams poleParams(PoleTask task);

/// Steps the network keeps the cart going from `start`, at most `max_steps`.
int balanceSteps(const Genome& g, PoleTask task, const CartState& start, int max_steps,
                 NetworkOptions network = {});

/// Gruau's fitness over 1,000 steps from the standard start, without velocities:
/// 0.1 * t / 1000 + 0.9 * (t < 100 ? 0 : 0.75 / jiggle), the jiggle the sum of |x| + |x'| +
/// |theta1| + |theta1'| over the last 100 steps.
double gruauFitness(const Genome& g, NetworkOptions network = {});

/// Of the 625 start states (x, x', theta1 and theta1' each at 0.05, 0.25, 0.5, 0.75 and 0.95 of
/// their range), those from which the network balances 1,000 steps.
int generalisationScore(const Genome& g, PoleTask task, NetworkOptions network = {});

struct PoleRun {
  bool solved = false;
  int generations = 0;           // generations evaluated, the solving one included
  std::int64_t evaluations = 0;  // genomes scored until the solution
  int hidden_nodes = 0;          // of the solution
  int generalisation = 0;        // of 625, without velocities
};

PoleRun runDoublePole(PoleTask task, const NeatParams& params, std::uint64_t seed,
                      int max_generations, NetworkOptions network = {});

}  // namespace neat
