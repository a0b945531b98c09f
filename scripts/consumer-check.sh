#!/usr/bin/env bash
# Installs the build in $1 to $2 and builds robot programs against it as an integrator would:
# CMake find_package (C++ and C, prediction and planner) and pkg-config (C), then runs them.
# A prediction-only program must not depend on Embree.
#   consumer-check.sh BUILD PREFIX         install BUILD to PREFIX (relative to the tree), then check
#   consumer-check.sh --installed PREFIX   check what is installed in PREFIX (e.g. /usr, the packages)
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)
if [ "$1" = "--installed" ]; then
  prefix=$(realpath "$2") work=build/consumer-installed
  rm -rf "$work"
else
  build=$1 prefix=$PWD/$2 work=$2-consumer
  rm -rf "$prefix" "$work"
  cmake --install "$build" --prefix "$prefix" >/dev/null
fi
cmake -S tests/consumer -B "$work" -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build "$work" -j"$jobs" >/dev/null
export LD_LIBRARY_PATH="$prefix/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
"$work/consumer_predict" "$work/untrained.pgnw"
"$work/consumer_plan" "$work/untrained.pgnw"
if readelf -d "$work/consumer_predict" | grep -q embree; then
  echo "consumer-check: a prediction-only program depends on Embree" >&2
  exit 1
fi

# pkg-config, C only: static archives need --static (their private libraries).
export PKG_CONFIG_PATH="$prefix/lib/pkgconfig"
static=""
[ -e "$prefix/lib/libpushgn.so" ] || static=--static
cat > "$work/pc_predict.c" <<'C'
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
cc -o "$work/pc_predict" "$work/pc_predict.c" $(pkg-config $static --cflags --libs pushgn)
"$work/pc_predict" "$work/untrained.pgnw"
cat > "$work/pc_plan.c" <<'C'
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
cc -o "$work/pc_plan" "$work/pc_plan.c" $(pkg-config $static --cflags --libs pushgn-planner)
"$work/pc_plan" "$work/untrained.pgnw"
