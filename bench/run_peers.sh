#!/usr/bin/env bash
# Peers for `stochspec bench`: FINUFFT (pip) and numpy in a virtual environment under build/, then bench/peers.py
# on the bench.json given (default: the newest results/bench/*/bench.json). Benchmark tools only.
set -euo pipefail
cd "$(dirname "$0")/.."
venv=build/peers-venv
[ -x "$venv/bin/python" ] || /usr/bin/python3 -m venv --system-site-packages "$venv"
"$venv/bin/python" -c "import finufft" 2>/dev/null || "$venv/bin/pip" install -q finufft
bench_json=${1:-$(ls -t results/bench/*/bench.json | head -1)}
shift || true
stochspec=(); [ -x build/stochspec ] && stochspec=(--stochspec build/stochspec)
"$venv/bin/python" bench/peers.py "$bench_json" "${stochspec[@]}" "$@"
