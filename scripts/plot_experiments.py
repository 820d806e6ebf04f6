#!/usr/bin/python3
"""Learning curves of every policy of an experiment grid, one figure per map.

Each run's training-episode throughput (one point per round of finished episodes) against the
training episodes seen, with no control on the very same episodes dashed in the run's colour.
Reads RESULTS/<map>/<policy>/s<seed>/run/train.csv as fastsim-experiments lays them out and writes
OUT_DIR/learning_curves_<map>.png. With the conservative-AV study (RESULTS/conservative.csv, written
by `fastsim-experiments report`) also OUT_DIR/conservative.png: throughput against the share of
conservative AVs, NC and DVC, and each group's median travel time with quartile bars.

usage: python3 scripts/plot_experiments.py RESULTS_DIR OUT_DIR
"""
import csv
import glob
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def save(fig, out):
    """Writes the figure atomically (a temporary file renamed onto out)."""
    tmp = out + ".tmp.png"
    fig.tight_layout()
    fig.savefig(tmp, dpi=110)
    plt.close(fig)
    os.replace(tmp, out)
    print(f"wrote {out}")


def rounds(path):
    episodes, policy, nc = [], [], []
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            try:
                tp, ref = float(row["episode_throughput_pct"]), float(row["nc_throughput_pct"])
                ep = float(row["episodes_total"])
            except (KeyError, ValueError) as e:
                raise SystemExit(f"{path}: not a fastsim-train train.csv ({e})")
            if tp >= 0 and ref >= 0:
                episodes.append(ep)
                policy.append(tp)
                nc.append(ref)
    return episodes, policy, nc


def plot_conservative(csv_path, out_dir):
    rows = list(csv.DictReader(open(csv_path, newline="")))
    if not rows:
        return
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 4.5))
    groups = sorted({r["group"] for r in rows})
    controllers = [c for c in ("NC", "DVC") if any(r["controller"] == c for r in rows)]
    for k, c in enumerate(controllers):
        pts = sorted({(int(r["conservative_av_pct"]), float(r["throughput_pct"])) for r in rows if r["controller"] == c})
        ax1.plot([p for p, _ in pts], [t for _, t in pts], "-o", color=f"C{k}", label=c)
        for gi, g in enumerate(groups):
            sel = sorted((int(r["conservative_av_pct"]), r) for r in rows
                         if r["controller"] == c and r["group"] == g and r["travel_time_median_s"])
            if not sel:
                continue
            x = [p + (gi - len(groups) / 2) * 0.6 + k * 0.3 for p, _ in sel]
            med = [float(r["travel_time_median_s"]) for _, r in sel]
            lo = [m - float(r["travel_time_q25_s"]) for m, (_, r) in zip(med, sel)]
            hi = [float(r["travel_time_q75_s"]) - m for m, (_, r) in zip(med, sel)]
            ax2.errorbar(x, med, yerr=[lo, hi], fmt="o-" if c == "DVC" else "s--", ms=3, capsize=2,
                         label=f"{c} {g}", color=f"C{gi}", alpha=1.0 if c == "DVC" else 0.6)
    ax1.set_xlabel("conservative AVs, % of vehicles")
    ax1.set_ylabel("throughput, %")
    ax1.grid(alpha=0.3)
    ax1.legend()
    ax2.set_xlabel("conservative AVs, % of vehicles")
    ax2.set_ylabel("travel time, s (median, quartile bars)")
    ax2.grid(alpha=0.3)
    ax2.legend(fontsize=7, ncol=2)
    fig.suptitle("conservative-AV study: no control (NC) and DVC trained with them")
    save(fig, os.path.join(out_dir, "conservative.png"))


def main() -> int:
    if len(sys.argv) != 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    results, out_dir = sys.argv[1], sys.argv[2]
    os.makedirs(out_dir, exist_ok=True)
    if os.path.exists(os.path.join(results, "conservative.csv")):
        plot_conservative(os.path.join(results, "conservative.csv"), out_dir)
    runs = sorted(glob.glob(os.path.join(results, "*", "*", "s*", "run", "train.csv")))
    by_map = {}
    for path in runs:
        parts = os.path.relpath(path, results).split(os.sep)
        by_map.setdefault(parts[0], []).append((f"{parts[1]} {parts[2]}", path))
    if not by_map:
        print(f"plot_experiments: no training runs under {results} yet; no figures", file=sys.stderr)
        return 0
    for m, items in sorted(by_map.items()):
        fig, ax = plt.subplots(figsize=(8, 4.5))
        for k, (label, path) in enumerate(items):
            ep, tp, nc = rounds(path)
            if not ep:
                continue
            colour = f"C{k % 10}"
            ax.plot(ep, tp, "-o", ms=3, color=colour, label=label)
            ax.plot(ep, nc, "--", color=colour, alpha=0.6, lw=1)
        ax.set_xlabel("training episodes")
        ax.set_ylabel("throughput of the training episodes, %")
        ax.set_title(f"{m}: policies (solid) and no control on the same episodes (dashed)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        save(fig, os.path.join(out_dir, f"learning_curves_{m}.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
