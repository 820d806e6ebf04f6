#!/usr/bin/env python3
"""How much SUMO disagrees with itself: two validate-against-sumo reports of the same episodes whose SUMO
runs differ only in SUMO's random seed (the second run with --sumo-seed), compared figure by figure
under the very tolerances of the report. A fastsim FAIL on a figure where SUMO also fails against
itself is the drivers' dawdling (a congested route whose queue one seed builds and another does not),
not evidence that a model differs.

  validate-against-sumo --map all --episodes 5 --no-plots --out A
  validate-against-sumo --map all --episodes 5 --no-plots --out B --sumo-seed 2
  /usr/bin/python3 scripts/sumo_noise_floor.py A/figures.csv B/figures.csv [--fails-only]

Per figure: fastsim, SUMO (A), SUMO (B), the verdict of fastsim against A and of B against A; then
the counts. Figures without a numeric tolerance (reported only, must be 0) or not judged in either
report (n/a) are skipped.
"""
import argparse
import csv
import re
import sys

REL = re.compile(r'abs diff <= ([0-9.]+) % of SUMO(?: or ([0-9.e+]+) (?:s|veh|veh/h))?$')
PTS = re.compile(r'abs diff <= ([0-9.]+) pts$')


def passes(tolerance, value, reference):
    """The report's rule for one figure, or None when the tolerance is not a numeric bound."""
    m = PTS.match(tolerance)
    if m:
        return abs(value - reference) <= float(m.group(1))
    m = REL.match(tolerance)
    if m:
        bound = float(m.group(1)) / 100.0 * abs(reference)
        if m.group(2):
            bound = max(bound, float(m.group(2)))
        return abs(value - reference) <= bound
    return None


def load(path):
    try:
        with open(path, newline='') as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        sys.exit(f'sumo_noise_floor: {path}: {e}')
    need = {'map', 'demand_vph', 'figure', 'fastsim', 'sumo', 'tolerance'}
    if rows and not need <= set(rows[0]):
        sys.exit(f'sumo_noise_floor: {path}: not a validate-against-sumo figures.csv (columns {sorted(need)})')
    return {(r['map'], r['demand_vph'], r['figure']): r for r in rows}


def number(text):
    try:
        return float(text)
    except ValueError:
        return None


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('a', help='figures.csv of the first report')
    ap.add_argument('b', help='figures.csv of the report whose SUMO ran with another --sumo-seed')
    ap.add_argument('--fails-only', action='store_true', help='list only figures that fail either comparison')
    args = ap.parse_args()
    a, b = load(args.a), load(args.b)
    counts = {(fs, ss): 0 for fs in (True, False) for ss in (True, False)}
    out = csv.writer(sys.stdout)
    out.writerow(['map', 'demand_vph', 'figure', 'fastsim', 'sumo_a', 'sumo_b', 'tolerance', 'fastsim_vs_a', 'b_vs_a'])
    for key, ra in a.items():
        rb = b.get(key)
        if rb is None or 'n/a' in (ra.get('verdict'), rb.get('verdict')):
            continue  # absent, or not judged in one report (a discharge without enough saturated intervals)
        fs, sa, sb = number(ra['fastsim']), number(ra['sumo']), number(rb['sumo'])
        if fs is None or sa is None or sb is None:
            continue
        fs_ok, sb_ok = passes(ra['tolerance'], fs, sa), passes(ra['tolerance'], sb, sa)
        if fs_ok is None or sb_ok is None:
            continue
        counts[(fs_ok, sb_ok)] += 1
        if args.fails_only and fs_ok and sb_ok:
            continue
        out.writerow([*key, f'{fs:g}', f'{sa:g}', f'{sb:g}', ra['tolerance'], 'PASS' if fs_ok else 'FAIL',
                      'PASS' if sb_ok else 'FAIL'])
    total = sum(counts.values())
    print(f'# {total} figures: fastsim FAILs against SUMO {counts[(False, True)] + counts[(False, False)]}, '
          f'SUMO FAILs against itself {counts[(True, False)] + counts[(False, False)]}, '
          f'both {counts[(False, False)]}', file=sys.stderr)


if __name__ == '__main__':
    main()
