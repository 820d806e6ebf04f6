#!/usr/bin/python3
"""Learning curves of several fastsim-train runs side by side, against env-steps on a log axis: each
round of finished training episodes' throughput minus no control's on the very same episodes (points),
the full-speed share of the AVs' decisions, and, from diagnostics.csv, the stop share and the mean
advantage of stopping minus driving on one edge (the edge where a hold would act).

usage: python3 scripts/plot_ab.py OUT.png [--edge E] LABEL=RUN_DIR [LABEL=RUN_DIR ...]
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main() -> int:
    args = sys.argv[1:]
    if len(args) < 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    out, edge = args.pop(0), "3"
    if len(args) >= 2 and args[0] == "--edge":
        edge = args[1]
        args = args[2:]
    runs = []
    for a in args:
        if "=" not in a:
            print(f"plot_ab: error: '{a}': expected LABEL=RUN_DIR", file=sys.stderr)
            return 2
        label, run = a.split("=", 1)
        try:
            train = read(os.path.join(run, "train.csv"))
            diag = read(os.path.join(run, "diagnostics.csv")) if os.path.exists(os.path.join(run, "diagnostics.csv")) else []
        except OSError as e:
            print(f"plot_ab: error: {run}: {e.strerror}", file=sys.stderr)
            return 1
        runs.append((label, train, diag))
    # The third panel only when some run has diagnostics for the edge (virtual signals have none).
    with_diag = any(r["edge"] == edge for _, _, diag in runs for r in diag)
    fig, ax = plt.subplots(1, 3 if with_diag else 2, figsize=(15 if with_diag else 10, 4.2))
    for label, train, diag in runs:
        rounds = [r for r in train if float(r["episode_throughput_pct"]) >= 0 and float(r["nc_throughput_pct"]) >= 0]
        ax[0].plot([int(r["env_steps"]) for r in rounds],
                   [float(r["episode_throughput_pct"]) - float(r["nc_throughput_pct"]) for r in rounds], label=label)
        ax[1].plot([int(r["env_steps"]) for r in train], [100 * float(r["share_speed_1"]) for r in train], label=label)
        ax[1].set_ylabel("full speed (virtual signals: go), % of decisions")
        d = [r for r in diag if r["edge"] == edge and int(r["stop_n"]) > 0 and int(r["drive_n"]) > 0]
        if with_diag and d:
            ax[2].plot([int(r["env_steps"]) for r in d], [float(r["stop_adv"]) - float(r["drive_adv"]) for r in d],
                       ".", alpha=0.6, label=label)
    ax[0].axhline(0, color="k", lw=0.8)
    ax[0].set_ylabel("training episodes: policy - no control (points)")
    if with_diag:
        ax[2].axhline(0, color="k", lw=0.8)
        ax[2].set_ylabel(f"edge {edge}: advantage of stop - drive (normalised)")
    for a in ax:
        a.set_xscale("log")
        a.set_xlabel("env-steps")
        a.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
