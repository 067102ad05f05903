#!/usr/bin/env bash
# Installs the Debian 12 packages stochspec needs, only those missing. Idempotent; uses sudo when not root.
set -euo pipefail

packages=(
  cmake ninja-build g++ pkg-config git
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers vulkan-tools
  glslang-tools glslang-dev spirv-tools
  libvkfft-dev  # the NUFFT path's FFT (cmake/vkfft.cmake fixes its header for glslang 12)
  libglm-dev libglfw3-dev libopenexr-dev libcli11-dev libtomlplusplus-dev nlohmann-json3-dev libgtest-dev
  libpng-dev zlib1g-dev
  slurmctld slurmd slurm-client munge  # tests/slurm: the job-array recipe against a real Slurm
  xvfb xauth  # the viewer's tests (tests/test_view.cpp) start their own X server
  python3 python3-matplotlib python3-numpy
  python3-dev pybind11-dev python3-pytest python3-venv  # the Python module (python/, docs/python.md) and its tests
  clang-format
  clang libclang-rt-14-dev llvm  # scripts/sanitize.sh, scripts/fuzz.sh: sanitizers, libFuzzer, llvm-symbolizer
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

sudo=""
[ "$(id -u)" -ne 0 ] && sudo="sudo"
echo "stochspec: installing ${missing[*]}" >&2
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
