#!/usr/bin/env bash
# The main job for now: installs what is missing, builds, and simulates the lane drop at the four
# input rates of the paper (20 episodes each, 20 % AVs driving the default model), printing the table.
# Training (fastsim-train) replaces this once the PPO trainer lands.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
bash scripts/build.sh
for demand in 1500 2000 2500 3000; do
  ./build/examples/fastsim-run --map lane_drop --demand "$demand" --episodes 20 --av-share 0.2 "$@"
  echo
done
