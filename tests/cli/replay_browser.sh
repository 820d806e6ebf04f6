#!/usr/bin/env bash
# usage: replay_browser.sh FASTSIM_RUN FASTSIM_EVAL — the HTML replay. Everywhere: the one-line errors of
# bad --replay input, and that the files hold their data and load nothing. Then in a real browser:
# Debian's chromium (headless) opens a lane drop replay at t = 600 s, the page reports where it drew
# every vehicle, and replay_check.py compares that with the FCD trajectories the same run wrote, checks
# the screenshot's pixels under the vehicles and that neither the page nor the console reported an
# error; a side-by-side replay must show its two panels. Exits 77 (CTest's skip) after the checks that
# need no browser where chromium is not installed. CHROMIUM overrides the browser's path.
set -eu
exec 3>&1  # the test's own output, while a browser's is redirected into files
run=$1; eval=$2
here=$(dirname "$0")
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT

# Bad input: one line, a non-zero exit, nothing written.
"$here/expect_error.sh" "--replay-compare: xyz not in {nc,alinea}" "$eval" --map lane_drop --episodes 1 \
  --replay "$dir/never.html" --replay-compare xyz
"$here/expect_error.sh" "--replay-compare needs --replay" "$eval" --map lane_drop --episodes 1 --replay-compare nc
"$here/expect_error.sh" "has no meter" "$eval" --map three_way --episodes 1 --replay "$dir/never.html" \
  --replay-compare alinea
"$here/expect_error.sh" "cannot create output file" "$run" --map lane_drop --demand 100 --duration 10 \
  --replay "$dir/no/such/dir/r.html"
test ! -e "$dir/never.html" || { echo "FAIL: a refused run wrote its replay"; exit 1; }

# 700 s of a congested lane drop with AVs: the queue, stopped vehicles and the meter light at t = 600.
"$run" --map lane_drop --demand 3000 --av-share 0.2 --duration 700 --replay "$dir/run.html" \
  --fcd-out "$dir/run.xml" >/dev/null
# Side by side: an AV rule and no control on the same evaluation episode, one panel each.
"$eval" --map lane_drop --controller av-hold --demand 3000 --episodes 1 --episode-duration 700 \
  --replay "$dir/compare.html" --replay-compare nc >/dev/null
for f in run compare; do
  grep -q '<script id="replay-data" type="application/json">{"format":1' "$dir/$f.html" ||
    { echo "FAIL: $f.html holds no replay data"; exit 1; }
  # Self-contained: nothing is loaded from anywhere (no src / href to a URL, no fetch).
  if grep -qE '(src|href)=["'"'"']?[a-z]+://|fetch\(' "$dir/$f.html"; then
    echo "FAIL: $f.html loads something"; exit 1
  fi
done

browser=${CHROMIUM:-$(command -v chromium || command -v chromium-browser || true)}
if [ -z "$browser" ] || ! [ -x "$browser" ]; then
  echo "skipped: no chromium (apt-get install chromium, or set CHROMIUM=/path/to/chromium); the checks without"
  echo "a browser passed"; exit 77
fi
# A profile of its own, so that two test runs (or a user's browser) never share one. A start takes ~5 s
# on an idle machine and minutes on a loaded one; a browser that hangs is still a failure, with its reason.
chrome() {
  local status=0
  timeout 300 "$browser" --headless=new --no-sandbox --disable-gpu --hide-scrollbars --no-first-run \
    --user-data-dir="$dir/profile" --force-device-scale-factor=1 --window-size=1400,700 \
    --virtual-time-budget=5000 --enable-logging=stderr --v=0 "$@" || status=$?
  [ "$status" -eq 0 ] || { echo "FAIL: chromium exited with status $status (124: still running after 300 s)" >&3; exit 1; }
}
view="test=600&zoom=4&cx=420&cy=0"  # 5 px per metre: every vehicle in view covers whole pixels
chrome --dump-dom "file://$dir/run.html#$view" >"$dir/dom.html" 2>"$dir/console.txt"
chrome --screenshot="$dir/shot.png" "file://$dir/run.html#$view" >/dev/null 2>>"$dir/console.txt"
python3 "$here/replay_check.py" --dom "$dir/dom.html" --fcd "$dir/run.xml" --fcd-time 599 --png "$dir/shot.png" \
  --console "$dir/console.txt" --panels 1
chrome --dump-dom "file://$dir/compare.html#$view" >"$dir/dom2.html" 2>"$dir/console2.txt"
python3 "$here/replay_check.py" --dom "$dir/dom2.html" --console "$dir/console2.txt" --panels 2 \
  --labels "av-hold rule" "no control"
echo "replay_browser: all cases pass"
