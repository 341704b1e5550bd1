#!/usr/bin/env python3
"""Poses of a recorded run's processed vision frames, for `ingress_eval --replay`.

Usage: replay_poses.py RUN.tlm [T0_S T1_S] > POSES.txt
RUN.tlm is a `campaign ... --only I --record` recording (runs/NAME.tlm). For every
VISION.WAYPOINT (0x0841) in ingress mode whose frame time lies in [T0_S, T1_S] (mission clock,
s; default: all), one line `t_us x y z qw qx qy qz`: the vehicle pose at the frame's
mid-exposure, linearly interpolated (normalised quaternion) between the two POSE.STATE (0x0821)
samples around it. Offsets are docs/icd.md's.
Then: ingress_eval --scenario RUN.toml --replay POSES.txt --verbose, where RUN.toml is
ingress_60cm.toml with the wall, opening and wall texture that `campaign --only I` prints for
the run (and, to draw the same camera noise, its sim seed and camera noise_dn).
"""
import os
import struct
import sys

_ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
sys.path.insert(0, os.path.join(_ROOT, 'platform', 'sim', 'campaign', 'tools'))
from vision_frames import packets  # noqa: E402


def main():
    if len(sys.argv) not in (2, 4):
        sys.exit(__doc__)
    t0 = float(sys.argv[2]) * 1e6 if len(sys.argv) == 4 else -1.0
    t1 = float(sys.argv[3]) * 1e6 if len(sys.argv) == 4 else float('inf')
    poses, frames = [], []
    for mid, p in packets(sys.argv[1]):
        if mid == 0x0821 and len(p) >= 136:
            t, = struct.unpack_from('<Q', p, 16)
            poses.append((t, struct.unpack_from('<3d', p, 24), struct.unpack_from('<4d', p, 72)))
        elif mid == 0x0841 and len(p) >= 208 and p[202] == 1:
            t, = struct.unpack_from('<Q', p, 16)
            if t0 <= t <= t1:
                frames.append(t)
    poses.sort()
    k = 0
    for t in frames:
        while k + 2 < len(poses) and poses[k + 1][0] <= t:
            k += 1
        (ta, pa, qa), (tb, pb, qb) = poses[k], poses[k + 1]
        if not ta <= t <= tb:
            continue  # no pose on both sides: not replayed
        f = (t - ta) / (tb - ta) if tb > ta else 0.0
        if sum(a * b for a, b in zip(qa, qb)) < 0:
            qb = tuple(-c for c in qb)
        q = [a + f * (b - a) for a, b in zip(qa, qb)]
        n = sum(c * c for c in q) ** 0.5
        pos = [a + f * (b - a) for a, b in zip(pa, pb)]
        print('%d %.6f %.6f %.6f %.9f %.9f %.9f %.9f' % (t, *pos, *(c / n for c in q)))


if __name__ == '__main__':
    main()
