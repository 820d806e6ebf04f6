#!/usr/bin/env bash
# usage: breakdown_in_sumo.sh VALIDATE_BINARY — the breakdown detector in both simulators: a short lane drop
# run without control far above the merges' capacity must write breakdown.md with fastsim's and SUMO's
# columns side by side and break down in both (the same rule, each on its own vehicles), each case result
# must carry its first breakdown, and the --breakdown-* options must reach both sides. Skipped (exit 77)
# when the build has no SUMO.
set -u
bin=$1
. "$(dirname "$0")/sumo_or_skip.sh"
fail=0
run() {  # run DIR [OPTIONS...]
  local dir=$1; shift
  "$bin" --map lane_drop --demand 3000 --episodes 1 --duration 300 --jobs 1 --no-plots --out "$dir" "$@" >/dev/null
  local rc=$?
  if [ $rc -ne 0 ] && [ $rc -ne 3 ]; then echo "FAIL: $*: exit status $rc"; exit 1; fi
}
run "$out/d"
md="$out/d/breakdown.md"
grep -q "^| map | controller | veh/h | broke down fastsim | onset s fastsim | free out fastsim | broke down SUMO | onset s SUMO | free out SUMO |" "$md" ||
  { echo "FAIL: breakdown.md has no fastsim and SUMO columns"; fail=1; }
# At 3000 veh/h a merge breaks down in both simulators (this episode: at 83 s in fastsim, 79 s in SUMO).
grep "^| lane_drop | NC | 3000 | 100 % (1/1) | [0-9]* | -1 | 100 % (1/1) | [0-9]* | -1 |" "$md" ||
  { echo "FAIL: no breakdown in both at 3000 veh/h: $(grep '^| lane_drop' "$md")"; fail=1; }
/usr/bin/env python3 - "$out/d" <<'PY' || { echo "FAIL: the case files do not carry the breakdown"; fail=1; }
import csv, json, sys
d = sys.argv[1]
rows = {r["simulator"]: r for r in csv.DictReader(open(d + "/breakdown.csv"))}
for sim in ("fastsim", "sumo"):
    assert rows[sim]["broke_down"] == "1" and 0 <= float(rows[sim]["mean_onset_s"]) < 300, rows[sim]
# SUMO's child process hands its breakdown over in its result file; the parameters went out in the case file.
b = json.load(open(d + "/cases/lane_drop_3000_ep0.sumo.json"))["breakdown"]
assert b["broke_down"] and b["bottleneck"] in (0, 1) and b["onset_s"] == float(rows["sumo"]["mean_onset_s"]), b
case = json.load(open(d + "/cases/lane_drop_3000_ep0.case.json"))
assert case["breakdown"] == {"zone_m": 200.0, "speed_mps": 8.0, "min_duration_s": 30.0}, case["breakdown"]
print("breakdown at 3000 veh/h: fastsim %s s, SUMO %s s" % (rows["fastsim"]["mean_onset_s"], rows["sumo"]["mean_onset_s"]))
PY
# A run must last longer than the episode: no breakdown in either, so each side's outflow is breakdown-free.
run "$out/long" --breakdown-duration 400
grep -q "^| lane_drop | NC | 3000 | 0 % (0/1) | -1 | [0-9][0-9]* | 0 % (0/1) | -1 | [0-9][0-9]* | - |" "$out/long/breakdown.md" ||
  { echo "FAIL: --breakdown-duration did not reach both sides: $(grep '^| lane_drop' "$out/long/breakdown.md")"; fail=1; }
exit $fail
