#!/usr/bin/env bash
# usage: policy_in_sumo.sh VALIDATE_BINARY TRAIN_BINARY — a policy drives the activated AVs in both
# simulators: the report must hold the policy's rows next to no control, slowed AVs in both simulators,
# zero collisions in both, and bad input must be refused with one line. The policy is one PPO iteration
# from a first policy that rarely takes full speed (--init-full-speed-prob 0.05), so that its greedy
# actions slow AVs often. Skipped (exit 77) when the build has no SUMO.
set -u
bin=$1
train=$2
. "$(dirname "$0")/sumo_or_skip.sh"
fail=0
"$train" --map three_way --iterations 1 --envs 2 --steps 300 --episode-duration 300 --checkpoint-every 1 --init-full-speed-prob 0.05 --threads 1 \
  --out "$out/run" >/dev/null || { echo "FAIL: training the policy"; exit 1; }
"$bin" --checkpoint "$out/run/policy.bin" --demand 1500 --episodes 1 --duration 300 --no-plots --out "$out/v"
rc=$?
if [ $rc -ne 0 ] && [ $rc -ne 3 ]; then echo "FAIL: exit status $rc"; exit 1; fi
for f in report.md figures.csv policy.md; do [ -s "$out/v/$f" ] || { echo "FAIL: $f missing"; fail=1; }; done
grep -q "^three_way (policy),1500,throughput_pct," "$out/v/figures.csv" || { echo "FAIL: no policy row"; fail=1; }
grep -q "^three_way (policy),1500,collisions,0,0,.*,PASS" "$out/v/figures.csv" || { echo "FAIL: collisions"; fail=1; }
grep -q "^three_way,1500,throughput_pct," "$out/v/figures.csv" || { echo "FAIL: no NC row"; fail=1; }
# The AVs' actions in both simulators: a share of slowed decisions above 1 % in each.
row=$(grep "^| three_way | 1500 |" "$out/v/policy.md")
echo "$row"
[ "$(echo "$row" | grep -oE "slowed ([1-9][0-9]*\.[0-9]) %" | wc -l)" -eq 2 ] ||
  { echo "FAIL: the AVs should slow down in both simulators"; fail=1; }
# The same tensors from both simulators (issue 21): a lane drop policy (80 % AVs, one iteration from the
# full-speed prior, so greedy it drives as the default driver) on deterministic drivers (--sigma 0) at
# 1500 veh/h, where fastsim and SUMO agree to FCD precision for the first 25 s (measured: every tensor
# equal to 1e-4; at 26 s one speed-gain change happens a step apart). Both sides build the tensors
# from their own vehicles: the masks, slots and every feature must agree over those decisions.
"$train" --map lane_drop --av-share 0.8 --iterations 1 --envs 2 --steps 300 --episode-duration 300 --checkpoint-every 1 --threads 1 --out "$out/ld" >/dev/null ||
  { echo "FAIL: training the lane drop policy"; exit 1; }
"$bin" --checkpoint "$out/ld/policy.bin" --demand 1500 --episodes 1 --duration 30 --sigma 0 --trace-tensors 30 \
  --no-plots --out "$out/t" >/dev/null
rc=$?
if [ $rc -ne 0 ] && [ $rc -ne 3 ]; then echo "FAIL: tensor trace: exit status $rc"; fail=1; fi
/usr/bin/env python3 - "$out/t/cases/lane_drop_policy_1500_ep0.rou.xml" <<'PY' || { echo "FAIL: the tensors differ"; fail=1; }
import json, sys
AGREE_UNTIL_S = 25.0   # the scene's trajectories agree to FCD precision until then
FEATURE_TOL = 1e-3     # features are normalised (box ~1000 m, speed / limit): 1e-3 is ~1 m or 2 cm/s
fa = json.load(open(sys.argv[1] + ".fastsim.tensors.json"))
fs = json.load(open(sys.argv[1] + ".sumo.tensors.json"))
checked = vehicles = activated = 0
for a, b in zip(fa, fs):
    if a["time_s"] > AGREE_UNTIL_S:
        break
    assert a["time_s"] == b["time_s"], (a["time_s"], b["time_s"])
    for key in ("state_mask", "av_mask", "av_row", "obs_mask", "action_mask"):
        assert a[key] == b[key], "t=%g: %s differs" % (a["time_s"], key)
    worst = max(abs(x - y) for x, y in zip(a["features"], b["features"]))
    assert worst <= FEATURE_TOL, "t=%g: a feature differs by %g" % (a["time_s"], worst)
    checked += 1
    vehicles = max(vehicles, int(sum(a["state_mask"])))
    activated = max(activated, int(sum(a["av_mask"])))
print("tensors equal over %d decisions (up to %d vehicles, %d activated AVs)" % (checked, vehicles, activated))
sys.exit(0 if checked >= 25 and vehicles >= 5 and activated >= 1 else 1)
PY
# Bad input: one line naming the problem, non-zero exit.
msg=$("$bin" --checkpoint "$out/nothing.bin" --out "$out/bad" --no-plots 2>&1); rc=$?
[ $rc -ne 0 ] && [ "$(echo "$msg" | wc -l)" -eq 1 ] && echo "$msg" | grep -q "nothing.bin" ||
  { echo "FAIL: a missing checkpoint: '$msg' ($rc)"; fail=1; }
msg=$("$bin" --checkpoint "$out/run/policy.bin" --map lane_drop --out "$out/bad" --no-plots 2>&1); rc=$?
[ $rc -ne 0 ] && echo "$msg" | grep -q "a policy of map three_way" ||
  { echo "FAIL: a policy on another map: '$msg' ($rc)"; fail=1; }
exit $fail
