#!/usr/bin/env bash
# Command 2 of the README: install what is missing, build, run the whole test suite. GPU tests run on lavapipe
# when no GPU is present; they fail, never skip, without a Vulkan device.
#   scripts/test.sh            every stage below (what CI runs): about 25 minutes on 2 cores from a cold build
#   scripts/test.sh ARGS…      only the native ctest run, with ARGS passed to ctest (e.g. -L unit)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh

native() { ctest --test-dir build --output-on-failure -j "$(nproc)" "$@"; }
if [ $# -gt 0 ]; then
  native "$@"
  exit
fi

# Results must not depend on the CPU that runs lavapipe (docs/determinism.md): the gpu and hard labels again on
# llvmpipe's other code paths, 128-bit vectors and SSE4.1 without AVX or FMA. (The crosspath tests compare the
# paths themselves and run once, natively.)
for path in LP_NATIVE_VECTOR_WIDTH=128 GALLIUM_OVERRIDE_CPU_CAPS=sse4.1; do
  echo "stochspec: gpu and hard tests with $path" >&2
  env "$path" ctest --test-dir build --output-on-failure -j "$(nproc)" -L "gpu|hard" -LE crosspath
done

# AddressSanitizer + UndefinedBehaviorSanitizer on the unit, cli and a gpu subset; then every parser fuzzed.
scripts/sanitize.sh
FUZZ_SECONDS=${FUZZ_SECONDS:-20} scripts/fuzz.sh

echo "stochspec: the whole suite, natively" >&2
native
