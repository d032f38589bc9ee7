"""focusnbv.Episode: the state as arrays, the steps, the CLI's episode exactly,
policies, and every fault as a Python exception."""

import json
import os
import pathlib
import signal
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import focusnbv
from conftest import SMALL

# what two runs of one episode may differ in: the project's own definition
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "scripts"))
from same_results import strip as without_wall_clock  # noqa: E402


def greedy(ep):
    """The CLI's choice written in Python: highest RSV gain, the lowest id among ties."""
    c = ep.candidates()
    return int(c["id"][np.flatnonzero(c["gain"] == c["gain"].max())[0]])


def test_the_state_reads_as_arrays(small):
    ep = focusnbv.Episode(method="focus", **small)
    assert ep.running and ep.nbvs == 2 and ep.nbvs_done == 0 and ep.method == "focus"
    assert len(ep.steps) == 1 and ep.steps[0]["nbv"] == 0
    occ, lo, cov = ep.occupancy(), ep.log_odds(), ep.coverage_mask()
    assert occ.dtype == np.int8 and lo.dtype == np.float32 and cov.dtype == np.int8
    assert occ.shape == lo.shape == cov.shape and occ.ndim == 3
    assert set(np.unique(occ)) <= {-1, 0, 1} and (occ == 1).any() and (occ == 0).any()
    # unknown cells have no log-odds; occupied ones are at or above 0
    assert np.isnan(lo[occ == -1]).all() and (lo[occ == 1] >= 0).all() and (lo[occ == 0] < 0).all()
    # what coverage counts: the covered cells are occupied, and their share is step 0's coverage
    assert (occ[cov == 1] == 1).all()
    centres, counted, covered = ep.coverage_voxels()
    assert centres.shape == (len(counted), 3) and counted.sum() == ep.result()["ground_truth_voxels"]
    assert (covered & counted).sum() / counted.sum() == ep.steps[0]["coverage"]
    origin, res = ep.grid_geometry()
    # the grid holds those inside the box, each in its cell
    idx = np.round((centres - origin) / res).astype(int)[:, ::-1]
    inside = ((idx >= 0) & (idx < cov.shape)).all(axis=1)
    assert inside.sum() > 0.95 * len(inside)
    cells = cov[tuple(idx[inside].T)]
    assert (cells == np.where(counted[inside], covered[inside].astype(np.int8), -1)).all()
    assert res == SMALL["map.resolution_m"] and len(origin) == 3
    pose = ep.camera_pose()
    assert pose.shape == (4, 4) and np.allclose(pose[:3, :3] @ pose[:3, :3].T, np.eye(3), atol=1e-9)
    depth = ep.depth_image()
    assert depth.shape == (SMALL["camera.height"], SMALL["camera.width"]) and depth.dtype == np.float32
    assert (depth > 0).any() and (depth >= 0).all()
    names, q, qdot = ep.joints()
    assert len(names) == len(q) == len(qdot) and names[:3] == ["base_x", "base_y", "base_yaw"]
    assert ep.view_positions().shape == (ep.n_views, 3) == ep.view_directions().shape
    assert ep.n_views == 100 and not ep.visited().any()
    c = ep.candidates()
    assert len(c["id"]) == ep.n_views and c["position"].shape == (ep.n_views, 3) and (c["gain"] >= 0).all()
    # a ray from the camera towards an occupied cell meets it, or one before it
    cell = np.argwhere(occ == 1)[0][::-1] * res + origin
    cam = pose[:3, 3]
    ent, hit, rear = ep.cast_rays(cam[None, :].copy(), (cell - cam)[None, :])
    assert ent.shape == (1,) and hit.shape == (1, 3) and rear.shape == (1,)
    assert not np.isnan(hit).any() and np.linalg.norm(hit[0] - cam) <= np.linalg.norm(cell - cam) + res
    ep.close()


def test_a_python_loop_of_the_best_rsv_view_is_the_cli_episode_to_the_bit(small, cli, tmp_path):
    sets = [f"--set={k}={v}" for k, v in SMALL.items()]
    cli_out = tmp_path / "cli"
    subprocess.run([cli, "episode", "--robot", "wheeled", "--object", "table", "--method", "focus", "--nbvs", "2",
                    "--threads", "1", "--cache-dir", small["cache_dir"], "--out", str(cli_out), *sets],
                   check=True, capture_output=True)
    ep = focusnbv.Episode(method="focus", **small)
    views = []
    while ep.nbvs_done < ep.nbvs:
        views.append(greedy(ep))
        rec = ep.step(views[-1])
        assert rec["view"] == views[-1]
    result = ep.close()
    assert result["complete"]
    py_out = pathlib.Path(small["out"])
    assert (cli_out / "map.bt").read_bytes() == (py_out / "map.bt").read_bytes()
    a = json.loads((cli_out / "result.json").read_text())
    b = json.loads((py_out / "result.json").read_text())
    assert [s["view"] for s in a["steps"][1:]] == views
    assert without_wall_clock(a) == without_wall_clock(b)
    # the steps' rays and digests are in the comparison: the choice was evaluated once
    assert a["steps"][1]["rays_cast"] == b["steps"][1]["rays_cast"] > 0


def test_step_without_a_view_takes_the_best_and_a_pose_leaves_the_candidates(small):
    ep = focusnbv.Episode(method="no_path", **small)
    best = greedy(ep)
    rec = ep.step()
    assert rec["view"] == best and ep.visited()[best] and ep.visited().sum() == 1
    c = ep.candidates()
    target = c["position"][0] * 0.98
    rec = ep.step(pose=(target, -target / np.linalg.norm(target)))
    assert rec["view"] is None and isinstance(rec["gain"], int) and rec["nbv"] == 2
    assert ep.visited().sum() == 1
    with pytest.raises(ValueError, match="NBV steps are done"):
        ep.step()
    assert ep.close()["complete"]
    with pytest.raises(ValueError, match="has ended"):
        ep.candidates()
    assert len(ep.steps) == 3  # still readable


def test_bad_arguments_name_the_argument_and_what_was_expected(small):
    with pytest.raises(ValueError, match="nope"):
        focusnbv.Episode(**{**small, "robot": "nope"})
    with pytest.raises(TypeError, match="method"):
        focusnbv.Episode(**small, method=42)
    with pytest.raises(ValueError, match="teleport"):
        focusnbv.Episode(**small, method="teleport")
    for bad in ({"map.resolution_m": "fine"}, {"map.resolution_m": float("nan")}, {"map.resolution_m": -1.0},
                {"no.such_key": 1}, {"map.resolution_m": 1e300}):
        with pytest.raises(ValueError):
            focusnbv.Episode(**{**small, "sets": {**SMALL, **bad}})
    with pytest.raises(TypeError, match="sets"):
        focusnbv.Episode(**{**small, "sets": {"map.resolution_m": object()}})
    with pytest.raises(ValueError, match="threads"):
        focusnbv.Episode(**{**small, "threads": 0})
    with pytest.raises(ValueError):
        focusnbv.Episode(**{**small, "object": "no_such_object"})
    ep = focusnbv.Episode(method="no_path", **small)
    for view, err in ((-1, ValueError), (10**6, ValueError), (2**70, ValueError), ("a", TypeError), (1.5, TypeError),
                      (True, TypeError), (np.float64(2.0), TypeError)):
        with pytest.raises(err, match="view"):
            ep.step(view)
    nan, inf = float("nan"), float("inf")
    for pose, err in ((([nan, 0, 0.5], [1, 0, 0]), ValueError), (([0, 0, 0.5], [0, 0, 0]), ValueError),
                      (([1e30, 0, 0.5], [1, 0, 0]), ValueError), (([inf, 0, 0.5], [1, 0, 0]), ValueError),
                      (([0, 0], [1, 0, 0]), ValueError), ("pose", TypeError), (([0, 0, 0.5], [0, 0, inf]), ValueError)):
        with pytest.raises(err):
            ep.step(pose=pose)
        assert ep.running and ep.nbvs_done == 0  # a bad pick changes nothing
    with pytest.raises(ValueError, match="not both"):
        ep.step(0, pose=([0, 0, 0.5], [1, 0, 0]))
    # rays with arbitrary numbers: an error or a defined result, never a hang
    o = np.array([[0.0, 0.0, 0.5]] * 6)
    d = np.array([[1.0, 0, 0], [0, 0, 0], [nan, 0, 0], [inf, 0, 0], [1e300, 1e300, 0], [1, 0, 0]])
    for i in (1, 2, 3):
        with pytest.raises(ValueError, match=f"ray 0"):
            ep.cast_rays(o[i:i + 1], d[i:i + 1])
    ent, hit, _ = ep.cast_rays(o[4:5], d[4:5])  # normalised: a finite ray
    assert np.isfinite(ent).all()
    far = np.array([[1e30, -1e30, 1e30], [3e4, 3e4, 3e4]])
    ent, hit, rear = ep.cast_rays(far, np.array([[1.0, 0, 0], [-1.0, -1.0, -1.0]]))
    assert (ent == 0).all() and np.isnan(hit).all() and not rear.any()
    with pytest.raises(ValueError, match="origins"):
        ep.cast_rays(np.zeros((2, 2)), np.zeros((2, 2)))
    with pytest.raises(ValueError, match="2 origins but 1"):
        ep.cast_rays(np.zeros((2, 3)), np.ones((1, 3)))
    ep.step(np.int64(0))  # numpy's integers are ids
    with pytest.raises(ValueError, match="visited"):
        ep.step(0)
    ep.close()
    # numpy's numbers as settings
    ep = focusnbv.Episode(**{**small, "nbvs": None, "sets": {**SMALL, "nbvs": np.int64(1), "map.resolution_m": np.float32(0.06)}})
    assert ep.nbvs == 1
    ep.close()


def test_a_focus_policy_is_asked_when_the_focus_point_is_due(small):
    calls = []

    def toward_the_centre(state):
        assert isinstance(state, focusnbv.FocusState)
        assert state.occupancy.shape == state.log_odds.shape and state.occupancy.dtype == np.int8
        calls.append((state.nbv, tuple(state.camera)))
        return (0.0, 0.0, 0.5)

    ep = focusnbv.Episode(method=toward_the_centre, **small)
    assert ep.method.startswith("python:") and ep.method.endswith("toward_the_centre")
    ep.step()
    assert len(calls) >= 1 and calls[0][0] == 1
    assert ep.steps[1]["focus_points"] == len(calls)
    ep.step()
    assert calls[-1][0] == 2 and ep.steps[2]["focus_points"] == len(calls) - ep.steps[1]["focus_points"]
    assert ep.close()["complete"]


def test_a_policy_that_raises_ends_the_episode_with_its_exception(small):
    def broken(state):
        raise ZeroDivisionError("the policy's own error")

    ep = focusnbv.Episode(method=broken, **small)
    with pytest.raises(ZeroDivisionError, match="the policy's own error") as e:
        ep.step()
    assert any(tb.name == "broken" for tb in e.traceback)
    assert not ep.running and len(ep.steps) == 1
    out = pathlib.Path(small["out"])
    r = json.loads((out / "result.json").read_text())
    assert r["complete"] is False and len(r["steps"]) == 1 and (out / "map.bt").exists()

    for bad_point in ("centre", (0.0, float("nan"), 0.5), (1, 2)):
        ep = focusnbv.Episode(method=lambda s, p=bad_point: p, **{**small, "out": str(out) + "-bad"})
        with pytest.raises((TypeError, ValueError)):
            ep.step()
        assert not ep.running


def test_run_with_a_planner_and_save(small, tmp_path):
    rng = np.random.default_rng(0)
    seen = []

    def random_view(ep):
        free = np.flatnonzero(~ep.visited())
        seen.append(len(free))
        return int(rng.choice(free))

    ep = focusnbv.Episode(method="no_path", **small)
    result = ep.run(random_view)
    assert result["complete"] and len(result["steps"]) == 3 and seen == [100, 99]
    saved = pathlib.Path(ep.save(tmp_path / "saved"))
    for name in ("result.json", "steps.csv", "map.bt", "episode.mcap"):
        assert (saved / name).stat().st_size > 0, name

    def stops(ep):
        if ep.nbvs_done == 1:
            raise KeyError("planner stopped")
        return None

    ep = focusnbv.Episode(method="no_path", **{**small, "out": str(tmp_path / "stopped")})
    with pytest.raises(KeyError, match="planner stopped"):
        ep.run(stops)
    r = json.loads((tmp_path / "stopped" / "result.json").read_text())
    assert not ep.running and len(r["steps"]) == 2 and r["complete"] is False


CTRL_C = textwrap.dedent("""
    import signal, sys, time, focusnbv

    # Python leaves SIGINT ignored when it starts ignored (a job started with & from a
    # non-interactive shell, as CI may start the suite): install the handler a terminal gives it
    signal.signal(signal.SIGINT, signal.default_int_handler)

    def centre(state):
        # called as the segment starts, inside step(): the robot is about to move
        print("moving", flush=True)
        return (0.0, 0.0, 0.5)

    ep = focusnbv.Episode(robot="wheeled", object="table", method=centre, nbvs=3, threads=1,
                          sets={sets!r}, cache_dir={cache!r}, out={out!r})
    try:
        while True:
            ep.step()
    except KeyboardInterrupt:
        print("interrupted", time.monotonic(), len(ep.steps), ep.running, flush=True)
""")


def test_ctrl_c_stops_a_moving_episode_within_a_second(cache_dir, tmp_path):
    import time

    # a slow motion: the full-size image, so that the step is still moving when the signal comes
    sets = {**SMALL, "camera.width": 640, "camera.height": 480, "motion.time_limit_s": 600}
    script = CTRL_C.format(sets=sets, cache=cache_dir, out=str(tmp_path / "ep"))
    p = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "moving"
    time.sleep(0.3)
    sent = time.monotonic()
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=30)
    assert p.returncode == 0, err
    words = out.split()
    assert words[0] == "interrupted", out + err
    assert float(words[1]) - sent < 1.0, f"took {float(words[1]) - sent:.2f} s"
    assert words[3] == "False"  # ended, its steps readable
    r = json.loads((tmp_path / "ep" / "result.json").read_text())
    assert r["complete"] is False and len(r["steps"]) == int(words[2]) >= 1


FORKED = textwrap.dedent("""
    import multiprocessing as mp, focusnbv
    kw = dict(robot="wheeled", object="table", nbvs=1, threads=1, sets={sets!r}, cache_dir={cache!r})

    def child(q, parents):
        try:
            focusnbv.Episode(out={out!r} + "-child", **kw)
            q.put("made")
        except RuntimeError as e:
            q.put(str(e))
        try:
            parents.step()
            q.put("stepped")
        except RuntimeError as e:
            q.put(str(e))

    if __name__ == "__main__":
        parents = focusnbv.Episode(out={out!r}, **kw)
        q = mp.get_context("fork").Queue()
        p = mp.get_context("fork").Process(target=child, args=(q, parents))
        p.start()
        print(q.get(timeout=60))
        print(q.get(timeout=60))
        p.join(timeout=60)
        print("child exit", p.exitcode)
        parents.step()
        print("parent stepped", parents.close()["complete"])
""")


def test_a_fork_after_rendering_is_an_error_not_a_hang(cache_dir, tmp_path):
    script = tmp_path / "forked.py"
    script.write_text(FORKED.format(sets=SMALL, cache=cache_dir, out=str(tmp_path / "ep")))
    out = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=120)
    lines = out.stdout.splitlines()
    assert len(lines) == 4, out.stdout + out.stderr
    assert "spawn" in lines[0] and "fork" in lines[0]  # a new episode in the child
    assert "cannot cross a fork" in lines[1]  # the parent's episode in the child
    assert lines[2] == "child exit 0" and lines[3] == "parent stepped True"


def test_a_rust_panic_is_a_python_exception_not_an_abort():
    from focusnbv import _focusnbv

    with pytest.raises(BaseException, match="deliberate") as e:
        _focusnbv._panic("a deliberate panic")
    assert type(e.value).__name__ == "PanicException"
    assert focusnbv.methods()  # the interpreter and the module go on


def test_rays_with_arbitrary_numbers_are_errors_or_results(small):
    """2000 rays whose coordinates mix the ordinary with NaN, infinities,
    zeros and huge or tiny values: each ray an error naming it, or a result."""
    ep = focusnbv.Episode(method="no_path", **small)
    rng = np.random.default_rng(1)
    pool = np.array([0.0, -0.0, 1.0, -3.0, 0.5, 1e-300, -1e-320, 1e300, -1e308, 3.3e4, float("nan"), float("inf"),
                     -float("inf")])
    ok = bad = 0
    for _ in range(2000):
        o = rng.choice(pool, 3) if rng.random() < 0.5 else rng.normal(0, 2, 3)
        d = rng.choice(pool, 3) if rng.random() < 0.5 else rng.normal(0, 1, 3)
        try:
            ent, hit, rear = ep.cast_rays(o[None, :], d[None, :])
        except ValueError as e:
            assert "ray 0" in str(e)
            bad += 1
            continue
        assert ent.shape == (1,) and np.isfinite(ent).all() and ent[0] >= 0
        assert np.isnan(hit).all() or np.isfinite(hit).all()
        ok += 1
    assert ok > 500 and bad > 100, (ok, bad)
    ep.close()
