"""Sweeps and optimisation populations on a dask.distributed cluster.

The driver splits the work into chunks of points, sends each chunk to a worker as one task,
and writes one results table as the chunks come back. A worker process evaluates its chunks
one point after the other on a system it builds once (the FMUs unpacked and instantiated
once per process, then ``fmi2Reset`` and new parameter values per point), so give each worker
process one thread: ``LocalCluster(n_workers=N, threads_per_worker=1)``, ``dask worker
--nthreads 1 --nworkers N``, or ``dask-jobqueue``'s ``processes=N`` with ``cores=N``.

**Workers need the package.** Every worker imports ``fescycle`` and needs the same version
as the client: ``pip install`` the same wheel on every node (a shared environment on a
cluster), or let Dask install it when a worker starts with its ``PipInstall`` worker plugin::

    from distributed.diagnostics.plugin import PipInstall
    client.register_plugin(PipInstall(packages=["/shared/wheels/fescycle-0.1.0-cp39-abi3-manylinux_2_34_x86_64.whl"]))

Shipped experiments and scenarios are named (``"ch5.4"``) and every worker reads its own
packaged copy; an experiment or scenario file of your own must be readable at the same path
on every worker (a shared file system, as on SLURM clusters).

**Dead workers.** When a worker process dies (out of memory, killed, a node lost), the
scheduler gives its unfinished chunks to another worker (up to
``distributed.scheduler.allowed-failures`` times, default 3); a chunk whose task raised is
retried ``retries`` times. Each finished chunk's rows are written and flushed at once, and a
rerun with the same ``out`` evaluates only the points not in the table yet.

A point that fails (an FMU error at an unreachable crank position, say) is a row with status
``failed`` and its message, never a failed task: the failure is deterministic.

**Clients.** Every function takes a ``distributed.Client``, a scheduler's address (a client
connected for the call and closed after it) or None (the default client): :func:`connected`
turns each into a client and names a bad or silent address in one :class:`FescycleError`.
Long calls show a progress bar when the session is interactive (``progress=False``: none).
"""

from __future__ import annotations

import csv
import math
import os
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Any, Iterator, Optional, Sequence, Union

if TYPE_CHECKING:  # imported where needed: the worker tasks never need pandas or a client
    import pandas as pd
    from distributed import Client

from . import _native, _progress
from ._native import FescycleError

PathLike = Union[str, "os.PathLike[str]"]

#: The Dask configuration recommended for workers that run fescycle tasks. A task spends its
#: time in Rust with the GIL released; Dask's statistical profiler, which samples every task
#: thread's Python stack every 10 ms, then only takes CPU from the simulations (about 5 % on
#: a 2-core machine). Set it before the workers start: ``with dask.config.set(WORKER_CONFIG):
#: LocalCluster(...)``, or in the workers' ``distributed.yaml`` / environment
#: (``DASK_DISTRIBUTED__WORKER__PROFILE__ENABLED=False``).
WORKER_CONFIG = {"distributed.worker.profile.enabled": False}

# Per worker process: the sweep plans and problems built so far (one system each, reused).
_CACHE: dict = {}


def _cached(kind: str, key: tuple, make):
    k = (kind,) + key
    obj = _CACHE.get(k)
    if obj is None:
        obj = _CACHE[k] = make()
    return obj


def _sweep_chunk(indices: Sequence[int], experiment: str, fmu_dir: Optional[str]) -> list:
    """A Dask task: the table rows of these points (run on a worker)."""
    plan = _cached("sweep", (experiment, fmu_dir), lambda: _native.SweepPlan(experiment, fmu_dir, check=False))
    return plan.evaluate(list(indices))


def _problem_chunk(chunk: tuple, experiment: str, fmu_dir: Optional[str], stop_time: Optional[float]) -> tuple:
    """A Dask task: the chunk's start and the (objectives, constraint metrics, error) of its
    candidates (``chunk``: start, candidates)."""
    start, xs = chunk
    problem = _cached("problem", (experiment, fmu_dir, stop_time), lambda: _native.Problem(experiment, fmu_dir, stop_time, check=False))
    return start, problem.evaluate(xs)


@contextmanager
def connected(scheduler: Any = None, timeout: float = 10.0) -> Iterator[Client]:
    """The ``distributed.Client`` to run on, as a context manager: ``scheduler`` itself if it
    is one, a new client connected to the address ``scheduler`` (``"tcp://10.0.0.5:8786"``;
    closed again on leaving the block), or the current default client (None). A malformed
    address, or one that does not answer within ``timeout`` seconds, raises
    :class:`FescycleError` naming it; so does no client at all. ``sweep``,
    ``evaluate_population`` and ``FescycleProblem`` all take their client through here::

        with fescycle.dask.connected("tcp://10.0.0.5:8786") as client:
            client.register_plugin(...)
    """
    try:
        from distributed import Client, get_client
    except ImportError:
        raise FescycleError("the Dask driver needs dask.distributed: pip install 'fescycle[dask]' (or the wheel with [dask])") from None
    if isinstance(scheduler, Client):
        yield scheduler
        return
    if scheduler is None:
        try:
            client = get_client()
        except ValueError:
            raise FescycleError(
                "no Dask client: pass scheduler='tcp://host:8786' (a running scheduler), a distributed.Client, "
                "or create one first, e.g. Client(LocalCluster(n_workers=2, threads_per_worker=1))"
            ) from None
        yield client
        return
    if not isinstance(scheduler, str):
        raise FescycleError(f"scheduler must be an address such as 'tcp://host:8786' or a distributed.Client, not {type(scheduler).__name__}")
    from distributed.comm.addressing import get_address_host_port, parse_address

    try:  # before a Client is made: one that fails to start complains again when collected
        if parse_address(scheduler)[0] != "inproc":
            get_address_host_port(scheduler)
    except ValueError as e:
        raise FescycleError(f"scheduler address {scheduler!r} is not an address such as 'tcp://10.0.0.5:8786': {e}") from None
    try:
        client = Client(scheduler, timeout=timeout, set_as_default=False)
    except (OSError, TimeoutError) as e:
        raise FescycleError(f"cannot reach the Dask scheduler at {scheduler} within {timeout:g} s: {e}") from None
    try:
        yield client
    finally:
        client.close()


def _workers(client) -> int:
    try:
        n = len(client.scheduler_info().get("workers", {}))
    except Exception:
        n = 0
    return max(1, n)


def _task_name(experiment: str) -> str:
    base = os.path.basename(experiment).replace(".toml", "")
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in base) or "fescycle"


def _experiment_arg(experiment: PathLike) -> str:
    """What workers are told: an existing file as an absolute path, else the shipped name."""
    p = Path(experiment)
    return str(p.resolve()) if p.is_file() else os.fspath(experiment)


def _read_done(table: Path, header: list, nparams: int) -> set:
    """Cells of the rows already in ``table`` (a torn last line is cut off first)."""
    raw = table.read_bytes()
    if raw and not raw.endswith(b"\n"):
        keep = raw.rfind(b"\n") + 1
        with open(table, "r+b") as f:
            f.truncate(keep)
        raw = raw[:keep]
    if not raw:
        return set()
    rows = list(csv.reader(raw.decode("utf-8").splitlines()))
    if rows[0] != header:
        raise FescycleError(
            f"{table}: the table was written by a different sweep (its columns are {','.join(rows[0])}); "
            "choose another out or move it away"
        )
    return {tuple(r[1 : 1 + nparams]) for r in rows[1:]}


def sweep(
    experiment: PathLike,
    scheduler: Any = None,
    *,
    out: Optional[PathLike] = None,
    chunk_size: Optional[int] = None,
    retries: int = 2,
    fmu_dir: Optional[PathLike] = None,
    timeout: float = 10.0,
    progress: Optional[bool] = None,
) -> pd.DataFrame:
    """Run a sweep experiment on a Dask cluster; returns its table sorted by point.

    ``scheduler`` is a ``distributed.Client``, a scheduler's address (a client is connected
    for the sweep and closed after it) or None (the default client); see :func:`connected`.
    The table has exactly the columns and cells of ``fescycle sweep``'s ``sweep.csv``
    (``point``, the swept parameters, ``status``, ``error``, ``wall_time_s``, every metric);
    with ``out`` (a CSV file) the rows are streamed there as chunks finish and a rerun
    resumes. The experiment is read and checked against the models here, before any task is
    sent. ``chunk_size`` defaults to a sixteenth of an even share per worker (sixteen chunks
    per worker: points differ in cost, and with few large chunks one worker is left with the
    last one while the others idle; a task costs the scheduler a few milliseconds).
    ``progress``: a bar of the points (default: when the session is interactive).
    """
    fmu = None if fmu_dir is None else os.fspath(fmu_dir)
    exp_arg = _experiment_arg(experiment)
    plan = _native.SweepPlan(exp_arg, fmu)  # parse and check before anything is sent
    if chunk_size is not None and chunk_size < 1:
        raise FescycleError(f"chunk_size = {chunk_size} must be at least 1")
    header = plan.header
    cells = plan.cells
    nparams = len(cells[0]) if cells else 0
    out_path = Path(out) if out is not None else None
    fingerprint = plan.fingerprint
    done: set = set()
    if out_path is not None:
        out_path.parent.mkdir(parents=True, exist_ok=True)
        fp_file = out_path.with_name(out_path.name + ".fingerprint")
        if out_path.is_file() and out_path.stat().st_size > 0:
            recorded = fp_file.read_text().strip() if fp_file.is_file() else ""
            if recorded != fingerprint:
                raise FescycleError(
                    f"{out_path}: the table was written by a different sweep (the experiment file or its base scenario "
                    "changed since); resuming would mix two sweeps: choose another out or move it away"
                )
            done = _read_done(out_path, header, nparams)
        else:
            fp_file.write_text(fingerprint + "\n")
    todo = [i for i in range(len(plan)) if tuple(cells[i]) not in done]
    rows: list = []
    if todo:
        with connected(scheduler, timeout) as client:
            size = chunk_size or max(1, math.ceil(len(todo) / (16 * _workers(client))))
            chunks = [todo[k : k + size] for k in range(0, len(todo), size)]
            bar = _progress.bar(progress, f"sweep {_progress.name(exp_arg)}", "point", total=len(plan), initial=len(plan) - len(todo))
            f = None
            try:
                if out_path is not None:
                    f = open(out_path, "a", newline="")
                    w = csv.writer(f, lineterminator="\n")
                    if out_path.stat().st_size == 0:
                        w.writerow(header)
                        f.flush()
                for chunk_rows in _completed(client, _sweep_chunk, chunks, retries, f"fescycle-sweep-{_task_name(exp_arg)}",
                                             experiment=exp_arg, fmu_dir=fmu):
                    rows.extend(chunk_rows)
                    if f is not None:
                        w.writerows(chunk_rows)
                        f.flush()
                    if bar is not None:
                        bar.update(len(chunk_rows))
            finally:
                _progress.close(bar)
                if f is not None:
                    f.close()
    import pandas as pd

    if out_path is not None:
        table = pd.read_csv(out_path, dtype=str, keep_default_na=False)
    else:
        table = pd.DataFrame(rows, columns=header, dtype=str)
    table["point"] = table["point"].astype(int)
    table = table.sort_values("point", kind="stable").reset_index(drop=True)
    return _typed(table)


def _completed(client: Client, task, chunks: list, retries: int, key: str, **kwargs) -> Iterator[Any]:
    """Each chunk's result as its task finishes (one task per chunk, retried ``retries``
    times); the tasks not finished are cancelled if the caller stops early (an error)."""
    from distributed import as_completed

    futures = client.map(task, chunks, retries=retries, pure=False, key=key, **kwargs)
    try:
        for _, result in as_completed(futures, loop=client.loop, with_results=True):
            yield result
    finally:
        for fut in futures:
            fut.cancel()


def _typed(table: pd.DataFrame) -> pd.DataFrame:
    """Numeric columns as numbers (empty cells NaN); text columns (error, status, values with
    units) as given: a cell written with an apostrophe for spreadsheets (``'=x``) is ``=x``."""
    import pandas as pd

    from ._api import _unguard

    for c in table.columns:
        if c in ("status", "error"):
            table[c] = table[c].map(_unguard)
            continue
        conv = pd.to_numeric(table[c].replace("", float("nan")), errors="coerce")
        if conv.notna().sum() == (table[c] != "").sum():
            table[c] = conv
        else:
            table[c] = table[c].map(_unguard)
    return table


def evaluate_population(
    experiment: PathLike,
    xs: Sequence[Sequence[float]],
    client: Any = None,
    *,
    chunk_size: Optional[int] = None,
    retries: int = 2,
    fmu_dir: Optional[PathLike] = None,
    stop_time: Optional[float] = None,
    timeout: float = 10.0,
    progress: Optional[bool] = None,
) -> list:
    """Evaluate a population of an optimisation experiment on the cluster, in chunks; per
    candidate, in order: (objectives or None, constraint metrics, error or None), as
    :meth:`fescycle.Problem.evaluate` gives them. ``client`` as for :func:`sweep` (a Client,
    an address, or None: the default client); ``progress``: a bar of the candidates."""
    exp_arg = _experiment_arg(experiment)
    fmu = None if fmu_dir is None else os.fspath(fmu_dir)
    with connected(client, timeout) as c:
        bar = _progress.bar(progress, f"evaluate {_progress.name(exp_arg)}", "candidate", total=len(xs))
        try:
            return _population(c, exp_arg, xs, chunk_size, retries, fmu, stop_time, bar)
        finally:
            _progress.close(bar)


def _population(client: Client, exp_arg: str, xs: Sequence[Sequence[float]], chunk_size: Optional[int], retries: int,
                fmu: Optional[str], stop_time: Optional[float], bar: Any) -> list:
    """:func:`evaluate_population` on a connected client, moving ``bar`` (or None)."""
    if chunk_size is not None and chunk_size < 1:
        raise FescycleError(f"chunk_size = {chunk_size} must be at least 1")
    rows = [list(map(float, x)) for x in xs]
    if not rows:
        return []
    size = chunk_size or max(1, math.ceil(len(rows) / _workers(client)))
    starts = list(range(0, len(rows), size))
    parts: dict = {}
    chunks = [(k, rows[k : k + size]) for k in starts]
    for start, part in _completed(client, _problem_chunk, chunks, retries, f"fescycle-population-{_task_name(exp_arg)}",
                                  experiment=exp_arg, fmu_dir=fmu, stop_time=stop_time):
        parts[start] = part
        if bar is not None:
            bar.update(len(part))
    return [r for k in starts for r in parts[k]]
