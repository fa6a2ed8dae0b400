#!/usr/bin/env bash
#SBATCH --job-name=wmr-montecarlo
#SBATCH --cpus-per-task=4
#SBATCH --time=02:00:00
#SBATCH --output=wmr-montecarlo-%A_%a.out
#
# One Slurm array task = one shard of a `wmr montecarlo` study: task I of an array of N runs
# `wmr montecarlo SCENARIO --shard I/N` and writes the shard folder OUT/shard-I-of-N (complete
# or not at all). Submit it with submit.sh, or by hand: sbatch --array=1-N montecarlo-array.sh
#
# Environment (sbatch passes the submitting shell's by default):
#   SCENARIO   a built-in name or a scenario file (required)
#   WMR        the wmr program [default: `wmr` on PATH]
#   SHARDS     N, the number of shards [default: SLURM_ARRAY_TASK_COUNT]; give it when
#              resubmitting some tasks only (sbatch --array=3,5), or the count would be theirs
#   RUNS, SEED --runs and --seed of every shard [default: the scenario's]
#   OUT        the study's folder [default: out/wmr-montecarlo]
# Threads: SLURM_CPUS_PER_TASK when set (results do not depend on it).
set -euo pipefail
: "${SCENARIO:?set SCENARIO to a built-in name or a scenario file}"
: "${SLURM_ARRAY_TASK_ID:?run this as a Slurm array task: sbatch --array=1-N $0}"
wmr="${WMR:-wmr}"
shards="${SHARDS:-${SLURM_ARRAY_TASK_COUNT:?set SHARDS, the N of --shard I/N}}"
out="${OUT:-out/wmr-montecarlo}"
task="$SLURM_ARRAY_TASK_ID"
args=()
if [[ -n "${RUNS:-}" ]]; then args+=(--runs "$RUNS"); fi
if [[ -n "${SEED:-}" ]]; then args+=(--seed "$SEED"); fi
if [[ -n "${SLURM_CPUS_PER_TASK:-}" ]]; then args+=(--threads "$SLURM_CPUS_PER_TASK"); fi
exec "$wmr" montecarlo "$SCENARIO" --shard "$task/$shards" --quiet ${args[@]+"${args[@]}"} \
    --out "$out/shard-$task-of-$shards"
