"""A campaign runs a Python method (python:MODULE:NAME) beside a built-in one,
and the report compares them, as it does the built-in methods."""

import json
import os
import pathlib
import subprocess
import sys

from conftest import SMALL

POLICIES = '''
import numpy as np
import focusnbv

def nearest(ep):
    """The view of most RSV gain per metre (a planner)."""
    c = ep.candidates()
    d = np.linalg.norm(c["position"] - ep.camera_pose()[:3, 3], axis=1)
    return int(c["id"][np.argmax(c["gain"] / (0.5 + d))])

greedy = focusnbv.Policy(planner=nearest)

def centre(state):
    """A focus policy: the search space's centre."""
    return (0.0, 0.0, 0.5)
'''


def test_a_campaign_runs_python_methods_and_reports_them(cli, cache_dir, tmp_path):
    (tmp_path / "policies.py").write_text(POLICIES)
    sets = [f"{k}={v}" for k, v in SMALL.items()] + ["nbvs=2"]
    (tmp_path / "spec.toml").write_text(
        'objects = ["table"]\nmethods = ["python:policies:greedy", "python:policies:centre", "no_path"]\n'
        f"sets = {json.dumps(sets)}\n"
    )
    env = {**os.environ, "FOCUSNBV_PYTHON": sys.executable, "FOCUSNBV_CACHE_DIR": cache_dir}
    out = tmp_path / "campaign"
    r = subprocess.run([cli, "campaign", "spec.toml", "--out", str(out), "--jobs", "2"], cwd=tmp_path, env=env,
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    results = [json.loads(p.read_text()) for p in out.glob("runs/**/result.json")]
    assert sorted(x["method"] for x in results) == ["no_path", "python:policies:centre", "python:policies:greedy"]
    assert all(x["complete"] and len(x["steps"]) == 3 for x in results)
    centre = next(x for x in results if x["method"] == "python:policies:centre")
    assert sum(s["focus_points"] for s in centre["steps"]) >= 2
    r = subprocess.run([cli, "report", str(out), "--out", str(tmp_path / "report")], capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    text = "\n".join(p.read_text() for p in pathlib.Path(tmp_path / "report").glob("*.md"))
    assert "python:policies:greedy" in text and "python:policies:centre" in text


def test_python_m_focusnbv_episode_names_bad_methods(tmp_path):
    r = subprocess.run([sys.executable, "-m", "focusnbv", "episode", "--robot", "wheeled", "--object", "table",
                        "--method", "python:no_such_module:f", "--out", str(tmp_path / "x")],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 1 and "no_such_module" in r.stderr
