#!/usr/bin/env bash
# AddressSanitizer + UndefinedBehaviorSanitizer (clang) build into build-asan/, then the unit and cli tests and a
# subset of the gpu tests that still reaches every stage (samplers, spectrum, theory, integrate, render). Fails on
# any test failure and on any sanitizer report, also one from a child process whose exit code a test accepted.
# Extra arguments go to both ctest calls.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
# -O1 with line tables only: quicker to build than -O2 -g, and enough for the stack traces.
cmake -S . -B build-asan -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DSTOCHSPEC_SANITIZE=ON -DCMAKE_BUILD_TYPE=Debug \
  -DCMAKE_CXX_FLAGS_DEBUG="-O1 -gline-tables-only" "${launcher[@]}" >/dev/null
cmake --build build-asan --target stochspec_unit_tests stochspec_integrate_tests stochspec_render_unit_tests \
  stochspec_fuzz_regression_tests stochspec_cli_tests stochspec_robustness_tests stochspec_gpu_tests \
  stochspec_integrate_gpu_tests stochspec_render_gpu_tests

reports=$PWD/build-asan/sanitizer-reports
rm -rf "$reports" && mkdir -p "$reports"
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:log_path=$reports/report"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:log_path=$reports/report"
# The Vulkan loader unloads lavapipe at vkDestroyInstance, and with it the only pointer to 128 bytes of the
# driver's static state (a realloc in libvulkan_lvp.so), which LeakSanitizer then reports from an unknown module:
# once unloaded nothing names the frame, so no suppression can match it. Preloading the driver keeps it mapped to
# the end, the block stays reachable, and every allocation of ours is still checked.
LD_PRELOAD=$(sed -n 's/.*"library_path": *"\([^"]*\)".*/\1/p' /usr/share/vulkan/icd.d/lvp_icd.*.json | head -n 1)
export LD_PRELOAD

# One test per stage and sampler shader (random, stratified, sequences; spectrum at K = 512 and at a small K of
# partial tiles; theory; integrate; render with every effect): the rest of the gpu label runs these paths with
# other parameters, and lavapipe under ASan is slow. Host samplers (Poisson) are in the unit label.
gpu='GpuVsReference.*/(random|jitter|sobol_owen)( |$)|GpuGridSizes.*/6( |$)|JitterAgainstTheory.*/gjitter_0_1( |$)'
gpu+='|IntegrateGpu\.EstimatesEqualCpuTwin|RenderEffects.*/all_sobol_owen( |$)'

status=0
ctest --test-dir build-asan --output-on-failure -j "$(nproc)" -L 'unit|cli' "$@" || status=1
ctest --test-dir build-asan --output-on-failure -j "$(nproc)" -L gpu -R "$gpu" "$@" || status=1
if compgen -G "$reports/*" >/dev/null; then
  cat "$reports"/*
  echo "sanitize.sh: sanitizer reports above (build-asan/sanitizer-reports)" >&2
  status=1
fi
exit $status
