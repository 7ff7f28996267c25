"""The FMI cross-check layout `cargo xtask compat` writes (`target/compat`, issue 28), checked
against the FMUs and the rules it follows (FMI Cross-Check rules 4.1, 9.1.4-9.1.5, 9.2.3-9.2.4
and appendix B):

- for each FMU, FMI version (2.0 from target/fmu, 3.0 from target/fmu3) and platform of the
  archive that the rules name, one folder fmus/{version}/cs/{platform}/fescycle/{v}/{Model}
  holding {Model}.fmu (byte for byte the packaged archive), _ref.csv, _in.csv, _ref.opt and
  ReadMe.txt;
- _ref.csv: the names quoted, time first and increasing, at most 10 further variables, each an
  output of the FMU, each value that of the committed modelDescriptions/<Model>_ref.csv;
- _in.csv: exactly time and inputs of the FMU, the committed input file's values; both files
  at most 1 MB;
- _ref.opt: StartTime/StopTime/StepSize those of the reference's time column, a RelTol;
- results/: a `passed` file for FMPy, for libcosim (FMI 2.0) and for fescycle on the native
  platform, none `failed`.
"""

from __future__ import annotations

import csv
import os
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description

from harness import FMU_IDS, MD_DIR, REPO, fmu3_dir, fmu_dir, require_file

COMPAT = Path(os.environ.get("FES_COMPAT_DIR", REPO / "target" / "compat"))
LISTED = {"2.0": {"linux64", "win64"}, "3.0": {"x86_64-linux", "x86_64-windows", "aarch64-linux"}}
NATIVE = {"2.0": "linux64", "3.0": "x86_64-linux"}
VERSIONS = [("2.0", fmu_dir), ("3.0", fmu3_dir)]


def packaged(version, model):
    d = dict(VERSIONS)[version]()
    return require_file(d / f"{model}.fmu", f"FMU {model} (FMI {version}):", "run `cargo xtask package`")


def folders(version, model):
    root = COMPAT / "fmus" / version / "cs"
    if not root.is_dir():
        pytest.fail(f"the compat layout: {root} does not exist: run `cargo xtask compat`")
    return sorted(root.glob(f"*/fescycle/*/{model}"))


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_each_platform_folder_holds_the_files_and_the_fmu(version, fmu_id):
    fmu = packaged(version, fmu_id)
    with zipfile.ZipFile(fmu) as z:
        carried = {n.split("/")[1] for n in z.namelist() if n.startswith("binaries/") and n.count("/") == 2 and not n.endswith("/")}
    dirs = folders(version, fmu_id)
    assert {d.parts[-4] for d in dirs} == carried & LISTED[version], (dirs, carried)
    for d in dirs:
        names = sorted(p.name for p in d.iterdir())
        assert names == sorted([f"{fmu_id}.fmu", f"{fmu_id}_ref.csv", f"{fmu_id}_in.csv", f"{fmu_id}_ref.opt", "ReadMe.txt"]), names
        assert (d / f"{fmu_id}.fmu").read_bytes() == fmu.read_bytes()
        assert fmu_id in (d / "ReadMe.txt").read_text() and f"FMI:      {version} Co-Simulation" in (d / "ReadMe.txt").read_text()


def first_line_quoted(path):
    line = Path(path).read_text().splitlines()[0]
    return all(c.startswith('"') and c.endswith('"') for c in line.split(","))


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_the_csv_files_are_the_fmus_variables_and_the_committed_values(version, fmu_id):
    md = read_model_description(str(packaged(version, fmu_id)))
    outputs = [u.variable.name for u in md.outputs]
    inputs = [v.name for v in md.modelVariables if v.causality == "input"]
    committed_ref = read(MD_DIR / f"{fmu_id}_ref.csv")
    committed_in = read(MD_DIR / f"{fmu_id}_in.csv")
    for d in folders(version, fmu_id):
        ref, inp = d / f"{fmu_id}_ref.csv", d / f"{fmu_id}_in.csv"
        for p in (ref, inp):
            assert p.stat().st_size <= 1_000_000 and first_line_quoted(p), p
        head, rows = read(ref)
        assert head[0] == "time" and 1 <= len(head) - 1 <= 10
        assert set(head[1:]) <= set(outputs), set(head[1:]) - set(outputs)
        t = np.array([float(r[0]) for r in rows])
        assert np.all(np.diff(t) > 0)
        cols = [committed_ref[0].index(n) for n in head]
        assert rows == [[r[c] for c in cols] for r in committed_ref[1]]
        head, rows = read(inp)
        assert head[0] == "time" and set(head[1:]) <= set(inputs) and len(head) > 1
        assert (head, rows) == committed_in
        opt = dict(line.split(", ") for line in (d / f"{fmu_id}_ref.opt").read_text().splitlines())
        assert float(opt["StartTime"]) == t[0] and float(opt["StopTime"]) == t[-1]
        assert float(opt["StepSize"]) == pytest.approx(t[1] - t[0]) and 0 < float(opt["RelTol"]) < 1e-3


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_the_importers_passed(version, fmu_id):
    base = COMPAT / "results" / version / "cs" / NATIVE[version]
    verdicts = {p.parent.parts[-5]: p.name for p in base.glob(f"*/*/fescycle/*/{fmu_id}/*") if p.name in ("passed", "failed")}
    want = {"FMPy", "fescycle"} | ({"libcosim"} if version == "2.0" else set())
    assert set(verdicts) == want, verdicts
    assert all(v == "passed" for v in verdicts.values()), verdicts
