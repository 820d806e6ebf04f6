#!/usr/bin/python3
"""One line per training run, for A/B tables (docs/tuning.md): wall time, the rounds of training
episodes (policy / NC on the same episodes), the mean of policy - NC over the rounds, and the
explained variance and value loss as the mean of the last 4 iterations.

usage: python3 scripts/summarize_runs.py RUN_DIR [RUN_DIR ...]
"""
import csv
import os
import sys


def summary(run):
    path = os.path.join(run, "train.csv")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit(f"{path}: no iterations")
    rounds = [(float(r["episode_throughput_pct"]), float(r["nc_throughput_pct"])) for r in rows
              if float(r["episode_throughput_pct"]) >= 0 and float(r["nc_throughput_pct"]) >= 0]
    last = rows[-4:]
    ev = sum(float(r["explained_variance"]) for r in last) / len(last)
    vl = sum(float(r["value_loss"]) for r in last) / len(last)
    diff = sum(p - n for p, n in rounds) / len(rounds) if rounds else float("nan")
    text = " ".join(f"{p:.1f}/{n:.1f}" for p, n in rounds)
    return (f"{os.path.basename(os.path.normpath(run))}: {len(rows)} iterations, wall {float(rows[-1]['wall_s']):.0f} s"
            f" | rounds {text} | mean policy - NC {diff:+.2f} | explained variance {ev:.3f} | value loss {vl:.4f}")


def main():
    if len(sys.argv) < 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    for run in sys.argv[1:]:
        print(summary(run))
    return 0


if __name__ == "__main__":
    sys.exit(main())
