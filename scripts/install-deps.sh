#!/usr/bin/env bash
# Installs the Debian 12 packages pushgn builds and tests with; does nothing if all are present.
#   scripts/install-deps.sh              everything: the tests, trainers, benchmark peers, Python, MPI
#   scripts/install-deps.sh --planning   what the library, the planner and the CLI need (the demo)
set -euo pipefail

planning=(
  build-essential cmake pkgconf
  libeigen3-dev nlohmann-json3-dev libembree-dev
  libmujoco-dev  # the CLI's generator, `evalplan` and `plan --physics`
)
packages=(
  build-essential cmake git pkgconf clang clang-format-14 libclang-rt-14-dev
  libeigen3-dev nlohmann-json3-dev libgtest-dev libgmock-dev libbenchmark-dev
  libmujoco-dev libembree-dev libsuitesparse-dev
  libtorch-dev libopenblas0-openmp libdnnl-dev libbullet-dev
  # Debian's dnnl CMake package (built with an OpenCL GPU runtime) requires OpenCL's headers and
  # library at configure time even for a CPU-only user.
  ocl-icd-opencl-dev opencl-headers
  python3 python3-dev pybind11-dev python3-numpy python3-pytest
  # MPI, optional for the build (docs/cluster.md) and installed here so that CI runs its tests.
  libopenmpi-dev openmpi-bin
  # The Debian packages of pushgn (scripts/build-debs.sh: dpkg-shlibdeps).
  dpkg-dev
)

if [ "${1:-}" = "--planning" ]; then
  packages=("${planning[@]}")
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: missing packages and not root; run: sudo apt-get install -y ${missing[*]}" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
apt-get install -y -q --no-install-recommends "${missing[@]}"
