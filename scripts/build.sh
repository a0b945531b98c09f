#!/usr/bin/env bash
# Configures and builds pushgn into build/ (Release, warnings as errors); extra arguments go to
# CMake. The demo and the test suite both build through here, with one configuration, so the
# second of the README's commands rebuilds nothing the first built.
#   scripts/build.sh              every package (scripts/install-deps.sh) and every target
#   scripts/build.sh --planning   the demo's: the packages planning needs and the CLI only; the
#                                 optional parts it lacks (tests, trainers' LibTorch, Python, the
#                                 benchmark peers) are configured out, each with a line saying so
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = "--planning" ]; then
  shift
  bash scripts/install-deps.sh --planning
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DPUSHGN_WERROR=ON "$@" >/dev/null
  cmake --build build -j"$(nproc)" --target pushgn_cli
  exit 0
fi
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DPUSHGN_WERROR=ON "$@" >/dev/null
cmake --build build -j"$(nproc)"
