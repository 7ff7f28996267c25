"""Measurements behind the README's scale-out tables; ``python -m fescycle.compare``.

``throughput``: evaluations per second (median of 3 runs each) of one sweep (default the shipped ``scale-out``, 800
runs of 10 s) by ``fescycle sweep --jobs 2`` (the same library function, run here) and by
:func:`fescycle.dask.sweep` on a ``LocalCluster`` of 1 and 2 single-threaded worker
processes. Each figure is points / wall time of the whole call, system builds included; the
Dask figures exclude starting the cluster (a cluster is running before work is sent to it)
and include everything after: the up-front check, sending the tasks, each worker importing
fescycle and building its system, and writing the table.

``moo``: the thesis's 6.3 problem (``ch6.3-nsga2``: K1..K11, eq. 6.3 percentage error and
1/efficiency, mean cadence in 30-40 rpm) at one budget (default 40 x 100 = 4000
evaluations) by our NSGA-II, our MOGA (``ch6.3-moga``, the thesis's algorithm) and pymoo's
NSGA-II (``FescycleProblem`` on a 2-worker LocalCluster, pop_size 40, 40 offspring per
generation, seed 1). The hypervolume of each is that of the non-dominated set of all
feasible points it evaluated, against the experiment's reference point (500 %, 100), by
fescycle's exact algorithm; pymoo's own ``HV`` indicator on pymoo's set is shown beside it as
a cross-check of the two implementations. The wall times are not like for like: ours include
streaming every evaluation to ``evaluations.csv``, a checkpoint per generation and one more
run of the chosen solution.

``--write README.md`` replaces the tables between ``<!-- results:python-throughput -->`` /
``<!-- results:python-moo -->`` and their closing markers (through ``fescycle results --write
README.md --section NAME=FILE``, so the command line must be built); the tables are also
written to ``docs/results/python/``.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import shutil
import subprocess
import tempfile
import time
from pathlib import Path
from typing import Any

from . import _native
from . import dask as fdask


def _cluster(n: int):
    """A LocalCluster of ``n`` single-threaded worker processes, configured as
    :mod:`fescycle.dask` recommends (its workers' statistical profiler off)."""
    import dask
    from distributed import Client, LocalCluster

    with dask.config.set(fdask.WORKER_CONFIG):
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None)
    return cluster, Client(cluster)


def throughput(experiment: str = "scale-out", jobs: int = 2, repeat: int = 3) -> dict:
    """Median over ``repeat`` runs of each runner (the first Dask run on a fresh cluster, so
    every figure includes the workers' first import and build)."""
    import statistics

    plan = _native.SweepPlan(experiment, check=False)
    points = len(plan)
    rows: list[dict[str, Any]] = []
    walls, failed = [], 0
    for k in range(repeat):
        with tempfile.TemporaryDirectory() as d:
            total, ran, failed, wall = _native.sweep_local(experiment, os.path.join(d, "local"), jobs)
            walls.append(wall)
    rows.append({"runner": f"`fescycle sweep --jobs {jobs}`", "workers": jobs, "points": points, "failed": failed, "wall_s": statistics.median(walls), "walls": walls})
    for n in (1, 2):
        walls = []
        for k in range(repeat):
            cluster, client = _cluster(n)
            try:
                t0 = time.perf_counter()
                table = fdask.sweep(experiment, client, progress=False)
                walls.append(time.perf_counter() - t0)
            finally:
                client.close()
                cluster.close()
        failed = int((table["status"] == "failed").sum())
        rows.append({"runner": f"Dask LocalCluster, {n} worker process{'es' if n > 1 else ''}", "workers": n, "points": len(table), "failed": failed, "wall_s": statistics.median(walls), "walls": walls})
    base = rows[0]["points"] / rows[0]["wall_s"]
    for r in rows:
        r["per_s"] = r["points"] / r["wall_s"]
        r["vs_local"] = r["per_s"] / base
    return {"experiment": experiment, "points": points, "repeat": repeat, "rows": rows}


def throughput_table(res: dict) -> str:
    lines = [
        f"Sweep `{res['experiment']}` ({res['points']} runs of the ch4.5.2 system), median wall time of {res['repeat']} runs each, a fresh cluster per run; "
        f"{os.cpu_count()} cores, {platform.python_implementation()} {platform.python_version()}. "
        "Regenerate: `python -m fescycle.compare throughput --write README.md`.",
        "",
        "| runner | points | failed points | wall time (s) | evaluations / s | vs `fescycle sweep` |",
        "|---|---:|---:|---:|---:|---:|",
    ]
    for r in res["rows"]:
        lines.append(f"| {r['runner']} | {r['points']} | {r['failed']} | {r['wall_s']:.2f} | {r['per_s']:.1f} | {r['vs_local']:.2f}x |")
    return "\n".join(lines)


def moo(generations: int | None = None, workers: int = 2) -> dict:
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.indicators.hv import HV
    from pymoo.optimize import minimize
    import numpy as np

    from .pymoo import FescycleProblem

    problem0 = _native.Problem("ch6.3-nsga2", check=False)
    pop, gens, seed = problem0.budget
    gens = generations or gens
    ref = problem0.reference_point
    rows = []
    with tempfile.TemporaryDirectory() as d:
        for name, label in (("ch6.3-nsga2", "fescycle NSGA-II (`fescycle optimize ch6.3-nsga2`)"), ("ch6.3-moga", "fescycle MOGA, the thesis's (`fescycle optimize ch6.3-moga`)")):
            g, evals, wall, hv = _native.optimize_local(name, os.path.join(d, name), workers, gens)
            res = json.loads(Path(d, name, "result.json").read_text())
            front = {tuple(p["objectives"][o] for o in problem0.objectives) for p in res["non_dominated"]}
            rows.append({"optimiser": label, "evaluations": evals, "failed": res["failed_evaluations"], "front": len(front), "hv": hv, "wall_s": wall})
    cluster, client = _cluster(workers)
    try:
        problem = FescycleProblem("ch6.3-nsga2", client, progress=False)
        t0 = time.perf_counter()
        minimize(problem, NSGA2(pop_size=pop, n_offsprings=pop), ("n_gen", gens), seed=seed, verbose=False)
        wall = time.perf_counter() - t0
    finally:
        client.close()
        cluster.close()
    feasible = problem.feasible_objectives()
    hv = problem.hypervolume()
    hv_pymoo = float(HV(ref_point=np.array(ref))(np.array(feasible))) if feasible else 0.0
    rows.append(
        {
            "optimiser": f"pymoo NSGA-II on Dask ({workers} workers)",
            "evaluations": len(problem.evaluations),
            "failed": len(problem.evaluations) - len(feasible),
            "front": len({tuple(feasible[i]) for i in _native.non_dominated(feasible)}),
            "hv": hv,
            "hv_pymoo": hv_pymoo,
            "wall_s": wall,
        }
    )
    return {"population": pop, "generations": gens, "reference_point": ref, "rows": rows}


def moo_table(res: dict) -> str:
    lines = [
        f"ch6.3 problem (K1..K11; eq. 6.3 percentage error and 1/efficiency; mean cadence in 30-40 rpm), "
        f"{res['population']} x {res['generations']} for every optimiser; hypervolume against {res['reference_point']} "
        "of the non-dominated set of all feasible points evaluated. "
        "Regenerate: `python -m fescycle.compare moo --write README.md`.",
        "",
        "| optimiser | evaluations | infeasible or failed | distinct front points | hypervolume | pymoo's HV indicator | wall time (s) |",
        "|---|---:|---:|---:|---:|---:|---:|",
    ]
    for r in res["rows"]:
        cross = f"{r['hv_pymoo']:.1f}" if "hv_pymoo" in r else ""
        hv = "" if r["hv"] is None else f"{r['hv']:.1f}"
        lines.append(f"| {r['optimiser']} | {r['evaluations']} | {r['failed']} | {r['front']} | {hv} | {cross} | {r['wall_s']:.1f} |")
    return "\n".join(lines)


def _fescycle_bin(readme: Path) -> str:
    """The ``fescycle`` command line: ``$FESCYCLE_BIN``, else the workspace's
    ``target/release/fescycle`` beside ``readme`` (``cargo xtask package`` builds it), else
    ``fescycle`` on the ``PATH``."""
    exe = "fescycle.exe" if os.name == "nt" else "fescycle"
    for c in (os.environ.get("FESCYCLE_BIN"), readme.resolve().parent / "target" / "release" / exe, shutil.which("fescycle")):
        if c and Path(c).is_file():
            return str(c)
    raise SystemExit(f"cannot write {readme}: no fescycle command line (set FESCYCLE_BIN, or build it: cargo build --release -p fescycle-cli)")


def write_section(readme: Path, name: str, table: str) -> None:
    """Replace the text between ``<!-- results:NAME -->`` and ``<!-- /results:NAME -->`` in
    ``readme`` with ``table``, by ``fescycle results --write README --section NAME=FILE``: the
    command line holds the one implementation of the README's markers."""
    with tempfile.TemporaryDirectory() as d:
        f = Path(d, f"{name}.md")
        f.write_text(table + "\n")
        cmd = [_fescycle_bin(Path(readme)), "results", "--write", str(readme), "--section", f"{name}={f}"]
        p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit(p.stderr.strip() or f"{' '.join(cmd)} failed")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m fescycle.compare", description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="what", required=True)
    t = sub.add_parser("throughput", help="evaluations per second: fescycle sweep --jobs 2 against Dask with 1 and 2 workers")
    t.add_argument("--experiment", default="scale-out")
    t.add_argument("--repeat", type=int, default=3, help="runs per runner; the median is shown")
    m = sub.add_parser("moo", help="hypervolume of pymoo NSGA-II, our NSGA-II and our MOGA on ch6.3 at equal budgets")
    m.add_argument("--generations", type=int, default=None, help="generations for all three (default: the experiment's 100)")
    for p in (t, m):
        p.add_argument("--write", type=Path, metavar="README", help="replace the table in this README")
        p.add_argument("--out", type=Path, default=Path("docs/results/python"), help="where the table and its JSON go")
    args = ap.parse_args(argv)
    if args.what == "throughput":
        res, name = throughput(args.experiment, repeat=args.repeat), "python-throughput"
        table = throughput_table(res)
    else:
        res, name = moo(args.generations), "python-moo"
        table = moo_table(res)
    print(table)
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / f"{args.what}.md").write_text(table + "\n")
    (args.out / f"{args.what}.json").write_text(json.dumps(res, indent=2) + "\n")
    if args.write:
        write_section(args.write, name, table)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
