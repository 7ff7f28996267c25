"""Issue 23 from Python: FMU libraries are probed in a child process (the worker program the
package ships) before this process loads them, so a corrupted library raises FescycleError
instead of killing the interpreter; and ``isolation = "process"`` runs from Python too."""

from __future__ import annotations

import os
import zipfile
from pathlib import Path

import pandas as pd
import pytest

import fescycle
from fescycle import FescycleError


def test_the_package_ships_the_worker_and_points_the_master_at_it():
    worker = Path(os.environ["FESCYCLE_FMU_WORKER"])
    assert worker.is_file() and os.access(worker, os.X_OK), worker
    assert Path(fescycle.__file__).resolve().parent in worker.resolve().parents


def _evil(tmp_path: Path) -> Path:
    """fes_bike.fmu with one bit of its library's first program header flipped (p_vaddr)."""
    dest = tmp_path / "evil.fmu"
    with zipfile.ZipFile(fescycle.fmu_path("fes_bike")) as zin, zipfile.ZipFile(dest, "w") as zout:
        for item in zin.infolist():
            data = zin.read(item)
            if item.filename.endswith(".so"):
                b = bytearray(data)
                b[87] ^= 0x40
                data = bytes(b)
            zout.writestr(item, data)
    return dest


def test_a_corrupted_library_raises_instead_of_killing_python(tmp_path):
    evil = _evil(tmp_path)
    sc = tmp_path / "sc.toml"
    sc.write_text(f'[simulation]\nstop_time = 0.05\nstep = 0.005\n[instances]\nbike = "{evil}"\n')
    with pytest.raises(FescycleError, match=r"evil\.fmu: its library `binaries/linux64/fes_bike\.so` crashed \(SIG"):
        fescycle.run(str(sc), out_dir=tmp_path / "out")
    # the interpreter lives on and runs
    assert fescycle.run("ch4.5.2", stop_time=2.5).summary["status"] == "completed"


def test_isolation_process_gives_the_same_table(tmp_path):
    text = (Path(os.environ["FES_SCENARIO_DIR"]) / "ch4.5.2.toml").read_text()
    sc = tmp_path / "isolated.toml"
    sc.write_text(text.replace("[simulation]\n", '[simulation]\nisolation = "process"\n', 1))
    isolated = fescycle.run(str(sc), stop_time=2.5, out_dir=tmp_path / "isolated")
    here = fescycle.run("ch4.5.2", stop_time=2.5, out_dir=tmp_path / "here")
    assert isolated.summary["status"] == "completed"
    pd.testing.assert_frame_equal(isolated.data, here.data, check_exact=True)
