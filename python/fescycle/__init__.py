"""fescycle: FES-cycling co-simulation from Python.

Three FMI 2.0 Co-Simulation FMUs (``fes_muscle``, ``fes_controller``, ``fes_bike``) and the
``fescycle`` master that connects them, as a Python package:

- :func:`run` runs a scenario (a shipped name such as ``"ch4.5.2"`` or a scenario file) with
  parameter overrides and returns its results as a pandas DataFrame plus the run summary;
- :func:`batch` runs one set of parameter values per row of a table, in parallel (with a
  progress bar when the session is interactive; ``progress=False`` turns it off);
- :func:`fmu_path` gives the packaged FMUs, for FMPy or any FMI tool;
- :mod:`fescycle.dask` evaluates sweeps on a dask.distributed cluster, and
  :mod:`fescycle.pymoo` is a vectorised pymoo problem over an optimisation experiment.

Everything runs the same Rust code as the ``fescycle`` command line, so a result here is the
result there. Errors are :class:`FescycleError` with a message naming the file, variable or
value at fault.

On import, the package points the native code at its own data unless the user chose
otherwise: ``FES_FMU_DIR`` (the FMUs), ``FES_SCENARIO_DIR`` and ``FES_EXPERIMENT_DIR`` (the
shipped scenario and experiment files) are set to the package's ``data`` folders when they
are not already set, and ``FESCYCLE_FMU_WORKER`` to the worker program it ships (which
probes each FMU's library in a child process before it is loaded into this one).
"""

from __future__ import annotations

import os
from pathlib import Path

_DATA = Path(__file__).resolve().parent / "data"

for _env, _sub in (("FES_FMU_DIR", "fmu"), ("FES_SCENARIO_DIR", "scenarios"), ("FES_EXPERIMENT_DIR", "experiments")):
    if not os.environ.get(_env) and (_DATA / _sub).is_dir():
        os.environ[_env] = str(_DATA / _sub)
# The worker program that probes FMU libraries before they are loaded into this process (and
# runs instances with isolation = "process").
if not os.environ.get("FESCYCLE_FMU_WORKER") and (_DATA / "bin" / "fescycle-fmu-worker").is_file():
    os.environ["FESCYCLE_FMU_WORKER"] = str(_DATA / "bin" / "fescycle-fmu-worker")

from ._native import FescycleError, Problem, SweepPlan, hypervolume  # noqa: E402
from ._api import Run, Summary, batch, experiments, fmu_path, run, scenarios, validate  # noqa: E402


def _package_version() -> str:
    """The installed distribution's version (maturin writes the crate's Cargo version into
    the wheel's metadata), else, without metadata (a source tree on the path), the Cargo
    version the native module was compiled with: one number either way."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("fescycle")
    except PackageNotFoundError:
        from ._native import __version__ as native

        return native


__version__: str = _package_version()

__all__ = [
    "FescycleError",
    "Problem",
    "Run",
    "Summary",
    "SweepPlan",
    "__version__",
    "batch",
    "experiments",
    "fmu_path",
    "hypervolume",
    "run",
    "scenarios",
    "validate",
]
