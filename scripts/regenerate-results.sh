#!/usr/bin/env bash
# Rewrites the committed reference results under results/ — the only thing that does; every other run writes into
# stochspec-out/ (or --out). Each group lists the exact commands that wrote its folder, so a results file can be
# traced to one line here. Device-named folders (results/bench/<device>/, results/render/<device>/) are written for
# the device that runs this.
#   scripts/regenerate-results.sh                 fig2 samplers theory integration render (lavapipe: tens of minutes)
#   scripts/regenerate-results.sh fig2 theory     only the groups named
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
s=build/stochspec

fig2() { $s run experiments/fig2.toml --out results/fig2; }
samplers() { $s run experiments/samplers.toml --out results/samplers; }
theory() {
  $s theory experiments/departures.toml --out results/theory/departures
  $s theory experiments/fig11.toml --out results/theory/fig11
  $s theory experiments/fig4.toml --out results/theory/fig4
  $s run experiments/theory_radial.toml --out results/theory/radial
}
integration() {
  $s integrate experiments/fig5.toml --out results/integration
  $s integrate experiments/fig6.toml --out results/integration
  # After fig6: its convergence.md, with each disagreement's tested causes, replaces fig6's.
  $s run experiments/fig6-hypotheses.toml --out results/integration
  $s integrate experiments/fig10.toml --out results/integration
  $s integrate -s random,jitter,ujitter,sobol.owen,poisson,grid,bjitter:0.1,gjitter:0.1,gjitter:0.25,gjitter:0.5,gjitter:1 \
    --integrand trig -n 64 256 1024 -m 400 --instances 1 --predict --out results/integration/predict
}
render() {
  # Sheets write into <out>/<device>/<figure>/.
  for f in fig7 fig8 fig9; do $s render experiments/$f.toml --out results/render; done
}
bench() {
  # Not in the default groups (it is timing, not a result of the paper's): results/bench/<device>-on-<host CPU>/ for lavapipe, then the peers.
  STOCHSPEC_OUT=results $s bench
  bash bench/run_peers.sh
}

groups=("$@")
caps() {
  # Not in the default groups: the direct modes as llvmpipe compiles them for this CPU and without AVX-512
  # (GALLIUM_OVERRIDE_CPU_CAPS=avx), back to back, so that their ratios compare (docs/performance.md).
  $s bench --method direct --repetitions 1 --out results/bench/without-avx512/native
  GALLIUM_OVERRIDE_CPU_CAPS=avx $s bench --method direct --repetitions 1 --out results/bench/without-avx512/caps-avx
}
[ ${#groups[@]} -gt 0 ] || groups=(fig2 samplers theory integration render)
for g in "${groups[@]}"; do
  case "$g" in
    fig2 | samplers | theory | integration | render | bench | caps) echo "stochspec: regenerating $g" >&2 && "$g" ;;
    *) echo "stochspec: unknown group '$g' (fig2, samplers, theory, integration, render, bench, caps)" >&2 && exit 2 ;;
  esac
done
git status --short results/
