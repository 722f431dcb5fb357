#include "neatpilot/neat/operators.hpp"

#include <algorithm>
#include <cmath>

namespace neat {
namespace {

void insertNode(Genome& g, const NodeGene& n) {
  const auto it = std::lower_bound(g.nodes.begin(), g.nodes.end(), n.id,
                                   [](const NodeGene& a, std::int32_t v) { return a.id < v; });
  g.nodes.insert(it, n);
}

void insertConnection(Genome& g, const ConnectionGene& c) {
  const auto it =
      std::lower_bound(g.connections.begin(), g.connections.end(), c.innovation,
                       [](const ConnectionGene& a, std::int64_t v) { return a.innovation < v; });
  g.connections.insert(it, c);
}

double clampWeight(double w, const NeatParams& p) {
  return std::clamp(w, -p.weight_max, p.weight_max);
}

void mutateToggle(Genome& g, Rng& rng, bool recurrent) {
  if (g.connections.empty()) return;
  auto& c = g.connections[rng.below(static_cast<std::uint32_t>(g.connections.size()))];
  // re-enabling may not close a cycle in a feed-forward run
  if (!c.enabled && !recurrent) {
    c.enabled = true;
    const bool cycle = hasCycle(g);
    c.enabled = !cycle;
    return;
  }
  c.enabled = !c.enabled;
}

void mutateDelete(Genome& g, Rng& rng) {
  if (g.connections.size() <= 1) return;
  g.connections.erase(g.connections.begin() +
                      rng.below(static_cast<std::uint32_t>(g.connections.size())));
  // a hidden node with no connections left goes too
  std::erase_if(g.nodes, [&](const NodeGene& n) {
    return n.kind == NodeKind::Hidden &&
           std::none_of(g.connections.begin(), g.connections.end(),
                        [&](const ConnectionGene& c) { return c.from == n.id || c.to == n.id; });
  });
}

void mutateActivation(Genome& g, Rng& rng) {
  const auto hidden = g.hiddenCount();
  if (hidden == 0) return;
  auto pick = static_cast<int>(rng.below(static_cast<std::uint32_t>(hidden)));
  for (auto& n : g.nodes) {
    if (n.kind != NodeKind::Hidden) continue;
    if (pick-- == 0) {
      n.activation = static_cast<Activation>(rng.below(kActivationCount));
      return;
    }
  }
}

}  // namespace

std::int64_t initialInnovationCount(const NeatParams& p) {
  return static_cast<std::int64_t>(p.inputs + 1) * p.outputs;
}

std::int32_t initialNodeCount(const NeatParams& p) {
  return p.inputs + 1 + p.outputs;
}

Genome initialGenome(const NeatParams& p, std::int64_t id, Rng& rng) {
  Genome g;
  g.id = id;
  g.inputs = p.inputs;
  g.outputs = p.outputs;
  for (int i = 0; i < initialNodeCount(p); ++i) {
    const NodeKind kind = i < p.inputs    ? NodeKind::Input
                          : i == p.inputs ? NodeKind::Bias
                                          : NodeKind::Output;
    g.nodes.push_back({i, kind, p.activation});
  }
  std::int64_t innovation = 0;
  for (int o = 0; o < p.outputs; ++o) {
    for (int i = 0; i <= p.inputs; ++i) {
      g.connections.push_back({innovation++, i, g.outputId(o),
                               rng.uniform(-p.weight_init_range, p.weight_init_range), true});
    }
  }
  return g;
}

void mutateWeights(Genome& g, const NeatParams& p, Rng& rng) {
  for (auto& c : g.connections) {
    if (p.weight_connection_prob < 1.0 && !rng.chance(p.weight_connection_prob)) continue;
    if (rng.chance(p.weight_perturb_prob)) {
      c.weight =
          clampWeight(c.weight + rng.uniform(-p.weight_perturb_power, p.weight_perturb_power), p);
    } else {
      c.weight = rng.uniform(-p.weight_init_range, p.weight_init_range);
    }
  }
}

bool mutateAddNode(Genome& g, const NeatParams& p, InnovationTracker& tracker, Rng& rng) {
  std::vector<std::size_t> enabled;
  for (std::size_t i = 0; i < g.connections.size(); ++i) {
    if (g.connections[i].enabled) enabled.push_back(i);
  }
  if (enabled.empty()) return false;
  const auto pick = enabled[rng.below(static_cast<std::uint32_t>(enabled.size()))];
  const ConnectionGene old = g.connections[pick];
  const auto split = tracker.split(old.innovation, old.from, old.to);
  // this genome split the same connection before (then re-enabled it): nothing new to add
  if (g.findNode(split.node)) return false;
  g.connections[pick].enabled = false;
  const auto* to = g.findNode(old.to);
  const Activation f = p.per_node_activation ? to->activation : p.activation;
  insertNode(g, {split.node, NodeKind::Hidden, f});
  // neutral split: the new path carries the old signal as closely as the activation allows
  insertConnection(g, {split.in_innovation, old.from, split.node, 1.0, true});
  insertConnection(g, {split.out_innovation, split.node, old.to, old.weight, true});
  return true;
}

bool mutateAddConnection(Genome& g, const NeatParams& p, InnovationTracker& tracker, Rng& rng) {
  const auto n = static_cast<std::uint32_t>(g.nodes.size());
  for (int attempt = 0; attempt < p.add_connection_tries; ++attempt) {
    const auto& from = g.nodes[rng.below(n)];
    const auto& to = g.nodes[rng.below(n)];
    if (to.kind == NodeKind::Input || to.kind == NodeKind::Bias) continue;
    if (g.hasConnection(from.id, to.id)) continue;
    if (!p.recurrent && createsCycle(g, from.id, to.id)) continue;
    insertConnection(g, {tracker.connection(from.id, to.id), from.id, to.id,
                         rng.uniform(-p.weight_init_range, p.weight_init_range), true});
    return true;
  }
  return false;
}

void mutate(Genome& g, const NeatParams& p, InnovationTracker& tracker, Rng& rng) {
  // structural mutations replace weight mutation, as in the original code
  if (rng.chance(p.add_node_prob)) {
    mutateAddNode(g, p, tracker, rng);
  } else if (rng.chance(p.add_connection_prob)) {
    mutateAddConnection(g, p, tracker, rng);
  } else {
    if (rng.chance(p.weight_mutate_prob)) mutateWeights(g, p, rng);
    if (rng.chance(p.toggle_enable_prob)) mutateToggle(g, rng, p.recurrent);
    if (rng.chance(p.delete_connection_prob)) mutateDelete(g, rng);
    if (p.per_node_activation && rng.chance(p.mutate_activation_prob)) mutateActivation(g, rng);
  }
  g.evaluated = false;
  g.fitness = 0;
}

Genome crossover(const Genome& a, const Genome& b, const NeatParams& p, std::int64_t child_id,
                 Rng& rng) {
  const bool equal = a.fitness == b.fitness;
  const bool a_fitter =
      a.fitness > b.fitness ||
      (equal && (!p.ties_prefer_smaller || a.connections.size() <= b.connections.size()));
  const Genome& fit = a_fitter ? a : b;
  const Genome& weak = a_fitter ? b : a;
  const bool mix_unmatched = equal && !p.ties_prefer_smaller;
  Genome child;
  child.id = child_id;
  child.inputs = fit.inputs;
  child.outputs = fit.outputs;
  std::vector<const ConnectionGene*> from_weak;  // unmatched genes of the weaker parent

  std::size_t i = 0, k = 0;
  auto inherit = [&](ConnectionGene c, bool disabled_in_a_parent) {
    if (disabled_in_a_parent) c.enabled = !rng.chance(p.disable_inherit_prob);
    child.connections.push_back(c);
  };
  while (i < fit.connections.size() || k < weak.connections.size()) {
    const ConnectionGene* f = i < fit.connections.size() ? &fit.connections[i] : nullptr;
    const ConnectionGene* w = k < weak.connections.size() ? &weak.connections[k] : nullptr;
    if (f && w && f->innovation == w->innovation) {
      const ConnectionGene& pick = rng.chance(0.5) ? *f : *w;
      inherit(pick, !f->enabled || !w->enabled);
      ++i;
      ++k;
    } else if (f && (!w || f->innovation < w->innovation)) {
      inherit(*f, !f->enabled);
      ++i;
    } else {
      if (mix_unmatched && rng.chance(0.5)) from_weak.push_back(w);
      ++k;
    }
  }
  // node genes: every node of the fitter parent, then those the weaker parent's genes need
  child.nodes = fit.nodes;
  for (const auto* c : from_weak) {
    for (const auto id : {c->from, c->to}) {
      if (child.findNode(id)) continue;
      const NodeGene* src = weak.findNode(id);
      insertNode(child, *src);
    }
    if (child.hasConnection(c->from, c->to)) continue;
    ConnectionGene gene = *c;
    if (!gene.enabled) gene.enabled = !rng.chance(p.disable_inherit_prob);
    if (gene.enabled && !p.recurrent && createsCycle(child, gene.from, gene.to)) continue;
    insertConnection(child, gene);
  }
  // a gene disabled in the fitter parent and enabled again in the child may close a cycle there
  if (!p.recurrent) {
    std::vector<std::size_t> revived;
    for (std::size_t n = 0; n < child.connections.size(); ++n) {
      auto& c = child.connections[n];
      const auto* in_fit =
          std::find_if(fit.connections.begin(), fit.connections.end(),
                       [&](const ConnectionGene& o) { return o.innovation == c.innovation; })
              .base();
      if (c.enabled && in_fit != fit.connections.data() + fit.connections.size() &&
          !in_fit->enabled) {
        c.enabled = false;
        revived.push_back(n);
      }
    }
    for (const auto n : revived) {
      auto& c = child.connections[n];
      c.enabled = !createsCycle(child, c.from, c.to);
    }
  }
  // drop nodes of the weaker parent that ended up unconnected
  std::erase_if(child.nodes, [&](const NodeGene& n) {
    return n.kind == NodeKind::Hidden && !fit.findNode(n.id) &&
           std::none_of(child.connections.begin(), child.connections.end(),
                        [&](const ConnectionGene& c) { return c.from == n.id || c.to == n.id; });
  });
  return child;
}

double compatibilityDistance(const Genome& a, const Genome& b, const NeatParams& p) {
  const auto& x = a.connections;
  const auto& y = b.connections;
  std::size_t i = 0, k = 0;
  int disjoint = 0, excess = 0, matching = 0;
  double weight_diff = 0;
  const std::int64_t x_max = x.empty() ? -1 : x.back().innovation;
  const std::int64_t y_max = y.empty() ? -1 : y.back().innovation;
  while (i < x.size() || k < y.size()) {
    if (i < x.size() && k < y.size() && x[i].innovation == y[k].innovation) {
      weight_diff += std::abs(x[i].weight - y[k].weight);
      ++matching;
      ++i;
      ++k;
    } else if (k >= y.size() || (i < x.size() && x[i].innovation < y[k].innovation)) {
      (x[i].innovation > y_max ? excess : disjoint) += 1;
      ++i;
    } else {
      (y[k].innovation > x_max ? excess : disjoint) += 1;
      ++k;
    }
  }
  const std::size_t larger = std::max(x.size(), y.size());
  const double n =
      static_cast<int>(larger) < p.normalise_below_genes ? 1.0 : static_cast<double>(larger);
  const double w = matching > 0 ? weight_diff / matching : 0.0;
  return p.excess_coefficient * excess / n + p.disjoint_coefficient * disjoint / n +
         p.weight_coefficient * w;
}

}  // namespace neat
