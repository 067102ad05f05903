#!/usr/bin/env bash
# Submits n shards as a job array and the merge that waits for all of them (afterok):
#   scripts/slurm/submit.sh N SHARD_DIR OUT_DIR [--wait] -- STOCHSPEC_ARGS...
# e.g. scripts/slurm/submit.sh 16 shards merged -- spectrum -s jitter -n 4096 -m 100000
# STOCHSPEC names the binary (default: stochspec on PATH). With --wait it returns when the merge has finished,
# with the merge's exit status. Extra sbatch options (partition, account, time) go in SBATCH_* variables.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
[ $# -ge 4 ] || { echo "usage: $0 N SHARD_DIR OUT_DIR [--wait] -- STOCHSPEC_ARGS..." >&2; exit 2; }
n=$1 shards=$2 out=$3
shift 3
wait=()
[ "$1" = --wait ] && { wait=(--wait); shift; }
[ "$1" = -- ] || { echo "$0: expected -- before the stochspec arguments" >&2; exit 2; }
shift
mkdir -p "$shards" "$out"
export STOCHSPEC=${STOCHSPEC:-stochspec} SHARD_DIR=$shards OUT_DIR=$out
array=$(sbatch --parsable --array="0-$((n - 1))" --output="$shards/slurm-%A_%a.out" "$here/shard.sbatch" "$@")
echo "stochspec: shards: job array $array" >&2
sbatch --parsable "${wait[@]}" --dependency="afterok:${array%%;*}" --kill-on-invalid-dep=yes \
  --output="$out/slurm-merge-%j.out" "$here/merge.sbatch"
