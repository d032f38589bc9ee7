"""The tutorial's scripts (examples/python, docs/python.md) run, in their
small configuration, and say what they measured."""

import pathlib
import subprocess
import sys

import pytest

EXAMPLES = pathlib.Path(__file__).resolve().parents[2] / "examples" / "python"


@pytest.mark.parametrize(
    "script, expect",
    [
        ("greedy.py", "coverage after NBV 1"),
        ("focus_policy.py", "python:__main__:nearest_frontier"),
        ("gym_loop.py", "two environments: returns"),
        ("compare_policies.py", "gain_per_metre"),
    ],
)
def test_the_tutorial_scripts_run(script, expect, tmp_path):
    out = subprocess.run([sys.executable, str(EXAMPLES / script), "--quick", "--objects", "table",
                          "--out", str(tmp_path)], capture_output=True, text=True, timeout=600, cwd=EXAMPLES)
    assert out.returncode == 0, out.stderr
    assert expect in out.stdout, out.stdout
