"""Issue 23 from Python: the archives `fescycle.run` and `fescycle.validate` read are confined
to themselves and bounded, as from the command line (the same Rust code), with the limits and
the permission for outside sources read from the process environment at each call. Each
archive is built here from the packaged fes_bike.fmu; TMPDIR is the test's own, checked empty
after."""

from __future__ import annotations

import zipfile
from pathlib import Path

import pytest

import fescycle
from fescycle import FescycleError


def _copy_fmu(out: Path, skip: str | None = None) -> zipfile.ZipFile:
    src = zipfile.ZipFile(fescycle.fmu_path("fes_bike"))
    z = zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED)
    for info in src.infolist():
        if info.filename != skip:
            copy = zipfile.ZipInfo(info.filename, info.date_time)
            copy.external_attr, copy.create_system, copy.compress_type = info.external_attr, info.create_system, zipfile.ZIP_DEFLATED
            z.writestr(copy, src.read(info.filename))
    return z


def _scenario(dir: Path, fmu: str) -> Path:
    p = dir / "sc.toml"
    p.write_text(f'[simulation]\nstop_time = 0.05\nstep = 0.005\n\n[instances]\nbike = "{fmu}"\n')
    return p


@pytest.fixture
def tmpdir_env(tmp_path, monkeypatch):
    """A TMPDIR of the test's own (the Rust code reads it at each unpack)."""
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    monkeypatch.setenv("TMPDIR", str(tmp))
    for v in ("FESCYCLE_MAX_UNPACKED_BYTES", "FESCYCLE_MAX_ENTRIES", "FESCYCLE_MAX_RATIO", "FESCYCLE_MAX_XML_BYTES", "FESCYCLE_ALLOW_OUTSIDE_SOURCES"):
        monkeypatch.delenv(v, raising=False)
    yield tmp
    left = [p.name for p in tmp.iterdir() if p.name.startswith("fescycle-")]
    assert not left, f"temporary folders left: {left}"


def test_a_symlinked_model_description_is_refused_and_its_target_not_shown(tmp_path, tmpdir_env):
    secret = tmp_path / "passwd"
    secret.write_text("root:x:0:0:root:/root:/bin/bash\n")
    z = _copy_fmu(tmp_path / "evil.fmu", skip="modelDescription.xml")
    link = zipfile.ZipInfo("modelDescription.xml")
    link.create_system = 3
    link.external_attr = (0o120777 << 16)
    z.writestr(link, str(secret))
    z.close()
    sc = _scenario(tmp_path, "evil.fmu")
    for call in (fescycle.validate, lambda p: fescycle.run(p, out_dir=tmp_path / "out")):
        with pytest.raises(FescycleError) as e:
            call(str(sc))
        msg = str(e.value)
        assert "evil.fmu" in msg and "entry `modelDescription.xml` is a symbolic link" in msg, msg
        assert "root:x" not in msg, msg


def test_the_limits_come_from_the_environment(tmp_path, tmpdir_env, monkeypatch):
    z = _copy_fmu(tmp_path / "bike.fmu")
    z.close()
    sc = _scenario(tmp_path, "bike.fmu")
    fescycle.validate(str(sc))
    monkeypatch.setenv("FESCYCLE_MAX_UNPACKED_BYTES", "1000")
    with pytest.raises(FescycleError, match=r"bike.fmu: cannot unpack it: its entries unpack to more than the limit of 1000 bytes .*; raise it with FESCYCLE_MAX_UNPACKED_BYTES"):
        fescycle.validate(str(sc))


def test_an_ssp_source_outside_the_archive_is_refused_unless_allowed(tmp_path, tmpdir_env, monkeypatch, cli):
    cli("export-ssp", "ch4.5.2", "-o", str(tmp_path / "system.ssp"))
    host = Path(fescycle.fmu_path("fes_bike")).resolve()
    src = zipfile.ZipFile(tmp_path / "system.ssp")
    with zipfile.ZipFile(tmp_path / "evil.ssp", "w", zipfile.ZIP_DEFLATED) as z:
        for info in src.infolist():
            data = src.read(info.filename)
            if info.filename == "SystemStructure.ssd":
                data = data.replace(b'source="resources/fes_bike.fmu"', f'source="{host}"'.encode())
            z.writestr(info.filename, data)
    with pytest.raises(FescycleError, match="is an absolute path; fescycle reads only files inside the archive"):
        fescycle.validate(str(tmp_path / "evil.ssp"))
    monkeypatch.setenv("FESCYCLE_ALLOW_OUTSIDE_SOURCES", "1")
    fescycle.validate(str(tmp_path / "evil.ssp"))
