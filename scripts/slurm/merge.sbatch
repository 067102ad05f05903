#!/usr/bin/env bash
# The merge after the array (--dependency=afterok:<array job>): every shard in $SHARD_DIR into $OUT_DIR.
#SBATCH --job-name=stochspec-merge
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
set -euo pipefail
: "${STOCHSPEC:=stochspec}" "${SHARD_DIR:?set SHARD_DIR}" "${OUT_DIR:?set OUT_DIR}"
shards=()
for f in "$SHARD_DIR"/*.shard-*-of-*.state; do
  [[ $f == *.checkpoint.state ]] || shards+=("$f")  # a finished task leaves none; never merge one
done
exec "$STOCHSPEC" merge "${shards[@]}" --out "$OUT_DIR" "$@"
