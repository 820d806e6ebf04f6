#!/usr/bin/env bash
# usage: stagger_in_sumo.sh VALIDATE_BINARY — the staggered meter (issue 46) in both simulators: a short
# lane drop case with --controller stagger's defaults must run in both, record the recipe in its case file,
# write stagger.md, collide nowhere, and SUMO's light (read back from SUMO) must show fastsim's per-link
# states wherever they are equal by construction. Skipped (exit 77) when the build has no SUMO.
set -u
bin=$1
. "$(dirname "$0")/sumo_or_skip.sh"
fail=0
# The defaults: fastsim-eval --controller stagger's recipe.
"$bin" --map lane_drop --controller stagger --demand 2500 --episodes 1 --duration 300 --jobs 1 --no-plots --out "$out/d" >/dev/null
rc=$?
if [ $rc -ne 0 ] && [ $rc -ne 3 ]; then echo "FAIL: defaults: exit status $rc"; exit 1; fi
[ -s "$out/d/stagger.md" ] || { echo "FAIL: stagger.md missing"; fail=1; }
grep "^| lane_drop | 2500 |" "$out/d/stagger.md" || { echo "FAIL: no stagger row in stagger.md"; fail=1; }
grep -q "^lane_drop (stagger),2500,collisions,0,0,.*,PASS" "$out/d/figures.csv" || { echo "FAIL: collisions"; fail=1; }
base="$out/d/cases/lane_drop_stagger_2500_ep0"
/usr/bin/env python3 - "$base" <<'PY' || { echo "FAIL: the case file does not record the recipe"; fail=1; }
import json, sys
c = json.load(open(sys.argv[1] + ".case.json"))
s, a = c["stagger"], c["alinea"]
want = {"pair_choice": True, "spare_slots": True, "guard_speed_mps": 14.0, "guard_release_mps": 17.0, "guard_cycle_s": 10.0, "queue_zone_m": 60.0}
assert all(s[k] == v for k, v in want.items()), s
assert a["gain_vph"] == 0 and a["initial_rate_vph"] == 2057.14 and a["min_cycle_s"] == 5, a
PY
# SUMO's light against fastsim's, step by step. No vehicle can be within the pair choice's 60 m before
# node 3 (410 m from the entry) before 350 m / 23 m/s = 15.2 s, nor past the guard's detectors (edge 4
# beyond 100 m: 650 m) before 28 s: until then both run the fixed schedule from the same state, so the
# first 15 steps (two 7 s cycles) must be equal. Without the pair choice and the guard the schedule is
# the whole episode's: every step must be equal.
compare() {  # compare CASE_BASE STEPS_THAT_MUST_AGREE (all: every step)
  /usr/bin/env python3 - "$1" "$2" <<'PY'
import csv, sys
base, must = sys.argv[1], sys.argv[2]
f = list(csv.DictReader(open(base + ".rou.xml.fastsim.stagger.csv")))
s = list(csv.DictReader(open(base + ".rou.xml.sumo.stagger.csv")))
assert len(f) == len(s) == 300, (len(f), len(s))
n = len(f) if must == "all" else int(must)
for a, b in zip(f[:n], s[:n]):
    assert a["time_s"] == b["time_s"] and a["state"] == b["state"], (a, b)
# One link at a time: a per-link state, not the whole light's.
assert any(r["state"].count("G") == 1 and "r" in r["state"] for r in s[:n])
same = sum(a["state"] == b["state"] for a, b in zip(f, s))
print("%s: SUMO's light equals fastsim's over the first %d steps (%d of %d in all)" % (base.split("/")[-1], n, same, len(f)))
PY
}
compare "$base" 15 || { echo "FAIL: SUMO's light differs from fastsim's in the first two cycles"; fail=1; }
"$bin" --map lane_drop --controller stagger --no-stagger-pair-choice --stagger-guard-speed 0 --demand 2500 --episodes 1 \
  --duration 300 --jobs 1 --no-plots --out "$out/f" >/dev/null
rc=$?
if [ $rc -ne 0 ] && [ $rc -ne 3 ]; then echo "FAIL: fixed schedule: exit status $rc"; fail=1; fi
compare "$out/f/cases/lane_drop_stagger_2500_ep0" all || { echo "FAIL: the fixed schedule differs between the simulators"; fail=1; }
msg=$("$bin" --map lane_drop --controller stagger --stagger-offsets 0,0.5 --episodes 1 --duration 10 --out "$out/bad" --no-plots 2>&1); rc=$?
[ $rc -ne 0 ] && [ "$(echo "$msg" | wc -l)" -eq 1 ] && echo "$msg" | grep -q "2 offsets for a light of 4 links" ||
  { echo "FAIL: bad offsets: '$msg' ($rc)"; fail=1; }
exit $fail
