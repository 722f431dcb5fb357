#include "neatpilot/host/training/training_run.hpp"

namespace host {

void crownChampion(TrainingRun& run, std::span<const neat::Genome> genomes, int generation,
                   const ValidationResult& validated, std::size_t best_index) {
  const bool by_validation = validated.best.has_value();
  const auto& best = genomes[by_validation ? *validated.best : best_index];
  const auto& current = run.champion;
  const bool better =
      !current.present || (by_validation ? validated.score.better(current.pilot.validation)
                                         : best.fitness > current.pilot.genome.fitness);
  if (!better) return;
  run.champion.present = true;
  run.champion.pilot = {best,
                        run.setup.io,
                        generation + 1,
                        trainingEpisodeSeed(run.setup.seed, generation, 0),
                        by_validation ? validated.score : ValidationScore{},
                        {},
                        profileOf(run.setup.config)};
  writePilotFile(run.dir.champion().string(), run.champion.pilot);
}

}  // namespace host
