#!/usr/bin/env bash
# usage: cvtsc_defaults.sh FASTSIM_TRAIN — --controller cvtsc without a teacher starts from the go prior
# 0.7 with persistent stops (0.9); with a teacher, or with either option given, the user's values stay.
set -eu
train=$1
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
tiny=(--map three_way --controller cvtsc --iterations 1 --envs 1 --steps 10 --checkpoint-every 1
      --episode-duration 10 --d 16 --heads 2)
field() { /usr/bin/python3 -c "import json,sys; j=json.load(open(sys.argv[1])); print(j$2)" "$1/run.json"; }
"$train" "${tiny[@]}" --out "$dir/alone" 2>/dev/null
test "$(field "$dir/alone" "['ppo']['persist']")" = 0.9 || { echo "FAIL: persist is not 0.9"; exit 1; }
test "$(field "$dir/alone" "['init_full_speed_prob']")" = 0.7 || { echo "FAIL: the go prior is not 0.7"; exit 1; }
"$train" "${tiny[@]}" --persist 0 --out "$dir/told" 2>/dev/null
test "$(field "$dir/told" "['ppo']['persist']")" = 0.0 || { echo "FAIL: --persist 0 was overridden"; exit 1; }
"$train" "${tiny[@]}" --teacher signal-yield --teacher-iterations 1 --out "$dir/taught" 2>/dev/null
test "$(field "$dir/taught" "['ppo']['persist']")" = 0.0 || { echo "FAIL: a teacher's run got persistence"; exit 1; }
test "$(field "$dir/taught" "['init_full_speed_prob']")" = 0.95 || { echo "FAIL: a teacher's run changed its prior"; exit 1; }
echo "cvtsc defaults: OK"
