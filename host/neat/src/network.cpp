#include "neatpilot/neat/network.hpp"

#include <algorithm>
#include <cassert>
#include <stdexcept>

namespace neat {

Network::Network(const Genome& g, NetworkOptions options) : options_(options), inputs_(g.inputs) {
  const std::size_t n = g.nodes.size();
  auto slot = [&](std::int32_t id) {
    const auto* node = g.findNode(id);
    if (!node) throw std::invalid_argument("network: connection names a missing node");
    return static_cast<std::uint32_t>(node - g.nodes.data());
  };
  // incoming enabled connections per node, in innovation order
  std::vector<std::vector<const ConnectionGene*>> incoming(n);
  std::vector<int> pending(n, 0);  // incoming connections from nodes not yet placed
  for (const auto& c : g.connections) {
    if (!c.enabled) continue;
    incoming[slot(c.to)].push_back(&c);
  }
  std::vector<char> placed(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto kind = g.nodes[i].kind;
    if (kind == NodeKind::Input || kind == NodeKind::Bias) placed[i] = 1;
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (const auto* c : incoming[i]) {
      if (!placed[slot(c->from)]) ++pending[i];
    }
  }
  // Kahn's order; when only cycles remain, the lowest-id waiting node goes next
  std::vector<std::uint32_t> order;
  std::size_t remaining = 0;
  for (std::size_t i = 0; i < n; ++i) remaining += placed[i] ? 0 : 1;
  std::vector<std::vector<std::uint32_t>> outgoing(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (const auto* c : incoming[i])
      outgoing[slot(c->from)].push_back(static_cast<std::uint32_t>(i));
  }
  while (remaining > 0) {
    std::size_t next = n;
    for (std::size_t i = 0; i < n && next == n; ++i) {
      if (!placed[i] && pending[i] == 0) next = i;
    }
    if (next == n) {
      for (std::size_t i = 0; i < n && next == n; ++i) {
        if (!placed[i]) next = i;
      }
    }
    placed[next] = 1;
    --remaining;
    order.push_back(static_cast<std::uint32_t>(next));
    for (const auto t : outgoing[next]) {
      if (!placed[t]) --pending[t];
    }
  }
  std::vector<std::size_t> position(n, 0);
  for (std::size_t k = 0; k < order.size(); ++k) position[order[k]] = k + 1;  // inputs: 0

  for (const auto i : order) {
    Step s{i, static_cast<std::uint32_t>(source_slot_.size()), 0, g.nodes[i].activation};
    // Sum the values in the order they become ready (inputs and last activation's values, then
    // nodes in evaluation order), so that a node waits on its latest source for one multiply-add
    // instead of the rest of its sum: most of an activation is one chain of dependent nodes.
    const auto ready = [&](const ConnectionGene* c) {
      const auto p = position[slot(c->from)];
      return p < position[i] ? p : 0;
    };
    std::stable_sort(
        incoming[i].begin(), incoming[i].end(),
        [&](const ConnectionGene* a, const ConnectionGene* b) { return ready(a) < ready(b); });
    for (const auto* c : incoming[i]) {
      const auto src = slot(c->from);
      // reads last activation's value: a cycle in order, any node-to-node connection in step
      const bool from_node = position[src] > 0;
      if (position[src] >= position[i] ||
          (options_.propagation == Propagation::Synchronous && from_node)) {
        recurrent_ = true;
      }
      source_slot_.push_back(src);
      weight_.push_back(c->weight);
    }
    s.conn_end = static_cast<std::uint32_t>(source_slot_.size());
    steps_.push_back(s);
  }
  for (int k = 0; k < g.outputs; ++k) output_slot_.push_back(slot(g.outputId(k)));
  values_.assign(n, 0.0);
  if (options_.propagation == Propagation::Synchronous) previous_.assign(n, 0.0);
  reset();
}

std::string_view propagationName(Propagation p) {
  return p == Propagation::Synchronous ? "synchronous" : "in_order";
}

std::optional<Propagation> propagationFromName(std::string_view name) {
  if (name == "in_order") return Propagation::InOrder;
  if (name == "synchronous") return Propagation::Synchronous;
  return std::nullopt;
}

void Network::reset() {
  std::fill(values_.begin(), values_.end(), 0.0);
  if (!values_.empty()) values_[static_cast<std::size_t>(inputs_)] = options_.bias;
}

void Network::activate(std::span<const double> in, std::span<double> out) {
  // checked in debug builds only: the closed loop calls this every pilot period
  assert(in.size() >= static_cast<std::size_t>(inputs_) && "too few inputs");
  assert(out.size() >= output_slot_.size() && "too few outputs");
  double* v = values_.data();
  // inputs saturate where ReLU and identity nodes do: the exported code's Q16.16 range
  for (int i = 0; i < inputs_; ++i) {
    v[i] = std::clamp(in[static_cast<std::size_t>(i)], -kUnboundedLimit, kUnboundedLimit);
  }
  const std::uint32_t* src = source_slot_.data();
  const double* w = weight_.data();
  // in order, nodes read the values as they are updated; synchronously, all read a copy taken
  // before any is (this step's inputs, last step's nodes)
  const double* read = v;
  if (options_.propagation == Propagation::Synchronous) {
    std::copy(values_.begin(), values_.end(), previous_.begin());
    read = previous_.data();
  }
  for (const auto& s : steps_) {
    double sum = 0;
    for (std::uint32_t c = s.conn_begin; c < s.conn_end; ++c) sum += w[c] * read[src[c]];
    v[s.slot] = neat::activate(s.activation, sum);
  }
  for (std::size_t k = 0; k < output_slot_.size(); ++k) out[k] = v[output_slot_[k]];
}

}  // namespace neat
