"""A greedy NBV policy of one's own: the view of most RSV gain per metre the
camera must travel to it (docs/python.md). Run: python examples/python/greedy.py"""

import numpy as np

import focusnbv
from _common import arguments


def gain_per_metre(ep):
    """The planner: called once per NBV with the episode; returns a view id."""
    c = ep.candidates()  # the views not visited yet, their RSV gains on the map now
    camera = ep.camera_pose()[:3, 3]
    distance = np.linalg.norm(c["position"] - camera, axis=1)
    score = c["gain"] / (0.5 + distance)  # half a metre: a view next to the camera is not free
    return int(c["id"][np.argmax(score)])


if __name__ == "__main__":
    args = arguments(__doc__)
    for obj in args.objects:
        ep = focusnbv.Episode(robot="wheeled", object=obj, method="focus", nbvs=args.nbvs, sets=args.sets,
                              out=None if args.out is None else f"{args.out}/{obj}")
        result = ep.run(gain_per_metre)
        cov = [s["coverage"] for s in result["steps"]]
        print(f"{obj}: coverage after NBV 1 {cov[1]:.3f}, after NBV {len(cov) - 1} {cov[-1]:.3f}, "
              f"T_exec {result['t_exec_s']:.0f} s (outputs in {ep.out})")
