// What one generation's training episodes came to, counted once while scoring and carried as is
// to the console and to generations.csv.
#pragma once

namespace host {

struct GenerationTally {
  int completed = 0, succeeded = 0;  // genomes that completed / succeeded in every episode
  int crashes = 0, boundary_exits = 0, deflection_events = 0, alignment_events = 0;  // episodes
};

}  // namespace host
