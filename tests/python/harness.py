"""Helpers of the FMPy conformance tests (the fixtures are in conftest.py).

The FMUs under test are the packaged ones (`cargo xtask package` writes them), found in
`$FES_FMU_DIR` or else `<repo>/target/fmu`. Every test is parametrised over `FMUS`: adding an
FMU is one entry there. Variable names, value references, types and start values always come
from the FMU's modelDescription; the entries below only name the parameters a test changes
(checked against the modelDescription, so a rename fails loudly).

A missing FMU file makes the tests FAIL (not skip) with a message saying to package.
"""

from __future__ import annotations

import ctypes
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import fmpy
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2True,
)

REPO = Path(__file__).resolve().parents[2]
MD_DIR = REPO / "modelDescriptions"
STEP = 0.005
STOP = 2.0

STATUS_NAMES = ["fmi2OK", "fmi2Warning", "fmi2Discard", "fmi2Error", "fmi2Fatal", "fmi2Pending"]
OK, WARNING, DISCARD, ERROR = 0, 1, 2, 3


@dataclass(frozen=True)
class FmuCase:
    """One FMU under test.

    probe: parameters a test sets to values other than their defaults (name -> value, or
    (value, display unit) as FMPy's start_values accept), chosen so that the standard case's
    outputs change; at least one fixed and, where the FMU has one, one tunable parameter.
    invalid: parameter values inside their declared range that a rule of the model refuses, so
    fmi2ExitInitializationMode must fail (docs/design.md, section "FMI 2.0 behaviour of the
    FMUs"), each tried alone; the error message must name the parameter.
    refused: parameter values outside their declared range, or (a mode parameter) not one of
    its items, that the fmi2Set* call itself must refuse, each tried alone; the error message
    must name the parameter, the value and the allowed range or items.
    """

    id: str
    probe: dict[str, Any] = field(default_factory=dict)
    invalid: dict[str, Any] = field(default_factory=dict)
    refused: dict[str, Any] = field(default_factory=dict)


FMUS = [
    FmuCase(
        "fes_bike",
        probe={"body_mass": 85.0, "initial_crank_angle": (120.0, "deg")},
        invalid={"crank_x": 0.80},
        refused={"body_mass": -70.0, "crank_length": 0.0, "gear_ratio": 0.0, "flywheel_radius": -0.2, "drive_mode": 2},
    ),
    FmuCase(
        "fes_muscle",
        probe={"frequency": 25.0, "pulse_width_max": 450.0},
        invalid={"d_sat": 100.0},
        refused={"rf_f_max": 0.0, "t_fat": 0.0, "model": 9},
    ),
    FmuCase(
        "fes_controller",
        probe={"cadence_reference": (45.0, "rpm"), "pulse_width_max": 400.0},
        invalid={"k6_output_min": 0.9},
        refused={"sample_period": -0.005, "push_start": (400.0, "deg"), "cadence_reference": 1e308, "law": 9},
    ),
]
FMU_IDS = [c.id for c in FMUS]
CASES = {c.id: c for c in FMUS}


def fmu_dir() -> Path:
    env = os.environ.get("FES_FMU_DIR")
    return Path(env) if env else REPO / "target" / "fmu"


def fmu_file(fmu_id: str) -> Path:
    return fmu_dir() / f"{fmu_id}.fmu"


def probe_fmu_file(fmu_id: str = "feature_probe") -> Path:
    """A test FMU (feature_probe): $FES_TEST_FMU_DIR or target/fmu-test."""
    env = os.environ.get("FES_TEST_FMU_DIR")
    d = Path(env) if env else REPO / "target" / "fmu-test"
    return require_file(d / f"{fmu_id}.fmu", f"test FMU {fmu_id}:", "run `cargo xtask package --tests`")


def fescycle_exe() -> Path:
    """The fescycle binary `cargo xtask package` builds ($FESCYCLE overrides)."""
    env = os.environ.get("FESCYCLE")
    return require_file(
        Path(env) if env else REPO / "target" / "release" / "fescycle", "fescycle:", "run `cargo xtask package`"
    )


def run_fescycle(*args, cwd=None) -> str:
    """Run fescycle with the packaged FMUs; fails the test with its stderr when it fails."""
    import subprocess

    env = dict(os.environ, FES_FMU_DIR=str(fmu_dir()))
    p = subprocess.run([str(fescycle_exe()), *map(str, args)], cwd=cwd, env=env, capture_output=True, text=True)
    if p.returncode != 0:
        pytest.fail(f"fescycle {' '.join(map(str, args))} failed ({p.returncode}):\n{p.stderr}", pytrace=False)
    return p.stdout


def read_results(path: Path) -> dict[str, list[str]]:
    """A fescycle results.csv as columns of text cells (Strings unquoted)."""
    import csv

    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return {name: [r[i] for r in rows[1:]] for i, name in enumerate(rows[0])}


def require_file(path: Path, what: str, fix: str) -> Path:
    if not path.is_file():
        pytest.fail(f"{what} {path} does not exist: {fix}", pytrace=False)
    return path


def status_name(s: int) -> str:
    return STATUS_NAMES[s] if 0 <= s < len(STATUS_NAMES) else f"illegal status {s}"


def call(f, *args) -> int:
    """Status of an FMPy call: FMPy 0.3.32 raises FMICallException for every status above
    fmi2Warning (fmi2Discard included), and returns the status otherwise."""
    try:
        r = f(*args)
    except FMICallException as e:
        return e.status
    return OK if r is None else r


# ---------------------------------------------------------------------------------------------
# Model descriptions


class Variables:
    """The modelDescription's variables, looked up by name, causality and type."""

    def __init__(self, md):
        self.md = md
        self.all = list(md.modelVariables)
        self.by_name = {v.name: v for v in self.all}
        self.inputs = [v for v in self.all if v.causality == "input"]
        self.outputs = [v for v in self.all if v.causality == "output"]
        self.parameters = [v for v in self.all if v.causality == "parameter"]
        self.real_inputs = [v for v in self.inputs if v.type == "Real"]
        self.real_outputs = [v for v in self.outputs if v.type == "Real"]

    def __getitem__(self, name):
        try:
            return self.by_name[name]
        except KeyError:
            raise AssertionError(
                f"{self.md.coSimulation.modelIdentifier}: no variable '{name}' in the modelDescription"
            ) from None

    def unknown_vr(self) -> int:
        return max(v.valueReference for v in self.all) + 1000


def read_md(path: Path):
    return fmpy.read_model_description(str(path), validate=False)


def md_real_inputs(fmu_id: str) -> list[str]:
    """Names of the Real inputs (collection time): from the packaged FMU, else from the XML in
    the repository, else a placeholder whose test then fails on the missing FMU."""
    for p in (fmu_file(fmu_id), MD_DIR / f"{fmu_id}.xml"):
        if p.is_file():
            try:
                md = read_md(p)
            except Exception:
                continue
            names = [v.name for v in md.modelVariables if v.causality == "input" and v.type == "Real"]
            if names:
                return names
    return ["<no modelDescription>"]


# ---------------------------------------------------------------------------------------------
# Logging: a callback that receives the FMU's messages without FMPy's printf proxy.
#
# The FMUs call the logger as logger(env, name, status, category, "%s", message) (FMI 2.0
# importers may treat the message as a printf format). This callback declares the variadic
# argument as a sixth pointer (what the SysV x86-64 and AAPCS64 Linux conventions pass it as)
# and reads it only when the format is exactly "%s"; otherwise it takes the format as the text.

LoggerWithArg = ctypes.CFUNCTYPE(
    None, ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_char_p, ctypes.c_void_p
)


@dataclass
class LogRecord:
    env: int | None
    instance: str
    status: int
    category: str
    message: str
    format: str

    def __str__(self):
        return f"[{status_name(self.status)}] {self.instance} {self.category}: {self.message}"


class Log:
    """Collects log messages; keeps the ctypes callback and callbacks struct alive."""

    def __init__(self, env: int | None = None):
        self.records: list[LogRecord] = []

        def cb(env_, name, status, category, fmt, arg):
            fmt_s = fmt.decode("utf-8", "replace") if fmt else ""
            if fmt_s == "%s" and arg:
                text = ctypes.string_at(arg).decode("utf-8", "replace")
            else:
                text = fmt_s
            self.records.append(
                LogRecord(
                    env_,
                    name.decode("utf-8", "replace") if name else "",
                    status,
                    category.decode("utf-8", "replace") if category else "",
                    text,
                    fmt_s,
                )
            )

        self._cb = LoggerWithArg(cb)
        self.callbacks = fmi2CallbackFunctions()
        # fmi2CallbackFunctions.logger has FMPy's 5-argument type; store our 6-argument one.
        self.callbacks.logger = ctypes.cast(self._cb, fmi2CallbackLoggerTYPE)
        # allocateMemory / freeMemory / stepFinished stay NULL (canNotUseMemoryManagementFunctions)
        self.callbacks.componentEnvironment = env

    def tail(self, n: int = 8) -> str:
        if not self.records:
            return "(the FMU logged nothing)"
        return "\n".join(f"    {r}" for r in self.records[-n:])

    def errors(self) -> list[LogRecord]:
        return [r for r in self.records if r.status >= ERROR]


# ---------------------------------------------------------------------------------------------
# Slaves


class Slave:
    """An FMU2Slave with its log, plus helpers that assert statuses informatively."""

    def __init__(self, unzipdir: Path, md, name: str, log: Log | None = None):
        self.md = md
        self.vars = Variables(md)
        self.log = log if log is not None else Log()
        self.name = name
        self.fmu = FMU2Slave(
            guid=md.guid,
            unzipDirectory=str(unzipdir),
            modelIdentifier=md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.freed = False

    # --- instantiation

    def instantiate(self, logging_on=False):
        self.fmu.instantiate(callbacks=self.log.callbacks, loggingOn=logging_on)
        return self

    def raw_instantiate(self, name=..., guid=..., resources=..., fmu_type=1, callbacks=None):
        """fmi2Instantiate with explicit arguments (None = NULL); returns the component or None."""
        name = self.name.encode() if name is ... else name
        guid = self.md.guid.encode() if guid is ... else guid
        if resources is ...:
            resources = (Path(self.fmu.unzipDirectory) / "resources").as_uri().encode()
        cbs = self.log.callbacks if callbacks is None else callbacks
        return self.fmu.fmi2Instantiate(name, fmu_type, guid, resources, ctypes.byref(cbs), 0, 0)

    def free(self):
        if not self.freed:
            self.freed = True
            if self.fmu.component is not None:
                self.fmu.fmi2FreeInstance(self.fmu.component)
                self.fmu.component = None
            self.fmu.freeLibrary()

    # --- status assertions

    def expect(self, what: str, status: int, expected, calls: str = ""):
        exp = expected if isinstance(expected, (tuple, list, set)) else (expected,)
        if status not in exp:
            raise AssertionError(
                f"{self.md.coSimulation.modelIdentifier}: {what} returned {status_name(status)}, "
                f"expected {' or '.join(status_name(e) for e in exp)}"
                + (f"\n  call sequence: {calls}" if calls else "")
                + f"\n  FMU log:\n{self.log.tail()}"
            )

    def ok(self, what: str, f, *args, warning_ok=True):
        s = call(f, *args)
        self.expect(what, s, (OK, WARNING) if warning_ok else OK)
        return s

    # --- standard sequences

    def initialise(self, start=0.0, stop=None, before_exit=None):
        self.ok("fmi2SetupExperiment", self.fmu.setupExperiment, None, start, stop)
        self.ok("fmi2EnterInitializationMode", self.fmu.enterInitializationMode)
        if before_exit is not None:
            before_exit(self)
        self.ok("fmi2ExitInitializationMode", self.fmu.exitInitializationMode)
        return self

    def do_step(self, t, h=STEP) -> int:
        return call(self.fmu.fmi2DoStep, self.fmu.component, t, h, fmi2True)

    def step_ok(self, t, h=STEP):
        s = self.do_step(t, h)
        self.expect(f"fmi2DoStep(t={t!r}, h={h!r})", s, (OK, WARNING))

    def real_outputs(self) -> np.ndarray:
        vrs = [v.valueReference for v in self.vars.real_outputs]
        return np.array(self.fmu.getReal(vrs))

    def all_outputs(self) -> dict[str, float]:
        """Every output by name (Integer and Boolean as floats)."""
        out = {}
        by_type = {"Real": self.fmu.getReal, "Integer": self.fmu.getInteger, "Boolean": self.fmu.getBoolean}
        for ty, getter in by_type.items():
            vs = [v for v in self.vars.outputs if v.type == ty]
            if vs:
                for v, x in zip(vs, getter([v.valueReference for v in vs])):
                    out[v.name] = float(x)
        return out

    def set_value(self, name: str, value):
        v = self.vars[name]
        if isinstance(value, tuple):  # (value, display unit)
            value = to_si(self.md, v, *value)
        setter = {"Real": self.fmu.setReal, "Integer": self.fmu.setInteger, "Boolean": self.fmu.setBoolean}[v.type]
        self.ok(f"set {name} = {value!r}", setter, [v.valueReference], [value])

    def assert_outputs_finite(self, when: str):
        y = self.real_outputs()
        bad = [v.name for v, x in zip(self.vars.real_outputs, y) if not math.isfinite(x)]
        assert not bad, f"{self.md.coSimulation.modelIdentifier}: non-finite outputs {bad} {when}\n{self.log.tail()}"

    def assert_usable_after_reset(self, calls: str):
        """fmi2Reset, then a full initialisation and one step succeed with finite outputs."""
        s = call(self.fmu.reset)
        self.expect("fmi2Reset", s, OK, calls + " -> fmi2Reset")
        self.initialise()
        self.step_ok(0.0)
        self.assert_outputs_finite(f"after {calls} -> fmi2Reset -> initialise -> fmi2DoStep(0, {STEP})")


def to_si(md, variable, value, unit):
    """A value in a display unit (as FMPy's start_values take it) in the variable's unit."""
    if unit == variable.unit:
        return value
    for u in md.unitDefinitions:
        if u.name == variable.unit:
            for d in u.displayUnits:
                if d.name == unit:
                    return (value - d.offset) / d.factor
    raise AssertionError(f"{variable.name}: unit {unit} is not a display unit of {variable.unit}")


# ---------------------------------------------------------------------------------------------
# Input tables


class InputTable:
    """The standard case's inputs (an `_in.csv`), applied row by row through FMU2Slave."""

    def __init__(self, table, variables: Variables):
        self.table = table
        self.time = np.asarray(table["time"], dtype=float)
        self.columns = []
        for name in table.dtype.names[1:]:
            v = variables[name]
            assert v.causality == "input" or v.variability == "tunable", (
                f"column {name} of the input file is not an input of the FMU"
            )
            self.columns.append((v, np.asarray(table[name])))

    def apply(self, slave: Slave, k: int):
        for v, col in self.columns:
            x = col[k]
            if v.type == "Real":
                slave.fmu.setReal([v.valueReference], [float(x)])
            elif v.type == "Integer":
                slave.fmu.setInteger([v.valueReference], [int(round(x))])
            else:
                slave.fmu.setBoolean([v.valueReference], [bool(x)])


def run_case(slave: Slave, table: InputTable, first: int, last: int, record=True):
    """Steps k = first..last-1: inputs of row k, fmi2DoStep(k*STEP, STEP); outputs after each."""
    rows = []
    for k in range(first, last):
        table.apply(slave, k)
        slave.step_ok(k * STEP)
        if record:
            rows.append(slave.all_outputs())
    return rows


def fmu3_dir() -> Path:
    """The FMI 3.0 archives: $FES_FMU3_DIR, or else the FMI 2.0 folder's name with "3"
    (`target/fmu` -> `target/fmu3`, as `cargo xtask package` writes them)."""
    env = os.environ.get("FES_FMU3_DIR")
    return Path(env) if env else fmu_dir().with_name(fmu_dir().name + "3")


def fmu3_file(fmu_id: str) -> Path:
    """The FMI 3.0 archive of a shipped FMU (`feature_probe`, `dahlquist`: of a test FMU)."""
    if fmu_id in ("feature_probe", "dahlquist"):
        d = probe_fmu_file(fmu_id).parent
        path = d.with_name(d.name + "3") / f"{fmu_id}.fmu"
    else:
        path = fmu3_dir() / f"{fmu_id}.fmu"
    return require_file(path, f"FMI 3.0 FMU {fmu_id}:", "run `cargo xtask package --tests`")
