#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <vector>

#include "neatpilot/fwexport/codegen.hpp"
#include "neatpilot/fwexport/verify.hpp"

namespace {

namespace fs = std::filesystem;
using neat::Activation;

// 6 inputs, bias, 4 outputs with the given activations, two hidden nodes, one self-loop
neat::Genome handGenome(Activation out_f, Activation hidden_f, bool recurrent) {
  neat::Genome g;
  g.inputs = 6;
  g.outputs = 4;
  for (int i = 0; i < 11; ++i) {
    g.nodes.push_back({i,
                       i < 6    ? neat::NodeKind::Input
                       : i == 6 ? neat::NodeKind::Bias
                                : neat::NodeKind::Output,
                       out_f});
  }
  g.nodes.push_back({11, neat::NodeKind::Hidden, hidden_f});
  g.nodes.push_back({12, neat::NodeKind::Hidden, hidden_f});
  std::int64_t inn = 0;
  auto c = [&](int from, int to, double w) { g.connections.push_back({inn++, from, to, w, true}); };
  for (int i = 0; i < 7; ++i) c(i, 11, 0.3 * (i - 3));
  c(2, 12, 1.7);
  c(11, 12, -2.2);
  c(6, 12, 0.4);
  for (int o = 7; o < 11; ++o) {
    c(11, o, 1.1 - 0.5 * (o - 7));
    c(12, o, -0.8 + 0.3 * (o - 7));
    c(6, o, 0.05 * (o - 8));
  }
  if (recurrent) {
    // loop gains below 1, so that rounding errors die out instead of growing (a chaotic
    // recurrent net amplifies any difference, float against float included)
    c(12, 12, 0.3);  // self-loop
    c(8, 11, -0.3);  // output back to a hidden node
  }
  return g;
}

class Codegen : public ::testing::TestWithParam<std::tuple<Activation, Activation, bool>> {};

TEST_P(Codegen, HostBuildMatchesTheFloatNetworkWithinTheBound) {
  const auto [out_f, hidden_f, recurrent] = GetParam();
  const auto g = handGenome(out_f, hidden_f, recurrent);
  neat::Network net(g);
  EXPECT_EQ(net.recurrent(), recurrent);
  fwexport::ExportSpec spec;
  spec.inputs = fwexport::imuInputs(0.05, 0.2);
  const auto code = fwexport::generateC(net, spec);
  const auto dir = fs::temp_directory_path() /
                   ("neatpilot_codegen_" + std::to_string(::getpid()) + "_" +
                    std::to_string(static_cast<int>(out_f)) +
                    std::to_string(static_cast<int>(hidden_f)) + (recurrent ? "r" : "f"));
  fs::create_directories(dir);
  std::ofstream(dir / "np_net.h") << code.header;
  std::ofstream(dir / "np_net.c") << code.source;
  auto build = fwexport::HostBuild::compile(dir.string(), "np");
  const auto vectors = fwexport::generateVectors(spec, 3000, 5);
  const auto cmp = fwexport::compare(net, spec, build, vectors);
  // half a microsecond of output rounding plus the arithmetic's error
  EXPECT_LT(cmp.worst_us, 1.0);
  EXPECT_EQ(code.multiply_accumulates, static_cast<int>(g.connections.size()));
  EXPECT_EQ(code.recurrent, recurrent);
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(
    Activations, Codegen,
    ::testing::Values(
        std::make_tuple(Activation::SteepenedSigmoid, Activation::SteepenedSigmoid, false),
        std::make_tuple(Activation::SteepenedSigmoid, Activation::SteepenedSigmoid, true),
        std::make_tuple(Activation::Sigmoid, Activation::Tanh, true),
        std::make_tuple(Activation::Gaussian, Activation::Gaussian, true),
        std::make_tuple(Activation::SteepenedSigmoid, Activation::Relu, false),
        std::make_tuple(Activation::Sigmoid, Activation::Identity, true)));

// the network's options reach the generated code: the bias input's value and synchronous
// propagation (every connection reads the last step) give the float network's outputs too
TEST(CodegenOptions, ABiasOtherThanOneAndSynchronousPropagationMatchTheFloatNetwork) {
  const auto g = handGenome(Activation::SteepenedSigmoid, Activation::Tanh, true);
  fwexport::ExportSpec spec;
  spec.inputs = fwexport::imuInputs(0.05, 0.2);
  const auto vectors = fwexport::generateVectors(spec, 3000, 5);
  int k = 0;
  std::vector<double> first_outputs;
  for (const auto propagation : {neat::Propagation::InOrder, neat::Propagation::Synchronous}) {
    for (const double bias : {1.0, -0.5}) {
      SCOPED_TRACE(std::string(neat::propagationName(propagation)) + " bias " +
                   std::to_string(bias));
      neat::Network net(g, {bias, propagation});
      const auto code = fwexport::generateC(net, spec);
      EXPECT_EQ(code.source.find("last[") != std::string::npos,
                propagation == neat::Propagation::Synchronous);
      const auto dir =
          fs::temp_directory_path() /
          ("neatpilot_codegen_options_" + std::to_string(::getpid()) + "_" + std::to_string(k++));
      fs::create_directories(dir);
      std::ofstream(dir / "np_net.h") << code.header;
      std::ofstream(dir / "np_net.c") << code.source;
      auto build = fwexport::HostBuild::compile(dir.string(), "np");
      EXPECT_LT(fwexport::compare(net, spec, build, vectors).worst_us, 1.0);
      fs::remove_all(dir);
      // the options change what the network computes, so the comparison above could tell
      net.reset();
      std::array<double, 6> in{0.1, -0.2, 0.49, 0.3, 0.0, -0.1};
      std::array<double, 4> out{};
      net.activate(in, out);
      net.activate(in, out);
      if (first_outputs.empty()) {
        first_outputs.assign(out.begin(), out.end());
      } else {
        EXPECT_NE(std::vector<double>(out.begin(), out.end()), first_outputs);
      }
    }
  }
  EXPECT_THROW(fwexport::generateC(neat::Network(g, {100.0, neat::Propagation::InOrder}), spec),
               std::invalid_argument);
}

TEST(CodegenLimits, RefusesWhatCouldOverflowOrDoesNotFit) {
  auto g = handGenome(Activation::Sigmoid, Activation::Sigmoid, false);
  g.connections[0].weight = 100;  // beyond +-64
  fwexport::ExportSpec spec;
  spec.inputs = fwexport::imuInputs(0.05, 0.2);
  EXPECT_THROW(fwexport::generateC(neat::Network(g), spec), std::invalid_argument);
  g.connections[0].weight = 1;
  spec.inputs.pop_back();  // five inputs for a six-input network
  EXPECT_THROW(fwexport::generateC(neat::Network(g), spec), std::invalid_argument);
}

}  // namespace
