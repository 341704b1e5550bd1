#!/usr/bin/env python3
"""Ingress pass margins of campaign directories (campaign --out DIR), pooled.

From each run's report (runs/NAME.json): outcome, collision, and where the vehicle's centre
crossed the target wall plane (wall_crossing_along_m / _vertical_m: offset from the true
opening centre; wall_crossing_clearance_m). From the 10 Hz truth (runs/NAME.txt, 'T' lines),
while the body sphere straddles the plane (|x| < r): the least gap between the sphere and the
frame (the contact model's distance: sqrt(q^2 + x^2) - r, q = in-plane distance to the nearest
edge) and the worst lateral tracking error from the aimed line (final estimate).
The wall is assumed to face world x (the campaign's ingress scenes: wall yaw 90 deg).
Usage: pass_margins.py DIR [DIR...]
"""
import glob
import json
import math
import sys

R_M = 0.25  # body sphere radius (tables/scenarios/ingress_60cm.toml vehicle.body_radius_m)


def pct(a, p):
    a = sorted(a)
    return a[min(len(a) - 1, int(p * len(a)))] if a else float('nan')


def zone(j, path):
    """Least sphere-frame gap and worst lateral tracking error while straddling the plane."""
    c, fe = j['target_center_m'], j['final_estimate_m']
    w, h = j['opening_width_true_m'], j['opening_height_true_m']
    gap, track = None, 0.0
    for line in open(path):
        if not line.startswith('T '):
            continue
        _, x_m, y_m, z_m = (float(v) for v in line.split()[1:5])
        dx = x_m - c[0]
        if abs(dx) >= R_M:
            continue
        q = min(w / 2 - abs(y_m - c[1]), h / 2 - abs(z_m - c[2]))
        g = math.hypot(q, dx) - R_M if q > 0 else -1.0
        gap = g if gap is None else min(gap, g)
        track = max(track, abs(y_m - fe[1]))
    return gap, track


def main(dirs):
    n, collided, outcomes = 0, 0, {}
    off, clr, minclr, gaps, tracks = [], [], [], [], []
    for d in dirs:
        for jf in sorted(glob.glob(d + '/runs/*.json')):
            j = json.load(open(jf))
            n += 1
            outcomes[j['outcome']] = outcomes.get(j['outcome'], 0) + 1
            collided += bool(j['collided'])
            if j.get('wall_crossed'):
                off.append(max(abs(j['wall_crossing_along_m']), abs(j['wall_crossing_vertical_m'])))
                clr.append(j['wall_crossing_clearance_m'])
                if j.get('min_clearance_m') is not None:  # null: never straddled the plane
                    minclr.append(j['min_clearance_m'])
            if j['estimate_valid'] and j.get('opening_width_true_m') is not None:
                g, t = zone(j, jf[:-5] + '.txt')
                if g is not None:
                    gaps.append(g)
                    tracks.append(t)
    print(f"runs {n} {outcomes} collided {collided}")
    if off:
        print(f"wall plane: {len(off)} crossings, offset p50 {1e3 * pct(off, .5):.1f} p95 {1e3 * pct(off, .95):.1f} "
              f"max {1e3 * max(off):.1f} mm; least clearance there {1e3 * min(clr):.1f} mm; "
              f"least min_clearance_m {(1e3 * min(minclr)) if minclr else float('nan'):.0f} mm")
    if gaps:
        print(f"straddling the plane (10 Hz truth): least sphere-frame gap {1e3 * min(gaps):.0f} mm; worst lateral "
              f"tracking error p50 {1e3 * pct(tracks, .5):.0f} p95 {1e3 * pct(tracks, .95):.0f} "
              f"max {1e3 * max(tracks):.0f} mm")


if __name__ == '__main__':
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
