"""Every error class: InputError (a ValueError) with the library's one-line
message, RunError (a RuntimeError) with t, coordinate, status and samples,
InternalError for a caught panic — and the same lines as the CLI prints."""
from __future__ import annotations

import subprocess

import numpy as np
import pytest

import geardyn
from conftest import cli_path


def cli_error(args):
    cli = cli_path()
    if cli is None:
        return None
    p = subprocess.run([str(cli), *args], capture_output=True, text=True, timeout=300)
    return p.returncode, p.stderr.strip().removeprefix("error: ")


def test_classes():
    assert issubclass(geardyn.InputError, ValueError)
    assert issubclass(geardyn.RunError, RuntimeError)
    assert issubclass(geardyn.InternalError, RuntimeError)


def test_out_of_range_names_field_unit_and_range_like_the_cli():
    s = geardyn.example("spur-pair").with_overrides({"mesh.damping_ratio": -1.0})
    with pytest.raises(geardyn.InputError) as e:
        geardyn.spur_pair.time(s)
    msg = str(e.value)
    assert "mesh.damping_ratio" in msg and "-1" in msg and "(with --set)" in msg, msg
    with pytest.raises(geardyn.InputError) as v:
        s.validate()
    assert str(v.value) == msg
    got = cli_error(["spur-pair", "time", "--set", "mesh.damping_ratio=-1.0", "--json"])
    if got is not None:
        assert got == (2, msg)


def test_unit_in_message():
    s = geardyn.example("spur-pair").with_overrides({"run.duration": -0.5})
    with pytest.raises(geardyn.InputError, match=r"run\.duration = -0\.5 s"):
        s.validate()


def test_unknown_field_and_bad_toml_and_bad_type():
    s = geardyn.example("spur-pair").with_overrides({"mesh.half_backlash": 5.0})
    with pytest.raises(geardyn.InputError, match="half_backlash"):
        s.validate()
    with pytest.raises(geardyn.InputError, match=r"line 2"):
        geardyn.loads("spur-pair", "[mesh]\nhalf_backlash_um = \n", "bad.toml")
    with pytest.raises(geardyn.InputError, match=r"stage\[7\]"):
        geardyn.example("planetary").set("stage[7].planets", 4)
    with pytest.raises(TypeError, match="mesh.half_backlash_um"):
        geardyn.example("spur-pair").set("mesh.half_backlash_um", object())
    with pytest.raises(geardyn.InputError, match="mesh.stiffness_mean"):
        geardyn.example("spur-pair").set("mesh.stiffness_mean", "stiff").validate()


def test_unknown_model_analysis_example_target_window():
    with pytest.raises(geardyn.InputError, match="spur-pair"):
        geardyn.example("gearbox")
    with pytest.raises(geardyn.InputError, match="mechanism-gearbox"):
        geardyn.example("mechanism-nope")
    with pytest.raises(geardyn.InputError, match="time"):
        geardyn.example("spur-pair").run("nope")
    with pytest.raises(geardyn.InputError, match="spur-pair"):
        geardyn.reproduce("nope")
    with pytest.raises(geardyn.InputError, match="hann"):
        geardyn.spectrum(np.ones(64), 100.0, window="triangle")
    with pytest.raises(geardyn.InputError, match="sample_rate_hz"):
        geardyn.spectrum(np.ones(64), -1.0)
    with pytest.raises(geardyn.InputError, match="apvsa"):
        geardyn.apvsa.identify(geardyn.example("spur-pair"))
    with pytest.raises(geardyn.InputError, match="theta_sun"):
        geardyn.apvsa.identify(data={"t": [0.0, 1.0]})


def test_missing_file_is_an_os_error():
    with pytest.raises(FileNotFoundError):
        geardyn.load("spur-pair", "/nonexistent/scenario.toml")


# An explicit Euler step far above the stability limit 2/ω_n of the mesh
# mode (f_n ≈ 6.2 kHz, so 2/ω_n ≈ 51 µs): the DTE grows without bound.
DIVERGING = {"solver.method": "euler", "solver.step": 2e-4, "run.duration": 0.05}


def test_run_error_carries_time_coordinate_status_and_samples():
    s = geardyn.example("spur-pair").with_overrides(DIVERGING)
    with pytest.raises(geardyn.RunError) as e:
        geardyn.spur_pair.time(s)
    err = e.value
    assert not isinstance(err, ValueError)
    assert err.status == "diverged"
    assert 0.0 < err.t < 0.05
    assert isinstance(err.coordinate, str) and err.coordinate
    assert err.details["kind"] == "diverged" and err.details["t"] == err.t
    assert err.what.startswith("spur-pair")
    assert isinstance(err.samples, dict)
    for col, arr in err.samples.items():
        assert arr.dtype == np.float64
    if err.samples:
        assert err.samples["t"][-1] <= err.t
    msg = str(err)
    assert err.coordinate in msg
    got = cli_error(["spur-pair", "time", *sum((["--set", f"{k}={v}"] for k, v in DIVERGING.items()), []), "--json"])
    if got is not None:
        assert got == (1, msg)


def test_panic_is_an_exception_not_an_abort():
    with pytest.raises(geardyn.InternalError, match="deliberate test panic"):
        geardyn._geardyn._panic_for_test()
    # the interpreter and the library still work
    assert geardyn.example("spur-pair").model == "spur-pair"
