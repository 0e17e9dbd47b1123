"""Mechanisms from Python: the tutorial gearbox of docs/mechanisms.md built
with the Python builder is the same document as its TOML file, with the same
modes and time response to the last bit."""
from __future__ import annotations

import pathlib

import numpy as np
import pytest

import geardyn
from geardyn.mechanism import Mechanism, gear
from conftest import ROOT, same


def tutorial_toml():
    """The TOML block between the tutorial markers of docs/mechanisms.md (as tests/it/assembly.rs reads it)."""
    text = (ROOT / "docs" / "mechanisms.md").read_text(encoding="utf-8")
    block = text.split("<!-- tutorial-start -->")[1].split("<!-- tutorial-end -->")[0]
    return block.split("```toml")[1].split("```")[0]


def tutorial_python():
    """docs/mechanisms.md §3, written with the builder."""
    return (
        Mechanism("my helical gearbox", reference_speed_rpm=3000.0)
        .body("pinion", dofs="spatial", mass_kg=2.0, polar_inertia_kgm2=1.2e-3,
              diametral_inertia_kgm2=8.0e-3, position_mm=[0.0, 0.0])
        .body("wheel", dofs="spatial", mass_kg=9.0, polar_inertia_kgm2=2.0e-2,
              diametral_inertia_kgm2=3.0e-2, position_mm=[109.80, 0.0])
        .gear_mesh("mesh", kind="external", gear_1=gear("pinion", 23), gear_2=gear("wheel", 61),
                   module_mm=2.5, pressure_angle_deg=20.0, helix_angle_deg=17.0,
                   stiffness_n_per_m=3.0e8, stiffness_variation=0.15, damping_ratio=0.05,
                   backlash_um=8.0, error_um=1.5)
        .bearing("pinion_bearings", body="pinion", radial_stiffness_n_per_m=4.0e8,
                 axial_stiffness_n_per_m=1.5e8, tilt_stiffness_nm_per_rad=2.0e6,
                 radial_damping_n_s_per_m=400.0, axial_damping_n_s_per_m=200.0,
                 tilt_damping_nm_s_per_rad=4.0)
        .bearing("wheel_bearings", body="wheel", radial_stiffness_n_per_m=8.0e8,
                 axial_stiffness_n_per_m=3.0e8, tilt_stiffness_nm_per_rad=8.0e6,
                 radial_damping_n_s_per_m=800.0, axial_damping_n_s_per_m=400.0,
                 tilt_damping_nm_s_per_rad=10.0)
        .speed_drive("motor", body="pinion", stiffness_nm_per_rad=4.0e3, damping_nm_s_per_rad=1.0)
        .load("output_torque", body="wheel", dof="rz", torque_nm=150.0)
        .output("mesh_force", element="mesh", quantity="force")
        .output("axial_force", element="mesh", quantity="axial_force")
        .output("dte", element="mesh", quantity="deflection")
        .output("wheel_speed", body="wheel", dof="rz", quantity="velocity")
        .run_settings(duration_s=0.05, sample_rate_hz=40000.0, steady_from_s=0.025)
        .solver(method="dopri", rtol=1.0e-7)
    )


def test_builder_gives_the_document_of_the_file():
    from_file = geardyn.mechanism.loads(tutorial_toml(), "tutorial")
    built = tutorial_python()
    assert built.scenario().to_dict() == from_file.to_dict()


def test_tutorial_modes_and_time_from_python_equal_the_file():
    from_file = geardyn.mechanism.loads(tutorial_toml(), "tutorial")
    built = tutorial_python()
    a, b = geardyn.mechanism.modes(from_file), built.modes()
    same(a.summary, b.summary)
    # 2 spatial bodies: 12 coordinates, 12 modes (docs/mechanisms.md §3)
    assert len(b.modes) == 12
    f = np.array([m.frequency_hz for m in b.modes])
    assert np.all(np.diff(f) >= 0)
    # mesh frequency z_1 n / 60 = 23 · 3000 / 60 = 1150 Hz (docs/mechanisms.md §2)
    assert b.mesh_frequencies_hz[0].value == pytest.approx(1150.0, rel=1e-12)
    short = {"run.duration_s": 0.01, "run.steady_from_s": 0.005}
    ta, tb = geardyn.mechanism.time(from_file, short), built.time(short)
    same(ta.summary, tb.summary)
    for col in ta.tables["time"]:
        np.testing.assert_array_equal(ta.tables["time"][col], tb.tables["time"][col])
    # the helical mesh's axial force is F_a = F tan β_b at the static state (docs §5):
    # the ratio of the recorded columns is the same at every sample
    t = tb.tables["time"]
    ratio = t["axial_force"] / t["mesh_force"]
    assert np.allclose(ratio, ratio[0], rtol=1e-9)


def test_mechanism_entry_points():
    p = ROOT / "scenarios" / "mechanism-rack-pinion.toml"
    a = geardyn.mechanism.load(p)
    b = geardyn.example("mechanism-rack-pinion")
    assert a.to_dict() == b.to_dict() and a.label == str(p)
    c = geardyn.mechanism.from_dict(a.to_dict())
    assert c.to_dict() == a.to_dict()
    # a mechanism document replaces the default gearbox, it is not merged onto it
    small = Mechanism("one gear", reference_speed_rpm=100.0).body("g", polar_inertia_kgm2=1e-3) \
        .speed_drive("motor", body="g", stiffness_nm_per_rad=10.0)
    assert [x["name"] for x in small.scenario().to_dict()["body"]] == ["g"]
    r = small.modes()
    # one torsional body on a coupling k: f = sqrt(k / I) / 2π (closed form)
    assert r.modes[0].frequency_hz == pytest.approx((10.0 / 1e-3) ** 0.5 / (2 * np.pi), rel=1e-9)


def test_mechanism_errors_name_the_entry():
    bad = tutorial_python().to_dict()
    bad["element"][0]["backlash_um"] = -1.0
    with pytest.raises(geardyn.InputError, match=r"element\[0\]|backlash_um"):
        geardyn.mechanism.from_dict(bad).validate()
