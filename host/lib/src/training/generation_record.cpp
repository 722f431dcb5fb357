#include <algorithm>
#include <string>
#include <vector>

#include "neatpilot/host/training/training_run.hpp"

namespace host {
namespace {

// every species' member count, age in generations and id, largest first, space-separated
void speciesColumns(const neat::Population& population, GenerationRow& row) {
  struct SpeciesCount {
    std::size_t size;
    int age;
    std::int64_t id;
  };
  std::vector<SpeciesCount> counts;
  for (const auto& sp : population.species()) {
    counts.push_back({sp.members.size(), population.generation() - sp.created, sp.id});
  }
  std::stable_sort(counts.begin(), counts.end(),
                   [](const auto& a, const auto& b) { return a.size > b.size; });
  for (const auto& c : counts) {
    const char* sep = row.species_sizes.empty() ? "" : " ";
    row.species_sizes += sep + std::to_string(c.size);
    row.species_ages += sep + std::to_string(c.age);
    row.species_ids += sep + std::to_string(c.id);
  }
}

}  // namespace

void recordGeneration(const TrainingRun& run, const neat::Population& population,
                      const GenerationReport& report, const ValidationResult& validated,
                      std::int64_t episodes) {
  const auto& st = report.stats;
  GenerationRow row;
  row.generation = population.generation() + 1;
  row.best_fitness = st.best_fitness;
  row.mean_fitness = st.mean_fitness;
  row.median_fitness = st.median_fitness;
  row.tally = report.tally;
  row.mean_complexity = st.mean_complexity;
  row.best_complexity = st.best_complexity;
  row.species = st.species;
  row.compatibility_threshold = st.compatibility_threshold;
  row.evaluations = report.evaluations;
  if (!run.validation_seeds.empty()) {
    row.validated = true;
    row.validation_fitness = validated.score.fitness;
    row.validation_succeeded = validated.score.succeeded;
    row.validation_completed = validated.score.completed;
  }
  speciesColumns(population, row);
  run.dir.append(row);
  for (const auto& reflight : report.reflights) run.dir.append(reflight);
  const double per_s = report.wall_s > 0 ? static_cast<double>(episodes) / report.wall_s : 0.0;
  run.dir.append(TimingRow{row.generation, report.wall_s, per_s});
}

}  // namespace host
