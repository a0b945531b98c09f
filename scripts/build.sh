#!/usr/bin/env bash
# Configures and builds pushgn into build/ (Release, warnings as errors); extra arguments go to
# CMake. The demo and the test suite both build through here, with one configuration, so the
# second of the README's commands rebuilds nothing the first built.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DPUSHGN_WERROR=ON "$@" >/dev/null
cmake --build build -j"$(nproc)"
