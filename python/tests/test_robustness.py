"""What the package accepts from its callers (issue 23): one writer per output folder, many
overrides answered at once, values clipped and numbers named as written in messages, a bad
``jobs``, spreadsheet-safe ids, closed environments, and a vector environment too big for the
process refused with an exception instead of an abort."""

from __future__ import annotations

import os
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

import fescycle
from fescycle import FescycleError


def test_concurrent_runs_into_one_out_dir_each_complete_or_raise(tmp_path):
    out = tmp_path / "same"
    results: list = []

    def one():
        try:
            r = fescycle.run("ch4.5.2", stop_time=2.0, out_dir=out)
            results.append(len(r.data))
        except FescycleError as e:
            results.append(str(e))

    threads = [threading.Thread(target=one) for _ in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(results) == 8
    rows = [r for r in results if isinstance(r, int)]
    refused = [r for r in results if isinstance(r, str)]
    assert rows, f"no run completed: {results}"
    assert all(n == 401 for n in rows), f"a run returned a truncated table: {rows}"
    for e in refused:
        assert f"{out}: another fescycle run is writing into this output folder" in e, e
    # free again afterwards
    assert len(fescycle.run("ch4.5.2", stop_time=2.0, out_dir=out).data) == 401


def test_a_million_unknown_overrides_name_the_first_at_once():
    # The first code took 0.83 s for 16k (a pass over the list per override), hours for these;
    # each name is checked against the models as it is read (system::Catalogue), so the
    # first is the error before the rest are parsed (about 0.8 s, all of it Python's
    # keyword arguments). The bound is a hang guard, not a timing claim.
    overrides = {f"bike.nope{k}": 1.0 for k in range(1_000_000)}
    t0 = time.perf_counter()
    with pytest.raises(FescycleError, match=r"key `bike.nope0`: unknown variable 'nope0' of instance 'bike'"):
        fescycle.validate("ch4.5.2", **overrides)
    with pytest.raises(FescycleError, match=r"key `bike.nope0`: unknown variable 'nope0' of instance 'bike'"):
        fescycle.run("ch4.5.2", stop_time=0.1, **overrides)
    dt = time.perf_counter() - t0
    assert dt < 20.0, f"{dt:.1f} s"


def test_values_in_messages_are_clipped_and_numbers_named_as_written():
    huge = "x" * (10 << 20)
    with pytest.raises(FescycleError) as e:
        fescycle.validate("ch4.5.2", bike__gear_ratio=huge)
    text = str(e.value)
    assert len(text) < 1000 and "x" * 60 + "..." in text, text[:300]
    with pytest.raises(FescycleError, match=r"1e309 is out of range of a 64-bit float"):
        fescycle.validate("ch4.5.2", bike__gear_ratio="1e309")
    with pytest.raises(FescycleError) as e:
        fescycle.validate("ch4.5.2", bike__gear_ratio=10 ** 400)
    assert len(str(e.value)) < 1000, len(str(e.value))


@pytest.mark.parametrize("jobs", [-1, 0, 2 ** 70, 1.5, "2", True])
def test_a_bad_jobs_is_a_fescycle_error(tmp_path, jobs):
    with pytest.raises(FescycleError, match=r"jobs = .*: give 1 to \d+ worker threads"):
        fescycle.batch("ch4.5.2", [{"bike.gear_ratio": 0.8}], tmp_path / "out.csv", jobs=jobs, progress=False)


def test_ids_that_look_like_formulas_are_guarded_in_the_file_and_given_back_as_they_were(tmp_path):
    out = tmp_path / "t.csv"
    sets = [{"id": "=cmd|'/c calc'!A1", "bike.gear_ratio": 0.8}, {"id": "+1", "bike.gear_ratio": 0.9}, {"id": "'x", "bike.gear_ratio": 0.9}]
    t = fescycle.batch("ch4.5.2", sets, out, jobs=1, progress=False)
    assert list(t["id"]) == ["=cmd|'/c calc'!A1", "+1", "'x"]
    assert list(t["status"]) == ["ok"] * 3
    import csv

    cells = [r[0] for r in list(csv.reader(open(out, newline="")))[1:]]
    assert sorted(cells) == sorted(["'=cmd|'/c calc'!A1", "+1", "''x"]), cells  # +1 is a number


def _gym():
    return pytest.importorskip("gymnasium"), pytest.importorskip("fescycle.gym")


def test_closed_environments_refuse_step_and_reset():
    _, fg = _gym()
    import numpy as np

    env = fg.FesCyclingEnv(episode_seconds=1.0)
    env.reset(seed=0)
    env.close()
    for call in (lambda: env.step(np.zeros(2, dtype=np.float32)), lambda: env.reset(seed=0)):
        with pytest.raises(FescycleError, match="the environment is closed"):
            call()
    venv = fg.FesCyclingVectorEnv(2, episode_seconds=1.0)
    venv.reset(seed=0)
    venv.close()
    for call in (lambda: venv.step(np.zeros((2, 2), dtype=np.float32)), lambda: venv.reset(seed=0)):
        with pytest.raises(FescycleError, match="the environment is closed"):
            call()


def test_a_vector_env_too_big_for_the_process_is_an_exception_not_an_abort(tmp_path):
    _gym()
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    script = (
        "import resource, fescycle, fescycle.gym\n"
        "resource.setrlimit(resource.RLIMIT_AS, (4 << 30, 4 << 30))\n"
        "try:\n"
        "    fescycle.gym.FesCyclingVectorEnv(10000).reset(seed=0)\n"
        "    print('built')\n"
        "except fescycle.FescycleError as e:\n"
        "    print('refused:', e)\n"
    )
    p = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, env={**os.environ, "TMPDIR": str(tmp)}, timeout=600)
    assert p.returncode == 0, f"the process died ({p.returncode}): {p.stderr[-2000:]}"
    assert p.stdout.startswith("refused: n = 10000 systems need about"), p.stdout + p.stderr[-2000:]
    assert "use fewer systems" in p.stdout
    assert list(tmp.iterdir()) == [], f"temporary folders left: {list(tmp.iterdir())}"
