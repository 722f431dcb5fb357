#include <algorithm>

#include "neatpilot/host/training/training_run.hpp"

namespace host {
namespace {

void writeChampion(TrainingRun& run, const neat::Genome& genome, int generation,
                   const ValidationScore& validation) {
  run.champion.present = true;
  run.champion.pilot = {genome,
                        run.setup.io,
                        generation + 1,
                        trainingEpisodeSeed(run.setup.seed, generation, 0),
                        validation,
                        {},
                        profileOf(run.setup.config)};
  writePilotFile(run.dir.champion().string(), run.champion.pilot);
}

// the re-flown genome that did best on the bench (the better rank on a tie), when it beats the
// champion's own re-flight
void crownByReflight(TrainingRun& run, std::span<const neat::Genome> genomes, int generation,
                     const ValidationResult& validated, std::span<const ReflightRow> reflights) {
  if (reflights.empty()) return;
  const auto best = std::max_element(
      reflights.begin(), reflights.end(),
      [](const ReflightRow& a, const ReflightRow& b) { return a.bench_fitness < b.bench_fitness; });
  const auto& current = run.champion;
  if (current.present && current.reflight_fitness &&
      !(best->bench_fitness > *current.reflight_fitness)) {
    return;
  }
  const auto genome = std::find_if(genomes.begin(), genomes.end(),
                                   [&](const neat::Genome& g) { return g.id == best->genome_id; });
  if (genome == genomes.end()) return;
  const bool validated_too = validated.best && genomes[*validated.best].id == best->genome_id;
  writeChampion(run, *genome, generation, validated_too ? validated.score : ValidationScore{});
  run.champion.reflight_fitness = best->bench_fitness;
}

}  // namespace

void crownChampion(TrainingRun& run, std::span<const neat::Genome> genomes, int generation,
                   const ValidationResult& validated, std::size_t best_index,
                   std::span<const ReflightRow> reflights) {
  if (run.setup.crown_by_reflight) {
    crownByReflight(run, genomes, generation, validated, reflights);
    return;
  }
  const bool by_validation = validated.best.has_value();
  const auto& best = genomes[by_validation ? *validated.best : best_index];
  const auto& current = run.champion;
  const bool better =
      !current.present || (by_validation ? validated.score.better(current.pilot.validation)
                                         : best.fitness > current.pilot.genome.fitness);
  if (!better) return;
  writeChampion(run, best, generation, by_validation ? validated.score : ValidationScore{});
}

}  // namespace host
