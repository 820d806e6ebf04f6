#!/usr/bin/env bash
# usage: bench_phases.sh FASTSIM_BENCH — the per-phase timing names every phase of the step once, in
# order, and its rows add up to the whole step (shares to 100 %, nanoseconds to the step's).
set -eu
out=$("$1" --only phases --maps lane_drop --envs 1 --duration 120)
echo "$out"
names=$(echo "$out" | awk '$1 == "phase" {printf "%s ", $3}')
expected="switch_signals plan_speeds decide_junctions move_vehicles change_lanes insert_vehicles remove_arrived step "
[ "$names" = "$expected" ] || { echo "phases: got '$names', expected '$expected'"; exit 1; }
# Fields: phase MAP NAME NS "ns per vehicle-step" SHARE %
echo "$out" | awk '$1 == "phase" && $3 != "step" {ns += $4; share += $8}
                   $1 == "phase" && $3 == "step" {step = $4}
                   END {
                     # printed with one decimal: the sums may be off by the rounding of six rows
                     if (step <= 0 || (ns - step)^2 > 0.35^2 || (share - 100)^2 > 0.35^2) {
                       printf "phase rows sum to %.2f ns and %.2f %%, the step is %.2f ns\n", ns, share, step; exit 1
                     }
                   }'
echo ok
