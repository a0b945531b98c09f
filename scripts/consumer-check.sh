#!/usr/bin/env bash
# Installs the build in $1 to $2 and builds robot programs against it as an integrator would:
# CMake find_package (C++ and C, prediction and planner) and pkg-config (C), then runs them.
# A prediction-only program must not depend on Embree.
set -euo pipefail
cd "$(dirname "$0")/.."
build=$1 prefix=$2
jobs=$(nproc)
rm -rf "$prefix" "$prefix-consumer"
cmake --install "$build" --prefix "$prefix" >/dev/null
cmake -S tests/consumer -B "$prefix-consumer" -DCMAKE_PREFIX_PATH="$PWD/$prefix" >/dev/null
cmake --build "$prefix-consumer" -j"$jobs" >/dev/null
export LD_LIBRARY_PATH="$PWD/$prefix/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
"$prefix-consumer/consumer_predict" "$prefix-consumer/untrained.pgnw"
"$prefix-consumer/consumer_plan" "$prefix-consumer/untrained.pgnw"
if readelf -d "$prefix-consumer/consumer_predict" | grep -q embree; then
  echo "consumer-check: a prediction-only program depends on Embree" >&2
  exit 1
fi

# pkg-config, C only: static archives need --static (their private libraries).
export PKG_CONFIG_PATH="$PWD/$prefix/lib/pkgconfig"
static=""
[ -e "$prefix/lib/libpushgn.so" ] || static=--static
cat > "$prefix-consumer/pc_predict.c" <<'C'
#include <stdio.h>
#include "pushgn/pushgn.h"
int main(int argc, char** argv) {
  pushgn_model* model = NULL;
  if (argc != 2 || pushgn_model_load(argv[1], &model) != PUSHGN_OK) {
    fprintf(stderr, "pc_predict: %s\n", pushgn_last_error());
    return 1;
  }
  pushgn_model_free(model);
  printf("pc_predict: pkg-config pushgn linked\n");
  return 0;
}
C
# shellcheck disable=SC2046
cc -o "$prefix-consumer/pc_predict" "$prefix-consumer/pc_predict.c" $(pkg-config $static --cflags --libs pushgn)
"$prefix-consumer/pc_predict" "$prefix-consumer/untrained.pgnw"
cat > "$prefix-consumer/pc_plan.c" <<'C'
#include <stdio.h>
#include "pushgn/pushgn_planner.h"
int main(int argc, char** argv) {
  pushgn_planner* planner = NULL;
  if (argc != 2 || pushgn_planner_create(argv[1], &planner) != PUSHGN_OK) {
    fprintf(stderr, "pc_plan: %s\n", pushgn_last_error());
    return 1;
  }
  pushgn_planner_free(planner);
  printf("pc_plan: pkg-config pushgn-planner linked\n");
  return 0;
}
C
# shellcheck disable=SC2046
cc -o "$prefix-consumer/pc_plan" "$prefix-consumer/pc_plan.c" $(pkg-config $static --cflags --libs pushgn-planner)
"$prefix-consumer/pc_plan" "$prefix-consumer/untrained.pgnw"
