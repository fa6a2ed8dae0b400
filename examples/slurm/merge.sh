#!/usr/bin/env bash
#SBATCH --job-name=wmr-merge
#SBATCH --cpus-per-task=1
#SBATCH --time=00:30:00
#SBATCH --output=wmr-merge-%j.out
#
# Merges the N shard folders OUT/shard-I-of-N that montecarlo-array.sh wrote into OUT/merged:
# runs.csv, summary.json and histogram.svg byte-identical to the unsharded `wmr montecarlo`,
# and index.html. A missing or failed shard is refused by name; nothing is written then.
#
# Environment: SHARDS (N, required), WMR and OUT as in montecarlo-array.sh.
set -euo pipefail
: "${SHARDS:?set SHARDS, the number of shards}"
wmr="${WMR:-wmr}"
out="${OUT:-out/wmr-montecarlo}"
dirs=()
for ((i = 1; i <= SHARDS; i++)); do dirs+=("$out/shard-$i-of-$SHARDS"); done
exec "$wmr" merge "${dirs[@]}" --out "$out/merged"
