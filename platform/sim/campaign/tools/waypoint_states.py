#!/usr/bin/env python3
"""Landing error split of a campaign directory (campaign --out DIR), per run and per waypoint.

Per run (from runs/<name>.json): touchdown error = estimate error (final estimate vs the true
top centre) + control error (touchdown point vs the final estimate: approach drift, drop).
Per accepted refinement waypoint (from runs/<name>.txt: 'W' lines carry the pair's exposure
times and baseline, 'T' the true trajectory at 10 Hz): lateral error vs the true centre, binned
by the vehicle state at the pair's exposures: horizontal speed (spd) and acceleration (acc) at
the current exposure, velocity change between the two exposures (dv), camera offset from the
true centre at the current exposure (oc) and the larger of the two exposures' offsets (orf),
pair baseline (bl) and time between the exposures (dt).
Usage: waypoint_states.py DIR [a|b|c]
"""
import glob
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from waypoint_errors import load, pct  # noqa: E402


def interp(T, t):
    lo, hi = 0, len(T) - 1
    while hi - lo > 1:
        m = (lo + hi) // 2
        if T[m][0] <= t:
            lo = m
        else:
            hi = m
    a, b = T[lo], T[hi]
    if b[0] == a[0]:
        return a[1:4]
    f = min(max((t - a[0]) / (b[0] - a[0]), 0.0), 1.0)
    return [a[i] + f * (b[i] - a[i]) for i in (1, 2, 3)]


def vel(T, t, h=0.1):
    p1, p2 = interp(T, t - h), interp(T, t + h)
    return [(p2[i] - p1[i]) / (2 * h) for i in range(3)]


def acc(T, t, h=0.2):
    a, b = vel(T, t - h), vel(T, t + h)
    return [(b[i] - a[i]) / (2 * h) for i in range(3)]


def accepted_refinement(r):
    """Waypoints matched to the estimate updates, after the last restart of the statistics."""
    W, out, last_n, wi = r["W"], [], 0, 0
    for e in r["E"]:
        n = int(e[4])
        if n != last_n:
            if n < last_n:
                out = []
            while wi + 1 < len(W) and W[wi + 1][0] <= e[0] + 1e-6:
                wi += 1
            if W and W[wi][0] <= e[0] + 1e-6:
                out.append(W[wi])
            last_n = n
    return out


def main():
    d = sys.argv[1]
    kind = sys.argv[2] if len(sys.argv) > 2 else None
    runs, pts = [], []
    for jf in sorted(glob.glob(os.path.join(d, "runs", "landing*.json"))):
        name = os.path.basename(jf)[:-5]
        if kind and not name.startswith("landing_" + kind):
            continue
        j = json.load(open(jf))
        # A figure that does not apply to a run is null in its report (with a *_reason key).
        if not j.get("estimate_valid") or j.get("touchdown_lateral_err_m") is None:
            runs.append((name, j["outcome"], float("nan"), float("nan"), float("nan")))
            continue
        fe, tp, tc = j["final_estimate_m"], j["touchdown_pos_m"], j["target_center_m"]
        est = 1000 * math.hypot(fe[0] - tc[0], fe[1] - tc[1])
        ctl = 1000 * math.hypot(tp[0] - fe[0], tp[1] - fe[1])
        runs.append((name, j["outcome"], est, ctl, 1000 * j["touchdown_lateral_err_m"]))
        txt = jf[:-5] + ".txt"
        r = load(txt)
        T = [[float(x) for x in line.split()[1:]] for line in open(txt) if line.startswith("T ")]
        t_ref = min([ph["t_s"] for ph in j.get("phases", []) if ph["mode"] == "refinement"] or [0.0])
        for w in accepted_refinement(r):
            # The detection seed (taken before refinement) is dropped by the first near view.
            if len(w) < 8 or w[6] <= 0 or w[0] < t_ref:
                continue
            tf, tr = w[5], w[6]
            pc, pr = interp(T, tf), interp(T, tr)
            vc, vr = vel(T, tf), vel(T, tr)
            oc = math.hypot(pc[0] - tc[0], pc[1] - tc[1])
            pts.append(dict(e=1000 * math.hypot(w[1] - tc[0], w[2] - tc[1]), spd=math.hypot(vc[0], vc[1]),
                            acc=math.hypot(*acc(T, tf)[:2]), dv=math.hypot(*[vc[i] - vr[i] for i in range(3)]),
                            oc=oc, orf=max(oc, math.hypot(pr[0] - tc[0], pr[1] - tc[1])), bl=w[7], dt=tf - tr))
    print("%-20s %-18s %9s %9s %9s" % ("run", "outcome", "est_mm", "ctl_mm", "td_mm"))
    for x in runs:
        print("%-20s %-18s %9.1f %9.1f %9.1f" % x)
    ok = [x for x in runs if x[2] == x[2]]
    for k, i in (("estimate error", 2), ("control error", 3), ("touchdown error", 4)):
        v = [x[i] for x in ok]
        if v:
            print("%-16s p50 %6.1f  p95 %6.1f  max %6.1f mm" % (k, pct(v, .5), pct(v, .95), max(v)))
    e = [p["e"] for p in pts]
    if not e:
        return
    print("\n%d accepted refinement waypoints: lateral error p50 %.1f / p95 %.1f mm" % (len(e), pct(e, .5), pct(e, .95)))
    edges = {"spd": [0, .05, .1, .2, .3, .5, 2], "acc": [0, .1, .25, .5, 1, 10], "dv": [0, .05, .1, .2, .4, 2],
             "oc": [0, .05, .1, .15, .2, .3, 1], "orf": [0, .1, .15, .2, .3, .5, 1], "bl": [0, .15, .2, .3, .4, 1],
             "dt": [0, .5, 1, 1.5, 2.5]}
    for key, ed in edges.items():
        cells = []
        for lo, hi in zip(ed[:-1], ed[1:]):
            s = [p["e"] for p in pts if lo <= p[key] < hi]
            if s:
                cells.append("[%g,%g) n=%d %.0f/%.0f" % (lo, hi, len(s), pct(s, .5), pct(s, .95)))
        print("  %-4s p50/p95 mm: %s" % (key, " | ".join(cells)))


if __name__ == "__main__":
    main()
