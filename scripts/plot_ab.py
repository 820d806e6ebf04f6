#!/usr/bin/python3
"""Learning curves of several fastsim-train runs side by side, against env-steps on a log axis: each
round of finished training episodes' throughput minus no control's on the very same episodes (points;
thin, with its running mean over 10 rounds bold), the greedy checkpoints' gain on the selection episodes
(student_selection.csv, where the run has one), the full-speed share of the AVs' decisions, and, from
diagnostics.csv, the mean advantage of stopping minus driving on one edge (the edge where a hold would act).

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
            sel_path = os.path.join(run, "student_selection.csv")
            sel = read(sel_path) if os.path.exists(sel_path) else []
        except OSError as e:
            print(f"plot_ab: error: {run}: {e.strerror}", file=sys.stderr)
            return 1
        runs.append((label, train, diag, sel))
    # The third panel only when some run has diagnostics for the edge (virtual signals have none).
    with_diag = any(r["edge"] == edge for _, _, diag, _ in runs for r in diag)
    with_sel = any(sel for _, _, _, sel in runs)
    panels = ["sampled"] + (["greedy"] if with_sel else []) + ["full"] + (["diag"] if with_diag else [])
    fig, axes = plt.subplots(1, len(panels), figsize=(5 * len(panels), 4.2))
    ax = dict(zip(panels, axes))
    for i, (label, train, diag, sel) in enumerate(runs):
        colour = f"C{i}"
        rounds = [r for r in train if float(r["episode_throughput_pct"]) >= 0 and float(r["nc_throughput_pct"]) >= 0]
        x = [int(r["env_steps"]) for r in rounds]
        y = [float(r["episode_throughput_pct"]) - float(r["nc_throughput_pct"]) for r in rounds]
        ax["sampled"].plot(x, y, color=colour, lw=0.5, alpha=0.4)
        mean = [sum(y[max(0, k - 9):k + 1]) / len(y[max(0, k - 9):k + 1]) for k in range(len(y))]
        ax["sampled"].plot(x, mean, color=colour, lw=1.6, label=label)
        if sel:
            steps_of = {int(r["iteration"]): int(r["env_steps"]) for r in train}
            pts = [(steps_of[int(r["iteration"])], float(r["mean_gain_pts"])) for r in sel
                   if int(r["iteration"]) in steps_of]
            ax["greedy"].plot([p[0] for p in pts], [p[1] for p in pts], ".", color=colour, ms=3, alpha=0.5)
            best = [max(p[1] for p in pts[:k + 1]) for k in range(len(pts))]  # what policy.bin holds
            ax["greedy"].plot([p[0] for p in pts], best, color=colour, lw=1.6, label=f"{label} (best so far)")
        ax["full"].plot([int(r["env_steps"]) for r in train], [100 * float(r["share_speed_1"]) for r in train],
                        color=colour, lw=0.8, label=label)
        d = [r for r in diag if r["edge"] == edge and int(r["stop_n"]) > 0 and int(r["drive_n"]) > 0]
        if with_diag and d:
            ax["diag"].plot([int(r["env_steps"]) for r in d], [float(r["stop_adv"]) - float(r["drive_adv"]) for r in d],
                            ".", color=colour, alpha=0.5, ms=3, label=label)
    ax["sampled"].axhline(0, color="k", lw=0.8)
    ax["sampled"].set_ylabel("sampled training episodes: policy - no control (points)")
    if with_sel:
        ax["greedy"].axhline(0, color="k", lw=0.8)
        ax["greedy"].set_ylabel("greedy checkpoints, selection episodes: mean gain (points)")
        ax["greedy"].set_ylim(bottom=max(ax["greedy"].get_ylim()[0], -10))  # a blocking checkpoint reaches -50
    ax["full"].set_ylabel("full speed (virtual signals: go), % of decisions")
    if with_diag:
        ax["diag"].axhline(0, color="k", lw=0.8)
        ax["diag"].set_ylabel(f"edge {edge}: advantage of stop - drive (normalised)")
    for a in axes:
        a.set_xscale("log")
        a.set_xlabel("env-steps")
        a.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
