"""fescycle: FES-cycling co-simulation from Python.

Three FMI 2.0 Co-Simulation FMUs (``fes_muscle``, ``fes_controller``, ``fes_bike``) and the
``fescycle`` master that connects them, as a Python package:

- :func:`run` runs a scenario (a shipped name such as ``"ch4.5.2"`` or a scenario file) with
  parameter overrides and returns its results as a pandas DataFrame plus the run summary;
- :func:`batch` runs one set of parameter values per row of a table, in parallel;
- :func:`fmu_path` gives the packaged FMUs, for FMPy or any FMI tool;
- :mod:`fescycle.dask` evaluates sweeps on a dask.distributed cluster, and
  :mod:`fescycle.pymoo` is a vectorised pymoo problem over an optimisation experiment.

Everything runs the same Rust code as the ``fescycle`` command line, so a result here is the
result there. Errors are :class:`FescycleError` with a message naming the file, variable or
value at fault.

On import, the package points the native code at its own data unless the user chose
otherwise: ``FES_FMU_DIR`` (the FMUs), ``FES_SCENARIO_DIR`` and ``FES_EXPERIMENT_DIR`` (the
shipped scenario and experiment files) are set to the package's ``data`` folders when they
are not already set.
"""

from __future__ import annotations

import os
from pathlib import Path

_DATA = Path(__file__).resolve().parent / "data"

for _env, _sub in (("FES_FMU_DIR", "fmu"), ("FES_SCENARIO_DIR", "scenarios"), ("FES_EXPERIMENT_DIR", "experiments")):
    if not os.environ.get(_env) and (_DATA / _sub).is_dir():
        os.environ[_env] = str(_DATA / _sub)

from ._native import FescycleError, Problem, SweepPlan, hypervolume  # noqa: E402
from ._api import Run, batch, experiments, fmu_path, run, scenarios, validate  # noqa: E402

try:
    from importlib.metadata import version as _version

    __version__ = _version("fescycle")
except Exception:  # running from a source tree without metadata
    __version__ = "0.0.0"

__all__ = [
    "FescycleError",
    "Problem",
    "Run",
    "SweepPlan",
    "batch",
    "experiments",
    "fmu_path",
    "hypervolume",
    "run",
    "scenarios",
    "validate",
]
