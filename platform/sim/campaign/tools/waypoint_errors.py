#!/usr/bin/env python3
"""Decompose the landing estimate error of a campaign directory (campaign --out DIR).

For every landing run it reads runs/<name>.txt (the campaign's child dump: raw vision
waypoints 'W', estimate after each accepted waypoint 'E', truth) and prints, against the TRUE
top centre and height:
  raw      all valid vision waypoints while detection/refinement ran
  acc      the waypoints autonomy accepted (matched to the estimate updates)
  bias     |mean of accepted - truth| (what no averaging can remove)
  spread   rms of accepted about their own mean (what averaging should remove)
  median   error of the per-axis median of the accepted waypoints
  final    error of the final refined estimate (the mean)
Usage: waypoint_errors.py DIR [--csv OUT]
"""
import math
import os
import statistics
import sys


def load(path):
    run = {"W": [], "E": []}
    with open(path) as f:
        for line in f:
            p = line.split()
            if not p:
                continue
            if p[0] == "outcome":
                run["outcome"] = p[1]
            elif p[0] == "num":
                v = [float(x) for x in p[1:]]
                run["td"], run["est_lat"] = v[0], v[1]
                run["h_true"] = v[4]
                run["cx"], run["cy"] = v[18], v[19]
            elif p[0] in ("W", "E"):
                run[p[0]].append([float(x) for x in p[1:]])
    return run


def pct(v, q):
    if not v:
        return float("nan")
    s = sorted(v)
    i = q * (len(s) - 1)
    lo, hi = int(math.floor(i)), int(math.ceil(i))
    return s[lo] + (s[hi] - s[lo]) * (i - lo)


def main():
    d = sys.argv[1]
    rows = []
    for name in sorted(os.listdir(os.path.join(d, "runs"))):
        if not name.endswith(".txt") or not name.startswith("landing"):
            continue
        r = load(os.path.join(d, "runs", name))
        if "cx" not in r or not r["E"]:
            continue
        cx, cy, h = r["cx"], r["cy"], r["h_true"]
        # Accepted: the last raw waypoint at or before each estimate update (n increments).
        acc, last_n, wi = [], 0, 0
        W = r["W"]
        for e in r["E"]:
            n = int(e[4])
            if n > last_n:
                while wi + 1 < len(W) and W[wi + 1][0] <= e[0] + 1e-6:
                    wi += 1
                if W and W[wi][0] <= e[0] + 1e-6:
                    acc.append(W[wi])
                last_n = n
        if len(acc) < 3:
            continue
        lat = lambda p: math.hypot(p[1] - cx, p[2] - cy)
        raw_lat = [lat(w) for w in W]
        acc_lat = [lat(w) for w in acc]
        acc_dz = [w[3] - h for w in acc]
        mx = statistics.fmean(w[1] for w in acc)
        my = statistics.fmean(w[2] for w in acc)
        mz = statistics.fmean(w[3] for w in acc)
        bias = math.hypot(mx - cx, my - cy)
        spread = math.sqrt(statistics.fmean((w[1] - mx) ** 2 + (w[2] - my) ** 2 for w in acc))
        medx = statistics.median(w[1] for w in acc)
        medy = statistics.median(w[2] for w in acc)
        medz = statistics.median(w[3] for w in acc)
        fin = r["E"][-1]
        rows.append(dict(name=name[:-4], outcome=r["outcome"], n_raw=len(W), n_acc=len(acc),
                         raw_p50=pct(raw_lat, 0.5), acc_p50=pct(acc_lat, 0.5), acc_p95=pct(acc_lat, 0.95),
                         bias=bias, spread=spread, median=math.hypot(medx - cx, medy - cy),
                         final=math.hypot(fin[1] - cx, fin[2] - cy), dz_mean=mz - h, dz_med=medz - h,
                         dz_final=fin[3] - h, td=r["td"]))
    keys = ["n_raw", "n_acc", "raw_p50", "acc_p50", "acc_p95", "bias", "spread", "median", "final", "dz_mean",
            "dz_med", "dz_final", "td"]
    print("%-18s %-17s " % ("run", "outcome") + " ".join("%8s" % k for k in keys))
    for x in rows:
        print("%-18s %-17s " % (x["name"], x["outcome"]) +
              " ".join(("%8d" % x[k]) if k.startswith("n_") else ("%8.1f" % (1000 * x[k])) for k in keys))
    print("\nover %d runs (mm):  p50 / p95" % len(rows))
    for k in keys[2:]:
        v = [1000 * x[k] for x in rows]
        av = [abs(t) for t in v]
        print("  %-9s %7.1f / %7.1f   (mean %+.1f)" % (k, pct(av, 0.5), pct(av, 0.95), statistics.fmean(v)))
    if len(sys.argv) > 3 and sys.argv[2] == "--csv":
        with open(sys.argv[3], "w") as f:
            f.write("run,outcome," + ",".join(keys) + "\n")
            for x in rows:
                f.write("%s,%s," % (x["name"], x["outcome"]) + ",".join(str(x[k]) for k in keys) + "\n")


if __name__ == "__main__":
    main()
