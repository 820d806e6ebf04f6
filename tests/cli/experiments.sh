#!/usr/bin/env bash
# usage: experiments.sh FASTSIM_EXPERIMENTS — a tiny grid (NC, ALINEA and one DVC policy on the lane
# drop): the job list, one job by index (a second run skips it), the whole grid killed mid-training
# and run again finishing with the same results as an uninterrupted grid, the report, and errors.
set -eu
exp=$1
here=$(dirname "$0")
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
# 20 short iterations (~1 s, ~20 s under ASan): long enough to be killed in the middle of the training.
cat > "$dir/tiny.toml" <<'TOML'
name = "tiny"
maps = ["lane_drop"]
seeds = [1]
baselines = ["nc", "alinea"]
[train]
iterations = 20
options = ["--envs", "2", "--steps", "30", "--episode-duration", "60", "--checkpoint-every", "2", "--d", "16", "--heads", "2"]
[eval]
episodes = 1
options = ["--demand", "2000", "--episode-duration", "60"]
[[policies]]
variant = "dvc"
av_percent = [20]
TOML
fail() { echo "FAIL: $*"; exit 1; }

# The job list: index, status, id, commands.
"$exp" run "$dir/tiny.toml" --results "$dir/a" --list > "$dir/list"
test "$(wc -l < "$dir/list")" -eq 3 || fail "3 jobs expected: $(cat "$dir/list")"
grep -q "^0	todo	lane_drop/NC	.*fastsim-eval --map lane_drop --controller nc" "$dir/list" || fail "job 0: $(cat "$dir/list")"
grep -q "^2	todo	lane_drop/DVC-20-100/s1	.*fastsim-train .* && .*fastsim-eval --checkpoint" "$dir/list" ||
  fail "job 2: $(cat "$dir/list")"

# One job by index; a second run of it skips it.
"$exp" run "$dir/tiny.toml" --results "$dir/a" --job 0 | grep -q "job 0 lane_drop/NC done" || fail "--job 0"
test -s "$dir/a/lane_drop/NC/eval.json" || fail "no eval.json for job 0"
"$exp" run "$dir/tiny.toml" --results "$dir/a" --job 0 | grep -q "was done already" || fail "job 0 not skipped"
"$exp" run "$dir/tiny.toml" --results "$dir/a" --list | grep -q "^0	done	" || fail "job 0 not listed done"

# The whole grid, killed once the policy's training has its first checkpoint, then run again.
"$exp" run "$dir/tiny.toml" --results "$dir/a" --jobs 2 > "$dir/killed.log" &
pid=$!
run="$dir/a/lane_drop/DVC-20-100/s1/run"
for _ in $(seq 600); do [ -f "$run/checkpoint.bin" ] && break; sleep 0.05; done
[ -f "$run/checkpoint.bin" ] || fail "no checkpoint after 30 s"
kill -TERM "$pid"
status=0; wait "$pid" || status=$?
[ "$status" -ne 0 ] || fail "a killed grid must exit non-zero"
[ ! -f "$dir/a/lane_drop/DVC-20-100/s1/eval.json" ] || fail "killed too late: the policy job had finished"
grep -q "stopped with" "$dir/killed.log" || fail "no stop message: $(cat "$dir/killed.log")"
"$exp" run "$dir/tiny.toml" --results "$dir/a" --jobs 2 > "$dir/rerun.log"
grep -q "all 3 jobs done" "$dir/rerun.log" || fail "rerun: $(cat "$dir/rerun.log")"
grep -q "\-\-resume" "$dir/a/lane_drop/DVC-20-100/s1/log.txt" || fail "the training did not resume"
# The same results as a grid that was never interrupted (the eval JSON names its checkpoint's path).
"$exp" run "$dir/tiny.toml" --results "$dir/b" --jobs 2 > /dev/null
for j in lane_drop/NC lane_drop/ALINEA lane_drop/DVC-20-100/s1; do
  diff <(grep -v '"checkpoint"' "$dir/a/$j/eval.json") <(grep -v '"checkpoint"' "$dir/b/$j/eval.json") ||
    fail "$j differs after the interruption"
done

# The report: Table I as Markdown and CSV.
"$exp" report "$dir/tiny.toml" --results "$dir/a" --no-plots > /dev/null
grep -q "| DVC-20-100 |" "$dir/a/table1.md" || fail "table1.md: $(cat "$dir/a/table1.md")"
test "$(wc -l < "$dir/a/table1.csv")" -eq 4 || fail "table1.csv: $(cat "$dir/a/table1.csv")"

# The conservative-AV study: NC at every share (0: no AVs), DVC trained with conservative AVs.
cp "$dir/tiny.toml" "$dir/cons.toml"
printf '[conservative]\nmap = "on_ramp"\ndemand = 3500\nav_percent = [0, 40]\n' >> "$dir/cons.toml"
sed -i 's/"--demand", "2000", //' "$dir/cons.toml"
"$exp" run "$dir/cons.toml" --results "$dir/c" --list > "$dir/clist"
test "$(wc -l < "$dir/clist")" -eq 6 || fail "6 jobs expected: $(cat "$dir/clist")"
grep -q "^3	todo	on_ramp/conservative/NC-cons0	.*--controller nc --demand 3500 --av-share 0 --conservative-avs yes" \
  "$dir/clist" || fail "NC-cons0: $(cat "$dir/clist")"
grep -q "^5	todo	on_ramp/conservative/DVC-cons40-100/s1	.*--av-share 0.4 .*--conservative-avs .*--demand 3500" \
  "$dir/clist" || fail "DVC-cons40: $(cat "$dir/clist")"
# The study's DVC with its own options and budget (a teacher's recipe).
sed -e 's/^av_percent = \[0, 40\]$/av_percent = [0, 40]\niterations = 9\noptions = ["--epochs", "3"]/' "$dir/cons.toml" > "$dir/cons2.toml"
"$exp" run "$dir/cons2.toml" --results "$dir/c2" --list | grep -q "DVC-cons40-100/s1	.*--iterations 9 .*--epochs 3 " ||
  fail "the study's own options: $("$exp" run "$dir/cons2.toml" --results "$dir/c2" --list)"
# tiny.toml evaluates at --demand 2000: the study's own rate would be given twice.
cat "$dir/tiny.toml" > "$dir/demand.toml"
printf '[conservative]\nmap = "on_ramp"\ndemand = 3500\nav_percent = [0, 40]\n' >> "$dir/demand.toml"
"$here/expect_error.sh" "--demand conflicts with [conservative] demand" "$exp" run "$dir/demand.toml" --list

# CVTSC (ITSC at the intersections): a centralised family named by its share, trained with
# --controller cvtsc and its own options after the grid's.
printf 'name = "cv"\nmaps = ["three_way"]\nseeds = [1]\n[train]\niterations = 2\noptions = ["--epochs", "2"]\n[[policies]]\nvariant = "cvtsc"\nav_percent = [80]\nobs_range = [100, 50]\noptions = ["--epochs", "3"]\n' > "$dir/cv.toml"
"$exp" run "$dir/cv.toml" --results "$dir/v" --list > "$dir/vlist"
test "$(wc -l < "$dir/vlist")" -eq 1 || fail "1 CVTSC job expected: $(cat "$dir/vlist")"
grep -q "^0	todo	three_way/CVTSC-80/s1	.*fastsim-train --map three_way --controller cvtsc --av-share 0.8 .*--epochs 2 --epochs 3 " \
  "$dir/vlist" || fail "CVTSC-80: $(cat "$dir/vlist")"
# A family on some of the grid's maps only.
sed -e 's/maps = \["three_way"\]/maps = ["three_way", "lane_drop"]/' -e 's/variant = "cvtsc"/variant = "cvtsc"\nmaps = ["three_way"]/' \
  "$dir/cv.toml" > "$dir/cv2.toml"
"$exp" run "$dir/cv2.toml" --results "$dir/v2" --list > "$dir/v2list"
test "$(wc -l < "$dir/v2list")" -eq 1 || fail "CVTSC on three_way only: $(cat "$dir/v2list")"
sed -e 's/maps = \["three_way"\]$/maps = ["four_way"]/' "$dir/cv2.toml" > "$dir/cv3.toml"
"$here/expect_error.sh" "policies[0]: map 'four_way' is not one of the grid's maps" "$exp" run "$dir/cv3.toml" --list

# A family's own budget: in the new run's command and in the resumed one (the grid's would cut it short).
sed -e 's/variant = "cvtsc"/variant = "cvtsc"\niterations = 7/' "$dir/cv.toml" > "$dir/it.toml"
"$exp" run "$dir/it.toml" --results "$dir/it" --list | grep -q "fastsim-train --map three_way .*--iterations 7 " ||
  fail "the family's iterations: $("$exp" run "$dir/it.toml" --results "$dir/it" --list)"
mkdir -p "$dir/it/three_way/CVTSC-80/s1/run" && touch "$dir/it/three_way/CVTSC-80/s1/run/checkpoint.bin"
"$exp" run "$dir/it.toml" --results "$dir/it" --list | grep -q "fastsim-train --resume [^ ]*/run --iterations 7 " ||
  fail "the family's iterations on resume: $("$exp" run "$dir/it.toml" --results "$dir/it" --list)"
sed -e 's/options = \["--epochs", "3"\]/options = ["--iterations", "3"]/' "$dir/cv.toml" > "$dir/it2.toml"
"$here/expect_error.sh" "policies[0]: options: set the budget with 'iterations'" "$exp" run "$dir/it2.toml" --list

# Errors name the file and the problem.
printf 'name = "x"\nmaps = ["lane_drop"]\nbaselines = ["nc"]\nseed = [1]\n' > "$dir/typo.toml"
"$here/expect_error.sh" "typo.toml: unknown key 'seed'" "$exp" run "$dir/typo.toml" --list
printf 'name = "x"\nmaps = ["nowhere"]\nbaselines = ["nc"]\n' > "$dir/map.toml"
"$here/expect_error.sh" "unknown map 'nowhere'" "$exp" run "$dir/map.toml" --list
printf 'name = "x"\nmaps = [\n' > "$dir/broken.toml"
"$here/expect_error.sh" "broken.toml:" "$exp" run "$dir/broken.toml" --list
"$here/expect_error.sh" "--job 9: the grid has jobs 0 to 2" "$exp" run "$dir/tiny.toml" --results "$dir/a" --job 9
echo "experiments: ok"
