// A decoded genome: a flat program evaluated without allocation. Nodes are evaluated in one
// fixed order (a topological order of the enabled connections; in a cycle, the lowest id first).
// Two ways to propagate, both reproduced by the exporter:
// - InOrder: values are updated in place, so a connection from a node that comes later in the
//   order reads that node's value from the previous activation: a one-step delay on exactly the
//   connections that close cycles. A feed-forward genome never reads an old value.
// - Synchronous: every connection reads its source's value from the previous activation (one
//   pass of the NEAT reference implementation): a signal crosses one connection per step, and
//   every connection is a one-step memory.
// Inputs and the bias always carry this activation's values. reset() zeroes the state at the
// start of an episode.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "neatpilot/neat/activation.hpp"
#include "neatpilot/neat/genome.hpp"

namespace neat {

enum class Propagation : std::uint8_t { InOrder, Synchronous };

/// "in_order", "synchronous"
std::string_view propagationName(Propagation p);
std::optional<Propagation> propagationFromName(std::string_view name);

struct NetworkOptions {
  double bias = 1.0;  ///< the bias input's value
  Propagation propagation = Propagation::InOrder;
};

class Network {
 public:
  Network() = default;
  explicit Network(const Genome& g, NetworkOptions options = {});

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
  const NetworkOptions& options() const { return options_; }

 private:
  NetworkOptions options_;
  int inputs_ = 0;
  std::vector<Step> steps_;
  std::vector<std::uint32_t> source_slot_;
  std::vector<double> weight_;
  std::vector<std::uint32_t> output_slot_;
  std::vector<double> values_;    // slots: inputs, bias, outputs, hidden (genome order)
  std::vector<double> previous_;  // Synchronous: the values all connections read this step
  bool recurrent_ = false;
};

}  // namespace neat
