#!/usr/bin/env bash
# usage: grid_jobs.sh FASTSIM_EXPERIMENTS — a job is done only with a whole eval.json of its current
# options: an empty or truncated evaluation is redone, a job whose options changed runs again (its
# old results kept aside, not reported meanwhile), and the budget cannot hide among the options.
set -eu
exp=$1
here=$(dirname "$0")
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
cat > "$dir/g.toml" <<'TOML'
name = "jobs"
maps = ["lane_drop"]
baselines = ["nc"]
[eval]
episodes = 1
options = ["--demand", "2000", "--episode-duration", "60"]
TOML
job="$dir/r/lane_drop/NC"
"$exp" run "$dir/g.toml" --results "$dir/r" --threads 1 | grep -q "all 1 jobs done" || fail "first run"
grep -q '"demand_vph": 2000' "$job/eval.json" || fail "no evaluation"
# Another spelling of the results directory is the same grid.
(cd "$dir" && "$exp" run g.toml --results ./r/ --list) | grep -q "^0	done	" || fail "./r/ is not r"
# An empty evaluation is not done, and its row is not silently dropped: the job runs again.
echo '{}' > "$job/eval.json"
"$exp" run "$dir/g.toml" --results "$dir/r" --list | grep -q "^0	todo	" || fail "{} counted as done"
"$exp" run "$dir/g.toml" --results "$dir/r" --threads 1 | grep -q "1 to run" || fail "{} not redone"
grep -q '"demand_vph": 2000' "$job/eval.json" || fail "{} not replaced"
# A truncated one too.
head -c 40 "$job/eval.json" > "$dir/cut" && mv "$dir/cut" "$job/eval.json"
"$exp" run "$dir/g.toml" --results "$dir/r" --threads 1 | grep -q "1 to run" || fail "truncated eval.json not redone"
"$exp" report "$dir/g.toml" --results "$dir/r" --no-plots > /dev/null
grep -q "| NC |" "$dir/r/table1.md" || fail "no NC row: $(cat "$dir/r/table1.md")"
# Edited options: the job is not done, the report does not show the old results as the new ones'.
sed -i 's/"--demand", "2000"/"--demand", "2500"/' "$dir/g.toml"
"$exp" run "$dir/g.toml" --results "$dir/r" --list | grep -q "^0	changed	" || fail "changed options still done"
"$exp" report "$dir/g.toml" --results "$dir/r" --no-plots | grep -q "1 of 1 jobs not done" ||
  fail "the report used results of the old options"
"$exp" run "$dir/g.toml" --results "$dir/r" --threads 1 | grep -q "all 1 jobs done" || fail "rerun after the edit"
grep -q '"demand_vph": 2500' "$job/eval.json" || fail "not evaluated with the new options"
grep -q '"demand_vph": 2000' "$job/superseded-1/eval.json" || fail "the old results were not kept aside"
# A policy: a changed evaluation keeps its training, a changed training starts again.
cat > "$dir/p.toml" <<'TOML'
name = "policy"
maps = ["lane_drop"]
seeds = [1]
[train]
iterations = 2
options = ["--envs", "2", "--steps", "30", "--episode-duration", "30", "--checkpoint-every", "1", "--d", "16", "--heads", "2"]
[eval]
episodes = 1
options = ["--demand", "2000", "--episode-duration", "30"]
[[policies]]
variant = "dvc"
av_percent = [20]
TOML
pjob="$dir/p/lane_drop/DVC-20-100/s1"
"$exp" run "$dir/p.toml" --results "$dir/p" --threads 1 | grep -q "all 1 jobs done" || fail "policy grid"
sed -i 's/"--demand", "2000"/"--demand", "2500"/' "$dir/p.toml"
"$exp" run "$dir/p.toml" --results "$dir/p" --threads 1 | grep -q "all 1 jobs done" || fail "policy grid, new evaluation"
test "$(grep -c '^\$ .*fastsim-train' "$pjob/log.txt")" -eq 1 || fail "a new evaluation retrained the policy"
grep -q '"demand_vph": 2000' "$pjob/superseded-1/eval.json" || fail "the old evaluation was not kept aside"
sed -i 's/^iterations = 2$/iterations = 3/' "$dir/p.toml"
"$exp" run "$dir/p.toml" --results "$dir/p" --threads 1 | grep -q "all 1 jobs done" || fail "policy grid, new training"
grep -q '"iterations": 3' "$pjob/run/run.json" || fail "not retrained with the new budget"
grep -q '"iterations": 2' "$pjob/superseded-2/run/run.json" || fail "the old training was not kept aside"
# The budget is 'iterations' in every command, never an option of [train].
printf 'name = "x"\nmaps = ["lane_drop"]\nseeds = [1]\n[train]\noptions = ["--iterations", "3"]\n[[policies]]\nvariant = "dvc"\nav_percent = [20]\n' > "$dir/it.toml"
"$here/expect_error.sh" "train.options: set the budget with 'iterations', not --iterations" "$exp" run "$dir/it.toml" --list
# --job takes an index of the list, nothing else.
"$here/expect_error.sh" "--job: must be an integer in [0, 1000000000], got '-1'" "$exp" run "$dir/g.toml" --results "$dir/r" --job -1
"$here/expect_error.sh" "--job: must be an integer in [0, 1000000000], got ''" "$exp" run "$dir/g.toml" --results "$dir/r" --job ''
"$here/expect_error.sh" "--job 1: the grid has jobs 0 to 0" "$exp" run "$dir/g.toml" --results "$dir/r" --job 1
echo "grid jobs: ok"
