#!/usr/bin/env bash
# ALINEA's parameter sweep on the lane drop's TRAINING episodes (never the evaluation episodes): the
# throughput of each setting at 2000, 2500 and 3000 veh/h, 8 training episodes each, next to no
# control and the fixed-rate meters, as a markdown table on stdout (docs/alinea.md holds its output).
# usage: scripts/sweep_alinea.sh [BUILD_DIR] [--quick]   (default build; fastsim-run must be built)
#   --quick: three rows, 2 episodes each (the test that the sweep reproduces itself)
set -euo pipefail
cd "$(dirname "$0")/.."
run=${1:-build}/examples/fastsim-run
episodes=8
[ "${2:-}" = "--quick" ] && episodes=2
rates="2000 2500 3000"
row() {
  local label=$1; shift
  local cells=""
  for d in $rates; do
    cells+=" $("$run" --map lane_drop --demand "$d" --episodes "$episodes" --split train --json "$@" |
      /usr/bin/python3 -c 'import json, sys; print("%.1f" % json.load(sys.stdin)["throughput_pct"])') |"
  done
  echo "| $label |$cells"
}
echo "| setting | 2000 | 2500 | 3000 veh/h |"
echo "|---|---|---|---|"
row "no control"
if [ "$episodes" = 2 ]; then
  row "fixed rate 1800 veh/h (gain 0)" --controller alinea --alinea-gain 0 --alinea-initial-rate 1800
  row "the defaults" --controller alinea
  exit 0
fi
for r in 1600 1800 2057 2400; do
  row "fixed rate $r veh/h (gain 0)" --controller alinea --alinea-gain 0 --alinea-initial-rate "$r"
done
for det in "3 60" "4 50" "4 100" "4 150" "5 50"; do
  set -- $det
  for target in 4 6 8 12; do
    for gain in 50 100 200; do
      row "detectors edge $1 at $2 m, target $target %, gain $gain" --controller alinea \
        --alinea-detector-edge "$1" --alinea-detector-pos "$2" --alinea-target "$target" --alinea-gain "$gain"
    done
  done
done
# Finer targets where the coarse grid peaks (edge 4 at 100 m).
for target in 4.5 5 5.5 6.5 7; do
  for gain in 50 100 200; do
    row "detectors edge 4 at 100 m, target $target %, gain $gain" --controller alinea \
      --alinea-detector-edge 4 --alinea-detector-pos 100 --alinea-target "$target" --alinea-gain "$gain"
  done
done
for cycle in 4 5 8; do
  row "defaults with min cycle $cycle s" --controller alinea --alinea-min-cycle "$cycle"
done
for yellow in 0 3; do
  row "defaults with yellow $yellow s" --controller alinea --alinea-yellow "$yellow"
done
