#!/usr/bin/env bash
# Submits a sharded tiler run to Slurm (tiler/README.md "Batch: shards on Slurm
# and Kubernetes"): the N shards as one job array (`sbatch --array=0-(N-1)`,
# each task `merian-tiler --shard $SLURM_ARRAY_TASK_ID/N`), then the merge as a
# job that starts only when every task succeeded (`--dependency=afterok:`).
# Input, work and output directories must be on a path every node sees.
#
#   scripts/slurm/submit.sh --shards N --output DIR [--work DIR] [--tiler BIN]
#       [--sbatch-args "ARGS"] INPUT... [-- TILER_OPTIONS...]
#
#   --shards N        number of shards (array tasks)
#   --output DIR      the merged tileset (replaced atomically by the merge job)
#   --work DIR        the shards' outputs and the jobs' logs [DIR.shards]
#   --tiler BIN       merian-tiler on the nodes [build/tiler/merian-tiler]
#   --sbatch-args S   extra sbatch arguments for both jobs (partition, account, time...)
#
# Prints the array job's id and then the merge job's id, one a line; the merge
# job's state (scontrol show job ID) tells whether the whole run succeeded.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
shards='' output='' work='' tiler="$root/build/tiler/merian-tiler" extra=''
inputs=() options=()
usage() { sed -n '7,14p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//' >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --shards) shards=$2; shift 2 ;;
    --output) output=$2; shift 2 ;;
    --work) work=$2; shift 2 ;;
    --tiler) tiler=$2; shift 2 ;;
    --sbatch-args) extra=$2; shift 2 ;;
    --) shift; options=("$@"); break ;;
    -h|--help) usage ;;
    -*) echo "submit.sh: unknown option $1" >&2; usage ;;
    *) inputs+=("$1"); shift ;;
  esac
done
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || { echo "submit.sh: --shards N (N >= 1) is required" >&2; usage; }
[ -n "$output" ] || { echo "submit.sh: --output DIR is required" >&2; usage; }
[ ${#inputs[@]} -gt 0 ] || { echo "submit.sh: no INPUT given" >&2; usage; }
[ -x "$tiler" ] || { echo "submit.sh: $tiler is not an executable merian-tiler" >&2; exit 2; }
abs() { case "$1" in /*|PG:*) printf '%s' "$1" ;; *) printf '%s/%s' "$PWD" "$1" ;; esac; }
output=$(abs "$output")
work=$(abs "${work:-$output.shards}")
for i in "${!inputs[@]}"; do inputs[$i]=$(abs "${inputs[$i]}"); done
mkdir -p "$work/logs"
read -r -a extra_args <<< "$extra"

# the job scripts get everything as arguments: sbatch copies a script to the
# node's spool, so it cannot find anything relative to itself
array=$(sbatch --parsable "${extra_args[@]}" --job-name=merian-shard --array="0-$((shards - 1))" \
  --output="$work/logs/shard-%a.log" "$here/shard.sbatch" "$tiler" "$shards" "$work" "${inputs[@]}" -- "${options[@]}")
array=${array%%;*}
merge=$(sbatch --parsable "${extra_args[@]}" --job-name=merian-merge --dependency="afterok:$array" --kill-on-invalid-dep=yes \
  --output="$work/logs/merge.log" "$here/merge.sbatch" "$tiler" "$shards" "$work" "$output")
echo "$array"
echo "${merge%%;*}"
