#!/bin/bash
# neatpilot training under Slurm: one task per node with its cores as threads, every batch of
# episodes spread over the tasks (train --mpi; Open MPI joins them through Slurm's PMIx).
# The arguments are train's, for example:
#   sbatch configs/slurm/train.sbatch --config configs/experiments/hover_robust.ini \
#     --set neat.population_size=400 --out runs/big --seed 1
# `neatpilot` must be on the nodes' PATH; options given to sbatch override those below.
#SBATCH --job-name=neatpilot
#SBATCH --nodes=8
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=32
#SBATCH --time=01:00:00
srun --mpi=pmix --kill-on-bad-exit=0 neatpilot train "$@" --threads "${SLURM_CPUS_PER_TASK:-1}" --mpi
