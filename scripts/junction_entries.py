#!/usr/bin/env python3
"""Where two trajectories part at a junction: for every vehicle in both FCD files (validate-against-sumo
--trajectories writes cases/*.fastsim.fcd.xml and *.sumo.fcd.xml), the time it first stands on a
junction-internal lane (ids starting with ':') in each, in order of the earlier of the two; lines whose
times differ by more than --tolerance seconds are marked. The first marked line is the first divergence
to look at (with --trace ID,ID,... and a time window: both sides' lane, position and speed per step).

  /usr/bin/python3 scripts/junction_entries.py CASE.fastsim.fcd.xml CASE.sumo.fcd.xml
  /usr/bin/python3 scripts/junction_entries.py CASE.fastsim.fcd.xml CASE.sumo.fcd.xml --trace 12,16 --from 58 --to 84
"""
import argparse
import sys
import xml.etree.ElementTree as ET


def load(path):
    """vehicle id -> [(time, lane, pos, speed)] in time order."""
    rows = {}
    try:
        for _, el in ET.iterparse(path):
            if el.tag == 'timestep':
                t = float(el.get('time'))
                for v in el.findall('vehicle'):
                    rows.setdefault(v.get('id'), []).append((t, v.get('lane'), float(v.get('pos')), float(v.get('speed'))))
                el.clear()
    except (OSError, ET.ParseError, TypeError, ValueError) as e:
        sys.exit(f'junction_entries: {path}: {e}')
    return rows


def first_internal(rows):
    return next((t for t, lane, _, _ in rows if lane.startswith(':')), None)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('fastsim_fcd')
    ap.add_argument('sumo_fcd')
    ap.add_argument('--tolerance', type=float, default=0.0, help='seconds of difference not marked (default 0)')
    ap.add_argument('--trace', help='comma-separated vehicle ids: print both trajectories side by side')
    ap.add_argument('--from', dest='t0', type=float, default=0.0)
    ap.add_argument('--to', dest='t1', type=float, default=float('inf'))
    a = ap.parse_args()
    fast, sumo = load(a.fastsim_fcd), load(a.sumo_fcd)
    if a.trace:
        for vid in a.trace.split(','):
            print(f'== vehicle {vid}   (time | fastsim lane pos speed | SUMO lane pos speed)')
            fa = {r[0]: r for r in fast.get(vid, [])}
            su = {r[0]: r for r in sumo.get(vid, [])}
            for t in sorted(set(fa) | set(su)):
                if a.t0 <= t <= a.t1:
                    cell = lambda r: f'{r[1]:>14} {r[2]:8.2f} {r[3]:6.2f}' if r else ' ' * 30
                    print(f'{t:7.1f} | {cell(fa.get(t))} | {cell(su.get(t))}')
        return
    entries = []
    for vid in fast.keys() & sumo.keys():
        tf, ts = first_internal(fast[vid]), first_internal(sumo[vid])
        if tf is not None and ts is not None:
            entries.append((min(tf, ts), vid, tf, ts, fast[vid][0][1]))
    entries.sort()
    for _, vid, tf, ts, lane in entries:
        mark = '  <<<' if abs(tf - ts) > a.tolerance else ''
        print(f'{vid:>8} {lane:>10}  fastsim {tf:7.1f}  SUMO {ts:7.1f}  {tf - ts:+6.1f}{mark}')


if __name__ == '__main__':
    main()
