"""Run one FMU's standard case through the independent importers for `cargo xtask compat`
and print what each found, as JSON on stdout:

    python tests/python/compat_importers.py FMU IN.csv REF.csv

- FMPy (`fmpy.validation.validate_fmu`, then `simulate_fmu` with IN.csv, FMI 2.0 or 3.0);
- libcosim (libcosimpy; FMI 2.0 only: libcosim 0.11 reads no FMI 3.0): the FMU as the one
  slave of an execution with the same step, its inputs set from IN.csv before each step
  (initial values at t = 0, an override manipulator after), its outputs read after each step.

Each importer's outputs are compared with REF.csv (time and every output of the FMU, written
by `cargo xtask ref-results`) to the reference-result tolerance of the FMPy tests
(rtol 1e-9, atol 1e-12); the answer names the worst column.
"""

from __future__ import annotations

import json
import sys

import numpy as np
import fmpy
from fmpy import read_model_description, simulate_fmu
from fmpy.util import read_csv
from fmpy.validation import validate_fmu

RTOL, ATOL = 1e-9, 1e-12


def worst(ref, columns, rows=None):
    """(passed, worst relative difference, its column) over the outputs in `columns`."""
    worst_d, worst_n = 0.0, None
    for n, got in columns.items():
        want = np.asarray(ref[n], float)
        got = np.asarray(got, float)
        if rows is not None:
            want = want[rows]
        if len(got) != len(want):
            return False, float("inf"), n
        d = np.abs(got - want) / np.maximum(np.abs(want), ATOL / RTOL)
        if len(d) and float(d.max()) > worst_d:
            worst_d, worst_n = float(d.max()), n
    passed = all(
        np.allclose(np.asarray(got, float), np.asarray(ref[n], float)[rows] if rows is not None else np.asarray(ref[n], float), rtol=RTOL, atol=ATOL)
        for n, got in columns.items()
    )
    return passed, worst_d, worst_n


def fmpy_result(fmu, in_csv, ref):
    problems = validate_fmu(fmu)
    md = read_model_description(fmu)
    names = [u.variable.name for u in md.outputs]
    inputs = read_csv(in_csv)
    t = np.asarray(ref["time"], float)
    step = float(t[1] - t[0])
    r = simulate_fmu(fmu, start_time=float(t[0]), stop_time=float(t[-1]), step_size=step, output_interval=step, input=inputs, output=names)
    passed, d, n = worst(ref, {k: r[k] for k in names})
    return {
        "importer": "FMPy",
        "version": fmpy.__version__,
        "validated": not problems,
        "problems": problems[:5],
        "passed": passed and not problems,
        "rows": len(r),
        "worst_relative_difference": d,
        "worst_column": n,
    }


def libcosim_result(fmu, in_csv, ref):
    import libcosimpy
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    log_output_level(CosimLogLevel.ERROR)
    md = read_model_description(fmu)
    inputs = read_csv(in_csv)
    t = np.asarray(ref["time"], float)
    step = float(t[1] - t[0])
    ex = CosimExecution.from_step_size(step_size=int(round(step * 1e9)))
    slave = CosimLocalSlave(fmu_path=fmu, instance_name="fmu")
    i = ex.add_local_slave(local_slave=slave)
    override = CosimManipulator.create_override()
    ex.add_manipulator(manipulator=override)
    last = CosimObserver.create_last_value()
    ex.add_observer(observer=last)
    by_name = {v.name: v for v in md.modelVariables}
    in_names = [n for n in inputs.dtype.names if n != "time"]
    kinds = {n: by_name[n].type for n in in_names}

    def row(k, initial):
        for n in in_names:
            v, x = by_name[n], inputs[n][k]
            if kinds[n] == "Real":
                (ex.real_initial_value(i, v.valueReference, float(x)) if initial else override.slave_real_values(i, [v.valueReference], [float(x)]))
            elif kinds[n] == "Boolean":
                (ex.boolean_initial_value(i, v.valueReference, bool(x)) if initial else override.slave_boolean_values(i, [v.valueReference], [bool(x)]))
            else:
                (ex.integer_initial_value(i, v.valueReference, int(x)) if initial else override.slave_integer_values(i, [v.valueReference], [int(x)]))

    outs = [u.variable for u in md.outputs]
    getters = {
        "Real": last.last_real_values,
        "Integer": last.last_integer_values,
        "Enumeration": last.last_integer_values,
        "Boolean": last.last_boolean_values,
    }
    cols = {v.name: [] for v in outs if v.type in getters}
    row(0, True)
    for k in range(len(t) - 1):
        if k > 0:
            row(k, False)
        ex.step()
        for v in outs:
            if v.type in getters:
                cols[v.name].append(getters[v.type](i, [v.valueReference])[0])
    # libcosim's first step both initialises and steps: compare the rows after each step.
    passed, d, n = worst(ref, cols, rows=slice(1, None))
    return {
        "importer": "libcosim",
        "version": f"libcosimpy-{getattr(libcosimpy, '__version__', '0.0.6')}",
        "validated": None,
        "problems": [],
        "passed": passed,
        "rows": len(t) - 1,
        "worst_relative_difference": d,
        "worst_column": n,
    }


def main(fmu, in_csv, ref_csv):
    ref = read_csv(ref_csv)
    results = [fmpy_result(fmu, in_csv, ref)]
    if read_model_description(fmu).fmiVersion.startswith("2."):
        try:
            results.append(libcosim_result(fmu, in_csv, ref))
        except Exception as e:  # an importer that fails is a result, not a crash of the tool
            results.append({"importer": "libcosim", "version": "libcosimpy", "passed": False, "error": str(e)[:300]})
    print(json.dumps(results))


if __name__ == "__main__":
    main(*sys.argv[1:4])
