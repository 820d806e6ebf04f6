#!/usr/bin/env bash
# Fuzzing (SPEC §12): builds the libFuzzer harnesses of fuzz/ with clang, ASan and UBSan in build-asan/
# (scripts/sanitizer_build.sh, the build the test command's SANITIZE=1 pass uses),
# seeds each corpus from the committed files (maps' .net.xml and scenario.json; the checkpoint, policy
# and run.json of a tiny training run made here), replays the kept reproducers of fuzz/regressions/,
# then runs every harness for RUNS executions (default 10^6) and prints the executions and crashes of
# each. A crash stops the script (exit 1) and leaves its input in build-asan/crashes/.
#   usage: bash scripts/fuzz.sh [RUNS]
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-1000000}
b=build-asan
harnesses=(net_xml scenario_json checkpoint run_json)
bash scripts/sanitizer_build.sh fastsim-train $(printf 'fuzz-%s ' "${harnesses[@]}") >/dev/null
seeds=$b/seeds
rm -rf "$seeds" && mkdir -p "$seeds"/{net_xml,scenario_json,checkpoint,run_json} "$b/crashes"
cp maps/*/*.net.xml "$seeds/net_xml/"
for m in maps/*/; do cp "$m/scenario.json" "$seeds/scenario_json/$(basename "$m").json"; done
run=$(mktemp -d); trap 'rm -rf "$run"' EXIT
"$b/examples/fastsim-train" --map lane_drop --iterations 2 --envs 1 --steps 10 --checkpoint-every 2 \
    --episode-duration 20 --d 8 --heads 2 --critic-d 8 --critic-ff 16 --out "$run/r" 2>/dev/null
cp "$run/r/policy.bin" "$run/r/checkpoint.bin" "$seeds/checkpoint/"
cp "$run/r/run.json" "$seeds/run_json/"
for h in "${harnesses[@]}"; do
  corpus=$b/corpus/$h
  mkdir -p "$corpus"
  # Reproducers of crashes found earlier must stay fixed.
  if compgen -G "fuzz/regressions/$h/*" >/dev/null && ! "$b/fuzz/fuzz-$h" fuzz/regressions/$h/* >"$b/regress-$h.log" 2>&1
  then
    echo "fuzz: $h: a kept reproducer in fuzz/regressions/$h crashes again (log: $b/regress-$h.log)"
    exit 1
  fi
  log=$b/fuzz-$h.log
  if ! "$b/fuzz/fuzz-$h" -runs="$runs" -seed=1 -print_final_stats=1 -artifact_prefix="$b/crashes/$h-" \
       "$corpus" "$seeds/$h" >"$log" 2>&1; then
    echo "fuzz: $h crashed; the input is in $b/crashes/ (log: $log)"
    tail -30 "$log"
    exit 1
  fi
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$')
  echo "fuzz: $h  $execs executions, 0 crashes  (corpus $(ls "$corpus" | wc -l) inputs)"
done
