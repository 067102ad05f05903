#!/usr/bin/env bash
# An installed copy runs every verb from an empty folder: `cmake --install` into a temporary prefix, then each
# verb with small settings, in a folder that holds nothing but copies of experiment files, so nothing can come
# from the source tree or the current folder. The binary must say it found its data under the prefix.
#   tests/installed_copy.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$(cd "$1" && pwd) src=$(cd "$2" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
s=$tmp/prefix/bin/stochspec
mkdir "$tmp/work" && cd "$tmp/work"
unset STOCHSPEC_DATA_DIR STOCHSPEC_OUT

fail() { echo "installed_copy: $*" >&2; exit 1; }
step() { echo "installed_copy: $*" >&2; "$@" >"$tmp/log" 2>&1 || { cat "$tmp/log" >&2; fail "failed: $*"; }; }

"$s" --version | grep -qx "data: $tmp/prefix/share/stochspec" || fail "the binary does not find its data under the prefix"
step "$s" devices
step "$s" points -s jitter -n 16 -m 2 -o pts.txt
step "$s" spectrum -s jitter -n 16 -m 2 -r 16
step "$s" analyze pts.txt -r 16
step "$s" measure -s jitter -n 16 -m 2 --measures pcf,mindist
# A copied spectrum list with its plot: the plot script comes from the installed suite.
sed -e 's/^k = .*/k = 32/' -e 's/^realizations = .*/realizations = 2/' "$src/experiments/fig2.toml" >fig2-copy.toml
step "$s" run fig2-copy.toml
[ -s stochspec-out/fig2/fig2.png ] || fail "run of a copied fig2.toml wrote no plot"
cp "$src/experiments/fig11.toml" "$src/experiments/departures.toml" .
step "$s" run fig11.toml
step "$s" theory departures.toml --no-plot
step "$s" integrate -s random,jitter --integrand I -n 16 -m 4 --instances 2 --no-plot
# A sheet of one's own finds the suite's scene; a flag that a sheet ignores is refused with what to do instead.
cat >sheet.toml <<'TOML'
[sheet]
scene = "scenes/fig8-soft-shadow.toml"
strategies = ["random"]
spp = [1]
reference_spp = 2
TOML
step "$s" run sheet.toml --no-plot
if "$s" render sheet.toml --spp 4 2>"$tmp/log"; then fail "render SHEET --spp was accepted"; fi
grep -q "does not apply to a render sheet" "$tmp/log" || fail "render SHEET --spp: $(cat "$tmp/log")"
step "$s" render "$tmp/prefix/share/stochspec/experiments/scenes/fig8-soft-shadow.toml" --explain
step "$s" render "$tmp/prefix/share/stochspec/experiments/scenes/fig8-soft-shadow.toml" --spp 1 --reference-spp 2 --out r
step "$s" help bench
for f in stochspec-out/spectrum/jitter.exr stochspec-out/analyze/pts.exr stochspec-out/analyze/pts.png stochspec-out/measure/jitter.pcf.csv stochspec-out/theory/fig11/fig11.png \
  stochspec-out/integrate/integrate.csv "$tmp/prefix/share/stochspec/bench/plot_pareto.py"; do
  [ -s "$f" ] || fail "missing $f"
done
[ -z "$(find "$tmp/work" -newer "$tmp/prefix/bin/stochspec" -path '*results*')" ] || fail "something wrote results/"
echo "installed_copy: every verb ran from an installed copy" >&2
