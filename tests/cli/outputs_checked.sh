#!/usr/bin/env bash
# usage: outputs_checked.sh FASTSIM_RUN FASTSIM_EVAL FASTSIM_BENCH FASTSIM_EXPERIMENTS — every output
# is checked: standard output that cannot be written is a one-line error and a non-zero exit, an
# interrupted run leaves no temporary file, two outputs never share a path, and an output written per
# episode needs a regular file path.
set -eu
run=$1; eval=$2; bench=$3; exp=$4
here=$(dirname "$0")
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
short=(--map lane_drop --demand 1500 --duration 30)
full_stdout() {  # PATTERN COMMAND...: stdout on /dev/full
  local pattern=$1; shift
  local status=0
  "$@" > /dev/full 2> "$dir/err" || status=$?
  [ "$status" -ne 0 ] && [ "$status" -lt 128 ] || fail "exit $status with stdout on /dev/full: $*"
  [ "$(grep -c . "$dir/err")" -eq 1 ] && grep -qF "$pattern" "$dir/err" || fail "$*: $(cat "$dir/err")"
}
if [ -w /dev/full ]; then
  full_stdout "fastsim-run: error: standard output: write error" "$run" "${short[@]}" --json
  full_stdout "fastsim-run: error: standard output: write error" "$run" --help
  full_stdout "fastsim-eval: error: standard output: write error" "$eval" --map lane_drop --episodes 1 \
    --episode-duration 30 --demand 1500 --json
  full_stdout "fastsim-bench: error: standard output: write error" "$bench" --only sim --maps lane_drop --envs 1 --duration 10
  printf 'name = "x"\nmaps = ["lane_drop"]\nbaselines = ["nc"]\n' > "$dir/g.toml"
  full_stdout "fastsim-experiments: error: standard output: write error" "$exp" run "$dir/g.toml" --results "$dir/r" --list
  "$here/expect_error.sh" "--fcd-out /dev/full: 2 --episodes need a file each" "$run" "${short[@]}" --episodes 2 --fcd-out /dev/full
  test ! -e /dev/full_ep0 || fail "/dev/full_ep0 was created"
fi
# SIGINT while the trajectories are written: the temporary file goes with the process.
"$run" --map lane_drop --demand 3000 --duration 100000 --fcd-out "$dir/f.xml" > /dev/null 2>&1 &
pid=$!
for _ in $(seq 200); do ls "$dir"/f.xml.tmp* > /dev/null 2>&1 && break; sleep 0.05; done
ls "$dir"/f.xml.tmp* > /dev/null 2>&1 || fail "no temporary FCD file appeared"
sleep 0.3
kill -INT "$pid"
status=0; wait "$pid" || status=$?
[ "$status" -ne 0 ] || fail "an interrupted run exited 0"
left=$(ls "$dir" | grep 'f\.xml' || true)
[ -z "$left" ] || fail "left behind: $left"
# Two outputs on one path (also through another spelling of it).
"$here/expect_error.sh" "--fcd-out and --export-rou name the same file" "$run" "${short[@]}" --fcd-out "$dir/a.xml" \
  --export-rou "$dir/./a.xml"
test ! -e "$dir/a.xml" || fail "a refused run wrote a.xml"
"$here/expect_error.sh" "--json-out and --fcd-out name the same file" "$eval" --map lane_drop --episodes 1 \
  --json-out "$dir/e.json" --fcd-out "$dir/e.json"
"$run" "${short[@]}" --fcd-out /dev/null --export-rou /dev/null > /dev/null || fail "/dev/null twice was refused"
echo "outputs checked: ok"
