#!/usr/bin/env bash
# The main job: set up, build, and predict a push on the bundled example scene.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
weights=weights/pushgn-paper-v1.pgnw
if [ ! -f "$weights" ]; then
  # Before trained weights ship, run the same pipeline on an untrained model and say so.
  weights=build/untrained-demo.pgnw
  build/tools/pushgn random-weights --out "$weights" --seed 1
  echo "NOTE: no trained weights in weights/ yet; this prediction uses random weights and is meaningless."
fi
build/tools/pushgn predict --weights "$weights" --scene examples/two_boxes.json --push "1,0,0;0.47,0.0,0.065"
