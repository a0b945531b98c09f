#!/usr/bin/env bash
# Sets up, builds and runs the whole test suite.
#   scripts/test.sh              the Release build of scripts/build.sh in build/, tests, install +
#                                consumer check
#   scripts/test.sh --sanitize   the same tests under address+undefined sanitizers in build-asan/
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
jobs=$(nproc)

if [ "${1:-}" = "--sanitize" ]; then
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPUSHGN_WERROR=ON \
        -DPUSHGN_SANITIZE=address,undefined >/dev/null
  cmake --build build-asan -j"$jobs"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir build-asan --output-on-failure -j"$jobs"
  exit 0
fi

bash scripts/build.sh  # the demo's build too: one configuration, nothing built twice
ctest --test-dir build --output-on-failure -j"$jobs"

# The installed package must be usable by robot software through find_package(pushgn).
rm -rf build/install build/consumer
cmake --install build --prefix build/install >/dev/null
cmake -S tests/consumer -B build/consumer -DCMAKE_PREFIX_PATH="$PWD/build/install" >/dev/null
cmake --build build/consumer -j"$jobs" >/dev/null
build/consumer/consumer build/untrained-consumer.pgnw
