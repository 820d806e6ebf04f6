#!/usr/bin/env bash
# usage: run_checks.sh FASTSIM_TRAIN FASTSIM_EVAL — runs that could not be used or continued are
# refused before anything is written: unbounded numbers, a budget without a checkpoint, a resume
# that would go backwards or under other learning settings than its checkpoint's, and a directory
# holding any file of a run.
set -eu
train=$1; eval=$2
here=$(dirname "$0")
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
O=(--map lane_drop --envs 2 --steps 10 --episode-duration 20 --checkpoint-every 2 --d 16 --heads 2 --threads 1)
"$here/expect_error.sh" "--obs-range must be a finite number in (0, 100000] m" "$train" "${O[@]}" --obs-range inf --out "$dir/inf"
"$here/expect_error.sh" "--obs-range must be a finite number in (0, 100000] m" "$train" "${O[@]}" --obs-range 1e308 --out "$dir/inf"
test ! -e "$dir/inf" || fail "a refused run created its directory"
"$here/expect_error.sh" "--checkpoint-every (3) must be at most --iterations (2)" "$train" "${O[@]}" --iterations 2 \
  --checkpoint-every 3 --out "$dir/never"
"$train" "${O[@]}" --iterations 4 --out "$dir/run" 2> /dev/null
cp "$dir/run/policy.bin" "$dir/policy.before"
"$here/expect_error.sh" "--iterations 2: $dir/run has done 4 iterations already" "$train" --resume "$dir/run" --iterations 2
cmp -s "$dir/run/policy.bin" "$dir/policy.before" || fail "a refused resume rewrote policy.bin"
# run.json edited: every learning setting is checked against the checkpoint.
for edit in 's/"gamma": [0-9.e-]*/"gamma": 0.5/' 's/"lr": [0-9.e-]*/"lr": 0.5/' 's/"av_share": [0-9.e-]*/"av_share": 0.7/'; do
  cp -r "$dir/run" "$dir/edited"
  sed -i "$edit" "$dir/edited/run.json"
  key=$(printf '%s' "$edit" | sed 's/^s\/"\([a-z_]*\)".*/\1/')
  "$here/expect_error.sh" "run.json does not describe the run of $dir/edited/checkpoint.bin: " "$train" --resume "$dir/edited" --iterations 6
  err=$("$train" --resume "$dir/edited" --iterations 6 2>&1 || true)
  printf '%s' "$err" | grep -q "$key" || fail "the difference is not named ($key): $err"
  rm -rf "$dir/edited"
done
# A value run.json cannot hold (what inf was written as) is named, not a JSON type error.
cp -r "$dir/run" "$dir/null"
sed -i 's/"obs_range_m": [0-9.e]*/"obs_range_m": null/' "$dir/null/run.json"
"$here/expect_error.sh" "obs_range_m must be a finite number, got null" "$train" --resume "$dir/null"
# The budget may grow on resume.
"$train" --resume "$dir/run" --iterations 6 2> /dev/null || fail "a longer resume was refused"
# Any file of a run makes a directory a run's.
for f in train.csv checkpoint-good.bin student_selection.csv; do
  mkdir "$dir/only_$f" && echo x > "$dir/only_$f/$f"
  "$here/expect_error.sh" "holds a run already ($f)" "$train" "${O[@]}" --iterations 2 --out "$dir/only_$f"
  test "$(cat "$dir/only_$f/$f")" = x || fail "$f was overwritten"
done
# A policy evaluated without AVs measures nothing.
"$here/expect_error.sh" "--av-share 0: --controller policy drives the AVs" "$eval" --checkpoint "$dir/run/policy.bin" --av-share 0 --episodes 1
echo "run checks: ok"
