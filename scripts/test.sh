#!/usr/bin/env bash
# Command 2 of the README: install what is missing, build, run the whole test suite. GPU tests run on lavapipe
# when no GPU is present; they fail, never skip, without a Vulkan device.
#   scripts/test.sh            every stage below (what CI runs): about 28 minutes on 2 cores from a cold build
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
# llvmpipe's SSE4.1 path (128-bit vectors, no AVX, no FMA, no AVX-512). The crosspath tests compare it, and the
# 128-bit path with the CPU's own instruction set, with the native path byte for byte. Left out here, because the
# crosspath tests show their results are the same bytes on this path: the NUFFT's accuracy tests
# (CrossPath.NufftSpectraAreTheSame) and the renderer's (CrossPath.RendersAreTheSame); and the shard tests (label
# shard, which the anchored label pattern keeps out: "gpu|hard" alone matches "shard"), whose merges are exact
# whatever the CPU.
echo "stochspec: gpu and hard tests on llvmpipe's SSE4.1 path" >&2
GALLIUM_OVERRIDE_CPU_CAPS=sse4.1 ctest --test-dir build --output-on-failure -j "$(nproc)" -L "^(gpu|hard)$" -LE crosspath \
  -E "^Modes/Nufft\.|NufftExact32|NufftEveryFrequencyAtTheLargeSizes|^RenderGpu\."

# AddressSanitizer + UndefinedBehaviorSanitizer on the unit, cli and a gpu subset; then every parser fuzzed.
scripts/sanitize.sh
FUZZ_SECONDS=${FUZZ_SECONDS:-10} scripts/fuzz.sh

echo "stochspec: the whole suite, natively" >&2
native
