#!/usr/bin/env bash
# The main job: set up, build, and plan a push on the bundled example scene with the shipped
# weights: "the brown box right of the orange box, nothing else disturbed".
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh --planning  # the planning packages and the CLI only; test.sh adds the rest
weights=weights/pushgn-general-v3.pgnw
if [ ! -f "$weights" ]; then
  # Before trained weights ship, run the same pipeline on an untrained model and say so.
  weights=build/untrained-demo.pgnw
  build/tools/pushgn random-weights --out "$weights" --seed 1 >/dev/null
  echo "NOTE: no trained weights in weights/ yet; this plan uses random weights and is meaningless."
fi
build/tools/pushgn plan --weights "$weights" --scene examples/five_boxes.json \
  --goal "right_of(brown_box, orange_box)" --seed 1 --json build/demo-plan.json --svg build/demo-plan.svg
echo "plan written to build/demo-plan.json, picture to build/demo-plan.svg"
