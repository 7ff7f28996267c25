"""Runs, batches and the packaged files: the package's everyday functions."""

from __future__ import annotations

import csv
import json
import os
import shutil
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING, Any, Iterable, Mapping, NamedTuple, Optional, Union

if TYPE_CHECKING:  # pandas is imported when a table is made: Dask workers never need it
    import pandas as pd

from . import _native
from ._native import FescycleError

PathLike = Union[str, "os.PathLike[str]"]
Value = Union[float, int, bool, str]

_DATA = Path(__file__).resolve().parent / "data"


class Run(NamedTuple):
    """A finished run: ``data`` (one row per recorded step, the columns of ``results.csv``:
    ``time`` then ``instance.variable``) and ``summary`` (``summary.json`` as a dict: status,
    steps, wall time, the thesis's metrics under ``metrics``, the final values, warnings)."""

    data: pd.DataFrame
    summary: dict

    @property
    def metrics(self) -> dict:
        """The run's metrics (``summary["metrics"]``)."""
        return self.summary.get("metrics", {})


def _names(overrides: Mapping[str, Any]) -> dict:
    """``instance__variable`` keyword names as ``instance.variable`` (keys with a dot pass)."""
    out = {}
    for k, v in overrides.items():
        name = k if "." in k else k.replace("__", ".", 1)
        if name in out:
            raise FescycleError(f"override {name} is given twice")
        out[name] = v
    return out


def run(
    scenario: PathLike,
    /,
    *,
    stop_time: Optional[float] = None,
    out_dir: Optional[PathLike] = None,
    fmu_dir: Optional[PathLike] = None,
    **overrides: Value,
) -> Run:
    """Run a scenario and return its results and summary.

    ``scenario`` is a shipped scenario's name (see :func:`scenarios`), a scenario file, or an
    SSP system. Each keyword override sets one parameter, named ``instance.variable`` (pass
    those as ``**{"controller.cadence_reference": "30 rpm"}``) or ``instance__variable``
    (``controller__cadence_reference="30 rpm"``); a value is a number in the variable's unit,
    a string with a unit (``"120 deg"``), a bool, or text for a String parameter.

    ``out_dir`` keeps ``results.csv`` and ``summary.json`` there; without it they are
    written to a temporary folder that is removed after reading. A failed run raises
    :class:`FescycleError` naming the instance and the FMU's log (with ``out_dir``, the rows
    up to the failure stay on disk).

    >>> import fescycle
    >>> r = fescycle.run("ch4.5.2", stop_time=2.0, controller__cadence_reference="30 rpm")
    >>> r.data["bike.crank_speed"].iloc[-1] > 0
    True
    """
    import pandas as pd

    keep = out_dir is not None
    out = Path(out_dir) if keep else Path(tempfile.mkdtemp(prefix="fescycle-run-"))
    try:
        text = _native.run(os.fspath(scenario), _names(overrides), os.fspath(out), stop_time, _opt(fmu_dir))
        summary = json.loads(text)
        data = pd.read_csv(out / "results.csv")
        return Run(data, summary)
    finally:
        if not keep:
            shutil.rmtree(out, ignore_errors=True)


def validate(scenario: PathLike, /, *, stop_time: Optional[float] = None, fmu_dir: Optional[PathLike] = None, **overrides: Value) -> None:
    """Check a scenario with overrides against the models without running it (every
    instance built, every variable, unit and value resolved); raises :class:`FescycleError`."""
    _native.validate(os.fspath(scenario), _names(overrides), stop_time, _opt(fmu_dir))


def batch(
    scenario: PathLike,
    params: Union[PathLike, pd.DataFrame, Iterable[Mapping[str, Value]]],
    out: Optional[PathLike] = None,
    *,
    jobs: Optional[int] = None,
    fmu_dir: Optional[PathLike] = None,
) -> pd.DataFrame:
    """Run one set of parameter values per row of ``params``, in parallel (``jobs`` threads,
    default: every core), each worker reusing its FMU instances; ``fescycle batch``.

    ``params`` is a CSV file (a header of ``instance.variable`` columns, optionally ``id``), a
    DataFrame with such columns, or a list of dicts. Values are written as in scenario files
    (``35``, ``"35 rpm"``, ``true``); an empty cell keeps the scenario's value. The result has
    one row per set, in the order of the sets (the file ``out`` in the order they finished):
    ``id``, the values as given, ``status`` (``ok`` or the failed run's error message),
    ``wall_time_s`` and every metric. With ``out`` the table is streamed there and
    a rerun skips the ids already in it; the file and header are checked (unknown instance,
    empty or malformed file) before any run starts.
    """
    import pandas as pd

    tmp = Path(tempfile.mkdtemp(prefix="fescycle-batch-"))
    try:
        if isinstance(params, (str, os.PathLike)):
            params_file = Path(params)
        else:
            frame = params if isinstance(params, pd.DataFrame) else pd.DataFrame(list(params))
            if frame.empty:
                raise FescycleError("batch: no parameter sets given (an empty table)")
            params_file = tmp / "sets.csv"
            frame.to_csv(params_file, index=False, quoting=csv.QUOTE_MINIMAL)
        out_file = Path(out) if out is not None else tmp / "results.csv"
        _native.batch(os.fspath(scenario), os.fspath(params_file), os.fspath(out_file), jobs, _opt(fmu_dir))
        table = pd.read_csv(out_file, dtype={"id": str, "status": str}, keep_default_na=False, na_values=[""])
        # The file holds the rows as they finished; the table is in the order of the sets.
        given = pd.read_csv(params_file, dtype=str, keep_default_na=False)
        ids = list(given["id"]) if "id" in given.columns else [str(k + 1) for k in range(len(given))]
        rank = {i: k for k, i in enumerate(ids)}
        return table.sort_values("id", key=lambda c: c.map(rank), kind="stable").reset_index(drop=True)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def fmu_path(name: str) -> Path:
    """The packaged FMU ``name`` (``"fes_bike"``, ``"fes_muscle"``, ``"fes_controller"``),
    for FMPy or any FMI 2.0 tool: ``fmpy.simulate_fmu(fescycle.fmu_path("fes_bike"))``."""
    stem = name[:-4] if name.endswith(".fmu") else name
    d = Path(os.environ.get("FES_FMU_DIR") or _DATA / "fmu")
    p = d / f"{stem}.fmu"
    if p.is_file():
        return p
    have = sorted(f.stem for f in d.glob("*.fmu")) if d.is_dir() else []
    if not have:
        raise FescycleError(
            f"no FMUs in {d}: this fescycle was built without them (build the wheel with `cargo xtask wheel`, "
            "or run `cargo xtask package` before `pip install ./python`)"
        )
    raise FescycleError(f"no FMU named '{stem}' in {d} (it has: {', '.join(have)})")


def scenarios() -> dict:
    """The shipped scenarios: name -> file."""
    return {n: Path(p) for n, p in _native.shipped()[0]}


def experiments() -> dict:
    """The shipped experiments (sweeps and optimisations): name -> file."""
    return {n: Path(p) for n, p in _native.shipped()[1]}


def _opt(p: Optional[PathLike]) -> Optional[str]:
    return None if p is None else os.fspath(p)
