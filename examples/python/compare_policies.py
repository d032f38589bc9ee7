"""Three NBV policies side by side on the built-in objects: random views, the
paper's RSV choice, and greedy.py's gain per metre; all move with the focus
method. Prints coverage after NBV 1 and after the last NBV, and T_exec.
Run: python examples/python/compare_policies.py"""

import json

import numpy as np

import focusnbv
from _common import arguments
from greedy import gain_per_metre


def random_view(rng):
    return lambda ep: int(rng.choice(np.flatnonzero(~ep.visited())))


if __name__ == "__main__":
    args = arguments(__doc__, objects=("chair", "table", "barrier", "shelf"))
    rows = []
    for obj in args.objects:
        for name, planner in (("random", random_view(np.random.default_rng(0))), ("rsv", None),
                              ("gain_per_metre", gain_per_metre)):
            ep = focusnbv.Episode(robot="wheeled", object=obj, method="focus", nbvs=args.nbvs, sets=args.sets,
                                  out=None if args.out is None else f"{args.out}/{obj}-{name}")
            r = ep.run(planner)
            cov = [s["coverage"] for s in r["steps"]]
            rows.append(dict(object=obj, policy=name, nbv1=cov[1], last=cov[-1], t_exec_s=r["t_exec_s"]))
            print(f"{obj:8} {name:15} coverage NBV 1 {cov[1]:.3f}  NBV {len(cov) - 1} {cov[-1]:.3f}  "
                  f"T_exec {r['t_exec_s']:.0f} s", flush=True)
    if args.out is not None:
        with open(f"{args.out}/policies.json", "w") as f:
            json.dump(rows, f, indent=1)
