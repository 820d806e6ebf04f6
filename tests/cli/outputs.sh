#!/usr/bin/env bash
# usage: outputs.sh FASTSIM_RUN FASTSIM_EVAL — outputs never replace what they point at (issue 22): a
# device is written through (and a write error is one line), a symlink keeps pointing at its file, a
# FIFO is written through, "-" is standard output; a directory is refused, as output and as checkpoint.
set -eu
run=$1; eval=$2
here=$(dirname "$0")
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
short=(--map lane_drop --demand 1500 --duration 30)
"$run" "${short[@]}" --fcd-out /dev/null >/dev/null
test -c /dev/null || { echo "FAIL: /dev/null is no longer a device"; exit 1; }
if [ -w /dev/full ]; then
  "$here/expect_error.sh" "/dev/full: could not write output file" "$run" "${short[@]}" --fcd-out /dev/full
  test -c /dev/full || { echo "FAIL: /dev/full was replaced"; exit 1; }
fi
"$run" "${short[@]}" --fcd-out - | grep -q "<fcd-export" || { echo "FAIL: no FCD on standard output"; exit 1; }
"$run" "${short[@]}" --fcd-out /dev/stdout | grep -q "<fcd-export" || { echo "FAIL: nothing on /dev/stdout"; exit 1; }
touch "$dir/real.xml" && ln -s real.xml "$dir/link.xml"
"$run" "${short[@]}" --fcd-out "$dir/link.xml" >/dev/null
test -L "$dir/link.xml" || { echo "FAIL: the symlink was replaced"; exit 1; }
grep -q "<fcd-export" "$dir/real.xml" || { echo "FAIL: the symlink's target was not written"; exit 1; }
mkfifo "$dir/fifo"
cat "$dir/fifo" > "$dir/from_fifo" &
"$run" "${short[@]}" --fcd-out "$dir/fifo" >/dev/null
wait
test -p "$dir/fifo" || { echo "FAIL: the FIFO was replaced"; exit 1; }
grep -q "<fcd-export" "$dir/from_fifo" || { echo "FAIL: nothing came through the FIFO"; exit 1; }
mkdir "$dir/out.xml"
"$here/expect_error.sh" "is a directory, not a file" "$run" "${short[@]}" --fcd-out "$dir/out.xml"
"$here/expect_error.sh" "is a directory, not a checkpoint file" "$eval" --checkpoint "$dir"
echo ok
# fastsim-eval --fcd-out: one episode's trajectories with the controller driving, AVs as vType av, every
# simulation step; one file per rate when several are evaluated.
"$eval" --map lane_drop --controller av-hold --demand 2000 --episodes 2 --episode-duration 120 \
  --fcd-out "$dir/eval.xml" --fcd-episode 1 >/dev/null
grep -q 'type="av"' "$dir/eval.xml" || { echo "FAIL: no AV in the evaluation FCD"; exit 1; }
test "$(grep -c '<timestep' "$dir/eval.xml")" = 120 || { echo "FAIL: not one timestep per second"; exit 1; }
tail -n 1 "$dir/eval.xml" | grep -q "</fcd-export>" || { echo "FAIL: evaluation FCD not closed"; exit 1; }
"$eval" --map lane_drop --controller nc --demand 1500,2000 --episodes 1 --episode-duration 30 --fcd-out "$dir/r.xml" >/dev/null
test -s "$dir/r-1500.xml" && test -s "$dir/r-2000.xml" || { echo "FAIL: no FCD file per rate"; exit 1; }
"$here/expect_error.sh" "--fcd-episode must be within [0, 1]" "$eval" --map lane_drop --controller nc --episodes 2 \
  --fcd-out "$dir/never.xml" --fcd-episode 2
test ! -e "$dir/never.xml" || { echo "FAIL: a refused run wrote its FCD"; exit 1; }
echo "outputs: all cases pass"
