"""FMPy's validation of each packaged FMU, and the structural rules of docs/design.md, section
"FMI 2.0 behaviour of the FMUs"."""

from __future__ import annotations

import ctypes
import os
import subprocess
import sys
import zipfile

import fmpy
import fmpy.validation
import pytest

from harness import MD_DIR, require_file

# The 34 functions of the FMI 2.0 Co-Simulation API (fmi2Functions.h).
FMI2_CS_FUNCTIONS = """
fmi2GetTypesPlatform fmi2GetVersion fmi2SetDebugLogging fmi2Instantiate fmi2FreeInstance
fmi2SetupExperiment fmi2EnterInitializationMode fmi2ExitInitializationMode fmi2Terminate fmi2Reset
fmi2GetReal fmi2GetInteger fmi2GetBoolean fmi2GetString fmi2SetReal fmi2SetInteger fmi2SetBoolean
fmi2SetString fmi2GetFMUstate fmi2SetFMUstate fmi2FreeFMUstate fmi2SerializedFMUstateSize
fmi2SerializeFMUstate fmi2DeSerializeFMUstate fmi2GetDirectionalDerivative
fmi2SetRealInputDerivatives fmi2GetRealOutputDerivatives fmi2DoStep fmi2CancelStep fmi2GetStatus
fmi2GetRealStatus fmi2GetIntegerStatus fmi2GetBooleanStatus fmi2GetStringStatus
""".split()


def test_validate(fmu_path):
    problems = fmpy.validation.validate_fmu(str(fmu_path))
    assert problems == [], f"fmpy.validation.validate_fmu({fmu_path.name}) found problems:\n" + "\n".join(
        f"  - {p}" for p in problems
    )


def test_validate_cli(fmu_path):
    """`fmpy validate <fmu>` (run as `python -m fmpy validate`) exits 0 with no problems."""
    r = subprocess.run(
        [sys.executable, "-m", "fmpy", "validate", str(fmu_path)],
        capture_output=True,
        text=True,
        timeout=60,
    )
    out = r.stdout + r.stderr
    assert r.returncode == 0, f"fmpy validate {fmu_path.name} exited {r.returncode}:\n{out}"
    assert "no problems" in out.lower(), f"fmpy validate {fmu_path.name} printed:\n{out}"


def test_packaged_model_description_is_the_repository_one(fmu_id, fmu_path):
    """The FMU ships modelDescriptions/<id>.xml unchanged (else it is stale: repackage)."""
    xml = require_file(MD_DIR / f"{fmu_id}.xml", f"{fmu_id}: modelDescription", "it is the source of truth")
    with zipfile.ZipFile(fmu_path) as z:
        shipped = z.read("modelDescription.xml")
    assert shipped == xml.read_bytes(), (
        f"{fmu_path.name} carries a modelDescription.xml that differs from {xml}: "
        "the FMU is stale, run `cargo xtask package`"
    )


def test_archive_layout(fmu_id, fmu_path, md):
    """binaries/linux64/<modelIdentifier>.so without the `lib` prefix."""
    mid = md.coSimulation.modelIdentifier
    assert mid == fmu_id, f"modelIdentifier {mid} != file name {fmu_id}"
    with zipfile.ZipFile(fmu_path) as z:
        names = z.namelist()
    assert f"binaries/linux64/{mid}.so" in names, f"{fmu_path.name} holds {names}"
    assert f"binaries/linux64/lib{mid}.so" not in names


def test_archive_platforms(fmu_id, fmu_path):
    """Every platform's library (README, "Platforms"): FMPy finds linux64 and win64, and the
    aarch64-linux folder (the FMI 3.0 tuple) holds the ARM one, none with the `lib` prefix."""
    if os.environ.get("FESCYCLE_NATIVE_ONLY", "0") not in ("", "0"):
        pytest.skip("FESCYCLE_NATIVE_ONLY: the FMUs carry linux64 binaries only")
    platforms = fmpy.supported_platforms(str(fmu_path))
    assert "linux64" in platforms and "win64" in platforms, f"{fmu_path.name}: FMPy finds {platforms}"
    with zipfile.ZipFile(fmu_path) as z:
        names = z.namelist()
    for lib in (f"binaries/win64/{fmu_id}.dll", f"binaries/aarch64-linux/{fmu_id}.so"):
        assert lib in names, f"{fmu_path.name} has no {lib}: {names}"
    assert not [n for n in names if n.startswith("binaries/") and "/lib" in n], names


def test_all_34_functions_exported(unzipdir, md):
    lib = ctypes.CDLL(str(unzipdir / "binaries" / "linux64" / f"{md.coSimulation.modelIdentifier}.so"))
    missing = [f for f in FMI2_CS_FUNCTIONS if not hasattr(lib, f)]
    assert len(FMI2_CS_FUNCTIONS) == 34
    assert not missing, f"{md.coSimulation.modelIdentifier}: symbols not exported: {missing}"
    lib.fmi2GetVersion.restype = ctypes.c_char_p
    lib.fmi2GetTypesPlatform.restype = ctypes.c_char_p
    assert lib.fmi2GetVersion() == b"2.0"
    assert lib.fmi2GetTypesPlatform() == b"default"


def test_model_structure_and_attributes(md, variables):
    """Memory management not needed, FMU state supported, every output once in Outputs and in
    InitialUnknowns, parameters fixed/tunable with a start value, inputs with a start value
    (docs/design.md, section "FMI 2.0 behaviour of the FMUs")."""
    cs = md.coSimulation
    assert cs.canNotUseMemoryManagementFunctions, "canNotUseMemoryManagementFunctions must be true"
    assert cs.canGetAndSetFMUstate and cs.canSerializeFMUstate
    outputs = [u.variable.name for u in md.outputs]
    dupes = sorted({n for n in outputs if outputs.count(n) > 1})
    assert not dupes, f"outputs listed more than once in ModelStructure/Outputs: {dupes}"
    declared = {v.name for v in variables.outputs}
    assert set(outputs) == declared, (
        f"ModelStructure/Outputs {sorted(set(outputs) ^ declared)} disagree with the output variables"
    )
    initial = {u.variable.name for u in md.initialUnknowns}
    missing = sorted(n for n in declared if n not in initial)
    assert not missing, f"outputs missing from InitialUnknowns: {missing}"
    bad = [
        f"{v.name} (variability={v.variability}, start={v.start})"
        for v in variables.parameters
        if v.variability not in ("fixed", "tunable") or v.start is None
    ]
    assert not bad, f"parameters need fixed/tunable variability and a start value: {bad}"
    no_start = [v.name for v in variables.inputs if v.start is None]
    assert not no_start, f"inputs without a start value: {no_start}"
    assert variables.outputs, "the FMU has no outputs"


def test_mode_parameters_name_their_values_in_the_vendor_annotation(fmu_id, fmu_path):
    """The `fescycle` tool's <VendorAnnotations> lists the named values of each mode
    parameter (an Integer, not an Enumeration: libcosim 0.11 does not list Enumerations):
    each names an Integer parameter whose min/max span its items and whose description
    ends with them ("...: 1 pid (...), 2 mamdani (...)"), read here with lxml, independently
    of the Rust reader."""
    from lxml import etree

    with zipfile.ZipFile(fmu_path) as z:
        root = etree.fromstring(z.read("modelDescription.xml"))
    tools = root.findall("VendorAnnotations/Tool[@name='fescycle']")
    assert len(tools) == 1, f"{fmu_id}: expected one fescycle vendor annotation"
    modes = tools[0].findall("Modes/Variable")
    assert modes, f"{fmu_id}: no mode parameters annotated"
    scalars = {sv.get("name"): sv for sv in root.iterfind("ModelVariables/ScalarVariable")}
    for mode in modes:
        name = mode.get("name")
        sv = scalars.get(name)
        assert sv is not None, f"{fmu_id}: the annotation names '{name}', which is not a variable"
        integer = sv.find("Integer")
        assert sv.get("causality") == "parameter" and integer is not None, f"{fmu_id}: '{name}' is not an Integer parameter"
        items = [(i.get("name"), int(i.get("value")), i.get("description")) for i in mode.findall("Item")]
        values = [v for _, v, _ in items]
        assert len(set(values)) == len(values) and len({n for n, _, _ in items}) == len(items), f"{fmu_id}.{name}: {items}"
        assert (int(integer.get("min")), int(integer.get("max"))) == (min(values), max(values)), f"{fmu_id}.{name}"
        assert int(integer.get("start")) in values, f"{fmu_id}.{name}: start is not an item"
        text = ", ".join(f"{v} {n} ({d})" for n, v, d in items)
        assert sv.get("description").endswith(": " + text), f"{fmu_id}.{name}: {sv.get('description')!r} vs {text!r}"
