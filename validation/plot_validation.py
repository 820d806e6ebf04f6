#!/usr/bin/python3
"""Plots of a validate-against-sumo report: per map, throughput vs input rate (fastsim next to SUMO) and
the speed-flow picture at each bottleneck detector (60 s intervals; filled = saturated).

usage: python3 validation/plot_validation.py REPORT_DIR   (reads figures.csv and detector.csv there)
"""
import csv
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLOURS = {"fastsim": "tab:blue", "sumo": "tab:orange"}


def read(path):
    try:
        with open(path, newline="") as f:
            return list(csv.DictReader(f))
    except OSError as e:
        sys.exit(f"plot_validation: error: {path}: {e.strerror}")


def main() -> int:
    if len(sys.argv) != 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    d = sys.argv[1]
    figures = read(os.path.join(d, "figures.csv"))
    bins = read(os.path.join(d, "detector.csv"))
    thr = defaultdict(list)  # map -> (demand, fastsim, sumo)
    for r in figures:
        if r["figure"] == "throughput_pct":
            thr[r["map"]].append((float(r["demand_vph"]), float(r["fastsim"]), float(r["sumo"])))
    for m, rows in thr.items():
        rows.sort()
        fig, ax = plt.subplots(figsize=(5, 3.5))
        ax.plot([x[0] for x in rows], [x[1] for x in rows], "o-", color=COLOURS["fastsim"], label="fastsim")
        ax.plot([x[0] for x in rows], [x[2] for x in rows], "s--", color=COLOURS["sumo"], label="SUMO")
        ax.set_xlabel("input rate (veh/h)")
        ax.set_ylabel("throughput (%)")
        ax.set_title(f"{m}: throughput")
        ax.grid(alpha=0.3)
        ax.legend()
        fig.tight_layout()
        fig.savefig(os.path.join(d, f"{m}_throughput.png"), dpi=120)
        plt.close(fig)
    by_map = defaultdict(list)
    for r in bins:
        by_map[r["map"]].append(r)
    for m, rows in by_map.items():
        fig, ax = plt.subplots(figsize=(5, 3.5))
        for sim in ("fastsim", "sumo"):
            for sat, marker in ((True, "o"), (False, "x")):
                pts = [(float(r["flow_vph"]), float(r["mean_speed_mps"])) for r in rows
                       if r["simulator"] == sim and (r["saturated"] == "1") == sat and float(r["flow_vph"]) > 0]
                if pts:
                    ax.scatter([p[0] for p in pts], [p[1] for p in pts], s=10, marker=marker, alpha=0.5,
                               color=COLOURS[sim], label=f"{sim} ({'saturated' if sat else 'free'})")
        ax.set_xlabel("detector flow (veh/h)")
        ax.set_ylabel("mean speed at the detector (m/s)")
        ax.set_title(f"{m}: speed-flow downstream of the bottleneck")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(d, f"{m}_speed_flow.png"), dpi=120)
        plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main())
