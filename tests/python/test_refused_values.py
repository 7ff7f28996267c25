"""Every value a packaged FMU refuses is refused at the fmi2Set* call that sets it, through
FMPy's FMU2Slave (docs/design.md, section "FMI 2.0 behaviour of the FMUs"):

- every mode parameter (an Integer with items, listed in the modelDescription's `fescycle`
  vendor annotation) set to the extremes of a 32-bit Integer, to -1, 0 and just outside its
  items, whichever of those is not an item: fmi2Error with the message
  `fmi2SetInteger: <name> = <value> is invalid: allowed <value> (<item>), ...` in the log, in
  Instantiated and in Initialization Mode, and fmi2GetInteger still returns the start value;
  every item is accepted;
- every Real parameter with a declared bound set just beyond it, and to +-1e308:
  `fmi2SetReal: <name> = <value> ... is invalid: allowed range [...]`, the stored value
  unchanged; the bounds themselves are accepted; a tunable one is refused the same way
  between steps (fes_controller's cadence_reference);
- fmi2SetString with a value that is not UTF-8, or NULL (the test FMU feature_probe has the
  String variables): fmi2Error naming the value reference and what is wrong.
"""

from __future__ import annotations

import ctypes
import math
import xml.etree.ElementTree as ET
import zipfile

import fmpy

from harness import ERROR, OK, Log, Slave, call, probe_fmu_file

I32_MIN, I32_MAX = -(2**31), 2**31 - 1


def mode_items(fmu_path) -> dict[str, list[tuple[int, str]]]:
    """The items of each mode parameter, from the `fescycle` vendor annotation."""
    root = ET.fromstring(zipfile.ZipFile(fmu_path).read("modelDescription.xml"))
    tool = root.find("./VendorAnnotations/Tool[@name='fescycle']")
    assert tool is not None, f"{fmu_path.name}: no fescycle vendor annotation"
    return {
        v.get("name"): [(int(i.get("value")), i.get("name")) for i in v.findall("Item")]
        for v in tool.findall("./Modes/Variable")
    }


def last_error(s: Slave) -> str:
    errs = s.log.errors()
    return errs[-1].message if errs else f"(no error logged)\n{s.log.tail()}"


def refused_then_reset(s: Slave, what: str, status: int, want_start: str, stored, start):
    """The set returned fmi2Error, the log's last error starts as wanted, the stored value is
    the start value, and fmi2Reset makes the instance usable again."""
    s.expect(what, status, ERROR)
    msg = last_error(s)
    assert msg.startswith(want_start), f"{what}: logged {msg!r}, want it to start with {want_start!r}"
    assert stored() == start, f"{what}: the stored value changed to {stored()} (start {start})"
    s.expect("fmi2Reset", call(s.fmu.reset), OK)


def test_every_mode_parameter_refuses_a_value_that_is_not_an_item(fmu_id, fmu_path, slave, variables):
    s = slave
    modes = mode_items(fmu_path)
    assert modes, f"{fmu_id}: no mode parameters"
    refused = 0
    for name, items in modes.items():
        v = variables[name]
        assert (v.type, v.causality) == ("Integer", "parameter"), name
        values = {value for value, _ in items}
        allowed = ", ".join(f"{value} ({item})" for value, item in items)
        start = int(v.start)
        stored = lambda: s.fmu.getInteger([v.valueReference])[0]  # noqa: E731 (v of this pass)
        tries = sorted({I32_MIN, I32_MAX, -1, 0, min(values) - 1, max(values) + 1} - values)
        for init_mode in (False, True):
            for k in tries:
                if init_mode:
                    s.ok("fmi2EnterInitializationMode", s.fmu.enterInitializationMode)
                what = f"fmi2SetInteger({name} = {k}){' in Initialization Mode' if init_mode else ''}"
                st = call(s.fmu.setInteger, [v.valueReference], [k])
                refused_then_reset(s, what, st, f"fmi2SetInteger: {name} = {k} is invalid: allowed {allowed}", stored, start)
                refused += 1
        for k in sorted(values):
            s.ok(f"fmi2SetInteger({name} = {k}), an item", s.fmu.setInteger, [v.valueReference], [k])
        s.expect("fmi2Reset", call(s.fmu.reset), OK)
    print(f"{fmu_id}: {len(modes)} mode parameters, {refused} values refused at the set call")


def beyond(x: float, up: bool) -> float:
    """A value clearly past the bound x (1e-6 relative, at least 1e-6)."""
    d = max(abs(x) * 1e-6, 1e-6)
    return x + d if up else x - d


def test_every_real_parameter_refuses_a_value_outside_its_range(fmu_id, slave, variables):
    s = slave
    ranged = [v for v in variables.parameters if v.type == "Real" and (v.min is not None or v.max is not None)]
    assert ranged, f"{fmu_id}: no Real parameter declares a range"
    for v in ranged:
        lo = float(v.min) if v.min is not None else -math.inf
        hi = float(v.max) if v.max is not None else math.inf
        start = float(v.start)
        stored = lambda: s.fmu.getReal([v.valueReference])[0]  # noqa: E731 (v of this pass)
        tries = [x for x in (beyond(lo, False), beyond(hi, True), -1e308, 1e308) if math.isfinite(x) and not lo <= x <= hi]
        assert tries, v.name
        for x in tries:
            st = call(s.fmu.setReal, [v.valueReference], [x])
            refused_then_reset(s, f"fmi2SetReal({v.name} = {x!r})", st, f"fmi2SetReal: {v.name} = ", stored, start)
            assert "is invalid: allowed range [" in last_error(s), last_error(s)
        for x in (lo, hi):
            if math.isfinite(x):
                s.ok(f"fmi2SetReal({v.name} = {x!r}), a bound", s.fmu.setReal, [v.valueReference], [x])
        s.expect("fmi2Reset", call(s.fmu.reset), OK)
        if v.variability == "tunable":
            s.initialise()
            s.step_ok(0.0)
            st = call(s.fmu.setReal, [v.valueReference], [1e308])
            want = f"fmi2SetReal: {v.name} = 1e308"
            refused_then_reset(s, f"fmi2SetReal({v.name} = 1e308) between steps", st, want, stored, start)


def test_a_string_that_is_not_utf8_or_null_is_named(tmp_path):
    path = probe_fmu_file()
    md = fmpy.read_model_description(str(path))
    s = Slave(fmpy.extract(str(path), str(tmp_path / "probe")), md, "probe", Log())
    s.instantiate()
    try:
        label = next(v for v in md.modelVariables if v.name == "label")
        vrs = (ctypes.c_uint * 1)(label.valueReference)
        for raw, why in [(b"\xff\xfe\x80abc", "is not valid UTF-8 text"), (None, "is NULL")]:
            st = call(s.fmu.fmi2SetString, s.fmu.component, vrs, 1, (ctypes.c_char_p * 1)(raw))
            s.expect(f"fmi2SetString(label = {raw!r})", st, ERROR)
            want = f"fmi2SetString: the value for value reference {label.valueReference} {why}"
            assert last_error(s).startswith(want), f"logged {last_error(s)!r}, want {want!r}"
            assert s.fmu.getString([label.valueReference])[0] == b"probe", "the stored value is unchanged"
            s.expect("fmi2Reset", call(s.fmu.reset), OK)
    finally:
        s.free()
