#!/usr/bin/env python3
"""Where the LiDAR detector's false positives and misses are, and what the survey allows.

Reads the per-detection CSVs of `spf frontend eval-lidar --detections-csv` (docs/frontend.md):

  --aligned A.csv   eval-lidar --align --max-turn 360 --stride 1: the false-positive census
                    (where, how persistent), the precision ceiling of the survey, and the
                    post/trunk feature distributions of the matched detections;
  --rtk R.csv       eval-lidar --stride 1 (RTK reference): which of its false positives the
                    aligned reference matches to a surveyed landmark (the reference's error);
  --target T.csv    the target command's dump (--stride 5): precision with the false positives
                    at persistent unsurveyed objects set apart (a secondary figure);
  --dataset DIR     with --target: the misses (returns near the landmark, range, clutter),
                    from the dataset's scans.

Standard library only. Example:
  spf frontend eval-lidar --dataset D --survey S --align --max-turn 360 --detections-csv al.csv
  spf frontend eval-lidar --dataset D --survey S --detections-csv rtk.csv
  spf frontend eval-lidar --dataset D --survey S --stride 5 --detections-csv t.csv
  tools/lidar_false_positives.py --aligned al.csv --rtk rtk.csv --target t.csv --dataset D
"""
import argparse
import bisect
import collections
import csv
import math
import os

PERSIST_RADIUS = 0.15  # [m] false positives of other frames this close are the same object
PERSIST_FRAMES = 5     # ... seen in at least this many other frames
PASS_GAP = 40          # frames further apart than this belong to different passes
CELL = 0.2             # [m] grid cell of the neighbour search
DPHI = 0.0058          # [rad] beam step of the Riseholme scanner


def read(path):
    det, ref = [], []
    for r in csv.DictReader(open(path)):
        r['index'] = int(r['index'])
        for k in ('wx', 'wy', 'sx', 'sy', 'diam'):
            r[k] = float(r[k])
        (det if r['kind'] == 'det' else ref).append(r)
    return det, ref


class Grid:
    def __init__(self, pts):
        self.pts, self.cells = pts, collections.defaultdict(list)
        for k, p in enumerate(pts):
            self.cells[self.key(p['wx'], p['wy'])].append(k)

    @staticmethod
    def key(x, y):
        return int(math.floor(x / CELL)), int(math.floor(y / CELL))

    def near(self, x, y, radius):
        cx, cy = self.key(x, y)
        for i in (-1, 0, 1):
            for j in (-1, 0, 1):
                for k in self.cells.get((cx + i, cy + j), ()):
                    p = self.pts[k]
                    if math.hypot(p['wx'] - x, p['wy'] - y) < radius:
                        yield p


def persistence(d, grid):
    """Other frames with a detection within PERSIST_RADIUS, and the passes they span."""
    frames = sorted({p['index'] for p in grid.near(d['wx'], d['wy'], PERSIST_RADIUS)} | {d['index']})
    passes = 1 + sum(1 for a, b in zip(frames, frames[1:]) if b - a > PASS_GAP)
    return len(frames) - 1, passes


def survey(ref):
    lm = {}
    for r in ref:
        lm.setdefault(r['lm'], (r['wx'], r['wy'], r['cls']))
    return lm


def row_lines(lm):
    """Direction of the rows (median direction to the nearest landmark) and their offsets."""
    pts = list(lm.values())
    angles = []
    for i, (x, y, _) in enumerate(pts):
        _, dx, dy = min((math.hypot(u - x, v - y), u - x, v - y) for j, (u, v, _) in enumerate(pts) if j != i)
        angles.append(math.atan2(dy, dx) % math.pi)
    th = sorted(angles)[len(angles) // 2]
    u, n = (math.cos(th), math.sin(th)), (-math.sin(th), math.cos(th))
    across = sorted(x * n[0] + y * n[1] for x, y, _ in pts)
    rows, cur = [], [across[0]]
    for a in across[1:]:
        if a - cur[-1] > 1.0:
            rows.append(sum(cur) / len(cur))
            cur = []
        cur.append(a)
    rows.append(sum(cur) / len(cur))
    along = [x * u[0] + y * u[1] for x, y, _ in pts]
    return u, n, rows, (min(along), max(along))


def persistent_false_positives(det):
    fp = [d for d in det if d['status'] == '0']
    grid = Grid(det)
    return [(d, *persistence(d, grid)) for d in fp]


def census(det, ref):
    lm = survey(ref)
    u, n, rows, (amin, amax) = row_lines(lm)
    tp = [d for d in det if d['status'] == '1']
    fps = persistent_false_positives(det)
    matched = collections.defaultdict(set)
    for d in tp:
        matched[d['index']].add(d['lm'])
    table = collections.defaultdict(collections.Counter)
    near = collections.defaultdict(list)
    for d, frames, passes in fps:
        x, y = d['wx'], d['wy']
        dist, best = min((math.hypot(x - p[0], y - p[1]), k) for k, p in lm.items())
        off_row = min(abs(x * n[0] + y * n[1] - r) for r in rows)
        along = x * u[0] + y * u[1]
        if d['counted'] == '0':
            where = 'outside the survey hull'
        elif dist < 0.6:
            where = '0.3-0.6 m from a surveyed landmark'
            ex, ey = x - lm[best][0], y - lm[best][1]
            near[(lm[best][2], best in matched[d['index']])].append(
                (abs(ex * u[0] + ey * u[1]), abs(ex * n[0] + ey * n[1])))
        elif along < amin - 0.5 or along > amax + 0.5:
            where = 'beyond the row ends'
        elif off_row < 0.15:
            where = 'on a row line'
        elif off_row < 0.5:
            where = 'beside a row (0.15-0.5 m)'
        else:
            where = 'in a corridor'
        kind = ('persistent, >= 2 passes' if frames >= PERSIST_FRAMES and passes >= 2 else
                'persistent, 1 pass' if frames >= PERSIST_FRAMES else 'transient')
        table[where][kind] += 1
    total = len(fps)
    print(f'aligned reference: {len(det)} detections, {len(tp)} true, {total} false')
    for where, kinds in sorted(table.items(), key=lambda kv: -sum(kv[1].values())):
        k = sum(kinds.values())
        print(f'  {where:36s} {k:6d} ({100 * k / total:4.1f} %): ' +
              ', '.join(f'{kind} {v}' for kind, v in sorted(kinds.items())))
    for (cls, other), v in sorted(near.items()):
        med = lambda xs: sorted(xs)[len(xs) // 2]
        print(f'  near a {cls}, landmark {"matched by another detection" if other else "not matched"}: {len(v)}, '
              f'|along| median {med([a for a, _ in v]):.2f} m, within 0.15 m across {100 * sum(c < 0.15 for _, c in v) / len(v):.0f} %')
    sensor = collections.Counter((round(d['sx'] / 0.1), round(d['sy'] / 0.1)) for d, _, _ in fps)
    print(f'  largest 0.1 m sensor-frame cell of false positives: {sensor.most_common(1)}')
    two = sum(1 for _, f, p in fps if f >= PERSIST_FRAMES and p >= 2)
    one = sum(1 for _, f, _ in fps if f >= PERSIST_FRAMES)
    print(f'  persistent: {two} from >= 2 passes ({100 * two / total:.1f} %), {one} from >= 1 ({100 * one / total:.1f} %)')
    print(f'  precision ceiling of the survey (every compact static object found, nothing transient): '
          f'{100 * len(tp) / (len(tp) + two):.1f} % (>= 2 passes), {100 * len(tp) / (len(tp) + one):.1f} % (>= 1 pass)')
    return [d for d, f, p in fps if f >= PERSIST_FRAMES and p >= 2], len(tp) / (len(tp) + two), len(tp) / (len(tp) + one)


def reference_error(aligned, rtk):
    key = lambda d: (d['index'], d['sx'], d['sy'])  # the same detection in the scan frame
    a = {key(d): d['status'] for d in aligned}
    pairs = [(a[key(d)], d['status']) for d in rtk if key(d) in a]
    true_a = sum(1 for s, _ in pairs if s == '1')
    lost = sum(1 for s, r in pairs if s == '1' and r == '0')
    false_r = sum(1 for _, r in pairs if r == '0')
    print(f'RTK reference: {lost} of {false_r} false positives ({100 * lost / false_r:.1f} %) are matched by the aligned '
          f'reference; {100 * lost / true_a:.1f} % of the aligned matches lie beyond the gate at the RTK reference')
    return 1 - lost / true_a


def secondary(target, objects):
    grid = Grid(objects)
    tp = sum(d['status'] == '1' for d in target)
    fp = [d for d in target if d['status'] == '0']
    at = sum(1 for d in fp if next(grid.near(d['wx'], d['wy'], 0.3), None) is not None)
    print(f'target: precision {100 * tp / (tp + len(fp)):.1f} %; with the {at} false positives within 0.3 m of a '
          f'persistent unsurveyed object set apart {100 * tp / (tp + len(fp) - at):.1f} % (secondary figure)')


def misses(target_ref, target_det, dataset):
    dets = collections.defaultdict(list)
    for d in target_det:
        dets[d['index']].append(d)
    rows = {}
    for line in csv.DictReader(open(os.path.join(dataset, 'data.csv'))):
        rows[int(line['index'])] = os.path.join(dataset, line['lidar_csv'])
    stats = {True: collections.Counter(), False: collections.Counter()}
    scans = {}
    for r in (r for r in target_ref if r['counted'] == '3'):
        if r['index'] not in scans:
            scans = {r['index']: [(float(b[2]) * math.cos(float(b[1])), float(b[2]) * math.sin(float(b[1])))
                                  for b in csv.reader(l for l in open(rows[r['index']]) if l[0].isdigit())
                                  if 0.3 <= float(b[2]) <= 4.0]}
        pts = scans[r['index']]
        x, y = r['sx'], r['sy']
        d = [math.hypot(px - x, py - y) for px, py in pts]
        found = r['status'] == '1'
        s = stats[found]
        s['n'] += 1
        s['2 returns'] += sum(v < 0.12 for v in d) == 2
        s['3+ returns 0.12-0.25 m (clutter)'] += sum(0.12 <= v < 0.25 for v in d) >= 3
        s['beyond 2.5 m'] += math.hypot(x, y) > 2.5
        bearing = abs(math.degrees(math.atan2(y, x)))
        s['within 20 deg of the travel direction'] += min(bearing, 180 - bearing) < 20
        if not found:
            nearest = min([math.hypot(e['sx'] - x, e['sy'] - y) for e in dets[r['index']]] or [9])
            s['a detection 0.3-0.6 m away'] += 0.3 <= nearest < 0.6
    for found, s in ((False, stats[False]), (True, stats[True])):
        n = s.pop('n')
        print(f'observable landmarks {"found" if found else "missed"}: {n}; ' +
              ', '.join(f'{k} {100 * v / n:.1f} %' for k, v in sorted(s.items())))


def features(det, ref):
    cls = {r['lm']: r['cls'] for r in ref}

    def auc(a, b):
        b = sorted(b)
        return sum(bisect.bisect_left(b, x) + 0.5 * (bisect.bisect_right(b, x) - bisect.bisect_left(b, x))
                   for x in a) / (len(a) * len(b))

    def quart(v):
        v = sorted(v)
        return ' / '.join(f'{v[int(f * len(v))]:.3f}' for f in (0.25, 0.5, 0.75))

    groups = collections.defaultdict(lambda: collections.defaultdict(list))
    per_landmark = collections.defaultdict(list)
    for d in (d for d in det if d['status'] == '1'):
        rng = math.hypot(d['sx'], d['sy'])
        band = '< 1.5 m' if rng < 1.5 else '1.5-2.5 m' if rng < 2.5 else '> 2.5 m'
        c = cls[d['lm']]
        for name, v in (('diameter from the span [m]', d['diam']), ('returns', int(d['npts'])),
                        ('returns x range x dphi [m]', int(d['npts']) * rng * DPHI)):
            groups[(band, name)][c].append(v)
        if rng < 2.0:
            per_landmark[d['lm']].append(d['diam'] - rng * DPHI)
    print('post / trunk features of the matched detections (quartiles, AUC = P(post > trunk)):')
    for (band, name), g in sorted(groups.items()):
        print(f'  {band:9s} {name:28s} posts {quart(g["pole"])} ({len(g["pole"])}), trunks {quart(g["trunk"])} '
              f'({len(g["trunk"])}), AUC {auc(g["pole"], g["trunk"]):.2f}')
    med = {k: sorted(v)[len(v) // 2] for k, v in per_landmark.items() if len(v) >= 5}
    p = [v for k, v in med.items() if cls[k] == 'pole']
    t = [v for k, v in med.items() if cls[k] == 'trunk']
    if p and t:
        print(f'  per landmark, median diameter of its detections < 2 m minus one beam step: posts {quart(p)} ({len(p)}), '
              f'trunks {quart(t)} ({len(t)}), AUC {auc(p, t):.2f}')


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--aligned', required=True)
    ap.add_argument('--rtk')
    ap.add_argument('--target')
    ap.add_argument('--dataset')
    a = ap.parse_args()
    det, ref = read(a.aligned)
    objects, ceil2, ceil1 = census(det, ref)
    features(det, ref)
    if a.rtk:
        kept = reference_error(det, read(a.rtk)[0])
        print(f'precision ceiling at the RTK reference: {100 * kept * ceil1:.1f}-{100 * kept * ceil2:.1f} %')
    if a.target:
        tdet, tref = read(a.target)
        secondary(tdet, objects)
        if a.dataset:
            misses(tref, tdet, a.dataset)


if __name__ == '__main__':
    main()
