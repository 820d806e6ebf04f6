#!/usr/bin/env bash
# usage: stagger_defaults.sh FASTSIM_EVAL — --controller stagger's defaults are its measured recipe
# (docs/lane_drop_room.md): the same figures as the recipe's options spelt out, and other figures without
# the guard and the pair choice, and others without the spare slots.
set -eu
eval=$1
common=(--map lane_drop --controller stagger --demand 2500 --episodes 1 --episode-duration 400 --json)
defaults=$("$eval" "${common[@]}")
spelt=$("$eval" "${common[@]}" --stagger-pair-choice --stagger-spare-slots --alinea-gain 0 --alinea-initial-rate 2057.14 --alinea-min-cycle 5 \
        --stagger-guard-speed 14 --stagger-guard-release 17 --stagger-guard-cycle 10)
plain=$("$eval" "${common[@]}" --no-stagger-pair-choice --stagger-guard-speed 0)
no_spare=$("$eval" "${common[@]}" --no-stagger-spare-slots)
[ "$defaults" = "$spelt" ] || { echo "FAIL: the defaults are not the recipe"; exit 1; }
[ "$defaults" != "$plain" ] || { echo "FAIL: the guard and the pair choice changed nothing"; exit 1; }
[ "$defaults" != "$no_spare" ] || { echo "FAIL: the spare slots changed nothing"; exit 1; }
if "$eval" "${common[@]}" --no-stagger-pair-choice --stagger-spare-slots >/dev/null 2>&1; then
  echo "FAIL: spare slots without the pair choice were accepted"; exit 1
fi
echo "stagger defaults: OK"
