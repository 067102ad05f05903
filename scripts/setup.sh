#!/usr/bin/env bash
# Command 1 of the README: install what is missing, build, and run the main job (Figure 2 into stochspec-out/fig2/,
# git-ignored: the committed results/ are written only by scripts/regenerate-results.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
build/stochspec run experiments/fig2.toml
