#!/usr/bin/python3
"""The PyTorch PPO example's learning curve beside the C++ trainer's, run on the same seed and settings
(docs/python.md): mean reward per env-step, the finished training episodes' throughput (with no control
on the same episodes, from the C++ run) and the critic's explained variance, against
env-steps. Prints the means over blocks of iterations, so that the two can be compared in a note.

usage: python3 scripts/plot_torch_vs_cpp.py TORCH_CURVE.csv CPP_RUN_DIR OUT.png [--block 10]
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def num(row, key):
    """The value, NaN where there is none (an iteration that finished no episode: -1 in C++, nan in PyTorch)."""
    v = float(row[key])
    return v if math.isfinite(v) and not (key == "episode_throughput_pct" and v < 0) else float("nan")


def block_means(rows, key, block):
    out = []
    for b in range(0, len(rows), block):
        vals = [num(r, key) for r in rows[b:b + block]]
        vals = [v for v in vals if math.isfinite(v)]
        out.append(sum(vals) / len(vals) if vals else float("nan"))
    return out


def main() -> int:
    args = sys.argv[1:]
    block = 10
    if "--block" in args:
        i = args.index("--block")
        block = int(args[i + 1])
        del args[i:i + 2]
    if len(args) != 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    torch_csv, cpp_dir, out = args
    try:
        torch_rows = read(torch_csv)
        cpp_rows = read(os.path.join(cpp_dir, "train.csv"))
    except OSError as e:
        print(f"plot_torch_vs_cpp: error: {e.filename}: {e.strerror}", file=sys.stderr)
        return 1
    if not torch_rows or not cpp_rows:
        print("plot_torch_vs_cpp: error: an empty curve", file=sys.stderr)
        return 1
    # The example logs the last finished round's throughput at every iteration; keep it where the C++ run
    # (the same episode schedule) finished a round, so that each round counts once on both sides.
    rounds = {r["iteration"] for r in cpp_rows if math.isfinite(num(r, "episode_throughput_pct"))}
    for r in torch_rows:
        if r["iteration"] not in rounds:
            r["episode_throughput_pct"] = "nan"
    panels = [("mean_reward", "reward per env-step"), ("episode_throughput_pct", "training episodes' throughput %"),
              ("explained_variance", "critic's explained variance")]
    fig, ax = plt.subplots(1, len(panels), figsize=(18, 4.2))
    for a, (key, label) in zip(ax, panels):
        for name, rows in (("C++ fastsim-train", cpp_rows), ("PyTorch ppo_fastsim.py", torch_rows)):
            pts = [(int(r["env_steps"]), num(r, key)) for r in rows]
            pts = [(x, y) for x, y in pts if math.isfinite(y)]
            a.plot([x for x, _ in pts], [y for _, y in pts], ".-" if key == "episode_throughput_pct" else "-",
                   label=name, lw=1)
        if key == "episode_throughput_pct":
            nc = [(int(r["env_steps"]), float(r["nc_throughput_pct"])) for r in cpp_rows if float(r["nc_throughput_pct"]) >= 0]
            if nc:  # the C++ run measures it only with the collapse guard or a selection on
                a.plot([x for x, _ in nc], [y for _, y in nc], "k:", lw=1, label="no control (same episodes)")
        a.set_xscale("log")
        a.set_xlabel("env-steps")
        a.set_ylabel(label)
        a.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    n = min(len(torch_rows), len(cpp_rows))
    print(f"iterations 1-{n}, means per block of {block} (C++ | PyTorch):")
    print("  block       reward per step      throughput %       explained var")
    cols = [block_means(rows[:n], k, block) for rows in (cpp_rows, torch_rows) for k, _ in panels]
    for b in range(len(cols[0])):
        first, last = b * block + 1, min(n, (b + 1) * block)
        cells = "  ".join(f"{cols[k][b]:7.3f} | {cols[k + len(panels)][b]:7.3f}" for k in range(len(panels)))
        print(f"  {first:3d}-{last:<3d}  {cells}")
    for name, rows in (("C++", cpp_rows), ("PyTorch", torch_rows)):
        wall = float(rows[-1]["wall_s"])
        print(f"{name}: {rows[-1]['env_steps']} env-steps in {wall:.0f} s, {int(rows[-1]['env_steps']) / wall:.0f} env-steps/s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
