#!/usr/bin/env python3
"""Where the focus method's motions end, from the episodes' logs: for each
segment (stalled, converged, time limit) the camera's pose at its end and
the last focus point computed before it, against the FoV planes and d_th.
The numbers of docs/sensitivity.md, "Table III: the visibility threshold at
a narrow FoV".

    scripts/focus_stalls.py RUNS_DIR HFOV_DEG VFOV_DEG D_TH_M
    scripts/focus_stalls.py results/table3/runs/fov45x36 45 36 0.75

Reads each complete focus run's episode.mcap under RUNS_DIR/wheeled/free/
(the campaign writes them; they are not committed: rerun the campaign to
have them). Needs the Python packages mcap, mcap-protobuf-support and numpy
(`python3 -m venv /tmp/v && /tmp/v/bin/pip install mcap mcap-protobuf-support numpy`)."""
import glob
import json
import math
import os
import sys

import numpy as np
from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory


def rotation(q):
    x, y, z, w = q.x, q.y, q.z, q.w
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def frustum_normals(h, v):
    """The inward normals of the left, right, top and bottom planes in MuJoCo's camera frame (-z forward),
    as src/geometry.rs's frustum_normals."""
    sh, ch, sv, cv = math.sin(h / 2), math.cos(h / 2), math.sin(v / 2), math.cos(v / 2)
    return [np.array(n) for n in ([ch, 0, -sh], [-ch, 0, -sh], [0, -cv, -sv], [0, cv, -sv])]


def segments(mcap_path):
    """(termination, camera rotation, camera position, focus point) at the end of each segment."""
    ends, poses, focus = [], [], []
    with open(mcap_path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        for _, _, msg in reader.iter_messages(topics=["/metrics"]):
            d = json.loads(msg.data)
            if d["nbv"] > 0:
                ends.append((msg.log_time / 1e9, d["termination"]))
        f.seek(0)
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        for _, ch, msg, dec in reader.iter_decoded_messages(topics=["/tf", "/focus_point"]):
            t = msg.log_time / 1e9
            if ch.topic == "/focus_point":
                p = dec.entities[0].spheres[0].pose.position
                focus.append((t, np.array([p.x, p.y, p.z])))
            else:
                base, cam = dec.transforms[0], dec.transforms[1]
                rb = rotation(base.rotation)
                tb = np.array([base.translation.x, base.translation.y, base.translation.z])
                tc = np.array([cam.translation.x, cam.translation.y, cam.translation.z])
                poses.append((t, rb @ rotation(cam.rotation), tb + rb @ tc))
    for te, term in ends:
        before = [(r, p) for t, r, p in poses if t <= te + 1e-6]
        # a segment's focus points come before its end (the next one computes its own at its start)
        points = [x for t, x in focus if t < te - 1e-6]
        if before and points:
            yield term, before[-1][0], before[-1][1], points[-1]


def main():
    if len(sys.argv) != 5:
        sys.exit(__doc__)
    runs, hfov, vfov, d_th = sys.argv[1], math.radians(float(sys.argv[2])), math.radians(float(sys.argv[3])), \
        float(sys.argv[4])
    normals = frustum_normals(hfov, vfov)
    # on the axis, a point is z sin(vfov / 2) from the top and bottom planes
    zone = d_th / math.sin(min(hfov, vfov) / 2)
    by = {}
    for path in sorted(glob.glob(os.path.join(runs, "wheeled", "free", "*", "focus", "seed-*", "episode.mcap"))):
        result = os.path.join(os.path.dirname(path), "result.json")
        try:
            if not json.load(open(result)).get("complete"):
                continue
        except (OSError, ValueError):
            continue
        for term, r, p, f in segments(path):
            rel = f - p
            d = [(r @ n) @ rel - d_th for n in normals]
            by.setdefault(term, []).append((np.linalg.norm(rel), min(d[:2]), min(d[2:]), math.hypot(p[0], p[1])))
    if not by:
        sys.exit(f"no complete focus run with an episode.mcap under {runs}")
    print(f"the visibility zone holds a point on the axis from {zone:.2f} m on")
    for term, v in sorted(by.items()):
        a = np.array(v)
        print(f"{term}: {len(v)} segments; focus point {np.median(a[:, 0]):.2f} m from the camera (median), "
              f"nearer than {zone:.2f} m on {int(np.sum(a[:, 0] < zone))}; smallest left/right distance less d_th "
              f"{np.median(a[:, 1]):+.2f} m, top/bottom {np.median(a[:, 2]):+.2f} m (medians); camera "
              f"{np.median(a[:, 3]):.2f} m from the axis (median, largest {a[:, 3].max():.2f})")


if __name__ == "__main__":
    main()
