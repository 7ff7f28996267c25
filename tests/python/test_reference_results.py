"""Reference-result replay (docs/design.md, section "FMI 2.0 behaviour of the FMUs"): each FMU's
standard case (`modelDescriptions/<id>_in.csv`) run through the packaged FMU reproduces
`modelDescriptions/<id>_ref.csv` (written by `cargo xtask ref-results` through the Rust
state machine), per column to rtol 1e-9, atol 1e-12.

Two masters replay it: FMPy's `simulate_fmu`, and a plain FMU2Slave loop that repeats
xtask/src/reference.rs call for call (inputs at t set before fmi2DoStep(t, 0.005), outputs
after initialisation and after each step). If only the first fails, the difference is in
how FMPy drives the FMU, not in the FMU.
"""

from __future__ import annotations

import numpy as np
from fmpy import simulate_fmu
from fmpy.util import read_csv

from harness import STEP, STOP

RTOL = 1e-9
ATOL = 1e-12


def compare(fmu_id: str, how: str, ref, columns: dict[str, np.ndarray], times: np.ndarray, ref_path):
    names = list(ref.dtype.names[1:])
    missing = sorted(set(columns) - set(names))
    extra = sorted(set(names) - set(columns))
    assert not missing and not extra, (
        f"{fmu_id}: {ref_path.name} does not match the FMU's outputs "
        f"(outputs missing from the file: {missing}, columns that are no output: {extra}); "
        "regenerate it with `cargo xtask ref-results`"
    )
    t_ref = np.asarray(ref["time"], float)
    assert len(times) == len(t_ref), (
        f"{fmu_id} ({how}): {len(times)} output rows, {ref_path.name} has {len(t_ref)}"
    )
    np.testing.assert_allclose(times, t_ref, rtol=0, atol=1e-9, err_msg=f"{fmu_id} ({how}): time grids differ")
    bad = {}
    for n in names:
        expected = np.asarray(ref[n], float)
        actual = np.asarray(columns[n], float)
        diff = ~np.isclose(actual, expected, rtol=RTOL, atol=ATOL) & ~(np.isnan(actual) & np.isnan(expected))
        if diff.any():
            bad[n] = diff
    if not bad:
        return
    # the earliest time at which any column differs, and the columns that differ there (in file order)
    first_row = min(int(np.argmax(d)) for d in bad.values())
    at_first = [n for n in names if n in bad and bad[n][first_row]]
    n0 = at_first[0]
    lines = [
        f"{fmu_id} ({how}) differs from {ref_path.name} (rtol {RTOL:g}, atol {ATOL:g}): "
        f"first at t = {t_ref[first_row]:.6g} s in column '{n0}': "
        f"expected {float(ref[n0][first_row])!r}, got {float(columns[n0][first_row])!r}",
        f"  columns differing at that time: {at_first}",
        "  differing points per column: " + ", ".join(f"{n}: {int(d.sum())}" for n, d in bad.items()),
        "  if the change of behaviour is intended, regenerate with `cargo xtask ref-results`",
    ]
    raise AssertionError("\n".join(lines))


def test_reference_replay_simulate_fmu(fmu_id, fmu_path, variables, in_csv, ref_csv):
    ref = read_csv(str(ref_csv))
    names = [v.name for v in variables.outputs]
    r = simulate_fmu(
        str(fmu_path),
        start_time=0.0,
        stop_time=STOP,
        step_size=STEP,
        output_interval=STEP,
        input=read_csv(str(in_csv)),
        output=names,
    )
    compare(fmu_id, "simulate_fmu", ref, {n: r[n] for n in names}, np.asarray(r["time"]), ref_csv)


def test_reference_replay_fmu2slave(fmu_id, make_slave, variables, input_table, ref_csv):
    """The call sequence of xtask/src/reference.rs through FMPy's FMU2Slave."""
    ref = read_csv(str(ref_csv))
    s = make_slave("reference")
    fmu = s.fmu
    s.ok("fmi2SetupExperiment", fmu.setupExperiment, None, 0.0, STOP)
    s.ok("fmi2EnterInitializationMode", fmu.enterInitializationMode)
    input_table.apply(s, 0)
    s.ok("fmi2ExitInitializationMode", fmu.exitInitializationMode, warning_ok=False)
    rows = [s.all_outputs()]
    n = round(STOP / STEP)
    assert len(input_table.time) == n + 1, f"{fmu_id}: the input file has {len(input_table.time)} rows, expected {n + 1}"
    for k in range(n):
        input_table.apply(s, k)
        s.step_ok(k * STEP)
        rows.append(s.all_outputs())
    names = [v.name for v in variables.outputs]
    cols = {nm: np.array([r[nm] for r in rows]) for nm in names}
    compare(fmu_id, "FMU2Slave loop", ref, cols, np.arange(n + 1) * STEP, ref_csv)
