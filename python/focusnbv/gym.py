"""A Gymnasium environment over focusnbv's episode: choose the next best view.

``import focusnbv.gym`` registers ``focusnbv/NextBestView-v0``::

    import gymnasium as gym
    import focusnbv.gym  # noqa: F401  (registers the environment)

    env = gym.make("focusnbv/NextBestView-v0", object="chair", nbvs=10)
    obs, info = env.reset(seed=0)
    done = False
    while not done:
        mask = info["action_mask"]
        action = int(mask.nonzero()[0][0])
        obs, reward, terminated, truncated, info = env.step(action)
        done = terminated or truncated

Action: one of the candidate views, ``Discrete(n_views)`` (200 with the
paper's view space); the robot moves there with ``method`` (the paper's focus
method by default), sensing all the way, as ``Episode.step`` does.

Observation (a ``Dict``):

- ``camera_pose``: the camera's 4 x 4 world-from-camera transform (float32);
- ``depth``: the last frame's depth image, subsampled to ``depth_shape``
  (float32, metres, 0 where nothing was seen);
- ``occupancy``: the map over the metrics box, (nz, ny, nx) int8, -1 unknown,
  0 free, 1 occupied;
- ``gains``: every view's RSV gain on the map now (float32, 0 for a visited view;
  all 0 in an episode's last observation, where no view is chosen);
- ``visited``: which views were visited (``MultiBinary``).

Reward: the step's coverage gain minus ``time_cost`` per second of motion
(T_exec); a view visited already costs ``revisit_penalty`` and does not move
the robot. ``terminated`` after ``nbvs`` NBVs; ``truncated`` after
``max_steps`` actions (default ``2 * nbvs``: revisits count). ``info`` carries
the step's record (``info["step"]``, as result.json has it but for its
wall-clock times, which ``env.unwrapped.episode.steps`` keeps) and the
``action_mask`` (1 where a view is not visited). ``reset(seed=...)`` starts a
new episode with that seed; the same seed gives the same episode; a reset
without a seed takes the next one of the environment's own stream.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from typing import Any, Optional

import numpy as np

try:
    import gymnasium as gym
    from gymnasium import spaces
except ImportError as e:  # pragma: no cover
    raise ImportError("focusnbv.gym needs gymnasium: pip install gymnasium") from e

from . import Episode
from ._focusnbv import episode_shapes

__all__ = ["NextBestViewEnv", "ENV_ID"]

ENV_ID = "focusnbv/NextBestView-v0"

#: A step record's fields measured on the wall clock (left out of ``info``).
WALL_CLOCK_FIELDS = frozenset({"t_comp_s", "t_nbv_s"})

#: The default time cost: a 60 s segment costs 0.03 of coverage.
TIME_COST_PER_S = 0.0005


class NextBestViewEnv(gym.Env):
    """Next-best-view selection for a mobile manipulator reconstructing an object.

    Keyword arguments: ``robot``, ``object``, ``method``, ``scene``, ``nbvs``
    (NBVs per episode, default 10), ``sets`` / ``config`` / ``profile`` (the
    episode's settings, as :class:`focusnbv.Episode` takes them),
    ``depth_shape`` ((rows, cols) of the observed depth image, default (60, 80)),
    ``time_cost`` (reward per second of motion, default 0.0005),
    ``revisit_penalty`` (default 0.1), ``max_steps`` (default 2 * nbvs),
    ``out`` (a folder; each episode's outputs go to ``out/episode-K``;
    default: one temporary folder, each episode's replacing the last's,
    removed at ``close``), ``threads``, ``cache_dir``.
    """

    metadata = {"render_modes": []}

    def __init__(
        self,
        robot: str = "wheeled",
        object: str = "chair",
        method: Any = "focus",
        scene: str = "free",
        nbvs: int = 10,
        sets: Optional[dict] = None,
        config: Optional[str] = None,
        profile: str = "paper",
        depth_shape: tuple = (60, 80),
        time_cost: float = TIME_COST_PER_S,
        revisit_penalty: float = 0.1,
        max_steps: Optional[int] = None,
        out: Optional[str] = None,
        threads: Optional[int] = None,
        cache_dir: Optional[str] = None,
    ) -> None:
        if int(nbvs) < 1:
            raise ValueError(f"nbvs: expected at least 1, got {nbvs}")
        if max_steps is not None and int(max_steps) < 1:
            raise ValueError(f"max_steps: expected at least 1, got {max_steps}")
        if len(depth_shape) != 2 or min(depth_shape) < 1:
            raise ValueError(f"depth_shape: expected (rows, cols) >= 1, got {depth_shape}")
        for name, v in (("time_cost", time_cost), ("revisit_penalty", revisit_penalty)):
            if not np.isfinite(v) or v < 0:
                raise ValueError(f"{name}: expected a finite value >= 0, got {v}")
        self._kwargs = dict(
            robot=robot, object=object, method=method, scene=scene, nbvs=int(nbvs),
            sets=dict(sets or {}), config=config, profile=profile, threads=threads, cache_dir=cache_dir,
        )
        self.nbvs = int(nbvs)
        self.depth_shape = (int(depth_shape[0]), int(depth_shape[1]))
        self.time_cost = float(time_cost)
        self.revisit_penalty = float(revisit_penalty)
        self.max_steps = int(max_steps) if max_steps is not None else 2 * self.nbvs
        # without a folder of the user's, each episode overwrites the last one's
        # outputs in one temporary folder (removed at close): training makes many
        self._tmp = None if out is not None else tempfile.TemporaryDirectory(prefix="focusnbv-gym-")
        self._out = out
        self._episodes = 0
        self._seed = 0
        # the spaces from the settings alone: no episode (no renderer) before
        # reset, so that a parent may make one of these and then fork workers
        shapes = episode_shapes(robot=robot, config=config, sets=self._kwargs["sets"], profile=profile, nbvs=self.nbvs)
        self.episode: Optional[Episode] = None
        n = shapes["n_views"]
        self.action_space = spaces.Discrete(n)
        self.observation_space = spaces.Dict(
            {
                # poses stay within the map's keys; depth within the far plane
                "camera_pose": spaces.Box(-1e3, 1e3, (4, 4), np.float32),
                "depth": spaces.Box(0.0, 1e3, self.depth_shape, np.float32),
                "occupancy": spaces.Box(-1, 1, shapes["grid_shape"], np.int8),
                "gains": spaces.Box(0.0, 1e9, (n,), np.float32),
                "visited": spaces.MultiBinary(n),
            }
        )
        self._steps = 0
        self._coverage = 0.0

    def _new_episode(self, seed: int, options: Optional[dict] = None) -> Episode:
        kw = {**self._kwargs, **(options or {})}
        if self._out is not None:
            kw["out"] = os.path.join(self._out, f"episode-{self._episodes}")
        else:
            kw["out"] = os.path.join(self._tmp.name, "episode")
            shutil.rmtree(kw["out"], ignore_errors=True)
        self._episodes += 1
        return Episode(seed=int(seed), **kw)

    def _observation(self, last: bool = False) -> dict:
        ep = self.episode
        assert ep is not None
        n = ep.n_views
        gains = np.zeros(n, np.float32)
        if not last:
            # the next choice's evaluation (shared with the step that takes it);
            # after the last step there is no choice, and no evaluation the CLI would not make
            c = ep.candidates()
            gains[c["id"]] = c["gain"]
        depth = ep.depth_image()
        if depth.size == 0:
            small = np.zeros(self.depth_shape, np.float32)
        else:
            rows = np.linspace(0, depth.shape[0] - 1, self.depth_shape[0]).round().astype(int)
            cols = np.linspace(0, depth.shape[1] - 1, self.depth_shape[1]).round().astype(int)
            small = np.ascontiguousarray(depth[np.ix_(rows, cols)], np.float32)
        return {
            "camera_pose": ep.camera_pose().astype(np.float32),
            "depth": small,
            "occupancy": ep.occupancy(),
            "gains": gains,
            "visited": ep.visited().astype(np.int8),
        }

    def _info(self, record: dict) -> dict:
        ep = self.episode
        assert ep is not None
        # wall-clock times differ between two runs of one episode: they are
        # in episode.steps and result.json, not in the (deterministic) info
        step = {k: v for k, v in record.items() if k not in WALL_CLOCK_FIELDS}
        return {"step": step, "action_mask": (~ep.visited()).astype(np.int8)}

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        super().reset(seed=seed)
        if options:
            unknown = set(options) - {"object", "scene"}
            if unknown:
                raise ValueError(f"options: unknown keys {sorted(unknown)}, expected 'object' or 'scene'")
        # the episode's seed: the one given, else the next of the environment's
        # own stream (seeded by the first reset's seed)
        self._seed = int(seed) if seed is not None else int(self.np_random.integers(0, 2**31))
        if self.episode is not None and self.episode.running:
            self.episode.close()
        self.episode = None
        # options hold for this episode only
        self.episode = self._new_episode(self._seed, options)
        self._steps = 0
        record = self.episode.steps[0]
        self._coverage = record["coverage"]
        return self._observation(), self._info(record)

    def step(self, action):
        ep = self.episode
        if ep is None or not ep.running or ep.nbvs_done >= self.nbvs:
            raise RuntimeError("step() called on an ended episode: call reset() first")
        if isinstance(action, (bool, np.bool_)) or not isinstance(action, (int, np.integer)) and not (
            isinstance(action, np.ndarray) and action.shape == () and np.issubdtype(action.dtype, np.integer)
        ):
            raise TypeError(f"action: expected an integer view id, got {type(action).__name__}")
        a = int(action)
        if not 0 <= a < ep.n_views:
            raise ValueError(f"action: expected a view id in 0..{ep.n_views - 1}, got {action}")
        self._steps += 1
        if ep.visited()[a]:
            record = ep.steps[-1]
            reward = -self.revisit_penalty
        else:
            record = ep.step(a)
            if record is None:  # no view left (more NBVs than views)
                record = ep.steps[-1]
            reward = record["coverage"] - self._coverage - self.time_cost * record["t_exec_s"]
            self._coverage = record["coverage"]
        terminated = ep.nbvs_done >= self.nbvs
        truncated = not terminated and self._steps >= self.max_steps
        obs = self._observation(last=terminated or truncated)
        info = self._info(record)
        if terminated or truncated:
            result = ep.close()
            info["complete"] = result["complete"]
            info["coverage"] = result["coverage"]
        return obs, float(reward), terminated, truncated, info

    @property
    def worker_pid(self) -> int:
        """The process this environment runs in (one per AsyncVectorEnv worker)."""
        return os.getpid()

    def close(self) -> None:
        if self.episode is not None and self.episode.running:
            self.episode.close()
        if self._tmp is not None:
            self._tmp.cleanup()
        super().close()


gym.register(id=ENV_ID, entry_point="focusnbv.gym:NextBestViewEnv")
