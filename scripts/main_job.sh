#!/usr/bin/env bash
# The main job: install what is missing, build (the test command's build/, one instruction-set level for
# every machine of its kind, so the table is the same on each), train a DVC policy on the
# lane drop (20 % AVs, 100 m observation range), then print no control vs the trained policy on the
# fixed evaluation episodes of the four input rates (the policy greedy and sampled), and plot the
# learning curve. ALINEA (a signal metering the inflow) is printed beside them. Re-running continues
# the same run from its last checkpoint. Extra arguments go to fastsim-train. If the collapse guard
# stops the training (exit 3: the policy made the training episodes much worse than no control), the
# evaluation below uses the last good policy it kept.
#
# The training is PPO alone (no imitation) with fastsim-train's defaults for the lane drop
# (rl/ppo/ppo_alone_defaults.cpp): 1600 iterations (3.84 M env-steps) of one pass of 12 minibatches over
# each batch, with the equity term off (eta_a 0).
# The seen hold rule (--teacher av-hold, --teacher-iterations 0) only labels decisions for
# diagnostics.csv; it never acts and is never imitated. Every 4 iterations the policy is evaluated
# greedily on 2 training episodes per rate next to no control, and the best checkpoint is the policy
# (student_selection.csv). Why: with 3 epochs of 4 minibatches, at 400 iterations this recipe found a
# policy in two draws of three, and at 800 every draw did; one pass of 12 minibatches runs 2.2x the
# env-steps per second, so 1600 iterations take about the same time (docs/tuning.md). The imitation recipe
# (DAgger of the hold rule, 60 iterations, +3 to +4 points) is in docs/tuning.md.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
# Only the two programs it runs, in the build the test command makes (scripts/build.sh builds the rest).
TARGETS="fastsim-train fastsim-eval" bash scripts/build.sh
bin=build/examples
run=runs/main-lane_drop
status=0
if [ -f "$run/checkpoint.bin" ]; then
  "$bin/fastsim-train" --resume "$run" "$@" || status=$?
else
  "$bin/fastsim-train" --map lane_drop --av-share 0.2 --obs-range 100 --variant dvc \
                       --teacher av-hold --hold-seen --hold-on 0.1 --hold-off 0.07 \
                       --teacher-iterations 0 --teacher-select-episodes 2 \
                       --out "$run" "$@" || status=$?
fi
[ "$status" -eq 0 ] || [ "$status" -eq 3 ] || exit "$status"
[ -f "$run/policy.bin" ] || { echo "main_job: no policy to evaluate in $run" >&2; exit 1; }
echo
"$bin/fastsim-eval" --map lane_drop --controller nc --av-share 0.2
echo
# The classical controller on the same episodes: how much room the lane drop leaves (docs/alinea.md).
"$bin/fastsim-eval" --map lane_drop --controller alinea --av-share 0.2
echo
"$bin/fastsim-eval" --checkpoint "$run/policy.bin"
echo
"$bin/fastsim-eval" --checkpoint "$run/policy.bin" --sample
# Debian's python3 (where python3-matplotlib is installed), whatever python3 comes first on PATH.
/usr/bin/python3 scripts/plot_training.py "$run/train.csv" "$run/learning_curve.png"
