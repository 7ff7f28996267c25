"""The Dask driver and the pymoo problem on a LocalCluster of 2 worker processes."""

from __future__ import annotations

import os
import signal
import threading
import time

import numpy as np
import pytest

import fescycle
import fescycle.dask as fd
from fescycle import FescycleError

from conftest import DATA, read_table

SWEEP200 = DATA / "sweep200.toml"


def test_a_200_point_sweep_gives_the_rows_fescycle_sweep_gives(client, cli, tmp_path):
    table = fd.sweep(SWEEP200, client, out=tmp_path / "dask.csv", chunk_size=7)
    cli("sweep", str(SWEEP200), "--jobs", "2", "--out", str(tmp_path / "cli"))
    h1, dask_rows = read_table(tmp_path / "dask.csv")
    h2, cli_rows = read_table(tmp_path / "cli" / "sweep.csv")
    assert h1 == h2
    assert len(dask_rows) == 200 and dask_rows == cli_rows
    # the returned table is that file, sorted by point, numbers as numbers
    assert list(table["point"]) == list(range(200))
    assert table["cadence_rmse_rpm"].dtype.kind == "f"
    # a rerun with the same out runs nothing and returns the same table
    t0 = time.perf_counter()
    again = fd.sweep(SWEEP200, client, out=tmp_path / "dask.csv")
    assert again.drop(columns="wall_time_s").equals(table.drop(columns="wall_time_s"))
    assert len(read_table(tmp_path / "dask.csv")[1]) == 200
    assert time.perf_counter() - t0 < 60  # a hang guard, not a timing claim


def test_a_killed_worker_does_not_lose_the_sweep(client, cli, tmp_path):
    out = tmp_path / "dask.csv"
    pids = client.run(os.getpid)  # worker address -> pid
    killed = {}

    def kill_one_once_rows_arrive():
        deadline = time.time() + 120
        while time.time() < deadline:
            if out.is_file() and out.read_text().count("\n") > 10:
                addr, pid = sorted(pids.items())[0]
                killed["rows_then"] = out.read_text().count("\n") - 1
                os.kill(pid, signal.SIGKILL)
                killed["pid"] = pid
                return
            time.sleep(0.02)

    t = threading.Thread(target=kill_one_once_rows_arrive)
    t.start()
    table = fd.sweep("scale-out", client, out=out, chunk_size=10)
    t.join()
    assert "pid" in killed, "the worker was not killed"
    assert killed["rows_then"] < 800, "the kill came after the sweep had finished"
    cli("sweep", "scale-out", "--jobs", "2", "--out", str(tmp_path / "cli"))
    _, dask_rows = read_table(out)
    _, cli_rows = read_table(tmp_path / "cli" / "sweep.csv")
    assert len(table) == 800 and dask_rows == cli_rows
    # the nanny restarted the worker: the cluster is whole again
    client.wait_for_workers(2, timeout=60)
    assert killed["pid"] not in client.run(os.getpid).values()


def test_a_sweep_resumes_only_its_own_table(client, tmp_path):
    out = tmp_path / "t.csv"
    fd.sweep(SWEEP200, client, out=out)
    other = tmp_path / "other.toml"
    other.write_text(SWEEP200.read_text().replace("step = 0.1", "step = 0.2"))
    with pytest.raises(FescycleError, match="written by a different sweep"):
        fd.sweep(other, client, out=out)


def test_bad_input_is_refused_before_work_starts(client, tmp_path):
    with pytest.raises(FescycleError, match=r"cannot reach the Dask scheduler at tcp://127\.0\.0\.1:9 within 2 s"):
        fd.sweep(SWEEP200, "tcp://127.0.0.1:9", timeout=2)
    with pytest.raises(FescycleError, match="not a sweep experiment"):
        fd.sweep("ch6.3-nsga2", client)
    bad = tmp_path / "bad.toml"
    bad.write_text(SWEEP200.read_text().replace('"bike.gear_ratio"', '"bike.gear_ration"'))
    with pytest.raises(FescycleError, match="unknown variable 'gear_ration' of instance 'bike'"):
        fd.sweep(bad, client)
    bad.write_text(SWEEP200.read_text().replace('"bike.gear_ratio"', '"bicycle.gear_ratio"'))
    with pytest.raises(FescycleError, match="bicycle"):
        fd.sweep(bad, client)
    with pytest.raises(FescycleError, match="scheduler must be an address"):
        fd.sweep(SWEEP200, 8786)


def test_pymoo_nsga2_runs_a_small_budget_through_dask(client):
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.indicators.hv import HV
    from pymoo.optimize import minimize

    from fescycle.pymoo import FescycleProblem

    problem = FescycleProblem("ch6.3-nsga2", client)
    assert problem.n_var == 11 and problem.n_obj == 2 and problem.n_ieq_constr == 2
    minimize(problem, NSGA2(pop_size=8, n_offsprings=8), ("n_gen", 3), seed=1, verbose=False)
    assert len(problem.evaluations) == 24
    # a candidate evaluated on the cluster gives what this process gives
    x, f, g, err = problem.evaluations[0]
    local = fescycle.Problem("ch6.3-nsga2").evaluate([x])[0]
    assert local[0] == f and local[2] == err
    feasible = problem.feasible_objectives()
    ref = np.array(problem.reference_point)
    expected = HV(ref_point=ref)(np.array(feasible)) if feasible else 0.0
    assert problem.hypervolume() == pytest.approx(expected, rel=1e-12)
