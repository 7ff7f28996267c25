"""The FMI 3.0 Co-Simulation archives (`target/fmu3`, `target/fmu-test3`; issue 28), tested
with FMPy's FMI 3 support, an importer independent of this project:

- FMPy's validation (schema and rules) finds no problem in any of them;
- they declare the same variables as the FMI 2.0 archives (names, value references,
  causality, variability, start values, units, ranges), plus `time`, the independent
  variable FMI 3.0 requires;
- the library exports every function of `fmi3Functions.h`;
- FMPy's `simulate_fmu` replays each FMU's standard case (`modelDescriptions/<id>_in.csv`)
  on the 3.0 archive with results equal, bit for bit, to the same replay on the 2.0 archive,
  and within the reference result's tolerance of `<id>_ref.csv`;
- FMU3Slave call by call: `fmi3DoStep`'s out-arguments, the termination request of
  `feature_probe` as `terminateSimulation`, Enumerations through Int64, Strings, FMU state
  get/set/serialize, and the refusals (setting `time`, an Enumeration as Int32, a type the
  FMU has no variable of, Event Mode) each an `fmi3Error` with a message naming the call.
"""

from __future__ import annotations

import ctypes
import zipfile

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi3 import FMU3Slave
from fmpy.util import read_csv
from fmpy.validation import validate_fmu

from harness import FMU_IDS, MD_DIR, STEP, STOP, fmu3_file, fmu_file, probe_fmu_file
from test_reference_results import compare

ALL = [*FMU_IDS, "feature_probe"]


def fmu2_file(fmu_id: str):
    return probe_fmu_file() if fmu_id == "feature_probe" else fmu_file(fmu_id)


@pytest.mark.parametrize("model", ALL)
def test_fmi3_validates(model):
    path = fmu3_file(model)
    problems = validate_fmu(str(path))
    assert problems == [], f"validate_fmu({path}) found:\n" + "\n".join(f"  - {p}" for p in problems)
    md = read_model_description(str(path))
    assert md.fmiVersion == "3.0" and md.coSimulation is not None and md.modelExchange is None


def described(v):
    return (v.name, v.valueReference, v.causality, v.variability, v.start, v.unit, v.displayUnit, v.min, v.max, v.description)


@pytest.mark.parametrize("model", ALL)
def test_fmi3_declares_the_fmi2_variables(model):
    md2 = read_model_description(str(fmu2_file(model)))
    md3 = read_model_description(str(fmu3_file(model)))
    assert md3.guid == md2.guid, "instantiationToken is the FMI 2.0 GUID"
    v3 = [v for v in md3.modelVariables if v.causality != "independent"]
    (time,) = [v for v in md3.modelVariables if v.causality == "independent"]
    assert time.name == "time" and time.type == "Float64"
    assert time.valueReference not in {v.valueReference for v in md2.modelVariables}
    assert [described(v) for v in v3] == [described(v) for v in md2.modelVariables]
    types = {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean", "String": "String", "Enumeration": "Enumeration"}
    assert [v.type for v in v3] == [types[v.type] for v in md2.modelVariables]
    assert [u.variable.valueReference for u in md3.outputs] == [u.variable.valueReference for u in md2.outputs]
    deps2 = {u.variable.valueReference: sorted(d.valueReference for d in (u.dependencies or [])) for u in md2.initialUnknowns}
    deps3 = {u.variable.valueReference: sorted(d.valueReference for d in (u.dependencies or [])) for u in md3.initialUnknowns}
    assert deps3 == deps2
    assert md3.defaultExperiment.stepSize == md2.defaultExperiment.stepSize


def fmi3_functions() -> list[str]:
    import fmpy

    header = (fmpy.__file__.rsplit("/", 1)[0]) + "/c-code/fmi3Functions.h"
    names = []
    for line in open(header):
        parts = line.split()
        if len(parts) >= 3 and parts[0] == "#define" and parts[2].startswith("fmi3FullName("):
            names.append(parts[1])
    return sorted(set(names))


@pytest.mark.parametrize("model", ALL)
def test_fmi3_library_exports_every_function(model, tmp_path):
    unzipdir = extract(str(fmu3_file(model)), str(tmp_path / model))
    lib = ctypes.CDLL(f"{unzipdir}/binaries/x86_64-linux/{model}.so")
    names = fmi3_functions()
    assert len(names) == 75, names
    missing = [n for n in names if not hasattr(lib, n)]
    assert missing == []
    with zipfile.ZipFile(fmu3_file(model)) as z:
        folders = sorted({n.split("/")[1] for n in z.namelist() if n.startswith("binaries/") and n.count("/") == 2})
    assert "x86_64-linux" in folders and set(folders) <= {"x86_64-linux", "x86_64-windows", "aarch64-linux"}, folders


def test_fmi3_replays_the_standard_case_as_fmi2(fmu_id):
    ref_csv = MD_DIR / f"{fmu_id}_ref.csv"
    inputs = read_csv(str(MD_DIR / f"{fmu_id}_in.csv"))
    md = read_model_description(str(fmu2_file(fmu_id)))
    names = [u.variable.name for u in md.outputs]
    runs = {}
    for version, path in (("2.0", fmu2_file(fmu_id)), ("3.0", fmu3_file(fmu_id))):
        runs[version] = simulate_fmu(
            str(path), start_time=0.0, stop_time=STOP, step_size=STEP, output_interval=STEP, input=inputs, output=names
        )
    a, b = runs["2.0"], runs["3.0"]
    assert len(a) == len(b)
    for n in ["time", *names]:
        np.testing.assert_array_equal(np.asarray(b[n], float), np.asarray(a[n], float), err_msg=f"{fmu_id}: {n}")
    compare(fmu_id, "simulate_fmu, FMI 3.0", read_csv(str(ref_csv)), {n: b[n] for n in names}, np.asarray(b["time"]), ref_csv)


class Log:
    def __init__(self):
        self.lines = []

    def __call__(self, env, status, category, message):
        self.lines.append((status, category.decode(), message.decode()))

    def text(self):
        return "\n".join(m for _, _, m in self.lines)


def slave3(fmu_id, tmp_path, log):
    path = fmu3_file(fmu_id)
    md = read_model_description(str(path))
    unzipdir = extract(str(path), str(tmp_path / f"{fmu_id}3"))
    s = FMU3Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier=md.coSimulation.modelIdentifier, instanceName="t")
    s.instantiate(logMessage=log)
    return s, {v.name: v for v in md.modelVariables}


def test_fmi3slave_steps_and_reports_through_do_step(tmp_path):
    log = Log()
    s, v = slave3("fes_bike", tmp_path, log)
    s.enterInitializationMode(startTime=0.0, stopTime=1.0)
    s.exitInitializationMode()
    t = 0.0
    for _ in range(20):
        event, terminate, early, last = s.doStep(currentCommunicationPoint=t, communicationStepSize=STEP)
        t += STEP
        assert (event, terminate, early) == (False, False, False)
        assert last == pytest.approx(t, abs=1e-12)
    (now,) = s.getFloat64([v["time"].valueReference])
    assert now == pytest.approx(t, abs=1e-12)
    # FMU state: save, step on, restore; the restored instance steps as before.
    state = s.getFMUState()
    crank = v["crank_angle"].valueReference
    s.doStep(currentCommunicationPoint=t, communicationStepSize=STEP)
    (after,) = s.getFloat64([crank])
    blob = s.serializeFMUState(state)
    s.setFMUState(s.deserializeFMUState(blob))
    s.doStep(currentCommunicationPoint=t, communicationStepSize=STEP)
    assert s.getFloat64([crank]) == [after]
    s.freeFMUState(state)
    s.terminate()
    s.freeInstance()


def expect_error(s, log, call, *words):
    from fmpy.fmi1 import FMICallException

    before = len(log.lines)
    with pytest.raises(FMICallException):
        call()
    text = "\n".join(m for _, _, m in log.lines[before:])
    for w in words:
        assert w in text, f"{w!r} not in {text!r}"
    assert "fmi2" not in text, f"an FMI 2.0 name in an FMI 3.0 message: {text!r}"


def test_fmi3slave_refusals_name_the_call(tmp_path):
    log = Log()
    s, v = slave3("fes_bike", tmp_path, log)
    expect_error(s, log, lambda: s.enterEventMode(), "fmi3EnterEventMode", "hasEventMode")
    s.reset()
    s.enterInitializationMode(startTime=0.0)
    expect_error(s, log, lambda: s.setFloat64([v["time"].valueReference], [1.0]), "fmi3SetFloat64", "independent")
    s.reset()
    s.enterInitializationMode(startTime=0.0)
    speed = v["crank_speed"].valueReference
    expect_error(s, log, lambda: s.getFloat32([speed]), "fmi3GetFloat32", "no Float32")
    s.reset()
    s.enterInitializationMode(startTime=0.0)
    expect_error(s, log, lambda: s.getInt64([speed]), "fmi3GetInt64", "not an Enumeration")
    s.reset()
    s.enterInitializationMode(startTime=0.0)
    first = next(x for x in v.values() if x.causality == "parameter" and x.type == "Float64" and x.max is not None)
    expect_error(s, log, lambda: s.setFloat64([first.valueReference], [float(first.max) * 2 + 1]), "fmi3SetFloat64", first.name)
    s.freeInstance()


def test_feature_probe_through_fmi3slave(tmp_path):
    """Enumerations as Int64, Strings, a settable state start, and the termination request."""
    log = Log()
    s, v = slave3("feature_probe", tmp_path, log)
    vr = lambda n: v[n].valueReference  # noqa: E731
    s.setInt64([vr("mode")], [2])
    s.setString([vr("label")], ["P"])
    s.setFloat64([vr("x"), vr("stop_at")], [2.0, 0.02])
    s.enterInitializationMode(startTime=0.0)
    s.setString([vr("command")], ["go"])
    s.exitInitializationMode()
    assert s.getInt64([vr("mode_out")]) == [2]
    assert s.getString([vr("echo")]) == [b"P:go"] or s.getString([vr("echo")]) == ["P:go"]
    expect_error(s, log, lambda: s.getInt32([vr("mode_out")]), "fmi3GetInt32", "Enumeration")
    s.reset()
    s.setFloat64([vr("stop_at")], [0.02])
    s.enterInitializationMode(startTime=0.0)
    s.exitInitializationMode()
    t, terminate = 0.0, False
    for k in range(10):
        _, terminate, _, last = s.doStep(currentCommunicationPoint=t, communicationStepSize=0.01)
        t += 0.01
        if terminate:
            break
    assert terminate and k == 1 and last == pytest.approx(0.02)
    s.terminate()
    s.freeInstance()
