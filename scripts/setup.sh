#!/usr/bin/env bash
# Command 1 of the README: install what is missing, build, and run the main job (Figure 2 into stochspec-out/fig2/,
# git-ignored: the committed results/ are written only by scripts/regenerate-results.sh). The build includes the
# Python module (build/python/stochspec, docs/python.md); its example runs last, with the interpreter it was built
# for. `pip install ./python` installs the module into a virtual environment of your own.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
build/stochspec run experiments/fig2.toml
if grep -q '^STOCHSPEC_PYTHON:BOOL=ON' build/CMakeCache.txt; then
  python=$(sed -n 's/^Python_EXECUTABLE:[A-Z]*=//p' build/CMakeCache.txt)
  PYTHONPATH=build/python "$python" examples/python_spectrum.py --n 256 --m 20 --k 64
else
  echo "stochspec: the Python module is off in build/ (-DSTOCHSPEC_PYTHON=OFF); docs/python.md" >&2
fi
