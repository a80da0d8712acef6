#!/usr/bin/env bash
# One array task of scripts/slurm/submit.sh: share $SLURM_ARRAY_TASK_ID of N.
#   shard.sbatch TILER N WORK INPUT... -- TILER_OPTIONS...
#SBATCH --cpus-per-task=1
set -euo pipefail
tiler=$1 shards=$2 work=$3
shift 3
inputs=()
while [ $# -gt 0 ] && [ "$1" != -- ]; do inputs+=("$1"); shift; done
[ $# -gt 0 ] && shift
i=${SLURM_ARRAY_TASK_ID:?not run as a Slurm array task}
# --resume: a shard whose output is up to date (manifest.json) is kept, so a
# resubmitted run re-tiles only what did not finish or what its input changed
exec "$tiler" "${inputs[@]}" "$@" --shard "$i/$shards" --resume --threads "${SLURM_CPUS_PER_TASK:-1}" --progress json -o "$work/shard-$i"
