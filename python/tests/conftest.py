"""Fixtures of the Python package's tests: the installed `fescycle` wheel (never the source
folder), the `fescycle` command line built beside it (for like-for-like comparisons), and a
LocalCluster of 2 single-threaded worker processes shared by the Dask tests."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
DATA = Path(__file__).resolve().parent / "data"


@pytest.fixture(scope="session")
def fescycle_bin() -> Path:
    exe = Path(os.environ.get("FESCYCLE_BIN") or REPO / "target" / "release" / "fescycle")
    if not exe.is_file():
        pytest.fail(f"the fescycle command line is not built at {exe} (cargo xtask package builds it)")
    return exe


@pytest.fixture(scope="session")
def cli(fescycle_bin):
    """Run `fescycle ARGS...`; returns the completed process (fails the test on error)."""

    def run(*args: str) -> subprocess.CompletedProcess:
        p = subprocess.run([str(fescycle_bin), *args], capture_output=True, text=True)
        assert p.returncode == 0, f"fescycle {' '.join(args)} failed:\n{p.stderr}"
        return p

    return run


@pytest.fixture(scope="module")
def client():
    from distributed import Client, LocalCluster

    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    c = Client(cluster)
    yield c
    c.close()
    cluster.close()


def read_table(path: Path) -> tuple[list, dict]:
    """A sweep table as (header, point -> cells without wall_time_s)."""
    import csv

    rows = list(csv.reader(open(path, newline="")))
    header = rows[0]
    w = header.index("wall_time_s")
    return header, {int(r[0]): [c for i, c in enumerate(r) if i != w] for r in rows[1:]}
