"""Illegal calls and bad inputs through FMPy's low-level FMU2Slave.

What the FMUs promise (fmi2-export/src/instance/ and ffi/): every fmi2Error puts the
instance into the Error state, from which fmi2Reset makes it usable again. FMPy 0.3.32 raises
FMICallException (with .status) for every status above fmi2Warning, fmi2Discard included;
`harness.call` turns that back into the status. Every error case ends by checking that the
instance is usable after fmi2Reset (set-up, initialisation, one step, finite outputs).
"""

from __future__ import annotations

import ctypes
import math
from pathlib import Path

import numpy as np
import pytest
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2DoStepStatus,
    fmi2LastSuccessfulTime,
    fmi2PendingStatus,
    fmi2Terminated,
)

from harness import DISCARD, ERROR, FMU_IDS, OK, STEP, Log, Slave, call, run_case, status_name, to_si

# ----------------------------------------------------------------------------------------------
# The state machine


def test_do_step_before_initialisation(slave):
    s = slave
    s.expect("fmi2DoStep before initialisation", s.do_step(0.0, STEP), ERROR, "fmi2Instantiate -> fmi2DoStep(0, h)")
    s.assert_usable_after_reset("fmi2Instantiate -> fmi2DoStep")


def test_do_step_in_initialisation_mode(slave):
    s = slave
    s.ok("fmi2SetupExperiment", s.fmu.setupExperiment, None, 0.0, None)
    s.ok("fmi2EnterInitializationMode", s.fmu.enterInitializationMode)
    s.expect("fmi2DoStep in initialisation mode", s.do_step(0.0, STEP), ERROR)
    s.assert_usable_after_reset("fmi2EnterInitializationMode -> fmi2DoStep")


def test_get_real_before_initialisation(slave, variables):
    s = slave
    vr = variables.real_outputs[0].valueReference if variables.real_outputs else variables.outputs[0].valueReference
    st = call(s.fmu.getReal, [vr])
    s.expect(f"fmi2GetReal([{vr}]) before initialisation", st, ERROR, "fmi2Instantiate -> fmi2GetReal")
    s.assert_usable_after_reset("fmi2Instantiate -> fmi2GetReal")


def test_setup_experiment_in_initialisation_mode(slave):
    s = slave
    s.ok("fmi2SetupExperiment", s.fmu.setupExperiment, None, 0.0, None)
    s.ok("fmi2EnterInitializationMode", s.fmu.enterInitializationMode)
    st = call(s.fmu.setupExperiment, None, 0.0, None)
    seq = "fmi2SetupExperiment -> fmi2EnterInitializationMode -> fmi2SetupExperiment"
    s.expect("fmi2SetupExperiment in initialisation mode", st, ERROR, seq)
    s.assert_usable_after_reset(seq)


def test_outputs_readable_after_exit_initialisation(slave, variables):
    s = slave.initialise()
    s.assert_outputs_finite("right after fmi2ExitInitializationMode")
    s.all_outputs()  # Integer and Boolean outputs too


def test_outputs_in_initialization_mode_equal_those_after_exit(slave, input_table):
    """FMI 2.0 section 4.2.4: outputs read in Initialization Mode follow from the parameters
    and inputs set so far, and equal what fmi2ExitInitializationMode then leaves (issue 14)."""
    s = slave
    s.ok("fmi2SetupExperiment", s.fmu.setupExperiment, None, 0.0, None)
    s.ok("fmi2EnterInitializationMode", s.fmu.enterInitializationMode)
    before = s.all_outputs()
    input_table.apply(s, 0)
    in_init = s.all_outputs()
    s.ok("fmi2ExitInitializationMode", s.fmu.exitInitializationMode)
    after = s.all_outputs()
    differ = {k: (in_init[k], after[k]) for k in after if not (in_init[k] == after[k])}
    assert not differ, f"outputs read in Initialization Mode differ from those after exit: {differ}"
    assert all(math.isfinite(x) for x in in_init.values())
    if input_table.columns:
        assert before != in_init, "setting the inputs in Initialization Mode changed no output"


@pytest.mark.parametrize(
    "t_next, label",
    [(0.5, "skips ahead"), (0.0, "repeats the last step"), (-STEP, "goes back")],
)
def test_do_step_time_does_not_continue(slave, t_next, label):
    s = slave.initialise()
    s.step_ok(0.0)
    seq = f"init -> fmi2DoStep(0, {STEP}) -> fmi2DoStep({t_next}, {STEP})"
    s.expect(f"fmi2DoStep whose time {label}", s.do_step(t_next, STEP), ERROR, seq)
    s.assert_usable_after_reset(seq)


@pytest.mark.parametrize("h", [0.0, -STEP, math.nan, math.inf], ids=["zero", "negative", "nan", "inf"])
def test_do_step_bad_step_size(slave, h):
    s = slave.initialise()
    seq = f"init -> fmi2DoStep(0, {h})"
    s.expect(f"fmi2DoStep with h = {h}", s.do_step(0.0, h), ERROR, seq)
    s.assert_usable_after_reset(seq)


def test_do_step_past_stop_time(slave):
    s = slave.initialise(stop=10 * STEP)
    for k in range(10):
        s.step_ok(k * STEP)
    seq = f"setupExperiment(stop={10 * STEP}) -> init -> 10 steps -> fmi2DoStep({10 * STEP}, {STEP})"
    s.expect("fmi2DoStep past the stop time", s.do_step(10 * STEP, STEP), ERROR, seq)
    s.assert_usable_after_reset(seq)


def test_variable_step_sizes(slave):
    """canHandleVariableCommunicationStepSize: steps that are not multiples of an internal
    step are fine."""
    s = slave.initialise()
    t = 0.0
    for h in (0.005, 0.0013, 0.01, 0.0001, 0.0237):
        s.step_ok(t, h)
        t += h
    s.assert_outputs_finite(f"after variable steps to t={t}")
    assert math.isclose(s.fmu.getRealStatus(fmi2LastSuccessfulTime), t, rel_tol=1e-12)


def test_terminate_twice(slave):
    s = slave.initialise()
    s.step_ok(0.0)
    s.ok("fmi2Terminate", s.fmu.terminate, warning_ok=False)
    seq = "init -> fmi2DoStep -> fmi2Terminate -> fmi2Terminate"
    s.expect("second fmi2Terminate", call(s.fmu.terminate), ERROR, seq)
    s.assert_usable_after_reset(seq)


def test_do_step_after_terminate(slave):
    s = slave.initialise()
    s.step_ok(0.0)
    s.ok("fmi2Terminate", s.fmu.terminate)
    s.expect("fmi2DoStep after fmi2Terminate", s.do_step(STEP, STEP), ERROR)
    s.assert_usable_after_reset("fmi2Terminate -> fmi2DoStep")


def test_outputs_readable_after_terminate(slave):
    s = slave.initialise()
    s.step_ok(0.0)
    before = s.real_outputs()
    s.ok("fmi2Terminate", s.fmu.terminate)
    after = s.real_outputs()
    np.testing.assert_array_equal(before, after)


def test_error_state_blocks_stepping(slave):
    """After an fmi2Error only reset (or set state) helps: a step is refused too; the
    outputs stay readable for diagnosis."""
    s = slave.initialise()
    s.step_ok(0.0)
    before = s.real_outputs()
    s.expect("fmi2CancelStep", call(s.fmu.cancelStep), ERROR)
    np.testing.assert_array_equal(s.real_outputs(), before)
    seq = "init -> fmi2CancelStep (error) -> fmi2DoStep"
    s.expect("fmi2DoStep in the Error state", s.do_step(0.0, STEP), ERROR, seq)
    s.assert_usable_after_reset(seq)


def test_cancel_step(slave):
    s = slave.initialise()
    s.step_ok(0.0)
    seq = "init -> fmi2DoStep -> fmi2CancelStep"
    s.expect("fmi2CancelStep", call(s.fmu.cancelStep), ERROR, seq)
    s.assert_usable_after_reset(seq)


def test_reset_restores_start_values(slave, variables, fmu_case):
    """fmi2Reset goes back to the state after instantiation: parameters set before are
    forgotten, so the trajectory equals a fresh instance's."""
    s = slave.initialise()
    s.step_ok(0.0)
    ref = s.all_outputs()
    s.ok("fmi2Reset", s.fmu.reset, warning_ok=False)
    for name, value in fmu_case.probe.items():
        s.set_value(name, value)
    s.ok("fmi2Reset", s.fmu.reset, warning_ok=False)
    s.initialise()
    s.step_ok(0.0)
    assert s.all_outputs() == ref


# ----------------------------------------------------------------------------------------------
# Bad values


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf], ids=["nan", "+inf", "-inf"])
def test_nonfinite_real_input(slave, variables, real_input, value):
    s = slave
    v = variables[real_input]
    s.initialise()
    s.step_ok(0.0)
    seq = f"init -> fmi2DoStep -> fmi2SetReal({v.name} = {value})"
    st = call(s.fmu.setReal, [v.valueReference], [value])
    s.expect(f"fmi2SetReal({v.name}, {value})", st, ERROR, seq)
    errs = s.log.errors()
    assert errs and v.name in errs[-1].message, (
        f"the error message should name the input '{v.name}'; log:\n{s.log.tail()}"
    )
    s.assert_usable_after_reset(seq)


@pytest.mark.parametrize("value", [math.nan, math.inf], ids=["nan", "inf"])
def test_nonfinite_real_input_before_initialisation(slave, variables, value):
    s = slave
    v = variables.real_inputs[0]
    seq = f"fmi2Instantiate -> fmi2SetReal({v.name} = {value})"
    s.expect(f"fmi2SetReal({v.name}, {value})", call(s.fmu.setReal, [v.valueReference], [value]), ERROR, seq)
    s.assert_usable_after_reset(seq)


def test_nonfinite_real_parameter(slave, variables):
    s = slave
    p = next(v for v in variables.parameters if v.type == "Real")
    seq = f"fmi2Instantiate -> fmi2SetReal({p.name} = nan)"
    s.expect(f"fmi2SetReal({p.name}, nan)", call(s.fmu.setReal, [p.valueReference], [math.nan]), ERROR, seq)
    s.assert_usable_after_reset(seq)


def test_invalid_parameter_fails_initialisation(slave, fmu_case, invalid_parameter):
    """A parameter inside its declared range that a rule of the model refuses makes
    fmi2ExitInitializationMode fail with a message naming it (docs/design.md, section "FMI 2.0
    behaviour of the FMUs")."""
    s = slave
    value = fmu_case.invalid[invalid_parameter]
    s.set_value(invalid_parameter, value)
    s.ok("fmi2SetupExperiment", s.fmu.setupExperiment, None, 0.0, None)
    s.ok("fmi2EnterInitializationMode", s.fmu.enterInitializationMode)
    seq = f"fmi2Set {invalid_parameter} = {value!r} -> setup -> enter -> fmi2ExitInitializationMode"
    s.expect("fmi2ExitInitializationMode", call(s.fmu.exitInitializationMode), ERROR, seq)
    errs = s.log.errors()
    assert errs and invalid_parameter in errs[-1].message, (
        f"the error message should name '{invalid_parameter}'; log:\n{s.log.tail()}"
    )
    s.assert_usable_after_reset(seq)


def test_refused_parameter_fails_the_set_call(slave, fmu_case, refused_parameter):
    """A parameter outside its declared range, or a mode parameter set to a value that is not
    one of its items, is refused by the fmi2Set* call itself: fmi2Error, the message naming the
    parameter, the value and what is allowed, and the stored value unchanged."""
    s = slave
    v = s.vars[refused_parameter]
    value = fmu_case.refused[refused_parameter]
    if isinstance(value, tuple):  # (value, display unit)
        value = to_si(s.md, v, *value)
    setter, getter = {"Real": (s.fmu.setReal, s.fmu.getReal), "Integer": (s.fmu.setInteger, s.fmu.getInteger)}[v.type]
    seq = f"fmi2Instantiate -> fmi2Set{v.type}({refused_parameter} = {value!r})"
    s.expect(f"fmi2Set{v.type}({refused_parameter}, {value!r})", call(setter, [v.valueReference], [value]), ERROR, seq)
    errs = s.log.errors()
    assert errs, f"no error logged for {seq}"
    msg = errs[-1].message
    allowed = "allowed range [" if v.type == "Real" else "allowed "
    assert msg.startswith(f"fmi2Set{v.type}: {refused_parameter} = ") and f"is invalid: {allowed}" in msg, (
        f"the error message should name '{refused_parameter}', its value and what is allowed; log:\n{s.log.tail()}"
    )
    if v.type == "Integer":
        assert f"{refused_parameter} = {value} is invalid" in msg, f"an Integer shows as an integer: {msg}"
    stored = getter([v.valueReference])[0]
    assert stored == type(stored)(v.start), f"{refused_parameter}: stored {stored} after the refused set, start {v.start}"
    s.assert_usable_after_reset(seq)


GETTERS = {"Real": "getReal", "Integer": "getInteger", "Boolean": "getBoolean"}
SETTERS = {"Real": ("setReal", 1.0), "Integer": ("setInteger", 1), "Boolean": ("setBoolean", True)}


@pytest.mark.parametrize("ty", ["Real", "Integer", "Boolean"])
@pytest.mark.parametrize("op", ["get", "set"])
def test_unknown_value_reference(slave, variables, op, ty):
    s = slave.initialise()
    vr = variables.unknown_vr()
    if op == "get":
        f, args = getattr(s.fmu, GETTERS[ty]), ([vr],)
    else:
        name, value = SETTERS[ty]
        f, args = getattr(s.fmu, name), ([vr], [value])
    seq = f"init -> fmi2{op.capitalize()}{ty}([{vr}])"
    s.expect(f"fmi2{op.capitalize()}{ty} of unknown vr {vr}", call(f, *args), ERROR, seq)
    s.assert_usable_after_reset(seq)


def test_value_reference_of_another_type(slave, variables):
    """fmi2GetInteger with the value reference of a Real output is an unknown reference."""
    s = slave.initialise()
    v = variables.real_outputs[0]
    ints = {x.valueReference for x in variables.all if x.type == "Integer"}
    assert v.valueReference not in ints
    seq = f"init -> fmi2GetInteger([{v.valueReference}] = Real '{v.name}')"
    s.expect(seq, call(s.fmu.getInteger, [v.valueReference]), ERROR, seq)
    s.assert_usable_after_reset(seq)


def test_set_output(slave, variables):
    s = slave.initialise()
    v = variables.real_outputs[0]
    seq = f"init -> fmi2SetReal(output {v.name})"
    s.expect(seq, call(s.fmu.setReal, [v.valueReference], [1.0]), ERROR, seq)
    s.assert_usable_after_reset(seq)


def test_set_fixed_parameter_after_initialisation(slave, variables):
    s = slave.initialise()
    p = next((v for v in variables.parameters if v.variability == "fixed"), None)
    if p is None:
        pytest.skip("no fixed parameter")
    setter, value = SETTERS[p.type]
    start = {"Real": float, "Integer": int, "Boolean": lambda x: x in (True, "true", "1", 1)}[p.type](p.start)
    seq = f"init -> fmi2Set{p.type}(fixed parameter {p.name} = {start!r})"
    s.expect(seq, call(getattr(s.fmu, setter), [p.valueReference], [start]), ERROR, seq)
    s.assert_usable_after_reset(seq)


# ----------------------------------------------------------------------------------------------
# fmi2Instantiate arguments


def test_wrong_guid(make_slave, md):
    log = Log()
    s = make_slave("wrong_guid", log=log, instantiate=False)
    c = s.raw_instantiate(guid=b"{00000000-0000-0000-0000-000000000000}")
    assert c is None, f"fmi2Instantiate with a wrong GUID returned {c:#x}, expected NULL"
    assert log.errors(), "fmi2Instantiate with a wrong GUID should log why"
    assert "GUID" in log.errors()[-1].message, log.tail()

    # FMU2Slave with a wrong guid: instantiate() raises
    bad = FMU2Slave(
        guid="{wrong}",
        unzipDirectory=s.fmu.unzipDirectory,
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName="wrong_guid_2",
    )
    try:
        with pytest.raises(Exception, match="Failed to instantiate"):
            bad.instantiate(callbacks=log.callbacks)
    finally:
        bad.freeLibrary()


@pytest.mark.parametrize("name", [None, b""], ids=["NULL", "empty"])
def test_bad_instance_name(make_slave, name):
    s = make_slave("bad_name", instantiate=False)
    c = s.raw_instantiate(name=name)
    if c is not None:
        s.fmu.component = c  # freed at teardown
    assert c is None, f"fmi2Instantiate with instanceName={name!r} returned {c:#x}, expected NULL"


def test_wrong_fmu_type(make_slave):
    s = make_slave("model_exchange", instantiate=False)
    c = s.raw_instantiate(fmu_type=0)
    if c is not None:
        s.fmu.component = c
    assert c is None, "fmi2Instantiate(fmi2ModelExchange) of a Co-Simulation-only FMU should return NULL"


def _resource_location(unzipdir: Path, kind: str):
    res = unzipdir / "resources"
    if kind == "uri_trailing_slash":
        return (res.as_uri() + "/").encode()
    if kind == "uri_no_trailing_slash":
        return res.as_uri().encode()
    if kind == "file_uri_of_missing_dir":
        return (unzipdir / "no_such_dir").as_uri().encode()
    return None


@pytest.mark.parametrize(
    "kind", ["uri_trailing_slash", "uri_no_trailing_slash", "null", "file_uri_of_missing_dir"]
)
def test_resource_location(make_slave, unzipdir, kind):
    s = make_slave(f"resources_{kind}", instantiate=False)
    loc = _resource_location(unzipdir, kind)
    c = s.raw_instantiate(resources=loc)
    assert c is not None, f"fmi2Instantiate with resourceLocation={loc!r} returned NULL\n{s.log.tail()}"
    s.fmu.component = c
    s.initialise()
    for k in range(4):
        s.step_ok(k * STEP)
    s.assert_outputs_finite(f"with resourceLocation={loc!r}")


def test_free_instance_after_error(make_slave):
    s = make_slave("free_after_error")
    s.expect("fmi2DoStep before initialisation", s.do_step(0.0, STEP), ERROR)
    s.fmu.fmi2FreeInstance(s.fmu.component)
    s.fmu.component = None
    # the library is still loaded and a new instance works
    s2 = make_slave("after_free")
    s2.initialise()
    s2.step_ok(0.0)
    s2.assert_outputs_finite("in an instance made after freeing one in the Error state")


def test_free_instance_in_every_state(make_slave):
    """fmi2FreeInstance right after instantiation, in initialisation mode, after steps and
    after terminate: no crash."""
    for stage in range(4):
        s = make_slave(f"free_{stage}")
        if stage >= 1:
            s.fmu.setupExperiment(None, 0.0, None)
            s.fmu.enterInitializationMode()
        if stage >= 2:
            s.fmu.exitInitializationMode()
            s.step_ok(0.0)
        if stage >= 3:
            s.fmu.terminate()
        s.fmu.fmi2FreeInstance(s.fmu.component)
        s.fmu.component = None


def test_null_component(slave):
    """Every entry point checks the instance pointer: NULL -> fmi2Error, no crash."""
    f = slave.fmu
    assert call(f.fmi2DoStep, None, 0.0, STEP, 1) == ERROR
    assert call(f.fmi2Reset, None) == ERROR
    assert call(f.fmi2Terminate, None) == ERROR
    vr = (ctypes.c_uint * 1)(0)
    val = (ctypes.c_double * 1)()
    assert call(f.fmi2GetReal, None, vr, 1, val) == ERROR
    f.fmi2FreeInstance(None)


# ----------------------------------------------------------------------------------------------
# Status family and unsupported functions


def test_status_family(slave, input_table):
    s = slave.initialise()
    n = 37
    run_case(s, input_table, 0, n, record=False)
    t = s.fmu.getRealStatus(fmi2LastSuccessfulTime)
    assert math.isclose(t, n * STEP, rel_tol=1e-12), f"fmi2LastSuccessfulTime = {t}, expected {n * STEP}"
    assert s.fmu.getBooleanStatus(fmi2Terminated) is False

    def status(f, kind, ctype):
        return call(f, s.fmu.component, kind, ctypes.byref(ctype()))

    from fmpy.fmi2 import fmi2Integer, fmi2Status, fmi2String

    got = {
        "fmi2GetStatus(fmi2DoStepStatus)": status(s.fmu.fmi2GetStatus, fmi2DoStepStatus, fmi2Status),
        "fmi2GetIntegerStatus": status(s.fmu.fmi2GetIntegerStatus, fmi2DoStepStatus, fmi2Integer),
        "fmi2GetStringStatus(fmi2PendingStatus)": status(s.fmu.fmi2GetStringStatus, fmi2PendingStatus, fmi2String),
    }
    wrong = {k: status_name(v) for k, v in got.items() if v != DISCARD}
    assert not wrong, f"expected fmi2Discard from {wrong}"
    # fmi2Discard of a status query does not stop the simulation
    s.step_ok(n * STEP)
    assert math.isclose(s.fmu.getRealStatus(fmi2LastSuccessfulTime), (n + 1) * STEP, rel_tol=1e-12)
    s.ok("fmi2Terminate", s.fmu.terminate)
    assert math.isclose(s.fmu.getRealStatus(fmi2LastSuccessfulTime), (n + 1) * STEP, rel_tol=1e-12)


def test_unsupported_functions(slave, variables):
    s = slave.initialise()
    vr = (ctypes.c_uint * 1)(variables.real_outputs[0].valueReference)
    order = (ctypes.c_int * 1)(1)
    val = (ctypes.c_double * 1)(0.0)
    cases = {
        "fmi2GetRealOutputDerivatives": lambda: s.fmu.fmi2GetRealOutputDerivatives(s.fmu.component, vr, 1, order, val),
        "fmi2SetRealInputDerivatives": lambda: s.fmu.fmi2SetRealInputDerivatives(
            s.fmu.component, (ctypes.c_uint * 1)(variables.real_inputs[0].valueReference), 1, order, val
        ),
        "fmi2GetDirectionalDerivative": lambda: s.fmu.fmi2GetDirectionalDerivative(
            s.fmu.component, vr, 1, (ctypes.c_uint * 1)(variables.real_inputs[0].valueReference), 1, val, val
        ),
    }
    for name, f in cases.items():
        st = call(f)
        s.expect(name, st, ERROR, f"init -> {name}")
        s.ok("fmi2Reset", s.fmu.reset, warning_ok=False)
        s.initialise()


def test_debug_logging_categories(slave, md):
    s = slave
    cats = [c.name for c in md.logCategories]
    assert cats, "the modelDescription declares no LogCategories"
    assert call(s.fmu.setDebugLogging, True, cats) in (OK, None)
    assert call(s.fmu.setDebugLogging, False, []) in (OK, None)
    s.expect("fmi2SetDebugLogging(unknown category)", call(s.fmu.setDebugLogging, True, ["noSuchCategory"]), ERROR)
    s.assert_usable_after_reset("fmi2SetDebugLogging(noSuchCategory)")


def test_run_with_logging_on(make_slave, input_table):
    """loggingOn = true at instantiation and every category on: the standard case runs and
    every message has a declared category."""
    s = make_slave("verbose", instantiate=False)
    s.instantiate(logging_on=True)
    s.ok("fmi2SetDebugLogging", s.fmu.setDebugLogging, True, [])
    s.initialise()
    run_case(s, input_table, 0, 50, record=False)
    declared = {c.name for c in s.md.logCategories}
    odd = [str(r) for r in s.log.records if r.category not in declared]
    assert not odd, f"messages with undeclared categories: {odd[:5]}"


# ----------------------------------------------------------------------------------------------
# Several instances, FMU state


def test_two_instances_are_independent(make_slave, fmu_case, variables, input_table):
    check_probe = [n for n in fmu_case.probe if variables[n].causality == "parameter"]
    assert check_probe, f"{fmu_case.id}: no probe parameters in harness.FMUS"
    a = make_slave("a")
    b = make_slave("b")
    for name, value in fmu_case.probe.items():
        b.set_value(name, value)
    a.initialise()
    b.initialise()
    n = 100
    b0 = b.all_outputs()
    ra = run_case(a, input_table, 0, n)
    assert b.all_outputs() == b0, "stepping instance a changed the outputs of instance b"
    rb = run_case(b, input_table, 0, n)
    changed = [k for k in ra[-1] if ra[-1][k] != rb[-1][k]]
    assert changed, f"instances with different parameters ({fmu_case.probe}) gave identical outputs"

    # a third instance with the default parameters reproduces a exactly
    c = make_slave("c").initialise()
    rc = run_case(c, input_table, 0, n)
    assert rc == ra, "two instances with the same parameters and inputs gave different trajectories"


def test_interleaved_instances(make_slave, input_table):
    """Two instances stepped alternately reproduce a single instance's trajectory."""
    solo = make_slave("solo").initialise()
    ref = run_case(solo, input_table, 0, 60)
    a = make_slave("a").initialise()
    b = make_slave("b").initialise()
    ra, rb = [], []
    for k in range(60):
        for s, r in ((a, ra), (b, rb)):
            input_table.apply(s, k)
            s.step_ok(k * STEP)
            r.append(s.all_outputs())
    assert ra == ref and rb == ref


def test_fmu_state_round_trip(make_slave, input_table):
    n1, n2 = 40, 60
    s = make_slave("state").initialise()
    run_case(s, input_table, 0, n1, record=False)
    state = s.fmu.getFMUstate()
    traj1 = run_case(s, input_table, n1, n1 + n2)

    s.fmu.setFMUstate(state)
    assert math.isclose(s.fmu.getRealStatus(fmi2LastSuccessfulTime), n1 * STEP, rel_tol=1e-12)
    traj2 = run_case(s, input_table, n1, n1 + n2)
    assert traj2 == traj1, "fmi2SetFMUstate then the same steps gave a different trajectory"

    data = s.fmu.serializeFMUstate(state)
    assert len(data) > 0
    s.fmu.freeFMUstate(state)
    state2 = s.fmu.deSerializeFMUstate(data)
    s.fmu.setFMUstate(state2)
    traj3 = run_case(s, input_table, n1, n1 + n2)
    assert traj3 == traj1, "serialize -> deserialize -> fmi2SetFMUstate gave a different trajectory"
    s.fmu.freeFMUstate(state2)

    # the serialized state restores into another, fresh instance
    other = make_slave("other")
    st3 = other.fmu.deSerializeFMUstate(data)
    other.fmu.setFMUstate(st3)
    other.fmu.freeFMUstate(st3)
    traj4 = run_case(other, input_table, n1, n1 + n2)
    assert traj4 == traj1, "a serialized state restored into another instance gave a different trajectory"


def test_set_fmu_state_leaves_error_state(make_slave, input_table):
    """fmi2SetFMUstate is also a way out of the Error state."""
    s = make_slave("state_error").initialise()
    run_case(s, input_table, 0, 10, record=False)
    state = s.fmu.getFMUstate()
    ref = run_case(s, input_table, 10, 20)
    s.expect("fmi2CancelStep", call(s.fmu.cancelStep), ERROR)
    s.fmu.setFMUstate(state)
    s.fmu.freeFMUstate(state)
    assert run_case(s, input_table, 10, 20) == ref


def test_serialized_state_of_another_fmu(fmu_id, slave, tmp_path):
    """A state serialized by another FMU is refused (fmi2Error), and the instance recovers."""
    import fmpy
    from harness import fmu_file, read_md, require_file

    other_id = FMU_IDS[(FMU_IDS.index(fmu_id) + 1) % len(FMU_IDS)]
    path = require_file(fmu_file(other_id), f"FMU {other_id}:", "run `cargo xtask package`")
    d = tmp_path / other_id
    fmpy.extract(str(path), str(d))
    other = Slave(d, read_md(path), "other").instantiate()
    try:
        other.initialise()
        other.step_ok(0.0)
        st = other.fmu.getFMUstate()
        data = other.fmu.serializeFMUstate(st)
        other.fmu.freeFMUstate(st)
    finally:
        other.free()
    s = slave.initialise()
    seq = f"init -> fmi2DeSerializeFMUstate(state serialized by {other_id})"
    s.expect(seq, call(lambda: s.fmu.deSerializeFMUstate(data)), ERROR, seq)
    s.assert_usable_after_reset(seq)


def test_get_fmu_state_in_error_state(slave):
    s = slave.initialise()
    s.expect("fmi2CancelStep", call(s.fmu.cancelStep), ERROR)
    s.expect("fmi2GetFMUstate in the Error state", call(s.fmu.getFMUstate), ERROR)
    s.assert_usable_after_reset("fmi2CancelStep -> fmi2GetFMUstate")


def test_deserialize_garbage(slave):
    s = slave.initialise()
    seq = "init -> fmi2DeSerializeFMUstate(b'not a state')"
    st = call(lambda: s.fmu.deSerializeFMUstate(b"not a state"))
    s.expect(seq, st, ERROR, seq)
    s.assert_usable_after_reset(seq)


# ----------------------------------------------------------------------------------------------
# Logging


def test_custom_logger_gets_errors_with_component_environment(make_slave):
    env = 0x5EED_F00D
    log = Log(env=env)
    s = make_slave("logged", log=log)
    s.expect("fmi2DoStep before initialisation", s.do_step(0.0, STEP), ERROR)
    errs = log.errors()
    assert errs, "no error message reached the logger"
    r = errs[-1]
    assert r.env == env, f"componentEnvironment {r.env!r} passed back, expected {env:#x}"
    assert r.instance == "logged"
    assert r.status == ERROR
    assert r.category == "logStatusError", r.category
    assert r.format == "%s", f"the message should be passed as an argument of the format '%s', got format {r.format!r}"
    assert "fmi2DoStep" in r.message and r.message.strip(), r.message


def test_callbacks_struct_may_be_freed_after_instantiate(make_slave, unzipdir, md):
    """The FMU copies the callbacks at fmi2Instantiate: overwriting the struct afterwards
    does not stop messages reaching the logger (and allocateMemory/freeMemory are NULL)."""
    log = Log(env=7)
    s = make_slave("copied_callbacks", log=log, instantiate=False)
    scratch = fmi2CallbackFunctions()
    ctypes.pointer(scratch)[0] = log.callbacks  # copy
    c = s.raw_instantiate(callbacks=scratch)
    assert c is not None, log.tail()
    s.fmu.component = c
    ctypes.memset(ctypes.addressof(scratch), 0, ctypes.sizeof(scratch))
    s.expect("fmi2DoStep before initialisation", s.do_step(0.0, STEP), ERROR)
    assert log.errors() and log.errors()[-1].env == 7, "the logger was not called after its struct was cleared"


def test_logger_through_fmpy_printf_proxy(make_slave):
    """FMPy's own way of taking a Python logger (addLoggerProxy formats the message with the
    variadic arguments): the formatted text is the message."""
    from fmpy.fmi1 import printLogMessage
    from fmpy.logging import addLoggerProxy

    got = []

    def logger(env, name, status, category, message):
        got.append((env, name, status, category, message))

    cb = fmi2CallbackLoggerTYPE(logger)
    callbacks = fmi2CallbackFunctions()
    callbacks.logger = cb
    callbacks.componentEnvironment = 42
    restore = fmi2CallbackFunctions()
    restore_cb = fmi2CallbackLoggerTYPE(printLogMessage)
    restore.logger = restore_cb
    addLoggerProxy(ctypes.byref(callbacks))  # sets FMPy's (process-wide) proxy target
    try:
        s = make_slave("proxied", instantiate=False)
        s.fmu.instantiate(callbacks=callbacks)
        s.do_step(0.0, STEP)
        s.fmu.fmi2FreeInstance(s.fmu.component)
        s.fmu.component = None
    finally:
        addLoggerProxy(ctypes.byref(restore))  # back to FMPy's printing logger
        _keep_alive.append((restore, restore_cb, cb, callbacks))
    errors = [g for g in got if g[2] == ERROR]
    assert errors, "no message through FMPy's logger proxy"
    env, name, status, category, message = errors[-1]
    assert env == 42 and name == b"proxied" and category == b"logStatusError"
    assert b"fmi2DoStep" in message and b"%s" not in message, message


_keep_alive: list = []  # ctypes callbacks FMPy's native proxy may still point to
