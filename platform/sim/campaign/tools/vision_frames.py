#!/usr/bin/env python3
"""Per-frame vision results of one recorded SIL run, against the vehicle's distance to a point.

Record with `campaign ... --only I --record` (runs/NAME.tlm, the recording format of
lib/tlm_record/tlm_record.hpp that `gnd replay` also reads: "QFSWTLM1", then per packet a
little-endian u64 time, u32 length and the CCSDS packet). Offsets are docs/icd.md's
VISION.WAYPOINT (0x0841) and POSE.STATE (0x0821) layouts.
Usage: vision_frames.py RUN.tlm X Y [RADIUS_M]
  counts reject reasons over the run and within RADIUS_M (default 0.6) of (X, Y), e.g. the
  platform centre that `campaign --only` prints, and lists the frames within RADIUS_M.
"""
import math
import struct
import sys
from collections import Counter

REJECTS = ['none', 'bad_image', 'no_pose', 'too_few_features', 'no_reference', 'small_baseline',
           'too_few_matches', 'no_dominant_plane', 'degenerate_homography', 'no_platform',
           'no_decomposition', 'inconsistent_motion', 'bad_geometry', 'no_opening', 'platform_at_edge']


MAGIC = b'QFSWTLM1'


def packets(path):
    data = open(path, 'rb').read()
    if not data.startswith(MAGIC):
        sys.exit('%s is not a telemetry recording (no QFSWTLM1 header)' % path)
    i = len(MAGIC)
    while i + 12 <= len(data):
        (n,) = struct.unpack_from('<I', data, i + 8)
        p = data[i + 12:i + 12 + n]
        i += 12 + n
        if len(p) >= 16:
            yield struct.unpack_from('>H', p, 0)[0] & 0x1FFF, p


def frames(path, px, py):
    pose = None
    for mid, p in packets(path):
        if mid == 0x0821 and len(p) >= 72:
            t, = struct.unpack_from('<Q', p, 16)
            x, y, _ = struct.unpack_from('<3d', p, 24)
            vx, vy, _ = struct.unpack_from('<3d', p, 48)
            pose = (t * 1e-6, x, y, math.hypot(vx, vy))
        elif mid == 0x0841 and pose is not None and len(p) >= 208:
            nf, nm, n1, n2 = struct.unpack_from('<4H', p, 192)
            reason = p[201]
            bl, = struct.unpack_from('<f', p, 188)
            yield dict(t=pose[0], d=math.hypot(pose[1] - px, pose[2] - py), v=pose[3], nf=nf, nm=nm, n1=n1,
                       n2=n2, valid=p[200], why=REJECTS[reason] if reason < len(REJECTS) else str(reason), bl=bl)


def main():
    if len(sys.argv) < 4:
        print(__doc__)
        return 2
    px, py = float(sys.argv[2]), float(sys.argv[3])
    r = float(sys.argv[4]) if len(sys.argv) > 4 else 0.6
    fr = list(frames(sys.argv[1], px, py))
    print('all frames:', dict(Counter(f['why'] for f in fr)))
    print('within %.2f m:' % r, dict(Counter(f['why'] for f in fr if f['d'] < r)))
    for f in fr:
        if f['d'] < r:
            print('t=%(t).1f d=%(d).2f v=%(v).2f features=%(nf)d matches=%(nm)d floor=%(n1)d platform=%(n2)d '
                  'valid=%(valid)d %(why)s baseline=%(bl).2f' % f)
    return 0


if __name__ == '__main__':
    sys.exit(main())
