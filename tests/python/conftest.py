"""Shared fixtures of the FMPy conformance tests: the FMU files, their model descriptions,
extracted directories (once per session, in a temporary directory), the standard cases'
input and reference files, and FMU2Slave instances that are freed after each test.

Tests are parametrised over `harness.FMUS` (`fmu_id`), tests that take `real_input` over
every Real input of each FMU, read from its modelDescription, and tests that take
`invalid_parameter` or `refused_parameter` over the names in each case's `invalid` or
`refused`.
"""

from __future__ import annotations

from pathlib import Path

import fmpy
import pytest
from fmpy.util import read_csv

from harness import (
    CASES,
    FMU_IDS,
    MD_DIR,
    FmuCase,
    InputTable,
    Log,
    Slave,
    Variables,
    fmu_file,
    md_real_inputs,
    read_md,
    require_file,
)


def pytest_generate_tests(metafunc):
    if "fmu_id" in metafunc.fixturenames and "real_input" in metafunc.fixturenames:
        pairs = [(i, n) for i in FMU_IDS for n in md_real_inputs(i)]
        metafunc.parametrize(("fmu_id", "real_input"), pairs, ids=[f"{i}-{n}" for i, n in pairs])
    elif "fmu_id" in metafunc.fixturenames and "invalid_parameter" in metafunc.fixturenames:
        pairs = [(c.id, n) for c in CASES.values() for n in c.invalid]
        metafunc.parametrize(("fmu_id", "invalid_parameter"), pairs, ids=[f"{i}-{n}" for i, n in pairs])
    elif "fmu_id" in metafunc.fixturenames and "refused_parameter" in metafunc.fixturenames:
        pairs = [(c.id, n) for c in CASES.values() for n in c.refused]
        metafunc.parametrize(("fmu_id", "refused_parameter"), pairs, ids=[f"{i}-{n}" for i, n in pairs])
    elif "fmu_id" in metafunc.fixturenames:
        metafunc.parametrize("fmu_id", FMU_IDS)


@pytest.fixture(scope="session")
def _md_cache():
    return {}


@pytest.fixture(scope="session")
def _unzip_cache(tmp_path_factory):
    return {"root": tmp_path_factory.mktemp("fmus")}


@pytest.fixture
def fmu_case(fmu_id) -> FmuCase:
    return CASES[fmu_id]


@pytest.fixture
def fmu_path(fmu_id) -> Path:
    return require_file(
        fmu_file(fmu_id),
        f"FMU {fmu_id}:",
        "run `cargo xtask package` (from the repository root) to build it, "
        "or point FES_FMU_DIR at the directory holding the .fmu files",
    )


@pytest.fixture
def md(fmu_path, _md_cache):
    key = str(fmu_path)
    if key not in _md_cache:
        _md_cache[key] = read_md(fmu_path)
    return _md_cache[key]


@pytest.fixture
def variables(md) -> Variables:
    return Variables(md)


@pytest.fixture
def unzipdir(fmu_id, fmu_path, _unzip_cache) -> Path:
    if fmu_id not in _unzip_cache:
        target = _unzip_cache["root"] / fmu_id
        fmpy.extract(str(fmu_path), str(target))
        _unzip_cache[fmu_id] = target
    return _unzip_cache[fmu_id]


def reference_file(fmu_id: str, suffix: str, what: str) -> Path:
    """``modelDescriptions/<fmu_id>_<suffix>.csv``, written by `cargo xtask ref-results`."""
    return require_file(MD_DIR / f"{fmu_id}_{suffix}.csv", f"{fmu_id}: {what}", "run `cargo xtask ref-results` to write it")


@pytest.fixture
def in_csv(fmu_id) -> Path:
    return reference_file(fmu_id, "in", "the standard case's input file")


@pytest.fixture
def ref_csv(fmu_id) -> Path:
    return reference_file(fmu_id, "ref", "the reference result")


@pytest.fixture
def inputs(in_csv):
    return read_csv(str(in_csv))


@pytest.fixture
def make_slave(unzipdir, md):
    """Factory of Slave objects (not yet instantiated); all are freed at teardown."""
    made: list[Slave] = []

    def make(name: str | None = None, log: Log | None = None, instantiate=True) -> Slave:
        s = Slave(unzipdir, md, name or f"{md.coSimulation.modelIdentifier}_{len(made)}", log)
        made.append(s)
        if instantiate:
            s.instantiate()
        return s

    yield make
    for s in made:
        s.free()


@pytest.fixture
def slave(make_slave) -> Slave:
    return make_slave()


@pytest.fixture
def input_table(inputs, variables) -> InputTable:
    return InputTable(inputs, variables)


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    """A missing FMU or reference file is a test failure, not an error of the fixture: report
    it as FAILED (with the message saying what to run)."""
    outcome = yield
    rep = outcome.get_result()
    if (
        rep.when == "setup"
        and rep.failed
        and call.excinfo is not None
        and call.excinfo.typename == "Failed"
        and "cargo xtask" in str(call.excinfo.value)
    ):
        rep.when = "call"
