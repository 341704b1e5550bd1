#!/usr/bin/env python3
"""Triage of an envelope campaign (campaign --variant envelope): every run that did not end
right, classed by what went wrong, with its run id and the drawn values that matter for it.

usage: envelope_triage.py CAMPAIGN_OUT_DIR   (reads CAMPAIGN_OUT_DIR/runs/*.json; markdown on stdout)

Landing classes: landed on another box (touchdown above the floor, estimate >= 0.3 m from the
target), landed beside the target, crashed on the target's edge / elsewhere, no target (no valid
waypoint: the reject reasons), aborted (in which phase), on target with a lateral error over
3 cm. Ingress classes: fitting opening refused (measured vs true size), fitting opening not
passed otherwise (outcome, phase), too-small opening not refused, collision.
"""
import glob
import json
import math
import os
import sys

NEED_M = 0.54  # the campaign summary's fitting rule: vehicle 0.50 m + 2 x 0.02 m margin
TD_LIMIT_M = 0.03


def drawn(r, k, fmt="%.3g"):
    v = r.get("drawn", {}).get(k)
    if v is None:
        return "-"
    return v if isinstance(v, str) else fmt % v


def cal_rms(r):
    lim = {"fx_error_frac": 0.01, "fy_error_frac": 0.01, "cx_error_px": 4, "cy_error_px": 4, "k1_error": 0.02,
           "mount_roll_error_deg": 1, "mount_pitch_error_deg": 1, "mount_yaw_error_deg": 1,
           "lever_arm_x_error_m": 0.01, "lever_arm_y_error_m": 0.01, "lever_arm_z_error_m": 0.01}
    d = r.get("drawn", {})
    s = [(d[k] / v) ** 2 for k, v in lim.items() if isinstance(d.get(k), (int, float))]
    return "%.2f" % math.sqrt(sum(s) / len(s)) if s else "-"


def last_phase(r):
    modes = [p["mode"] for p in r.get("phases", [])]
    keep = [m for m in modes if m not in ("hold", "abort", "aborted", "idle")]
    return keep[-1] if keep else (modes[-1] if modes else "-")


def reasons(r):
    w = r.get("waypoint_reasons", {})
    top = sorted(((n, k) for k, n in w.items() if k != "none"), reverse=True)[:2]
    return "valid %d; %s" % (w.get("none", 0), ", ".join("%s %d" % (k, n) for n, k in top))


def landing_row(r):
    if "platform_side_x_m" not in r.get("drawn", {}):  # a slice: the nominal run's platform
        return "platform %s (nominal), cal rms %s, hint off %s m" % (
            r["scenario"].split("_")[1], cal_rms(r), drawn(r, "search_center_offset_m"))
    return "platform %s x %s x %s m, top %s, floor %s, distractors %s, cal rms %s, hint off %s m" % (
        drawn(r, "platform_side_x_m"), drawn(r, "platform_side_y_m"), drawn(r, "platform_height_m"),
        drawn(r, "top_texture"), drawn(r, "floor_texture"), drawn(r, "distractor_count"), cal_rms(r),
        drawn(r, "search_center_offset_m"))


def ingress_row(r):
    if "opening_width_m" not in r.get("drawn", {}):  # a slice: the nominal run's opening
        return "nominal opening, wall yaw %s deg, alt hint err %s m, cal rms %s" % (
            drawn(r, "wall_yaw_from_heading_deg"), drawn(r, "takeoff_alt_hint_error_m"), cal_rms(r))
    return "opening %s x %s m at %s m, wall yaw %s deg, alt hint err %s m, room %s m, crates %s, wall %s, cal rms %s" % (
        drawn(r, "opening_width_m"), drawn(r, "opening_height_m"), drawn(r, "opening_center_height_m"),
        drawn(r, "wall_yaw_from_heading_deg"), drawn(r, "takeoff_alt_hint_error_m"), drawn(r, "room_depth_m"),
        drawn(r, "crate_count"), drawn(r, "wall_texture"), cal_rms(r))


def near_distractor(r, p):
    """Index of the distractor whose footprint circle (plus 0.2 m) holds point p, else None."""
    d = r.get("drawn", {})
    for i in range(2):
        x, y = d.get("distractor%d_x_m" % i), d.get("distractor%d_y_m" % i)
        if x is None or y is None:
            continue
        radius = 0.5 * math.hypot(d.get("distractor%d_side_x_m" % i, 0), d.get("distractor%d_side_y_m" % i, 0))
        if math.hypot(p[0] - x, p[1] - y) <= radius + 0.2:
            return i
    return None


def classify_landing(r):
    o = r["outcome"]
    est = r.get("final_estimate_m")
    tgt = r.get("target_center_m")
    est_off = math.hypot(est[0] - tgt[0], est[1] - tgt[1]) if est and tgt else None
    td = r.get("touchdown_pos_m") or [0, 0, 0]
    if o == "landed_on_target":
        e = r.get("touchdown_lateral_err_m")
        if e is not None and e > TD_LIMIT_M:
            return "on target, touchdown error > 3 cm", "td %.0f mm, estimate off %.0f mm" % (
                e * 1000, (r.get("estimate_lateral_err_m") or 0) * 1000)
        return None, None
    if o == "landed_off_target":
        if near_distractor(r, td) is not None or (td[2] > 0.02 + 0.08 and est_off is not None and est_off >= 0.3):
            return "landed on another box", "estimate %.2f m from the target" % est_off
        return "landed beside the target", "estimate off %s" % ("%.0f mm" % (est_off * 1000) if est_off is not None else "-")
    if o == "crashed":
        if est_off is not None and est_off < 0.5:
            return "crashed at the target (gear on its edge)", "estimate off %.0f mm, td error %s" % (
                est_off * 1000, "%.0f mm" % (r["touchdown_lateral_err_m"] * 1000) if r.get("touchdown_lateral_err_m") else "-")
        if near_distractor(r, td) is not None or (est and near_distractor(r, est) is not None):
            return "crashed at another box (aimed at a distractor)", "estimate %.2f m from the target" % est_off
        return "crashed elsewhere", "estimate %s from the target, last phase %s" % (
            "%.2f m" % est_off if est_off is not None else "-", last_phase(r))
    if o == "no_target":
        return "no target", reasons(r)
    if o == "aborted":
        return "aborted in %s" % last_phase(r), reasons(r)
    return o, "last phase %s" % last_phase(r)


def classify_ingress(r):
    o = r["outcome"]
    wt, ht = r.get("opening_width_true_m"), r.get("opening_height_true_m")
    fits = wt is not None and ht is not None and wt >= NEED_M and ht >= NEED_M
    we, he = r.get("opening_width_est_m"), r.get("opening_height_est_m")
    size = "measured %s x %s, true %.3f x %.3f m" % ("%.3f" % we if we else "-", "%.3f" % he if he else "-", wt or 0, ht or 0)
    if r.get("collided"):
        return "collision", "%s, outcome %s, clearance %s" % (size, o, r.get("min_clearance_m"))
    if fits:
        if o == "passed_through":
            return None, None
        if o == "refused":
            return "fitting opening refused", size
        return "fitting opening: %s in %s" % (o, last_phase(r)), size
    if o == "refused":
        return None, None
    return "too-small opening not refused (%s)" % o, size


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    runs = []
    for p in sorted(glob.glob(os.path.join(sys.argv[1], "runs", "*.json"))):
        with open(p) as f:
            runs.append(json.load(f))
    runs.sort(key=lambda r: int(r["scenario"].rsplit("_run", 1)[1]))
    classes = {}
    for r in runs:
        if r["mission"] == "ingress":
            c, why = classify_ingress(r)
            row = ingress_row(r)
        else:
            c, why = classify_landing(r)
            row = landing_row(r)
        if c is None:
            continue
        classes.setdefault((r["mission"], c), []).append("%s: %s; %s" % (r["scenario"], why, row))
    n_land = sum(r["mission"] == "landing" for r in runs)
    print("%d runs (%d landing, %d ingress) in %s\n" % (len(runs), n_land, len(runs) - n_land, sys.argv[1]))
    for (mission, c), items in sorted(classes.items(), key=lambda kv: (kv[0][0], -len(kv[1]))):
        print("* **%s: %s** (%d)" % (mission, c, len(items)))
        for it in items:
            print("  * %s" % it)
    return 0


if __name__ == "__main__":
    sys.exit(main())
