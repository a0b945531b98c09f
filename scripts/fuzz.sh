#!/usr/bin/env bash
# Builds the libFuzzer targets with clang and runs each for the given seconds (default 60).
set -euo pipefail
# Only the end of each run is printed; a crash report is longer than the progress lines kept.
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
seconds=${1:-60}
CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPUSHGN_FUZZ=ON -DPUSHGN_BUILD_PYTHON=OFF >/dev/null
cmake --build build-fuzz -j"$(nproc)" --target fuzz_weights fuzz_json fuzz_planning fuzz_dataset fuzz_checkpoint
mkdir -p build-fuzz/corpus/weights build-fuzz/corpus/json build-fuzz/corpus/planning build-fuzz/corpus/dataset build-fuzz/corpus/checkpoint
cp tests/fuzz/corpus/weights/* build-fuzz/corpus/weights/
cp tests/fuzz/corpus/json/* build-fuzz/corpus/json/
cp tests/fuzz/corpus/planning/* build-fuzz/corpus/planning/
cp tests/fuzz/corpus/dataset/* build-fuzz/corpus/dataset/
cp tests/fuzz/corpus/checkpoint/* build-fuzz/corpus/checkpoint/
build-fuzz/tests/fuzz/fuzz_weights -max_total_time="$seconds" -max_len=16384 build-fuzz/corpus/weights 2>&1 | tail -n 80
build-fuzz/tests/fuzz/fuzz_json -max_total_time="$((seconds / 2))" -max_len=4096 build-fuzz/corpus/json 2>&1 | tail -n 80
build-fuzz/tests/fuzz/fuzz_planning -max_total_time="$((seconds / 2))" -max_len=8192 build-fuzz/corpus/planning 2>&1 | tail -n 80
build-fuzz/tests/fuzz/fuzz_dataset -max_total_time="$((seconds / 2))" -max_len=8192 build-fuzz/corpus/dataset 2>&1 | tail -n 80
build-fuzz/tests/fuzz/fuzz_checkpoint -max_total_time="$((seconds / 2))" -max_len=16384 build-fuzz/corpus/checkpoint 2>&1 | tail -n 80
