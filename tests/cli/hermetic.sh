#!/usr/bin/env bash
# usage: hermetic.sh FASTSIM_TESTS — the C++ tests that write files keep them in a fresh directory of
# their own under $TMPDIR and remove it: nothing is left behind, nothing is shared by name with a
# second test run on the machine.
set -eu
tests=$1
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
mkdir "$dir/tmp"
touch "$dir/before"
TMPDIR="$dir/tmp" "$tests" "[checkpoint],[net],[episodes],[validation]" > "$dir/log" 2>&1 || { cat "$dir/log"; exit 1; }
left=$(ls -A "$dir/tmp")
[ -z "$left" ] || { echo "FAIL: left behind in \$TMPDIR: $left"; exit 1; }
fixed=$(find /tmp -maxdepth 1 \( -name 'fastsim_test*' -o -name 'fastsim_case_*' \) -newer "$dir/before" 2>/dev/null)
[ -z "$fixed" ] || { echo "FAIL: written under fixed names in /tmp: $fixed"; exit 1; }
echo "hermetic: ok"
