#!/usr/bin/env bash
# Sets up, builds and runs the whole test suite.
#   scripts/test.sh              the Release build of scripts/build.sh in build/, tests, install +
#                                consumer check
#   scripts/test.sh --sanitize   the same tests under address+undefined sanitizers in build-asan/
#   scripts/test.sh --tsan       the concurrency tests (thread pools, predictors and planners
#                                sharing one model) under ThreadSanitizer in build-tsan/
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
jobs=$(nproc)

if [ "${1:-}" = "--sanitize" ]; then
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPUSHGN_WERROR=ON \
        -DPUSHGN_SANITIZE=address,undefined -DPUSHGN_BUILD_PYTHON=OFF >/dev/null
  cmake --build build-asan -j"$jobs"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir build-asan --output-on-failure -j"$jobs"
  exit 0
fi

if [ "${1:-}" = "--tsan" ]; then
  cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPUSHGN_WERROR=ON -DPUSHGN_SANITIZE=thread -DPUSHGN_BUILD_PYTHON=OFF >/dev/null
  cmake --build build-tsan -j"$jobs" --target runtime_tests planner_tests kernel_tests
  export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$PWD/tests/tsan.supp"
  build-tsan/tests/kernels/kernel_tests --gtest_filter='ThreadPool.*:*DeterministicAcrossThreads*'
  build-tsan/tests/runtime_tests --gtest_filter='Predictor.*Thread*:Predictor.PredictorsShare*:Predictor.RunsOnTheCallersPool'
  build-tsan/tests/planner_tests --gtest_filter='Planner.ConcurrentPlannersOnOneModelAgree:PlannerWithNetwork.*Thread*'
  exit 0
fi

bash scripts/build.sh  # the demo's build too: one configuration, nothing built twice
ctest --test-dir build --output-on-failure -j"$jobs"

# The installed package must be usable by robot software, static (this build) and shared (the
# libraries alone, built again with BUILD_SHARED_LIBS): find_package(pushgn) and pkg-config, C and
# C++, prediction without the planner or Embree.
bash scripts/consumer-check.sh build build/install
cmake -S . -B build/shared -DCMAKE_BUILD_TYPE=Release -DPUSHGN_WERROR=ON -DBUILD_SHARED_LIBS=ON \
      -DPUSHGN_BUILD_TOOLS=OFF -DPUSHGN_BUILD_TESTS=OFF -DPUSHGN_BUILD_PYTHON=OFF >/dev/null
cmake --build build/shared -j"$jobs" >/dev/null
bash scripts/consumer-check.sh build/shared build/install-shared

# The Debian packages (README, "Installing the packages"): built from these two builds, installed
# with apt-get, the consumers built against /usr, then removed again.
bash scripts/deb-check.sh

# Without the tools (no MuJoCo, no LibTorch, no CLI): the kernel, runtime, planner, dataset and
# Python tests build and pass, so none of them quietly needs a simulator (docs/architecture.md,
# "Tools libraries and MuJoCo"). Static: the tests look inside the runtime, which a shared
# library hides.
cmake -S . -B build/notools -DCMAKE_BUILD_TYPE=Release -DPUSHGN_WERROR=ON -DPUSHGN_BUILD_TOOLS=OFF >/dev/null
cmake --build build/notools -j"$jobs" >/dev/null
ctest --test-dir build/notools --output-on-failure -j"$jobs"
