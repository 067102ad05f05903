#!/usr/bin/env bash
# Command 2 of the README: install what is missing, build, run the whole test suite (GPU tests on lavapipe when
# no GPU is present; they fail, never skip, without a Vulkan device).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
ctest --test-dir build --output-on-failure -j "$(nproc)" "$@"
