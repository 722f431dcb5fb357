// A decoded genome: a flat program evaluated without allocation. Nodes are evaluated in one
// fixed order (a topological order of the enabled connections; in a cycle, the lowest id first).
// Values persist between activations and are updated in place, so a connection from a node that
// comes later in the order reads that node's value from the previous activation: a one-step
// delay on exactly the connections that close cycles. A feed-forward genome never reads an old
// value. reset() zeroes the state at the start of an episode. The exporter reproduces this.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "neatpilot/neat/activation.hpp"
#include "neatpilot/neat/genome.hpp"

namespace neat {

class Network {
 public:
  Network() = default;
  explicit Network(const Genome& g);

  /// `in` has inputs() values (the bias is added here), each saturated at +-kUnboundedLimit;
  /// `out` gets outputs() values. Shorter spans are a bug, caught by an assertion in debug builds.
  void activate(std::span<const double> in, std::span<double> out);
  void reset();

  int inputs() const { return inputs_; }
  int outputs() const { return static_cast<int>(output_slot_.size()); }
  /// Evaluated nodes in order, each with its incoming connections [conn_begin, conn_end).
  struct Step {
    std::uint32_t slot;  // index into the value array
    std::uint32_t conn_begin, conn_end;
    Activation activation;
  };
  std::span<const Step> steps() const { return steps_; }
  std::span<const std::uint32_t> sources() const { return source_slot_; }
  std::span<const double> weights() const { return weight_; }
  std::span<const std::uint32_t> outputSlots() const { return output_slot_; }
  std::size_t slots() const { return values_.size(); }
  /// True when some connection reads a value from the previous activation.
  bool recurrent() const { return recurrent_; }

 private:
  int inputs_ = 0;
  std::vector<Step> steps_;
  std::vector<std::uint32_t> source_slot_;
  std::vector<double> weight_;
  std::vector<std::uint32_t> output_slot_;
  std::vector<double> values_;  // slots: inputs, bias, outputs, hidden (genome order)
  bool recurrent_ = false;
};

}  // namespace neat
