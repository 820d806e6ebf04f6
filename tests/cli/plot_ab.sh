#!/usr/bin/env bash
# usage: plot_ab.sh PLOT_AB_PY — scripts/plot_ab.py draws two hand-made runs (one with a selection and
# diagnostics, one with train.csv only) into a PNG, and refuses a malformed argument (exit 2) and a run
# without train.csv (exit 1), each with a one-line error naming it.
set -eu
script=$1
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
mkdir "$dir/a" "$dir/b" "$dir/empty"
for run in a b; do
  { echo "iteration,env_steps,episode_throughput_pct,nc_throughput_pct,share_speed_1"
    for i in 1 2 3 4 5 6 7 8; do echo "$i,$((i * 2400)),$([ $((i % 4)) = 0 ] && echo 80.$i || echo -1),80,0.$((9 - i))"; done
  } > "$dir/$run/train.csv"
done
printf 'iteration,mean_gain_pts,best\n4,0.5,1\n8,-40,0\n' > "$dir/a/student_selection.csv"
{ echo "iteration,env_steps,edge,stop_n,stop_adv,drive_n,drive_adv"
  echo "4,9600,NC,3,0.2,10,-0.1"; echo "8,19200,NC,5,0.1,12,0.0"; } > "$dir/a/diagnostics.csv"
/usr/bin/python3 "$script" "$dir/out.png" --edge NC "with selection=$dir/a" "train only=$dir/b" ||
  fail "two runs not drawn"
test -s "$dir/out.png" || fail "no PNG written"
test "$(head -c 8 "$dir/out.png" | od -An -c | tr -d ' ')" = '211PNG\r\n032\n' || fail "out.png is not a PNG"
set +e
/usr/bin/python3 "$script" "$dir/x.png" "$dir/a" 2> "$dir/err"; rc=$?
set -e
test $rc = 2 && grep -q "expected LABEL=RUN_DIR" "$dir/err" || fail "an argument without LABEL= gave $rc: $(cat "$dir/err")"
set +e
/usr/bin/python3 "$script" "$dir/x.png" "none=$dir/empty" 2> "$dir/err"; rc=$?
set -e
test $rc = 1 && grep -q "$dir/empty" "$dir/err" || fail "a run without train.csv gave $rc: $(cat "$dir/err")"
test "$(wc -l < "$dir/err")" = 1 || fail "the error is not one line: $(cat "$dir/err")"
echo "plot_ab: ok"
