#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, clang) into build-fuzz/ and runs each for FUZZ_SECONDS (default 30) from
# its seed corpus (fuzz/corpus/<target>) and its past crashers (fuzz/regressions/<target>), FUZZ_JOBS targets at a
# time (default: the CPU count); FUZZ_TARGETS="points scene" runs only those. Fails on any crash, sanitizer report,
# uncaught exception, leak, hang (over 10 s) or out-of-memory, and prints the reproducer. New corpus entries stay
# in build-fuzz/corpus/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DSTOCHSPEC_FUZZ=ON -DBUILD_TESTING=OFF \
  -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -gline-tables-only" "${launcher[@]}" >/dev/null
cmake --build build-fuzz --target fuzzers

seconds=${FUZZ_SECONDS:-30}
jobs=${FUZZ_JOBS:-$(nproc)}
read -r -a targets <<<"${FUZZ_TARGETS:-experiment theory integrate scene sheet points sampler_key cost_model state}"
logs=build-fuzz/logs
rm -rf "$logs" build-fuzz/artifacts && mkdir -p "$logs" build-fuzz/artifacts

fuzz_one() {
  local t=$1 corpus=build-fuzz/corpus/$1
  local dirs=("$corpus" "fuzz/corpus/$t")
  [ -d "fuzz/regressions/$t" ] && dirs+=("fuzz/regressions/$t")
  mkdir -p "$corpus"
  if "build-fuzz/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -artifact_prefix="build-fuzz/artifacts/$t-" -print_final_stats=1 "${dirs[@]}" >"$logs/$t.log" 2>&1; then
    echo "fuzz $t: no findings in $(grep -o 'executed_units: *[0-9]*' "$logs/$t.log" | grep -o '[0-9]*$') runs"
  else
    touch "$logs/$t.failed"
  fi
}

for t in "${targets[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || true; done
  fuzz_one "$t" &
done
wait

status=0
for t in "${targets[@]}"; do
  [ -e "$logs/$t.failed" ] || continue
  status=1
  echo "==== fuzz $t: FINDING (log: $logs/$t.log)"
  grep -v '^#[0-9]' "$logs/$t.log" | tail -n 60
  for a in build-fuzz/artifacts/"$t"-*; do
    [ -e "$a" ] && { echo "reproduce: build-fuzz/fuzz/fuzz_$t $a; its first bytes:"; head -c 400 "$a" | cat -v; echo; }
  done
done
exit $status
