#!/usr/bin/env bash
# A Furrow study on a Slurm cluster: one MPI process per node, each using
# all its node's cores (--jobs), rank 0 writing the study directory.
#
#   sbatch scripts/slurm_study.sbatch config/studies/mink_tag_spacing.yaml out/mink_full
#
# The study directory (second argument) must be on a file system rank 0's
# node can write; the study, scenario and vehicle files must be readable,
# with identical contents, on every node (a shared home or project
# directory, or a copy on each). Every worker checks their hashes against
# rank 0's before its first run, and the job stops (exit 2) naming the
# file and the node if one differs.
#
# After a node failure (the job ends; every run finished before it is in
# runs.csv), submit the same script again with --resume as third argument:
#
#   sbatch scripts/slurm_study.sbatch config/studies/mink_tag_spacing.yaml out/mink_full --resume
#
#SBATCH --job-name=furrow-study
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=32
#SBATCH --time=04:00:00
#SBATCH --output=furrow-study-%j.log

set -euo pipefail

study="${1:?usage: sbatch slurm_study.sbatch STUDY.yaml OUT_DIR [--resume]}"
out="${2:?usage: sbatch slurm_study.sbatch STUDY.yaml OUT_DIR [--resume]}"
resume="${3:-}"
if [ -n "$resume" ] && [ "$resume" != "--resume" ]; then
  echo "slurm_study: third argument must be --resume, got '$resume'" >&2
  exit 2
fi

# The furrow binary: FURROW on the submit host's environment, else the
# build tree next to this script, else the PATH.
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
furrow="${FURROW:-$here/build/apps/furrow}"
if [ ! -x "$furrow" ]; then
  furrow="$(command -v furrow || true)"
fi
if [ -z "$furrow" ]; then
  echo "slurm_study: no furrow binary (set FURROW=/path/to/furrow)" >&2
  exit 2
fi

# One thread per allocated core of each task; runs are single-threaded.
jobs="${SLURM_CPUS_PER_TASK:-1}"

# srun starts the MPI processes through Slurm's PMIx (Open MPI built with
# Slurm support); `mpirun` inside the allocation works as well.
srun --mpi=pmix "$furrow" study "$study" --out "$out" --jobs "$jobs" $resume
