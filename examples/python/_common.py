"""Shared by the tutorial's scripts: their command line (`--quick` is the
tests' small configuration: a coarse map, a small image, 2 NBVs)."""

import argparse

#: A coarse map, a small image, 20 view positions, a short time limit, a small reference scan.
QUICK = {
    "map.resolution_m": 0.06,
    "camera.width": 96,
    "camera.height": 74,
    "views.positions": 20,
    "motion.time_limit_s": 60,
    "gt.scan_width": 160,
    "gt.scan_height": 120,
}


def arguments(description, objects=("chair",), nbvs=10):
    p = argparse.ArgumentParser(description=description)
    p.add_argument("--objects", nargs="+", default=list(objects), help="built-in objects (default: %(default)s)")
    p.add_argument("--nbvs", type=int, default=nbvs, help="NBVs per episode (default: %(default)s)")
    p.add_argument("--quick", action="store_true", help="the tests' small configuration (2 NBVs, a coarse map)")
    p.add_argument("--out", default=None, help="a folder for the episodes' outputs")
    a = p.parse_args()
    a.sets = dict(QUICK) if a.quick else {}
    if a.quick:
        a.nbvs = min(a.nbvs, 2)
    return a
