"""`fmpy.simulate_fmu` runs each FMU: the standard case's inputs, start values, tunable
parameters between steps."""

from __future__ import annotations

import math

import numpy as np
import pytest
from fmpy import simulate_fmu

from harness import STEP, STOP, run_case


def simulate(fmu_path, md, inputs, **kw):
    names = [v.name for v in md.modelVariables if v.causality == "output"]
    return simulate_fmu(
        str(fmu_path),
        start_time=0.0,
        stop_time=STOP,
        step_size=STEP,
        output_interval=STEP,
        input=inputs,
        output=names,
        **kw,
    )


@pytest.fixture(scope="session")
def _sim_cache():
    return {}


@pytest.fixture
def default_result(fmu_id, fmu_path, md, inputs, _sim_cache):
    if fmu_id not in _sim_cache:
        _sim_cache[fmu_id] = simulate(fmu_path, md, inputs)
    return _sim_cache[fmu_id]


def test_simulate(fmu_id, md, default_result):
    r = default_result
    n = round(STOP / STEP) + 1
    assert len(r) == n, f"{fmu_id}: simulate_fmu recorded {len(r)} rows, expected {n} (0..{STOP} s every {STEP} s)"
    np.testing.assert_allclose(r["time"], np.arange(n) * STEP, rtol=0, atol=1e-9)
    outputs = [v for v in md.modelVariables if v.causality == "output"]
    bad = [v.name for v in outputs if v.type == "Real" and not np.all(np.isfinite(r[v.name]))]
    assert not bad, f"{fmu_id}: non-finite values in {bad}"
    # the standard case drives the FMU: some output moves
    moving = [v.name for v in outputs if np.ptp(np.asarray(r[v.name], dtype=float)) > 0]
    assert moving, f"{fmu_id}: no output changes over the standard case"


def check_probe(fmu_case, variables):
    assert fmu_case.probe, f"{fmu_case.id}: harness.FMUS names no probe parameters"
    for name in fmu_case.probe:
        v = variables[name]
        assert v.causality == "parameter", f"{fmu_case.id}: probe {name} is not a parameter ({v.causality})"


def test_simulate_start_values(fmu_case, fmu_path, md, variables, inputs, default_result):
    """Parameters set through start_values (one given in a display unit) are accepted
    (simulate_fmu(validate=True) raises if one cannot be set) and change the outputs."""
    check_probe(fmu_case, variables)
    r = simulate(fmu_path, md, inputs, start_values=dict(fmu_case.probe))
    outputs = [v.name for v in variables.outputs]
    changed = [
        n for n in outputs
        if not np.allclose(np.asarray(r[n], float), np.asarray(default_result[n], float), rtol=1e-12, atol=0)
    ]
    assert changed, (
        f"{fmu_case.id}: start values {fmu_case.probe} changed no output over the standard case"
    )


def test_start_values_are_the_defaults(fmu_id, fmu_path, md, variables, inputs, default_result):
    """Setting every parameter to its declared start value gives exactly the default run
    (the modelDescription's start values are the model's defaults)."""
    start_values = {}
    for v in variables.parameters:
        if v.type == "Real":
            start_values[v.name] = float(v.start)
        elif v.type == "Integer":
            start_values[v.name] = int(v.start)
        elif v.type == "Boolean":
            start_values[v.name] = v.start in (True, "true", "1", 1)
    r = simulate(fmu_path, md, inputs, start_values=start_values)
    for v in variables.outputs:
        a = np.asarray(r[v.name], float)
        b = np.asarray(default_result[v.name], float)
        assert np.array_equal(a, b), (
            f"{fmu_id}: setting every parameter to its modelDescription start value changes "
            f"'{v.name}' (first at t={r['time'][np.argmax(a != b)]:.3f} s): "
            "the XML start values and the Rust defaults disagree"
        )


def test_tunable_parameter_between_steps(fmu_case, variables, make_slave, input_table):
    """A tunable parameter set between steps is accepted and takes effect from then on; the
    steps before it are unchanged."""
    tunables = [n for n in fmu_case.probe if variables[n].variability == "tunable"]
    if not tunables:
        all_tunable = [v.name for v in variables.parameters if v.variability == "tunable"]
        pytest.skip(f"{fmu_case.id}: no tunable probe parameter (tunable parameters: {all_tunable or 'none'})")
    name = tunables[0]
    n = round(STOP / STEP)
    half = n // 2

    a = make_slave("a").initialise()
    ra = run_case(a, input_table, 0, n)
    b = make_slave("b").initialise()
    rb = run_case(b, input_table, 0, half)
    b.set_value(name, fmu_case.probe[name])
    rb += run_case(b, input_table, half, n)

    assert rb[:half] == ra[:half]
    changed = [k for k in ra[-1] if not math.isclose(ra[-1][k], rb[-1][k], rel_tol=1e-12, abs_tol=0)]
    assert changed, f"{fmu_case.id}: setting tunable {name} = {fmu_case.probe[name]} at t={half * STEP} s changed no output"

