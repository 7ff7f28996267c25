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


def _clients(client) -> int:
    """The clients the scheduler has now."""
    return client.run_on_scheduler(lambda dask_scheduler: len(dask_scheduler.clients))


def _settles_at(client, n: int) -> bool:
    deadline = time.time() + 10
    while _clients(client) != n and time.time() < deadline:
        time.sleep(0.05)
    return _clients(client) == n


def test_every_function_takes_an_address_and_closes_the_client_it_opened(client):
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.optimize import minimize

    from fescycle.pymoo import FescycleProblem

    address = client.scheduler.address
    before = _clients(client)
    table = fd.sweep("ch5.4", address)
    assert len(table) == 58 and _settles_at(client, before), "the sweep's own client is closed"
    problem = fescycle.Problem("ch6.3-nsga2")
    xs = [[v[1] for v in problem.variables], [v[2] for v in problem.variables]]
    assert fd.evaluate_population("ch6.3-nsga2", xs, address) == problem.evaluate(xs)
    assert _settles_at(client, before)
    with FescycleProblem("ch6.3-nsga2", address) as p:
        assert _clients(client) == before + 1, "the problem keeps one client for all its populations"
        minimize(p, NSGA2(pop_size=4, n_offsprings=4), ("n_gen", 2), seed=1, verbose=False)
        assert len(p.evaluations) == 8
    assert _settles_at(client, before), "leaving the with block closes the problem's client"
    # a Client given is used, not closed
    fd.sweep("ch5.4", client)
    assert client.status == "running"


@pytest.mark.parametrize("address", ["not-an-address", "tcp://host:port", "foo://10.0.0.5:8786"])
def test_a_malformed_address_is_one_clear_error(address):
    from fescycle.pymoo import FescycleProblem

    calls = [
        lambda: fd.sweep("ch5.4", address),
        lambda: fd.evaluate_population("ch6.3-nsga2", [[0.0] * 11], address),
        lambda: FescycleProblem("ch6.3-nsga2", address),
    ]
    for call in calls:
        with pytest.raises(FescycleError, match=f"scheduler address '{address}' is not an address such as 'tcp://10.0.0.5:8786'"):
            call()
    with pytest.raises(FescycleError, match=r"cannot reach the Dask scheduler at tcp://127\.0\.0\.1:9 within 1 s"):
        FescycleProblem("ch6.3-nsga2", "tcp://127.0.0.1:9", timeout=1)


def test_sweep_and_problem_progress_report_and_turn_off(client, capsys):
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.optimize import minimize

    from fescycle.pymoo import FescycleProblem

    fd.sweep("ch5.4", client, progress=True)
    err = capsys.readouterr().err
    assert "sweep ch5.4" in err and "58/58" in err, err
    for c in (client, None):  # on the cluster, and in this process
        with FescycleProblem("ch6.3-nsga2", c, progress=True) as p:
            minimize(p, NSGA2(pop_size=4, n_offsprings=4), ("n_gen", 2), seed=1, verbose=False)
        err = capsys.readouterr().err
        assert "ch6.3-nsga2 evaluations" in err and "8/8" in err, err
    fd.sweep("ch5.4", client, progress=False)
    with FescycleProblem("ch6.3-nsga2", client) as p:  # default: not interactive here
        minimize(p, NSGA2(pop_size=4, n_offsprings=4), ("n_gen", 1), seed=1, verbose=False)
    fd.evaluate_population("ch6.3-nsga2", [[v[1] for v in p.native.variables]], client, progress=False)
    assert capsys.readouterr().err == ""


def test_cells_guarded_for_spreadsheets_read_back_as_given():
    import pandas as pd

    raw = pd.DataFrame(
        {"point": ["0"], "p.label": ["'=HYPERLINK(1)"], "status": ["failed"], "error": ["'-x failed"], "m": ["-1.5"]}, dtype=str
    )
    t = fd._typed(raw)
    assert t["p.label"][0] == "=HYPERLINK(1)" and t["error"][0] == "-x failed" and t["m"][0] == -1.5
