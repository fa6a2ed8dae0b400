#!/usr/bin/env bash
# Submits a sharded `wmr montecarlo` study to Slurm: a job array of N shards
# (montecarlo-array.sh), then a merge job (merge.sh) that starts once every shard succeeded
# (--dependency=afterok).
#
#   examples/slurm/submit.sh SCENARIO N [sbatch options for both jobs, e.g. --partition=cpu]
#
# Environment: WMR, RUNS, SEED, OUT as in montecarlo-array.sh; they are passed to the jobs.
set -euo pipefail
if [[ $# -lt 2 ]]; then
    echo "usage: $0 SCENARIO N [sbatch options]" >&2
    exit 2
fi
here="$(cd "$(dirname "$0")" && pwd)"
export SCENARIO="$1" SHARDS="$2"
export OUT="${OUT:-out/wmr-montecarlo}"
shift 2
array="$(sbatch --parsable --array="1-$SHARDS" --export=ALL "$@" "$here/montecarlo-array.sh")"
array="${array%%;*}" # --parsable prints JOBID or JOBID;CLUSTER
merge="$(sbatch --parsable --dependency="afterok:$array" --export=ALL "$@" "$here/merge.sh")"
merge="${merge%%;*}"
echo "submitted shards: array job $array (tasks 1-$SHARDS); merge: job $merge"
echo "shard folders: $OUT/shard-I-of-$SHARDS; merged study: $OUT/merged"
