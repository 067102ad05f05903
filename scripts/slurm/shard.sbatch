#!/usr/bin/env bash
# One shard per array task (docs/shards.md): stochspec ARGS --shard $SLURM_ARRAY_TASK_ID/<tasks> into $SHARD_DIR.
# --resume: a requeued or preempted task continues from its checkpoint instead of starting over.
#   sbatch --array=0-$((n - 1)) --export=ALL,STOCHSPEC=/path/to/stochspec,SHARD_DIR=shards \
#     scripts/slurm/shard.sbatch spectrum -s jitter -n 1024 -m 100000
#SBATCH --job-name=stochspec-shard
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
set -euo pipefail
: "${STOCHSPEC:=stochspec}" "${SHARD_DIR:?set SHARD_DIR to the folder the shards go to}"
# The array's size: SLURM_ARRAY_TASK_COUNT, or from the bounds for an array numbered 0..n-1.
tasks=${SLURM_ARRAY_TASK_COUNT:-$((SLURM_ARRAY_TASK_MAX + 1))}
exec "$STOCHSPEC" "$@" --shard "$SLURM_ARRAY_TASK_ID/$tasks" --resume --out "$SHARD_DIR"
