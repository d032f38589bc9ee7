"""What the Python tests share: small settings (episodes of a few seconds,
as tests/common/mod.rs's SMALL; examples/python/_common.py holds them), one
ground-truth cache, the CLI's binary."""

import os
import pathlib
import sys

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]

# the tests' small settings are the tutorial scripts' --quick ones
sys.path.insert(0, str(REPO / "examples" / "python"))
from _common import QUICK as SMALL  # noqa: E402


@pytest.fixture(scope="session")
def cache_dir(tmp_path_factory):
    return str(tmp_path_factory.mktemp("gt-cache"))


@pytest.fixture(scope="session")
def cli():
    """The CLI's release binary (`cargo build --release` made it)."""
    path = pathlib.Path(os.environ.get("FOCUSNBV_BIN", REPO / "target" / "release" / "focusnbv"))
    if not path.exists():
        pytest.fail(f"{path} is missing: run `cargo build --release` (make test does)")
    return str(path)


@pytest.fixture
def small(cache_dir, tmp_path):
    """Keyword arguments of a small episode of the table (2 NBVs, one thread)."""
    return dict(robot="wheeled", object="table", nbvs=2, sets=dict(SMALL), threads=1, cache_dir=cache_dir,
                out=str(tmp_path / "ep"))
