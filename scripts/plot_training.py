#!/usr/bin/python3
"""Learning curve of a fastsim-train run: train.csv -> PNG, by training episode.

Panels: the training episodes' throughput next to no control on the same episodes; reward per
env-step; per-AV entropy and KL; the value loss (normalised units) and explained variance; the share
of each action among the activated AVs' decisions.

usage: python3 scripts/plot_training.py RUN_DIR/train.csv [OUT.png]
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ACTIONS = [("share_left", "change left"), ("share_right", "change right"), ("share_speed_0", "speed 0"),
           ("share_speed_033", "speed 0.33"), ("share_speed_066", "speed 0.66"), ("share_speed_1", "speed 1")]
NEEDED = ["env_steps", "episodes_total", "episode_throughput_pct", "nc_throughput_pct", "mean_reward",
          "entropy_per_av", "kl_per_av", "value_loss", "explained_variance"] + [k for k, _ in ACTIONS]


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
    missing = [k for k in NEEDED if k not in rows[0]]
    if missing:
        print(f"plot_training: error: {path}: no column {missing[0]} (a train.csv of an older fastsim?)",
              file=sys.stderr)
        return 1
    col = lambda k: [float(r[k]) for r in rows]  # noqa: E731
    steps = col("env_steps")
    # Training episodes as the x axis: finished episodes per env-step, from the last iteration with any.
    done = [(s, float(r["episodes_total"])) for s, r in zip(steps, rows) if float(r["episodes_total"]) > 0]
    per_step = done[-1][1] / done[-1][0] if done else 1.0
    x = [s * per_step for s in steps]
    xlabel = "training episodes" if done else "environment steps"

    fig, ax = plt.subplots(5, 1, figsize=(8, 13), sharex=True)
    ends = [(xi, float(r["episode_throughput_pct"]), float(r["nc_throughput_pct"]))
            for xi, r in zip(x, rows) if float(r["episode_throughput_pct"]) >= 0]
    if ends:
        ax[0].plot([e[0] for e in ends], [e[1] for e in ends], marker="o", label="policy (sampled)")
        nc = [e for e in ends if e[2] >= 0]
        if nc:
            ax[0].plot([e[0] for e in nc], [e[2] for e in nc], marker="s", ls="--", label="no control, same episodes")
        ax[0].legend(loc="lower right")
    ax[0].set_ylabel("episode throughput (%)")
    ax[1].plot(x, col("mean_reward"))
    ax[1].set_ylabel("reward per env-step")
    ax[2].plot(x, col("entropy_per_av"), label="entropy per AV (nats)")
    ax[2].set_ylabel("entropy per AV")
    kl = ax[2].twinx()
    kl.plot(x, col("kl_per_av"), color="tab:red", label="KL per AV")
    kl.set_ylabel("approx. KL per AV", color="tab:red")
    ax[3].plot(x, col("value_loss"), label="value loss (normalised)")
    ax[3].plot(x, col("explained_variance"), label="explained variance")
    ax[3].set_ylim(min(-0.5, min(col("explained_variance"))), max(1.5, min(5.0, max(col("value_loss")))))
    ax[3].legend(loc="upper right")
    ax[3].set_ylabel("critic")
    for key, name in ACTIONS:
        ax[4].plot(x, [100.0 * v for v in col(key)], label=name)
    ax[4].set_ylabel("share of AV decisions (%)")
    ax[4].legend(loc="center right", fontsize="small")
    ax[4].set_xlabel(xlabel)
    fig.suptitle(path)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
