#!/usr/bin/env bash
# usage: refused_run.sh FASTSIM_TRAIN — a training refused after its directory was locked (here by
# the environment: virtual signals need an intersection) removes the directory it made for the lock.
set -eu
train=$1
here=$(dirname "$0")
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
"$here/expect_error.sh" "map lane_drop has no intersection" "$train" --map lane_drop --controller cvtsc --out "$dir/run"
test ! -e "$dir/run" || { echo "FAIL: the refused run left $(ls -A "$dir/run")"; exit 1; }
echo ok
