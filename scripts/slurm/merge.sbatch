#!/usr/bin/env bash
# The merge job of scripts/slurm/submit.sh, after every shard succeeded.
#   merge.sbatch TILER N WORK OUTPUT
#SBATCH --cpus-per-task=1
set -euo pipefail
tiler=$1 shards=$2 work=$3 output=$4
dirs=()
for ((i = 0; i < shards; ++i)); do dirs+=("$work/shard-$i"); done
exec "$tiler" merge "$output" "${dirs[@]}"
