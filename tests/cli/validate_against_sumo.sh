#!/usr/bin/env bash
# usage: validate_against_sumo.sh VALIDATE_BINARY — a short validation (one 300 s episode per map at the
# top input rate) must complete and write the whole report: every map, throughput agreeing (PASS), zero collisions in
# both simulators, and a speed ratio. Skipped (exit 77) when the build has no SUMO.
set -u
bin=$1
. "$(dirname "$0")/sumo_or_skip.sh"
fail=0
for m in lane_drop on_ramp; do
  top=$(python3 -c "import json,sys; print(int(json.load(open(sys.argv[1]))['demand_vph'][-1]))" "$(dirname "$0")/../../maps/$m/scenario.json")
  "$bin" --map $m --demand "$top" --episodes 1 --duration 300 --out "$out/$m" --no-plots
  rc=$?
  if [ $rc -ne 0 ] && [ $rc -ne 3 ]; then echo "FAIL: $m: exit status $rc"; fail=1; continue; fi
  for f in report.md figures.csv detector.csv speed.csv; do
    [ -s "$out/$m/$f" ] || { echo "FAIL: $m: $f missing"; fail=1; }
  done
  grep -q "^$m,$top,collisions,0,0,.*,PASS" "$out/$m/figures.csv" || { echo "FAIL: $m: collisions"; fail=1; }
  # The two simulators agree where it matters most (exit 3 alone would accept any disagreement).
  grep -q "^$m,$top,throughput_pct,.*,PASS" "$out/$m/figures.csv" || { echo "FAIL: $m: throughput disagrees"; fail=1; }
  # Both simulators moved vehicles and were timed: a positive ratio.
  awk -F, -v m=$m 'NR > 1 && $1 == m && $2 > 0 && $3 > 0 { ok = 1 } END { exit !ok }' "$out/$m/speed.csv" ||
    { echo "FAIL: $m: speed row"; fail=1; }
  cat "$out/$m/report.md" | grep -E "^\| (throughput_pct|discharge)" || true
done
# Capacity mode: uniform arrivals below and far above the lane drop's capacity, both simulators.
"$bin" --capacity --map lane_drop --demand 1200,3000 --episodes 1 --duration 600 --out "$out/capacity" >/dev/null
rc=$?
if [ $rc -ne 0 ]; then echo "FAIL: capacity: exit status $rc"; fail=1; fi
grep -q "^lane_drop,node 5 zipper 2->1 lanes,1200,1,0,0," "$out/capacity/capacity.csv" ||
  { echo "FAIL: capacity: 1200 veh/h should pass without a breakdown in both"; fail=1; }
grep -q "^lane_drop,node 5 zipper 2->1 lanes,3000,1,1,1," "$out/capacity/capacity.csv" ||
  { echo "FAIL: capacity: 3000 veh/h should break down in both"; fail=1; }
grep -q "capacity drop" "$out/capacity/capacity.md" || { echo "FAIL: capacity.md"; fail=1; }
# Signals in both: a meter that shows green for 20 s of every 100 s (ALINEA's cycle with the gain at 0)
# holds the queue at red and releases it at green; both simulators agree on the result and count fewer
# vehicles through than without the light.
"$bin" --map lane_drop --demand 3000 --episodes 1 --duration 300 --out "$out/signal" --no-plots \
  --controller alinea --alinea-gain 0 --alinea-green 20 --alinea-min-cycle 100 --alinea-max-cycle 100 >/dev/null
rc=$?
if [ $rc -ne 0 ] && [ $rc -ne 3 ]; then echo "FAIL: signal: exit status $rc"; fail=1; fi
grep -q "^lane_drop (ALINEA),3000,throughput_pct,.*,PASS" "$out/signal/figures.csv" ||
  { echo "FAIL: signal: the metered throughput should agree"; fail=1; }
grep -q "^lane_drop (ALINEA),3000,collisions,0,0,.*,PASS" "$out/signal/figures.csv" || { echo "FAIL: signal: collisions"; fail=1; }
/usr/bin/env python3 - "$out/signal/alinea.md" <<'PY' || { echo "FAIL: signal: the light should cut the throughput in both"; fail=1; }
import sys
row = [l for l in open(sys.argv[1]) if l.startswith("| lane_drop |")][0].split("|")
gain_fastsim, gain_sumo = float(row[5]), float(row[8])
print("gain of a 20 s / 100 s light: fastsim %+.1f, SUMO %+.1f" % (gain_fastsim, gain_sumo))
sys.exit(0 if gain_fastsim < -5 and gain_sumo < -5 else 1)
PY
# Detectors in both: a fixed-rate meter (1800 veh/h) at 3000 veh/h keeps the merges flowing, and the
# occupancy ALINEA reads from the loops on edge 4 (cases/*.alinea.csv, per cycle) must agree. Reading
# the time a vehicle covers the loop in full reads ~12 % more than SUMO's getLastStepOccupancy (5.7 vs
# 5.1 %), so a 6 % tolerance catches that rule; the rest is the two simulators' different dawdling draws.
"$bin" --map lane_drop --demand 3000 --episodes 1 --duration 600 --out "$out/occupancy" --no-plots \
  --controller alinea --alinea-gain 0 --alinea-initial-rate 1800 >/dev/null
rc=$?
if [ $rc -ne 0 ] && [ $rc -ne 3 ]; then echo "FAIL: occupancy: exit status $rc"; fail=1; fi
/usr/bin/env python3 - "$out/occupancy/cases/lane_drop_alinea_3000_ep0.rou.xml" <<'PY' || { echo "FAIL: occupancy: the loops read differently"; fail=1; }
import csv, sys
kOccupancyRelTol = 0.06
mean = {}
for sim in ("fastsim", "sumo"):
    rows = [float(r["occupancy_pct"]) for r in csv.DictReader(open(sys.argv[1] + "." + sim + ".alinea.csv"))
            if float(r["cycle_end_s"]) > 60]  # after the first platoons reached the loops
    mean[sim] = sum(rows) / len(rows)
print("loop occupancy under a fixed meter: fastsim %.2f %%, SUMO %.2f %%" % (mean["fastsim"], mean["sumo"]))
sys.exit(0 if abs(mean["fastsim"] - mean["sumo"]) <= kOccupancyRelTol * mean["sumo"] else 1)
PY
# Conservative AVs (SPEC 5) without control, in both: the exported vehicles carry the conservative type.
"$bin" --map on_ramp --demand 3500 --episodes 1 --duration 300 --av-share 0.8 --conservative-avs --out "$out/cons" --no-plots >/dev/null
rc=$?
if [ $rc -ne 0 ] && [ $rc -ne 3 ]; then echo "FAIL: conservative: exit status $rc"; fail=1; fi
n=$(grep -c 'type="av_conservative" route' "$out/cons/cases/on_ramp_3500_ep0.rou.xml" || true)
all=$(grep -c '<vehicle ' "$out/cons/cases/on_ramp_3500_ep0.rou.xml" || true)
/usr/bin/env python3 -c "import sys; sys.exit(0 if 0.7 <= $n / max(1, $all) <= 0.9 else 1)" ||
  { echo "FAIL: conservative: $n of $all vehicles are conservative AVs, about 80 % expected"; fail=1; }
grep -q "^on_ramp,3500,throughput_pct,.*,PASS" "$out/cons/figures.csv" || { echo "FAIL: conservative: throughput disagrees"; fail=1; }
if "$bin" --map on_ramp --conservative-avs --episodes 1 --out "$out/cons_bad" 2>"$out/cons_bad.err"; then
  echo "FAIL: --conservative-avs without --av-share accepted"; fail=1
fi
grep -q "needs --av-share above 0" "$out/cons_bad.err" || { echo "FAIL: conservative error: $(cat "$out/cons_bad.err")"; fail=1; }
# Trajectories from both sides and SUMO's link approaches, for comparing a case step by step.
"$bin" --map three_way --demand 1000 --episodes 1 --duration 120 --sigma 0 --trajectories --out "$out/traj" --no-plots >/dev/null
rc=$?
if [ $rc -ne 0 ] && [ $rc -ne 3 ]; then echo "FAIL: trajectories: exit status $rc"; fail=1; fi
for f in fastsim.fcd.xml sumo.fcd.xml sumo.links.xml; do
  grep -q "<timestep" "$out/traj/cases/three_way_1000_ep0.rou.xml.$f" || { echo "FAIL: trajectories: $f"; fail=1; }
done
grep -q "<approaching" "$out/traj/cases/three_way_1000_ep0.rou.xml.sumo.links.xml" || { echo "FAIL: no link approaches"; fail=1; }
exit $fail
