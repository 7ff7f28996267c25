"""The package's version and types as a user's tools see them: ``fescycle.__version__``,
mypy's stubtest on the native module's stub, and mypy on a user's script."""

from __future__ import annotations

import re
import subprocess
import sys
from importlib.metadata import version

import pytest

import fescycle
from fescycle import _native

from conftest import REPO


def _cargo_version() -> str:
    text = (REPO / "Cargo.toml").read_text()
    m = re.search(r"\[workspace\.package\][^\[]*?\nversion = \"([^\"]+)\"", text)
    assert m, "no version in the workspace's Cargo.toml"
    return m.group(1)


def test_the_version_is_the_crates():
    assert fescycle.__version__ == version("fescycle") == _native.__version__ == _cargo_version()
    assert "__version__" in fescycle.__all__


def test_stubtest_finds_the_native_stub_true(tmp_path, mypy_ini):
    # Run outside the repo, so that `fescycle` is the installed wheel (with its _native.pyi).
    p = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "fescycle._native", "--mypy-config-file", str(mypy_ini)],
        cwd=tmp_path,
        capture_output=True,
        text=True,
    )
    assert p.returncode == 0 and "Success: no issues found" in p.stdout, p.stdout + p.stderr


@pytest.fixture(scope="module")
def mypy_ini(tmp_path_factory):
    """A mypy configuration whose cache both mypy runs share (typeshed is read once)."""
    d = tmp_path_factory.mktemp("mypy")
    ini = d / "mypy.ini"
    ini.write_text(f"[mypy]\ncache_dir = {d / 'cache'}\n")
    return ini


USER_SCRIPT = '''
import fescycle
from fescycle import _native

r = fescycle.run("ch4.5.2", stop_time=1.0)
reveal_type(r.data)
reveal_type(r.summary["status"])
reveal_type(r.summary["metrics"])
reveal_type(r.summary.get("terminated_by"))
reveal_type(r.metrics)
reveal_type(fescycle.__version__)
env = _native.VecEnv("ch4.5.2", 2, ["muscle_right.pulse_width"], ["bike.crank_speed"], steps_per_action=10)
reveal_type(env.step([0.0, 0.0]))
plan = _native.SweepPlan("ch5.4", check=False)
_native.VecEnv("ch4.5.2")
r.summary["no_such_key"]
'''


def test_a_users_script_sees_the_types(tmp_path, mypy_ini):
    script = tmp_path / "script.py"
    script.write_text(USER_SCRIPT)
    p = subprocess.run(
        [sys.executable, "-m", "mypy", "--config-file", str(mypy_ini), str(script)],
        cwd=tmp_path,
        capture_output=True,
        text=True,
    )
    revealed = re.findall(r"script\.py:(\d+): note: Revealed type is \"(.*)\"", p.stdout)
    assert [t for _, t in revealed] == [
        "pandas.core.frame.DataFrame",
        "str",
        "dict[str, Any]",
        "TypedDict(fescycle._api.TerminatedBy, {'instance': str, 'time': float}) | None",
        "dict[str, Any]",
        "str",
        "tuple[list[float], list[bool]]",
    ], p.stdout
    errors = re.findall(r"script\.py:(\d+): error: (.*)", p.stdout)
    lines = USER_SCRIPT.splitlines()
    # the two mistakes of the script, and nothing else
    assert [lines[int(n) - 1] for n, _ in errors] == ['_native.VecEnv("ch4.5.2")', 'r.summary["no_such_key"]'], p.stdout
    assert "Missing positional arguments" in errors[0][1] and "no_such_key" in errors[1][1], p.stdout
