#include "neatpilot/neat/genome_json.hpp"

#include <cmath>
#include <string>

namespace neat {
namespace {

using nlohmann::json;

constexpr const char* kGenomeFormat = "neatpilot-genome";
constexpr const char* kPopulationFormat = "neatpilot-population";

const char* kindName(NodeKind k) {
  switch (k) {
    case NodeKind::Input:
      return "input";
    case NodeKind::Bias:
      return "bias";
    case NodeKind::Output:
      return "output";
    case NodeKind::Hidden:
      return "hidden";
  }
  return "?";
}

// typed field access with the field's path in every error
class Fields {
 public:
  Fields(const json& j, std::string path) : j_(j), path_(std::move(path)) {
    if (!j_.is_object()) fail("", "is not an object");
  }
  [[noreturn]] void fail(const std::string& key, const std::string& why) const {
    throw FormatError(path_ + (key.empty() ? "" : "." + key) + " " + why);
  }
  const json& at(const std::string& key) const {
    const auto it = j_.find(key);
    if (it == j_.end()) fail(key, "is missing");
    return *it;
  }
  template <class T>
  T integer(const std::string& key) const {
    const auto& v = at(key);
    if (!v.is_number_integer()) fail(key, "must be an integer");
    return v.get<T>();
  }
  double number(const std::string& key) const {
    const auto& v = at(key);
    if (!v.is_number()) fail(key, "must be a number");
    return v.get<double>();
  }
  bool boolean(const std::string& key) const {
    const auto& v = at(key);
    if (!v.is_boolean()) fail(key, "must be true or false");
    return v.get<bool>();
  }
  std::string text(const std::string& key) const {
    const auto& v = at(key);
    if (!v.is_string()) fail(key, "must be a string");
    return v.get<std::string>();
  }
  const json& array(const std::string& key) const {
    const auto& v = at(key);
    if (!v.is_array()) fail(key, "must be an array");
    return v;
  }
  std::string path(const std::string& key) const { return path_ + "." + key; }
  void format(const char* name, int version) const {
    if (text("format") != name) fail("format", std::string("must be \"") + name + "\"");
    const int v = integer<int>("version");
    if (v != version) {
      fail("version",
           "is " + std::to_string(v) + "; this build reads version " + std::to_string(version));
    }
  }

 private:
  const json& j_;
  std::string path_;
};

}  // namespace

json genomeToJson(const Genome& g) {
  json nodes = json::array();
  for (const auto& n : g.nodes) {
    nodes.push_back({{"id", n.id},
                     {"kind", kindName(n.kind)},
                     {"activation", std::string(activationName(n.activation))}});
  }
  json connections = json::array();
  for (const auto& c : g.connections) {
    connections.push_back({{"innovation", c.innovation},
                           {"from", c.from},
                           {"to", c.to},
                           {"weight", c.weight},
                           {"enabled", c.enabled}});
  }
  return {{"format", kGenomeFormat},
          {"version", kGenomeFormatVersion},
          {"id", g.id},
          {"inputs", g.inputs},
          {"outputs", g.outputs},
          {"fitness", g.fitness},
          {"evaluated", g.evaluated},
          {"nodes", nodes},
          {"connections", connections}};
}

Genome genomeFromJson(const json& j, const std::string& where) {
  const Fields f(j, where);
  f.format(kGenomeFormat, kGenomeFormatVersion);
  Genome g;
  g.id = f.integer<std::int64_t>("id");
  g.inputs = f.integer<int>("inputs");
  g.outputs = f.integer<int>("outputs");
  g.fitness = f.number("fitness");
  g.evaluated = f.boolean("evaluated");
  const auto& nodes = f.array("nodes");
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const Fields n(nodes[i], f.path("nodes[" + std::to_string(i) + "]"));
    NodeGene node;
    node.id = n.integer<std::int32_t>("id");
    const auto kind = n.text("kind");
    if (kind == "input") {
      node.kind = NodeKind::Input;
    } else if (kind == "bias") {
      node.kind = NodeKind::Bias;
    } else if (kind == "output") {
      node.kind = NodeKind::Output;
    } else if (kind == "hidden") {
      node.kind = NodeKind::Hidden;
    } else {
      n.fail("kind", "must be input, bias, output or hidden");
    }
    const auto act = activationFromName(n.text("activation"));
    if (!act) n.fail("activation", "is not an activation this build knows");
    node.activation = *act;
    g.nodes.push_back(node);
  }
  const auto& conns = f.array("connections");
  for (std::size_t i = 0; i < conns.size(); ++i) {
    const Fields c(conns[i], f.path("connections[" + std::to_string(i) + "]"));
    ConnectionGene gene;
    gene.innovation = c.integer<std::int64_t>("innovation");
    gene.from = c.integer<std::int32_t>("from");
    gene.to = c.integer<std::int32_t>("to");
    gene.weight = c.number("weight");
    gene.enabled = c.boolean("enabled");
    g.connections.push_back(gene);
  }
  try {
    checkGenome(g);
  } catch (const std::invalid_argument& e) {
    throw FormatError(where + ": " + e.what());
  }
  return g;
}

json populationToJson(const Population::Saved& s) {
  json genomes = json::array();
  for (const auto& g : s.genomes) genomes.push_back(genomeToJson(g));
  json species = json::array();
  for (const auto& sp : s.species) {
    species.push_back({{"id", sp.id},
                       {"best_fitness", sp.best_fitness},
                       {"last_improved", sp.last_improved},
                       {"created", sp.created},
                       {"representative", genomeToJson(sp.representative)}});
  }
  // the generator state as strings: JSON readers elsewhere lose 64-bit integers
  json out = {{"format", kPopulationFormat},
              {"version", kGenomeFormatVersion},
              {"generation", s.generation},
              {"threshold", s.threshold},
              {"next_innovation", s.next_innovation},
              {"next_node", s.next_node},
              {"next_genome_id", s.next_genome_id},
              {"next_species_id", s.next_species_id},
              {"rng_state", std::to_string(s.rng_state)},
              {"rng_increment", std::to_string(s.rng_increment)},
              {"best_improved", s.best_improved},
              {"genomes", genomes},
              {"species", species}};
  // before any generation was scored the best is -infinity, which JSON cannot hold
  if (std::isfinite(s.best_fitness)) out["best_fitness"] = s.best_fitness;
  return out;
}

Population::Saved populationFromJson(const json& j, const std::string& where) {
  const Fields f(j, where);
  f.format(kPopulationFormat, kGenomeFormatVersion);
  Population::Saved s;
  s.generation = f.integer<int>("generation");
  s.threshold = f.number("threshold");
  s.next_innovation = f.integer<std::int64_t>("next_innovation");
  s.next_node = f.integer<std::int32_t>("next_node");
  s.next_genome_id = f.integer<std::int64_t>("next_genome_id");
  s.next_species_id = f.integer<std::int64_t>("next_species_id");
  auto u64 = [&](const char* key) {
    const auto text = f.text(key);
    try {
      std::size_t used = 0;
      const auto v = std::stoull(text, &used);
      if (used != text.size()) throw std::invalid_argument(key);
      return static_cast<std::uint64_t>(v);
    } catch (const std::exception&) {
      f.fail(key, "must be a decimal 64-bit unsigned integer in a string");
    }
  };
  s.rng_state = u64("rng_state");
  s.rng_increment = u64("rng_increment");
  // the population-wide stagnation clock: the best fitness so far and the generation it last
  // improved (absent in older checkpoints: the clock then starts at the saved generation)
  s.best_improved = j.contains("best_improved") ? f.integer<int>("best_improved") : s.generation;
  if (j.contains("best_fitness")) s.best_fitness = f.number("best_fitness");
  const auto& genomes = f.array("genomes");
  for (std::size_t i = 0; i < genomes.size(); ++i) {
    s.genomes.push_back(genomeFromJson(genomes[i], f.path("genomes[" + std::to_string(i) + "]")));
  }
  if (s.genomes.empty()) f.fail("genomes", "is empty");
  const auto& species = f.array("species");
  for (std::size_t i = 0; i < species.size(); ++i) {
    const auto path = f.path("species[" + std::to_string(i) + "]");
    const Fields sp(species[i], path);
    Species out;
    out.id = sp.integer<std::int64_t>("id");
    out.best_fitness = sp.number("best_fitness");
    out.last_improved = sp.integer<int>("last_improved");
    out.created = sp.integer<int>("created");
    out.representative = genomeFromJson(sp.at("representative"), path + ".representative");
    s.species.push_back(std::move(out));
  }
  return s;
}

}  // namespace neat
