"""focusnbv from Python: the Rust episode of focusnbv step by step.

An :class:`Episode` is the CLI's episode (``focusnbv episode``): the same
set-up, sensing, OctoMap, next-best-view gains, methods and records, in the
same Rust code. Between steps, Python reads the state as numpy arrays and
chooses where to go; a focus policy (a callable) can replace the focus point.
``focusnbv.gym`` registers a Gymnasium environment over it.

Example::

    import focusnbv
    ep = focusnbv.Episode(robot="wheeled", object="chair", method="focus", nbvs=3)
    for _ in range(ep.nbvs):
        c = ep.candidates()
        best = int(c["id"][c["gain"].argmax()])
        print(ep.step(best)["coverage"])
    ep.save("out/chair")
"""

from __future__ import annotations

import dataclasses
import importlib
import os
import shutil
import tempfile
from typing import Any, Callable, Optional, Union

import numpy as np

from . import _focusnbv
from ._focusnbv import FocusState, __version__, episode_shapes, methods

__all__ = ["Episode", "FocusState", "Policy", "resolve_method", "methods", "episode_shapes", "__version__"]

Planner = Callable[["Episode"], Union[int, tuple, None]]


@dataclasses.dataclass(frozen=True)
class Policy:
    """A method of one's own: an NBV planner, a focus policy, or both.

    ``planner(episode)`` is called once per NBV and returns a view id, a
    ``(position, direction)`` pose or None (the best RSV view); ``focus(state)``
    replaces the focus point (a :class:`FocusState` in, a point out; the
    visibility constraint keeps it in view). Without ``focus``, the robot
    moves by the built-in method ``moves`` (default ``"focus"``: the paper's
    focus point). ``name`` is what results and reports call it (default: the
    planner's or focus policy's ``python:MODULE:QUALNAME``).
    """

    planner: Optional[Planner] = None
    focus: Optional[Callable[[FocusState], Any]] = None
    moves: str = "focus"
    name: Optional[str] = None

    def __post_init__(self) -> None:
        if self.planner is None and self.focus is None:
            raise ValueError("Policy: give a planner, a focus policy or both")
        for what in ("planner", "focus"):
            f = getattr(self, what)
            if f is not None and not callable(f):
                raise TypeError(f"Policy's {what}: expected a callable, got {type(f).__name__}")
        if self.moves not in methods():
            raise ValueError(f"Policy's moves: expected one of {', '.join(methods())}, got {self.moves!r}")

    def method_name(self) -> str:
        if self.name is not None:
            return self.name
        f = self.planner if self.planner is not None else self.focus
        return f"python:{getattr(f, '__module__', '?')}:{getattr(f, '__qualname__', 'policy')}"


def resolve_method(name: str) -> Union[Policy, Callable]:
    """The object a ``python:MODULE:NAME`` method names (a campaign's spec,
    ``python -m focusnbv episode --method``): a :class:`Policy`, or a callable
    taking a :class:`FocusState` (a focus policy). MODULE is imported (the
    working folder is on the path); NAME may be dotted."""
    parts = name.split(":")
    if len(parts) != 3 or parts[0] != "python" or not parts[1] or not parts[2]:
        raise ValueError(f"method {name!r}: expected python:MODULE:NAME (e.g. python:my_policies:greedy)")
    try:
        obj: Any = importlib.import_module(parts[1])
    except ImportError as e:
        raise ValueError(f"method {name!r}: module {parts[1]!r} could not be imported: {e}") from e
    for attr in parts[2].split("."):
        try:
            obj = getattr(obj, attr)
        except AttributeError:
            raise ValueError(f"method {name!r}: {parts[1]} has no {parts[2]!r}") from None
    if isinstance(obj, Policy):
        return dataclasses.replace(obj, name=name)
    if callable(obj):
        return Policy(focus=obj, name=name)
    raise TypeError(f"method {name!r}: expected a focusnbv.Policy or a callable, got {type(obj).__name__}")


class Episode(_focusnbv.Episode):
    """One episode of focusnbv: a robot reconstructs an object with a method.

    Keyword arguments (the CLI's): ``robot`` (a built-in's name or a
    description file), ``object``, ``method`` (a built-in method's name; a
    focus policy: a callable taking a :class:`FocusState` and returning a
    point (x, y, z), run as the focus method with that point; a
    :class:`Policy`; or ``"python:MODULE:NAME"`` naming one), ``scene``,
    ``seed``, ``nbvs``, ``config`` (a TOML file), ``sets`` (a dict of
    settings, as ``--set``), ``profile``, ``out`` (the output folder; a new
    temporary one when None), ``video``, ``threads``, ``cache_dir``.

    Set-up senses the initial view (step 0). Each :meth:`step` goes to one
    NBV; :meth:`run` does every remaining step (with a planner of one's own,
    if given); :meth:`close` writes ``map.bt`` and the final ``result.json``;
    :meth:`save` copies the outputs to a folder.
    """

    def __new__(cls, *, out: Optional[Union[str, os.PathLike]] = None, method: Any = None, **kwargs: Any) -> "Episode":
        if out is None:
            out = tempfile.mkdtemp(prefix="focusnbv-")
        policy = None
        if isinstance(method, str) and method.startswith("python:"):
            method = resolve_method(method)
        if isinstance(method, Policy):
            policy = method
            kwargs["method_name"] = policy.method_name()
            method = policy.focus if policy.focus is not None else policy.moves
        self = super().__new__(cls, out=os.fspath(out), method=method, **kwargs)
        self._policy = policy
        return self

    def __init__(self, **_kwargs: Any) -> None:
        # everything is set up in __new__ (the Rust constructor)
        pass

    def step(self, view: Any = None, *, pose: Any = None) -> Optional[dict]:
        """Goes to the next NBV and returns its step's record (a dict, as
        result.json's ``steps`` have it), or None when no view is left.

        ``view``: a candidate's id, or None for the view of highest RSV gain
        (the CLI's choice). ``pose``: instead, a ``(position, direction)``
        pair of one's own (the candidates stay). A bad pick raises and
        changes nothing; a motion stopped by Ctrl-C or a policy's exception
        ends the episode with its outputs written.
        """
        if pose is not None and not isinstance(pose, tuple) and hasattr(pose, "__len__") and len(pose) == 2:
            pose = (pose[0], pose[1])
        return super().step(view, pose=pose)

    def cast_rays(self, origins: Any, directions: Any):
        """Casts rays through the map as the planners do: origins and
        directions, (n, 3) array-likes; returns (entropy (n,), the first
        occupied voxel's centre (n, 3), NaN where none, rear_side (n,))."""
        o = np.ascontiguousarray(origins, dtype=np.float64)
        d = np.ascontiguousarray(directions, dtype=np.float64)
        if o.ndim == 1:
            o = o[None, :]
        if d.ndim == 1:
            d = d[None, :]
        return super().cast_rays(o, d)

    def run(self, planner: Optional[Planner] = None) -> dict:
        """Does the remaining NBV steps and closes the episode; returns the result.

        ``planner(episode)`` is called once per NBV, before it, and returns
        the view's id, a ``(position, direction)`` pose, or None for the
        view of highest RSV gain (the CLI's choice; also what no planner
        means). An exception from it ends the episode (its outputs written,
        ``result.json`` incomplete) and propagates. Without ``planner``, a
        :class:`Policy` method's planner is used.
        """
        if planner is None and self._policy is not None:
            planner = self._policy.planner
        try:
            while self.running and self.nbvs_done < self.nbvs:
                pick = planner(self) if planner is not None else None
                if pick is None or isinstance(pick, (int, np.integer)):
                    rec = self.step(pick)
                else:
                    rec = self.step(pose=pick)
                if rec is None:
                    break
        except BaseException:
            if self.running:
                self.close()
            raise
        return self.close()

    def save(self, directory: Union[str, os.PathLike]) -> str:
        """Closes the episode and copies its outputs (``result.json``,
        ``steps.csv``, ``map.bt``, ``episode.mcap``) into ``directory``;
        returns its path. The same files the CLI writes."""
        self.close()
        directory = os.fspath(directory)
        os.makedirs(directory, exist_ok=True)
        src = os.fspath(self.out)
        if os.path.abspath(src) != os.path.abspath(directory):
            for name in os.listdir(src):
                path = os.path.join(src, name)
                if os.path.isfile(path):
                    shutil.copy2(path, os.path.join(directory, name))
        return directory

    def __enter__(self) -> "Episode":
        return self

    def __exit__(self, *_exc: Any) -> None:
        if self.running:
            self.close()

