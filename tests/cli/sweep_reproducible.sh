#!/usr/bin/env bash
# usage: sweep_reproducible.sh BUILD_DIR — the ALINEA sweep (quick form) gives the same table twice, and
# its rows are real figures (no control below the fixed-rate meter at 2500 and 3000 veh/h).
set -u
here=$(cd "$(dirname "$0")" && pwd)
sweep=$here/../../scripts/sweep_alinea.sh
a=$("$sweep" "$1" --quick) || { echo "FAIL: the sweep failed"; exit 1; }
b=$("$sweep" "$1" --quick) || { echo "FAIL: the sweep failed"; exit 1; }
echo "$a"
[ "$a" = "$b" ] || { echo "FAIL: two runs of the sweep differ"; echo "$b"; exit 1; }
echo "$a" | /usr/bin/env python3 -c '
import sys
rows = {l.split("|")[1].strip(): [float(x) for x in l.split("|")[2:5]] for l in sys.stdin if l.startswith("| ") and "veh/h |" not in l}
nc, fixed = rows["no control"], rows["fixed rate 1800 veh/h (gain 0)"]
sys.exit(0 if fixed[1] > nc[1] and fixed[2] > nc[2] else "FAIL: the fixed-rate meter should beat no control")'
