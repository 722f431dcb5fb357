#include "neatpilot/neat/activation.hpp"

#include <array>
#include <cmath>

namespace neat {
namespace {

constexpr std::array<std::string_view, 6> kNames{
    "steepened_sigmoid", "sigmoid", "gaussian", "tanh", "relu", "identity"};

}  // namespace

double activate(Activation f, double x) {
  switch (f) {
    case Activation::SteepenedSigmoid:
      return 1.0 / (1.0 + std::exp(-4.9 * x));
    case Activation::Sigmoid:
      return 1.0 / (1.0 + std::exp(-x));
    case Activation::Gaussian:
      return std::exp(-x * x);
    case Activation::Tanh:
      return std::tanh(x);
    case Activation::Relu:
      return x > 0.0 ? x : 0.0;
    case Activation::Identity:
      return x;
  }
  return x;
}

std::string_view activationName(Activation f) {
  return kNames[static_cast<std::size_t>(f)];
}

std::optional<Activation> activationFromName(std::string_view name) {
  for (std::size_t i = 0; i < kNames.size(); ++i) {
    if (kNames[i] == name) return static_cast<Activation>(i);
  }
  return std::nullopt;
}

}  // namespace neat
