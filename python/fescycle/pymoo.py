"""A pymoo problem over a fescycle optimisation experiment, evaluated on Dask.

:class:`FescycleProblem` is vectorised: pymoo hands it the whole population per call, and
the population is split into chunks evaluated in parallel on a dask.distributed cluster
(as :func:`fescycle.dask.evaluate_population` does), or in this process without a client.
So pymoo's NSGA-II (or any of its algorithms) can drive the thesis's 6.3 optimisation::

    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.optimize import minimize
    from fescycle.pymoo import FescycleProblem

    with FescycleProblem("ch6.3-nsga2", "tcp://10.0.0.5:8786") as problem:  # or a Client
        res = minimize(problem, NSGA2(pop_size=40), ("n_gen", 100), seed=1)

Variables, bounds and objectives are the experiment's (``[optimize.variables]``,
``objectives``, all minimised); each ``constraints`` bound becomes one inequality ``G <= 0``
(``min - metric`` and ``metric - max``), so pymoo's feasibility rules apply. A failed run
(an FMU error) is infeasible: objectives and constraint values :data:`FAILED`. Every
evaluation is kept in :attr:`FescycleProblem.evaluations`, so the hypervolume of all feasible
points evaluated can be computed exactly as ``fescycle optimize`` reports it
(:meth:`FescycleProblem.hypervolume`).
"""

from __future__ import annotations

import math
import os
import weakref
from contextlib import ExitStack
from typing import Any, Optional, Union

import numpy as np

try:
    from pymoo.core.problem import Problem as _PymooProblem
except ImportError as e:  # pragma: no cover - the extra is missing
    raise ImportError("fescycle.pymoo needs pymoo: pip install 'fescycle[pymoo]'") from e

from . import _native, _progress
from .dask import _experiment_arg, _population, connected

PathLike = Union[str, "os.PathLike[str]"]

#: Objective and constraint value of a failed evaluation (large and finite: pymoo's sorting
#: and crowding need finite numbers).
FAILED = 1e12


class FescycleProblem(_PymooProblem):
    """The optimisation experiment ``experiment`` (a shipped name such as ``"ch6.3-nsga2"``
    or a file) as a vectorised pymoo problem. ``client``: a ``distributed.Client``, a
    scheduler's address (``"tcp://10.0.0.5:8786"``: connected here, within ``timeout`` s, and
    kept until :meth:`close` or the end of a ``with`` block), or None (evaluate in this
    process). ``stop_time`` overrides the simulated time per evaluation. ``progress``: a bar
    counting the evaluations (default: when the session is interactive)."""

    def __init__(
        self,
        experiment: PathLike,
        client: Any = None,
        *,
        chunk_size: Optional[int] = None,
        stop_time: Optional[float] = None,
        fmu_dir: Optional[PathLike] = None,
        timeout: float = 10.0,
        progress: Optional[bool] = None,
    ):
        self.experiment = _experiment_arg(experiment)
        self.chunk_size = chunk_size
        self.stop_time = stop_time
        self.fmu_dir = None if fmu_dir is None else os.fspath(fmu_dir)
        # read and check up front (the models built at both bounds)
        self.native = _native.Problem(self.experiment, self.fmu_dir, stop_time)
        _progress.wanted(progress)  # a bad value is refused here, not at the first evaluation
        self.progress = progress
        self._bar: Any = None
        self._connection = ExitStack()
        self.client = None if client is None else self._connection.enter_context(connected(client, timeout))
        weakref.finalize(self, self._connection.close)
        variables = self.native.variables
        self.variable_names = [v[0] for v in variables]
        self.objective_names = list(self.native.objectives)
        self.constraint_bounds = []
        for metric, lo, hi in self.native.constraints:
            if lo is not None:
                self.constraint_bounds.append((metric, "min", lo))
            if hi is not None:
                self.constraint_bounds.append((metric, "max", hi))
        self.reference_point = self.native.reference_point
        #: Every evaluation in order: (x, objectives or None, constraint values G, error or None).
        self.evaluations: list = []
        super().__init__(
            n_var=len(variables),
            n_obj=len(self.objective_names),
            n_ieq_constr=len(self.constraint_bounds),
            xl=np.array([v[1] for v in variables], dtype=float),
            xu=np.array([v[2] for v in variables], dtype=float),
            vtype=float,
        )

    def close(self) -> None:
        """Close the progress bar, and the client if this problem connected it (an address)."""
        _progress.close(self._bar)
        self._bar = None
        self._connection.close()

    def __enter__(self) -> "FescycleProblem":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    def _evaluate(self, X, out, *args, **kwargs):
        xs = np.atleast_2d(X).tolist()
        if self._bar is None:
            self._bar = _progress.bar(self.progress, f"{_progress.name(self.experiment)} evaluations", "run", total=0)
        if self._bar is not None:
            self._bar.total += len(xs)
            self._bar.refresh()
        if self.client is None:
            results = self.native.evaluate(xs, _progress.reporter(self._bar, len(self.evaluations)))
        else:
            results = _population(self.client, self.experiment, xs, chunk_size=self.chunk_size, retries=2, fmu=self.fmu_dir,
                                  stop_time=self.stop_time, bar=self._bar)
        F = np.full((len(xs), self.n_obj), FAILED)
        G = np.full((len(xs), max(self.n_ieq_constr, 0)), FAILED)
        names = [c[0] for c in self.native.constraints]
        for i, (x, (objs, cons, error)) in enumerate(zip(xs, results)):
            values = dict(zip(names, cons))
            if objs is not None and all(math.isfinite(v) for v in objs):
                F[i] = objs
                for j, (metric, side, bound) in enumerate(self.constraint_bounds):
                    v = values.get(metric, float("nan"))
                    G[i, j] = FAILED if not math.isfinite(v) else (bound - v if side == "min" else v - bound)
            self.evaluations.append((x, objs if objs is not None else None, G[i].tolist(), error))
        out["F"] = F
        if self.n_ieq_constr > 0:
            out["G"] = G

    def feasible_objectives(self) -> list:
        """The objectives of every feasible, successful evaluation so far."""
        return [f for _, f, g, e in self.evaluations if f is not None and e is None and all(v <= 0 for v in g)]

    def hypervolume(self, reference: Optional[list] = None) -> float:
        """Hypervolume of the non-dominated set of all feasible points evaluated, against
        ``reference`` (default: the experiment's ``reference_point``), computed by
        ``fescycle``'s exact algorithm: the figure ``fescycle optimize`` writes in
        ``history.csv``, so the two compare like with like."""
        ref = reference if reference is not None else self.reference_point
        if ref is None:
            raise _native.FescycleError(f"{self.experiment}: no reference_point in the experiment; pass reference=[...]")
        return _native.hypervolume(self.feasible_objectives(), list(ref))
