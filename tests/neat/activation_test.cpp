#include <gtest/gtest.h>

#include <cmath>

#include "neatpilot/neat/activation.hpp"

namespace {

using neat::Activation;

TEST(Activation, HandComputedValues) {
  EXPECT_DOUBLE_EQ(neat::activate(Activation::SteepenedSigmoid, 0.0), 0.5);
  EXPECT_NEAR(neat::activate(Activation::SteepenedSigmoid, 0.5), 1.0 / (1.0 + std::exp(-2.45)),
              1e-15);
  EXPECT_NEAR(neat::activate(Activation::SteepenedSigmoid, 1.0), 0.992608, 1e-6);
  EXPECT_NEAR(neat::activate(Activation::Sigmoid, 1.0), 0.731059, 1e-6);
  EXPECT_NEAR(neat::activate(Activation::Gaussian, 1.0), 0.367879, 1e-6);
  EXPECT_DOUBLE_EQ(neat::activate(Activation::Gaussian, 0.0), 1.0);
  EXPECT_NEAR(neat::activate(Activation::Tanh, -0.5), -0.462117, 1e-6);
  EXPECT_DOUBLE_EQ(neat::activate(Activation::Relu, -2.0), 0.0);
  EXPECT_DOUBLE_EQ(neat::activate(Activation::Relu, 2.0), 2.0);
  EXPECT_DOUBLE_EQ(neat::activate(Activation::Identity, -3.25), -3.25);
}

TEST(Activation, NamesRoundTrip) {
  for (auto f : {Activation::SteepenedSigmoid, Activation::Sigmoid, Activation::Gaussian,
                 Activation::Tanh, Activation::Relu, Activation::Identity}) {
    EXPECT_EQ(neat::activationFromName(neat::activationName(f)), f);
  }
  EXPECT_FALSE(neat::activationFromName("softmax"));
}

}  // namespace
