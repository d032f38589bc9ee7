"""Type stubs of focusnbv's Rust extension (python/src/lib.rs)."""

import pathlib
from os import PathLike
from typing import Any, Callable, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

Point = Union[Sequence[float], npt.NDArray[np.float64]]
Pose = Tuple[Point, Point]

def methods() -> list[str]:
    """The built-in methods' names."""

def episode_shapes(
    *,
    robot: str,
    config: Optional[Union[str, PathLike]] = None,
    sets: Optional[dict[str, Any]] = None,
    profile: str = "paper",
    nbvs: Optional[int] = None,
) -> dict[str, Any]:
    """{"n_views", "grid_shape" (nz, ny, nx), "resolution", "nbvs"} of these settings, without an episode."""

class FocusState:
    """What a focus policy is called with (copies, valid after the call)."""

    camera: list[float]
    nbv: int
    view_position: list[float]
    view_direction: list[float]
    time_s: float
    origin: list[float]
    resolution: float
    occupancy: npt.NDArray[np.int8]
    log_odds: npt.NDArray[np.float32]

class Episode:
    """One episode of focusnbv, driven step by step (the CLI's Rust episode)."""

    def __new__(
        cls,
        *,
        robot: str,
        object: str,
        method: Union[str, Callable[[FocusState], Point], None] = None,
        scene: str = "free",
        seed: Optional[int] = None,
        nbvs: Optional[int] = None,
        config: Optional[Union[str, PathLike]] = None,
        sets: Optional[dict[str, Any]] = None,
        profile: str = "paper",
        out: Union[str, PathLike],
        video: Optional[Union[str, PathLike]] = None,
        threads: Optional[int] = None,
        cache_dir: Optional[Union[str, PathLike]] = None,
    ) -> "Episode": ...
    def step(self, view: Optional[int] = None, *, pose: Optional[Pose] = None) -> Optional[dict[str, Any]]:
        """Goes to the next NBV (a view id, a pose, or None: the best RSV view); its step's record."""
    def candidates(self) -> dict[str, npt.NDArray[Any]]:
        """The views not visited yet: "id", "gain", "position" (n, 3), "direction" (n, 3)."""
    def view_positions(self) -> npt.NDArray[np.float64]: ...
    def view_directions(self) -> npt.NDArray[np.float64]: ...
    def visited(self) -> npt.NDArray[np.bool_]: ...
    def camera_pose(self) -> npt.NDArray[np.float64]:
        """4 x 4 world-from-camera (x right, y up, looking along -z)."""
    def depth_image(self) -> npt.NDArray[np.float32]:
        """(height, width), metres along the optical axis, 0 where nothing was seen."""
    def occupancy(self) -> npt.NDArray[np.int8]:
        """(nz, ny, nx): -1 unknown, 0 free, 1 occupied."""
    def log_odds(self) -> npt.NDArray[np.float32]:
        """(nz, ny, nx), NaN unknown."""
    def coverage_mask(self) -> npt.NDArray[np.int8]:
        """(nz, ny, nx): -1 no counted ground-truth voxel, 0 not covered yet, 1 covered."""
    def coverage_voxels(
        self,
    ) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.bool_], npt.NDArray[np.bool_]]:
        """Every ground-truth surface voxel: (centres (n, 3), counted, covered)."""
    def grid_geometry(self) -> Tuple[list[float], float]:
        """(centre of the first cell, cell edge) of the grids."""
    def cast_rays(
        self, origins: npt.NDArray[np.float64], directions: npt.NDArray[np.float64]
    ) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.bool_]]:
        """(entropy (n,), first occupied voxel (n, 3), NaN if none; rear_side (n,))."""
    def joints(self) -> Tuple[list[str], npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
    def result(self) -> dict[str, Any]: ...
    def close(self) -> dict[str, Any]: ...
    @property
    def sim_time_s(self) -> float: ...
    @property
    def steps(self) -> list[dict[str, Any]]: ...
    @property
    def nbvs_done(self) -> int: ...
    @property
    def nbvs(self) -> int: ...
    @property
    def n_views(self) -> int: ...
    @property
    def method(self) -> str: ...
    @property
    def running(self) -> bool: ...
    @property
    def out(self) -> "pathlib.Path": ...
