"""The example FMU of the FMI crates (examples/dahlquist: dx/dt = -k x + u in one file, issue
28), built by `cargo xtask package --tests` as FMI 2.0 (target/fmu-test) and FMI 3.0
(target/fmu-test3): FMPy validates both and simulates both to the closed form
x(t) = u/k + (x0 - u/k) exp(-k t), and a negative rate is refused at the set call."""

from __future__ import annotations

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from harness import fmu3_file, probe_fmu_file


def example(version):
    return probe_fmu_file("dahlquist") if version == "2.0" else fmu3_file("dahlquist")


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_the_example_fmu_validates(version):
    path = example(version)
    assert validate_fmu(str(path)) == []
    md = read_model_description(str(path))
    assert md.fmiVersion == version and md.coSimulation.modelIdentifier == "dahlquist"


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_the_example_fmu_follows_the_closed_form(version):
    k, x0, u = 2.0, 3.0, 4.0
    r = simulate_fmu(
        str(example(version)),
        start_values={"k": k, "x": x0, "u": u},
        stop_time=3.0,
        output_interval=0.01,
        output=["x"],
    )
    t = np.asarray(r["time"])
    exact = u / k + (x0 - u / k) * np.exp(-k * t)
    assert len(t) == 301
    np.testing.assert_allclose(r["x"], exact, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_a_negative_rate_is_refused(version):
    with pytest.raises(Exception, match=r"fmi[23]Set(Real|Float64) failed with status 3"):
        simulate_fmu(str(example(version)), start_values={"k": -1.0}, stop_time=1.0)
