#!/usr/bin/env python3
"""POSE.STATE against the simulated truth of one SIL run.

usage: pose_vs_truth.py RECORD REPORT
  RECORD  the run's telemetry recording (fsw --scenario ... --record RECORD.tlm)
  REPORT  the run's report (fsw --scenario ... --report REPORT; its trajectory is the truth
          at 10 Hz)

Prints, over the time the vehicle is airborne (truth more than 5 cm above its start height),
the vertical and horizontal error of POSE.STATE at the packet's time of validity (p50, p95,
max), the share of packets marked valid, and the newest POSE.NAV counters if there are any.
"""
import bisect
import json
import os
import struct
import sys

_ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(_ROOT, 'platform', 'sim', 'campaign', 'tools'))
from vision_frames import packets as recorded_packets  # noqa: E402  (the .tlm reader, lib/tlm_record's format)

POSE_STATE_MID = 0x0821
POSE_NAV_MID = 0x0822
HEADER = 16


def packets(path):
    for _, pkt in recorded_packets(path):
        yield pkt


def validity_s(pkt):
    return struct.unpack_from('<Q', pkt, HEADER)[0] * 1e-6


def truth_at(traj, t):
    ts = [p[0] for p in traj]
    k = bisect.bisect_left(ts, t)
    if k <= 0 or k >= len(traj):
        return None
    a, b = traj[k - 1], traj[k]
    w = (t - a[0]) / (b[0] - a[0])
    return [a[i] + w * (b[i] - a[i]) for i in (1, 2, 3)]


def pct(v, q):
    if not v:
        return float('nan')
    s = sorted(v)
    return s[min(len(s) - 1, int(q * (len(s) - 1) + 0.5))]


def main():
    record, report = sys.argv[1], sys.argv[2]
    traj = json.load(open(report))['trajectory']
    if not traj:
        sys.exit('the report has no trajectory')
    z0 = traj[0][3]
    vert, horiz, valid, total = [], [], 0, 0
    nav = None
    for p in packets(record):
        mid = struct.unpack_from('>H', p, 0)[0] & 0x1FFF
        if mid == POSE_NAV_MID:
            nav = p
            continue
        if mid != POSE_STATE_MID:
            continue
        t = validity_s(p)
        truth = truth_at(traj, t)
        if truth is None or truth[2] < z0 + 0.05:
            continue
        pos = struct.unpack_from('<3d', p, HEADER + 8)
        flags = struct.unpack_from('<I', p, HEADER + 8 + 13 * 8 + 4)[0]
        total += 1
        valid += flags & 1
        vert.append(abs(pos[2] - truth[2]))
        horiz.append(((pos[0] - truth[0]) ** 2 + (pos[1] - truth[1]) ** 2) ** 0.5)
    print(f'airborne POSE.STATE packets: {total}, valid: {valid}')
    for name, v in (('vertical', vert), ('horizontal', horiz)):
        print(f'{name} error m: p50 {pct(v, 0.5):.4f}  p95 {pct(v, 0.95):.4f}  max {max(v) if v else float("nan"):.4f}')
    if nav is not None:
        names = ['imu_age_us', 'range_age_us', 'baro_age_us', 'velocity_age_us', 'imu_used', 'imu_rejected',
                 'imu_gaps', 'range_used', 'range_rejected', 'range_out_of_window', 'surface_changes', 'baro_used',
                 'baro_rejected', 'velocity_used', 'velocity_rejected', 'covariance_repairs', 'device_errors']
        off = HEADER + 8 + 8 + 26 * 4
        vals = struct.unpack_from(f'<{len(names)}I', nav, off)
        print('POSE.NAV (newest): ' + ', '.join(f'{n} {v}' for n, v in zip(names, vals)))
        sig = struct.unpack_from('<3f', nav, HEADER + 16)
        print(f'POSE.NAV position sigma m: {sig[0]:.3f} {sig[1]:.3f} {sig[2]:.4f}')


if __name__ == '__main__':
    main()
