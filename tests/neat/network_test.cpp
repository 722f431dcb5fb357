#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "neatpilot/neat/network.hpp"
#include "test_genomes.hpp"

namespace {

using neat::Activation;
using neat_test::addHidden;
using neat_test::bare;
using neat_test::connect;

double sig(double x) {
  return 1.0 / (1.0 + std::exp(-4.9 * x));
}

TEST(Network, FeedForwardMatchesHandComputation) {
  // inputs 0 1, bias 2, output 3, hidden 4 (tanh) and 5 (identity); 5 feeds 4
  auto g = bare(2, 1);
  addHidden(g, 4, Activation::Tanh);
  addHidden(g, 5, Activation::Identity);
  connect(g, 1, 0, 5, 0.5);
  connect(g, 2, 1, 5, -1.5);
  connect(g, 3, 5, 4, 2.0);
  connect(g, 4, 2, 4, 0.25);
  connect(g, 5, 4, 3, 1.5);
  connect(g, 6, 0, 3, -0.75);
  connect(g, 7, 1, 3, 3.0, false);  // disabled: ignored
  neat::Network net(g);
  EXPECT_FALSE(net.recurrent());
  const std::array<double, 2> in{0.8, -0.2};
  double out = 0;
  net.activate(in, std::span<double>(&out, 1));
  const double h5 = 0.5 * 0.8 - 1.5 * -0.2;
  const double h4 = std::tanh(2.0 * h5 + 0.25);
  EXPECT_NEAR(out, sig(1.5 * h4 - 0.75 * 0.8), 1e-15);
  // stateless: a second activation gives the same answer
  double again = 0;
  net.activate(in, std::span<double>(&again, 1));
  EXPECT_EQ(out, again);
}

TEST(Network, OutputWithoutInputsIsTheActivationOfZero) {
  auto g = bare(3, 2);
  connect(g, 1, 0, 4, 1.0);
  neat::Network net(g);
  const std::array<double, 3> in{1, 2, 3};
  std::array<double, 2> out{};
  net.activate(in, out);
  EXPECT_DOUBLE_EQ(out[1], 0.5);
  EXPECT_NEAR(out[0], sig(1.0), 1e-15);
}

TEST(Network, TheBiasInputCarriesItsConfiguredValue) {
  // input 0, bias 1, output 2 (identity) fed by the bias only
  auto g = bare(1, 1);
  g.nodes[2].activation = Activation::Identity;
  connect(g, 1, 1, 2, 0.5);
  const std::array<double, 1> in{0.3};
  double out = 0;
  neat::Network ones(g);
  ones.activate(in, std::span<double>(&out, 1));
  EXPECT_DOUBLE_EQ(out, 0.5);
  neat::Network minus_three(g, {-3.0, neat::Propagation::InOrder});
  minus_three.activate(in, std::span<double>(&out, 1));
  EXPECT_DOUBLE_EQ(out, -1.5);
  minus_three.reset();  // the bias survives a reset
  minus_three.activate(in, std::span<double>(&out, 1));
  EXPECT_DOUBLE_EQ(out, -1.5);
}

TEST(Network, SynchronousConnectionsAllReadTheLastStep) {
  // input 0 -> hidden 3 -> output 2, all identity: in order the input reaches the output in the
  // same step; synchronously it takes one step per connection
  auto g = bare(1, 1);
  g.nodes[2].activation = Activation::Identity;
  addHidden(g, 3, Activation::Identity);
  connect(g, 1, 0, 3, 2.0);
  connect(g, 2, 3, 2, 3.0);
  const std::array<double, 1> a{1.0}, b{10.0};
  double out = 0;
  neat::Network in_order(g);
  EXPECT_FALSE(in_order.recurrent());
  in_order.activate(a, std::span<double>(&out, 1));
  EXPECT_DOUBLE_EQ(out, 6.0);
  neat::Network sync(g, {1.0, neat::Propagation::Synchronous});
  EXPECT_TRUE(sync.recurrent());  // every node-to-node connection is a memory
  sync.activate(a, std::span<double>(&out, 1));
  EXPECT_DOUBLE_EQ(out, 0.0);  // the hidden node held 0 at the last step
  sync.activate(b, std::span<double>(&out, 1));
  EXPECT_DOUBLE_EQ(out, 6.0);  // the hidden node's 2 from input 1
  sync.activate(b, std::span<double>(&out, 1));
  EXPECT_DOUBLE_EQ(out, 60.0);
  sync.reset();
  sync.activate(b, std::span<double>(&out, 1));
  EXPECT_DOUBLE_EQ(out, 0.0);
  EXPECT_EQ(neat::propagationFromName("synchronous"), neat::Propagation::Synchronous);
  EXPECT_EQ(neat::propagationName(neat::Propagation::InOrder), "in_order");
  EXPECT_FALSE(neat::propagationFromName("bogus"));
}

TEST(Network, RecurrentConnectionsReadThePreviousActivation) {
  // one input, output 2 with a self-loop, hidden 3 fed by the output and feeding it (a cycle)
  auto g = bare(1, 1);
  for (auto& n : g.nodes) n.activation = Activation::Identity;
  addHidden(g, 3, Activation::Identity);
  connect(g, 1, 0, 2, 1.0);
  connect(g, 2, 2, 2, 0.5);  // self-loop
  connect(g, 3, 2, 3, 2.0);
  connect(g, 4, 3, 2, 0.25);
  neat::Network net(g);
  EXPECT_TRUE(net.recurrent());
  // order: node 2 (lowest id in the cycle) then 3. Step t:
  //   y2(t) = x(t) + 0.5 y2(t-1) + 0.25 y3(t-1);  y3(t) = 2 y2(t)
  double y2 = 0, y3 = 0;
  const std::array<double, 4> xs{1.0, -2.0, 0.5, 3.0};
  for (double x : xs) {
    y2 = x + 0.5 * y2 + 0.25 * y3;
    y3 = 2.0 * y2;
    double out = 0;
    net.activate(std::span<const double>(&x, 1), std::span<double>(&out, 1));
    EXPECT_DOUBLE_EQ(out, y2);
  }
  // reset clears the state: the first step again
  net.reset();
  double out = 0;
  const double x = 1.0;
  net.activate(std::span<const double>(&x, 1), std::span<double>(&out, 1));
  EXPECT_DOUBLE_EQ(out, 1.0);
}

TEST(Network, DepthOrderDoesNotDependOnGeneOrder) {
  // hidden 6 feeds hidden 5, which feeds the output: 6 must run first despite the higher id
  auto g = bare(1, 1);
  addHidden(g, 3, Activation::Identity);
  addHidden(g, 4, Activation::Identity);
  connect(g, 1, 0, 4, 2.0);
  connect(g, 2, 3, 2, 1.0);
  connect(g, 3, 4, 3, 3.0);
  neat::Network net(g);
  EXPECT_FALSE(net.recurrent());
  const double x = 0.1;
  double out = 0;
  net.activate(std::span<const double>(&x, 1), std::span<double>(&out, 1));
  EXPECT_NEAR(out, sig(3.0 * 2.0 * 0.1), 1e-15);
}

// Each node sums its inputs in the order they become ready: inputs, bias and last activation's
// values first, then nodes in evaluation order, whatever the genes' order. The output's gene
// from hidden 4 comes first here, yet it is summed last.
TEST(Network, NodesSumTheirSourcesInTheOrderTheyAreReady) {
  auto g = bare(2, 1);  // inputs 0 1, bias 2, output 3
  addHidden(g, 4, Activation::Identity);
  addHidden(g, 5, Activation::Identity);
  connect(g, 1, 4, 3, 1.0);
  connect(g, 2, 5, 4, 1.0);
  connect(g, 3, 0, 3, 1.0);
  connect(g, 4, 0, 5, 1.0);
  connect(g, 5, 2, 3, 1.0);
  connect(g, 6, 5, 3, 1.0);
  neat::Network net(g);
  ASSERT_EQ(net.steps().size(), 3u);
  const auto& output = net.steps().back();
  std::vector<std::uint32_t> order(net.sources().begin() + output.conn_begin,
                                   net.sources().begin() + output.conn_end);
  // slots: 0 input, 2 bias, then hidden 5 (slot 5) before hidden 4 (slot 4)
  EXPECT_EQ(order, (std::vector<std::uint32_t>{0, 2, 5, 4}));
}

#ifndef NDEBUG
// a debug build stops on spans too short for the network (release builds do not check)
TEST(NetworkDeathTest, ShortSpansStopADebugBuild) {
  auto g = bare(3, 2);
  neat::Network net(g);
  std::array<double, 2> two{};
  std::array<double, 3> three{};
  EXPECT_DEATH(net.activate(two, two), "too few inputs");
  EXPECT_DEATH(net.activate(three, std::span<double>(three.data(), 1)), "too few outputs");
}
#endif

}  // namespace
