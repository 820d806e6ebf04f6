#!/usr/bin/env bash
# usage: shipped_grids.sh FASTSIM_EXPERIMENTS EXPERIMENTS_DIR MAPS_DIR — the grids we ship expand into the
# job lists their comments and README promise (a typo in a family's options or a lost family fails here,
# not hours into a grid).
set -eu
exp=$1 grids=$2 maps=$3
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
count() { "$exp" run "$grids/$1" --results "$dir/$1" --maps-dir "$maps" --list > "$dir/list" || fail "$1 does not expand"; }

count quick.toml
test "$(wc -l < "$dir/list")" -eq 32 || fail "quick.toml: 32 jobs expected, $(wc -l < "$dir/list")"
test "$(grep -c '/CVTSC-80/' "$dir/list")" -eq 2 || fail "quick.toml: CVTSC-80 on both intersections"
grep -q "^9	todo	on_ramp/DVC-20-100/s8715736	.*--teacher-select-by t_wait" "$dir/list" || fail "quick.toml: the on-ramp recipe"
test "$(grep -c '/conservative/DVC-cons.*--conservative-avs .*--teacher av-merge' "$dir/list")" -eq 4 ||
  fail "quick.toml: the conservative study's DVC at 5, 20, 40 and 80 % imitates the merge rule"

count paper.toml
test "$(wc -l < "$dir/list")" -eq 340 || fail "paper.toml: 340 jobs expected (README's Slurm array), $(wc -l < "$dir/list")"
test "$(grep -c '/CVTSC-80/' "$dir/list")" -eq 10 || fail "paper.toml: CVTSC-80 on both intersections, 5 seeds"
test "$(grep -c '	lane_drop/ALINEA	' "$dir/list")" -eq 1 || fail "paper.toml: ALINEA at the lane drop"
count ppo_search.toml
test "$(wc -l < "$dir/list")" -eq 16 || fail "ppo_search.toml: 16 jobs expected, $(wc -l < "$dir/list")"
test "$(grep -c '	four_way/DVC-20-100-.*--teacher av-yield --teacher-iterations 0' "$dir/list")" -eq 14 ||
  fail "ppo_search.toml: 14 DVC points at four_way, the yield rule labelling only"
grep -q "DVC-20-100-rllib/.*--kl-coef 0.2 --kl-adapt-target 0.01 --target-kl 0" "$dir/list" ||
  fail "ppo_search.toml: the RLlib-like point with RLlib's adaptive KL penalty"
grep -q "DVC-20-100-stagger/.*--stagger-starts" "$dir/list" || fail "ppo_search.toml: staggered starts"

count lane_drop.toml
test "$(wc -l < "$dir/list")" -eq 4 || fail "lane_drop.toml: 4 jobs expected, $(wc -l < "$dir/list")"
count intersections.toml
test "$(wc -l < "$dir/list")" -eq 10 || fail "intersections.toml: 10 jobs expected, $(wc -l < "$dir/list")"
echo "shipped grids: ok"
