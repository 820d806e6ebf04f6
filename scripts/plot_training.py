#!/usr/bin/python3
"""Learning curve of a fastsim-train run: train.csv -> PNG (reward per step, episode throughput, entropy).

usage: python3 scripts/plot_training.py RUN_DIR/train.csv [OUT.png]
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main() -> int:
    if len(sys.argv) < 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    path = sys.argv[1]
    out = sys.argv[2] if len(sys.argv) > 2 else path.rsplit(".", 1)[0] + ".png"
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        print(f"plot_training: error: {path}: {e.strerror}", file=sys.stderr)
        return 1
    if not rows:
        print(f"plot_training: error: {path}: no iterations yet", file=sys.stderr)
        return 1
    steps = [int(r["env_steps"]) for r in rows]
    fig, axes = plt.subplots(3, 1, figsize=(7, 8), sharex=True)
    axes[0].plot(steps, [float(r["mean_reward"]) for r in rows])
    axes[0].set_ylabel("reward per env-step")
    tp = [(s, float(r["episode_throughput_pct"])) for s, r in zip(steps, rows) if float(r["episode_throughput_pct"]) >= 0]
    if tp:
        axes[1].plot([s for s, _ in tp], [t for _, t in tp], marker="o")
    axes[1].set_ylabel("episode throughput (%)")
    axes[2].plot(steps, [float(r["entropy"]) for r in rows])
    axes[2].set_ylabel("policy entropy")
    axes[2].set_xlabel("environment steps")
    fig.suptitle(path)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
