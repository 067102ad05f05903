#!/usr/bin/env bash
# Kernel variants side by side on a noisy machine: runs `stochspec spectrum` from several builds in interleaved
# rounds (one run per build per round, so a slow phase of the machine hits all of them) and prints, per build,
# the min and median over the rounds of the per-realization GPU time of each spectrum stage.
#
#   bench/compare_builds.sh [-r ROUNDS] [-p MODE] [-n N] [-m M] BINARY...
#
# A BINARY is a stochspec executable (its shaders are embedded), e.g. copies of build/stochspec built with
# different kOpRows / kOpCols / kOpUnroll in shaders/common/shared.h. Defaults: 8 rounds of W1 (N 256, M 20) in
# exact32. The kernel-variant comparisons were measured this way.
set -euo pipefail
rounds=8 mode=exact32 n=256 m=20
while getopts "r:p:n:m:" opt; do
  case $opt in
    r) rounds=$OPTARG ;; p) mode=$OPTARG ;; n) n=$OPTARG ;; m) m=$OPTARG ;;
    *) echo "usage: $0 [-r ROUNDS] [-p MODE] [-n N] [-m M] BINARY..." >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
[ $# -gt 0 ] || { echo "usage: $0 [-r ROUNDS] [-p MODE] [-n N] [-m M] BINARY..." >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for ((round = 0; round < rounds; ++round)); do
  for i in $(seq 0 $(($# - 1))); do
    binary=${*:$((i + 1)):1}
    "$binary" spectrum -s random -n "$n" -m "$m" --precision "$mode" --out "$work/run" >/dev/null 2>"$work/stderr" ||
      { cat "$work/stderr" >&2; exit 1; }
    cp "$work/run/random.json" "$work/b$i-r$round.json"
  done
done
/usr/bin/python3 - "$work" "$rounds" "$@" <<'EOF'
import json, statistics, sys
work, rounds, binaries = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
first = json.load(open(f"{work}/b0-r0.json"))
print(f"# {first['device']['name']}; {first['command']}; {rounds} interleaved rounds; ms per realization, min (median)")
stages = ["phasors", "outer_product", "accumulate"]
print("| build | total | " + " | ".join(stages) + " |\n|---|---|" + "---|" * len(stages))
for i, binary in enumerate(binaries):
    runs = [json.load(open(f"{work}/b{i}-r{r}.json")) for r in range(rounds)]
    m = runs[0]["config"]["realizations"]
    cols = [[run["timings"]["spectrum_ms_per_realization"] for run in runs]]
    cols += [[run["timings"]["gpu_ms"][s] / m for run in runs] for s in stages]
    print(f"| {binary} | " + " | ".join(f"{min(c):.2f} ({statistics.median(c):.2f})" for c in cols) + " |")
EOF
