#!/usr/bin/env bash
# usage: train_then_eval.sh FASTSIM_TRAIN FASTSIM_EVAL — a tiny training run through the programs,
# then its policy (greedy and sampled) and the no-control baseline on two evaluation episodes (JSON
# keys checked; train.csv has the per-AV and NC columns).
set -eu
train=$1; eval=$2
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
"$train" --map lane_drop --iterations 2 --envs 2 --steps 10 --checkpoint-every 2 --episode-duration 20 \
         --d 16 --heads 2 --out "$dir/run" 2>"$dir/log"
grep -q "iter    2/2" "$dir/log"
# The run directory is never overwritten, and a resumed run refuses options that would be ignored.
here=$(dirname "$0")
"$here/expect_error.sh" "holds a run already" "$train" --map lane_drop --iterations 2 --envs 2 --steps 10 \
    --checkpoint-every 2 --episode-duration 20 --d 16 --heads 2 --out "$dir/run"
"$here/expect_error.sh" "--lr: --resume continues the run" "$train" --resume "$dir/run" --lr 0.5
# --overwrite replaces a run on purpose (a copy, so that the checks below read the original).
cp -r "$dir/run" "$dir/replaced"
"$train" --map lane_drop --iterations 1 --envs 2 --steps 10 --checkpoint-every 1 --episode-duration 10 \
         --d 16 --heads 2 --out "$dir/replaced" --overwrite 2>/dev/null
test "$(wc -l < "$dir/replaced/train.csv")" -eq 2 || { echo "FAIL: --overwrite kept the old train.csv"; exit 1; }
"$here/expect_error.sh" "--lr-final must be a finite number > 0" "$train" --lr-final 0 --out "$dir/bad"
# An enum value run.json does not know is an error, not a silent default.
cp -r "$dir/run" "$dir/edited"
sed -i 's/"variant": "dvc"/"variant": "xyz"/' "$dir/edited/run.json"
"$here/expect_error.sh" "unknown variant 'xyz'" "$train" --resume "$dir/edited"
# A model setting in run.json that would crash the network (SIGFPE before issue 22) is refused.
sed -i 's/"variant": "xyz"/"variant": "dvc"/; s/"heads": 2/"heads": 0/' "$dir/edited/run.json"
"$here/expect_error.sh" "--heads must be a positive divisor" "$train" --resume "$dir/edited"
sed -i 's/"heads": 0/"heads": 2/; s/"seed": [0-9]*/"seed": 8.7e134/' "$dir/edited/run.json"
"$here/expect_error.sh" "seed must be an integer" "$train" --resume "$dir/edited"
test -s "$dir/run/policy.bin" && test -s "$dir/run/train.csv" && test -s "$dir/run/run.json"
head -1 "$dir/run/train.csv" | grep -q "nc_throughput_pct,.*explained_variance,entropy_per_av,kl_per_av,.*share_speed_1"
for c in policy nc; do
  "$eval" --checkpoint "$dir/run/policy.bin" --controller $c --demand 2000 --episodes 2 --json > "$dir/$c.json"
  for key in demand_vph throughput_pct t_wait_s travel_time_median_s; do grep -q "\"$key\"" "$dir/$c.json"; done
done
grep -q '"actions": "greedy"' "$dir/policy.json" && grep -q '"speed_1"' "$dir/policy.json"
"$eval" --checkpoint "$dir/run/policy.bin" --sample --demand 2000 --episodes 2 --json > "$dir/sampled.json"
grep -q '"actions": "sampled"' "$dir/sampled.json"
echo ok
