"""A focus point of one's own: keep in view the unknown cell next to the
object's surface that is nearest to the camera (a frontier), instead of the
paper's highest-entropy ray. Run: python examples/python/focus_policy.py"""

import numpy as np

import focusnbv
from _common import arguments


def nearest_frontier(state):
    """Called at each segment's start and every metre the camera moves."""
    occ = state.occupancy  # (nz, ny, nx): -1 unknown, 0 free, 1 occupied
    occupied = occ == 1
    near = np.zeros_like(occupied)
    for axis in range(3):  # cells next to an occupied one
        near |= np.roll(occupied, 1, axis) | np.roll(occupied, -1, axis)
    frontier = np.argwhere((occ == -1) & near)
    if len(frontier) == 0:
        return state.view_position  # nothing left to look at: the view itself
    centres = frontier[:, ::-1] * state.resolution + np.asarray(state.origin)
    return centres[np.argmin(np.linalg.norm(centres - np.asarray(state.camera), axis=1))]


if __name__ == "__main__":
    args = arguments(__doc__)
    for obj in args.objects:
        ep = focusnbv.Episode(robot="wheeled", object=obj, method=nearest_frontier, nbvs=args.nbvs, sets=args.sets,
                              out=None if args.out is None else f"{args.out}/{obj}")
        result = ep.run()
        print(f"{obj} ({ep.method}): coverage {result['coverage']:.3f}, "
              f"{sum(s['focus_points'] for s in result['steps'])} focus points")
