"""Every analysis of every model from Python: shapes, dtypes, a physical
property of each result, and the numbers equal to the CLI's ``--json`` on the
same scenario, to the last bit.

Long default runs are shortened through overrides (named per case); the
shortened scenario is what both Python and the CLI run.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

import geardyn
from conftest import check_tables, cli_json, read_csv, same

# (model, analysis) -> overrides that keep the run short (None: the defaults are short).
SHORT = {
    ("spur-pair", "time"): {"run.duration": 0.01, "run.steady_state_from": 0.004},
    ("spur-pair", "sweep"): {"sweep.points": 13, "sweep.transient_cycles": 60, "sweep.measured_cycles": 20},
    ("spur-pair", "spectrum"): {"run.duration": 0.012, "run.steady_state_from": 0.004},
    ("apvsa", "stiffness"): None,
    ("apvsa", "impact"): None,
    ("apvsa", "identify"): None,
    ("apvsa", "nonlinear-effects"): None,
    ("apvsa", "dynamic-stiffness"): None,
    ("apvsa", "compare"): None,
    ("planetary", "modes"): None,
    ("planetary", "time"): {"time.t_end_s": 0.2, "time.steady_after_s": 0.1},
    ("planetary", "campbell"): {"campbell.runup_duration_s": 0.2},
    ("roller-screw", "kinematics"): {"kinematics.duration": 0.02, "kinematics.viscous_friction": [10.0, 25.0]},
    ("roller-screw", "vibration"): {"run.duration": 0.08, "run.settle": 0.02},
    ("roller-screw", "clearance-sweep"): {
        "run.duration": 0.06,
        "run.settle": 0.02,
        "clearance_sweep.half_clearances_um": [10.0, 30.0],
    },
    ("roller-screw", "fault"): {"run.duration": 0.06, "run.settle": 0.02},
    ("roller-screw", "modes"): None,
    ("roller-screw", "mesh-stiffness"): None,
    ("mechanism", "modes"): None,
    ("mechanism", "time"): {"run.duration_s": 0.03, "run.steady_from_s": 0.015},
    ("mechanism", "sweep"): {"sweep.points": 5, "sweep.transient_cycles": 30, "sweep.measured_cycles": 10},
}


def scenario(model, analysis):
    s = geardyn.example(model)
    o = SHORT[(model, analysis)]
    return s.with_overrides(o) if o else s


def test_every_registered_analysis_is_covered_and_has_a_function():
    covered = set(SHORT)
    modules = {
        "spur-pair": geardyn.spur_pair,
        "apvsa": geardyn.apvsa,
        "planetary": geardyn.planetary,
        "roller-screw": geardyn.roller_screw,
        "mechanism": geardyn.mechanism,
    }
    for name, info in geardyn.models().items():
        assert tuple(info["analyses"]) == modules[name].ANALYSES, name
        for a in info["analyses"]:
            assert (name, a) in covered, (name, a)
            assert callable(getattr(modules[name], a.replace("-", "_"))), (name, a)


# ---- physical properties, one per analysis ---------------------------------------


def rb(module_mm, teeth, pressure_angle_deg):
    """Base radius r_b = m z / 2 · cos α [m]."""
    return module_mm * 1e-3 * teeth / 2 * math.cos(math.radians(pressure_angle_deg))


def spur_closed_forms(s, r):
    """Closed forms of the single-DOF pair (Kahraman & Singh 1990 form):
    f_m = z_1 n / 60, m_e = I_1 I_2 / (I_1 r_b2² + I_2 r_b1²),
    f_n = sqrt(k_m / m_e) / 2π, x_static = b + (T / r_b1) / k_m."""
    d = s.to_dict()
    g, m, ld = d["gears"], d["mesh"], d["load"]
    r1 = rb(g["module_mm"], g["pinion_teeth"], g["pressure_angle_deg"])
    r2 = rb(g["module_mm"], g["gear_teeth"], g["pressure_angle_deg"])
    i1, i2 = g["pinion_inertia"], g["gear_inertia"]
    me = i1 * i2 / (i1 * r2**2 + i2 * r1**2)
    fn = math.sqrt(m["stiffness_mean"] / me) / (2 * math.pi)
    assert r.mesh_frequency_hz == pytest.approx(g["pinion_teeth"] * ld["speed_rpm"] / 60, rel=1e-12)
    assert r.natural_frequency_hz == pytest.approx(fn, rel=1e-9)
    return r1


def prop_spur_time(s, r):
    r1 = spur_closed_forms(s, r)
    d = s.to_dict()
    x_static = d["mesh"]["half_backlash_um"] * 1e-6 + d["load"]["pinion_torque"] / r1 / d["mesh"]["stiffness_mean"]
    assert r.static_deflection == pytest.approx(x_static, rel=1e-9)
    t = r.tables["time"]
    assert r.dynamic_factor == pytest.approx(r.mesh_force_max / (d["load"]["pinion_torque"] / r1), rel=1e-9)
    assert np.all(np.diff(t["t"]) > 0)
    assert r.samples == len(t["t"])


def prop_spur_spectrum(s, r):
    spur_closed_forms(s, r)
    f = r.tables["spectrum"]["frequency_hz"]
    # bins at k fs / N: equal spacing from 0
    assert f[0] == 0.0 and np.allclose(np.diff(f), f[1], rtol=1e-9)
    # the dominant line is a mesh harmonic (the excitation): order within half a bin
    order = r.dominant.frequency_hz / r.mesh_frequency_hz
    assert abs(order - round(order)) * r.mesh_frequency_hz <= f[1]


def prop_spur_sweep(s, r):
    t = r.tables["sweep"]
    up = t["direction_up1_down-1"] > 0
    assert up.sum() == (~up).sum() == s.to_dict()["sweep"]["points"]
    # both branches visit the same frequency ratios
    assert np.allclose(np.sort(t["frequency_ratio"][up]), np.sort(t["frequency_ratio"][~up]), rtol=1e-12)
    # softening backlash pair (Kahraman & Singh 1990 Fig. 6): the branches differ somewhere
    a_up = t["dte_amplitude"][up]
    a_dn = t["dte_amplitude"][~up][::-1]
    assert np.max(np.abs(a_up - a_dn) / np.maximum(a_up, a_dn)) > 0.2
    assert len(r.jumps) >= 1


def prop_apvsa_stiffness(s, r):
    h = np.array([p.slider_distance for p in r.points])
    k = np.array([p.static_held for p in r.points])
    assert np.all(np.diff(h) > 0) and np.all(k > 0)
    # the lever stiffness falls as the slider moves out (seed Fig. 9)
    assert np.all(np.diff(k) < 0)


def prop_apvsa_impact(s, r):
    # the actuator comes back to rest after the pulse
    assert abs(r.steady_state) < 1e-3 * r.max_flexible_angle
    assert r.decay_time > 0


def prop_apvsa_nonlinear(s, r):
    assert all(0.0 <= f <= 1.0 for f in r.separation_fraction)
    assert r.max_output_torque > 0


def prop_apvsa_dynamic(s, r):
    # secant stiffness of the simulated experiment against the theory (seed Eqs. 50–52), within 1 %
    for secant, theory in zip(r.secant_range, r.theory_range):
        assert secant == pytest.approx(theory, rel=1e-2)


def prop_apvsa_compare(s, r):
    assert len(r.peers) >= 5
    assert "apvsa" in r


def prop_apvsa_identify(s, r):
    # simulated Table 2 record at 40 dB: every parameter within 10 % of the truth
    assert r.max_rel_error < 0.1
    assert {run.filter for run in r.runs} == {"unscented", "cubature"}


def prop_planetary_modes(s, r):
    hz = np.array([m.hz for m in r.modes])
    assert np.all(hz > 0) and np.all(np.diff(hz) >= -1e-9 * hz[1:])
    for m in r.modes:
        # strain energy split over meshes and bearings/shafts sums to 1
        assert m.strain_meshes + m.strain_bearings_shafts == pytest.approx(1.0, abs=1e-9)
    # translational modes of a cyclically symmetric stage come in equal pairs (Lin & Parker 1999)
    pairs = [m for m in r.modes if m.multiplicity == 2]
    assert pairs
    for g in {m.group for m in pairs}:
        f = [m.hz for m in pairs if m.group == g]
        assert len(f) == 2 and f[0] == pytest.approx(f[1], rel=1e-9)
    assert r.tables["modes"]["hz"].tolist() == hz.tolist()


def prop_planetary_time(s, r):
    # ring fixed, sun in, carrier out (seed 001 Table 3): n_c = n_s z_s / (z_s + z_r) per
    # stage, mesh frequency f_m = z_r n_c / 60 (the planets pass the fixed ring)
    d = s.to_dict()
    n = d["speed_rpm"]
    assert r.speed_rpm == n
    for k, st in enumerate(d["stage"]):
        n = n * st["sun_teeth"] / (st["sun_teeth"] + st["ring_teeth"])
        assert r.mesh_hz[k] == pytest.approx(st["ring_teeth"] * n / 60, rel=1e-12)
    assert r.output_speed_rpm == pytest.approx(n, rel=1e-12)
    for name, table in r.tables.items():
        if "t" in table:
            assert np.all(np.diff(table["t"]) > 0), name


def prop_planetary_campbell(s, r):
    # a crossing is where the h-th mesh order meets a natural frequency: h · slope · rpm = f
    assert r.crossings
    for c in r.crossings:
        slope = r.mesh_orders_hz_per_rpm[c.stage - 1]
        assert c.harmonic * slope * c.speed_rpm == pytest.approx(c.mode_hz, rel=1e-9)


def prop_screw_kinematics(s, r):
    g = s.to_dict()["geometry"]
    # lead L = n p (starts × thread pitch)
    assert r.lead == pytest.approx(g["starts"] * g["thread_pitch_mm"] * 1e-3, rel=1e-12)
    # the simulated carrier/screw ratio settles at the rigid-body ratio (seed §5.1), within 0.1 %
    for c in r.cases:
        assert c.steady_ratio == pytest.approx(r.geometric_ratio, rel=1e-3)


def prop_screw_vibration(s, r):
    assert r.mesh_frequency_hz == pytest.approx(r.rigid_body_mesh_frequency_hz, rel=1e-3)
    assert 0.0 <= r.open_thread_fraction <= 1.0


def prop_screw_clearance(s, r):
    b = s.to_dict()["clearance_sweep"]["half_clearances_um"]
    assert [c.half_clearance_um for c in r.steady.cases] == b
    assert [c.half_clearance_um for c in r.reversing.cases] == b
    # steady load (seed §5.3): the loaded flanks never separate, so the clearance does not matter
    assert all(c.open_thread_fraction == 0.0 for c in r.steady.cases)
    a = [c.accel_max - c.accel_min for c in r.steady.cases]
    assert a[-1] == pytest.approx(a[0], rel=1e-6)
    # reversing load: the threads open, more and with harder impacts the larger the clearance
    rev = r.reversing.cases
    assert all(c.open_thread_fraction > 0.0 for c in rev)
    assert rev[-1].open_thread_fraction > rev[0].open_thread_fraction
    assert rev[-1].accel_max - rev[-1].accel_min > rev[0].accel_max - rev[0].accel_min


def prop_screw_fault(s, r):
    assert len(r.conditions) >= 3


def prop_screw_modes(s, r):
    f = np.array([m.frequency_hz for m in r.undamped])
    assert np.all(f > 0) and np.all(np.diff(f) >= 0)
    assert all(m.damping_ratio == 0.0 for m in r.undamped)


def prop_screw_mesh_stiffness(s, r):
    for name, table in r.tables.items():
        for col, arr in table.items():
            if "stiffness" in col:
                assert np.all(arr > 0), (name, col)


def prop_mech_modes(s, r):
    d = s.to_dict()
    f = np.array([m.frequency_hz for m in r.modes])
    assert np.all(np.diff(f) >= 0)
    # mesh frequency z_1 n / 60 of the first stage at the reference speed
    z1 = d["element"][0]["gear_1"]["teeth"]
    assert r.mesh_frequencies_hz[0].value == pytest.approx(z1 * d["mechanism"]["reference_speed_rpm"] / 60, rel=1e-12)


def prop_mech_time(s, r):
    t = r.tables["time"]
    names = [o["name"] for o in s.to_dict()["output"]]
    assert list(t) == ["t", *names]


def prop_mech_sweep(s, r):
    t = r.tables["sweep"]
    up = t["direction_up1_down-1"] > 0
    assert up.sum() == (~up).sum() == s.to_dict()["sweep"]["points"]


PROPERTY = {
    ("spur-pair", "time"): prop_spur_time,
    ("spur-pair", "sweep"): prop_spur_sweep,
    ("spur-pair", "spectrum"): prop_spur_spectrum,
    ("apvsa", "stiffness"): prop_apvsa_stiffness,
    ("apvsa", "impact"): prop_apvsa_impact,
    ("apvsa", "identify"): prop_apvsa_identify,
    ("apvsa", "nonlinear-effects"): prop_apvsa_nonlinear,
    ("apvsa", "dynamic-stiffness"): prop_apvsa_dynamic,
    ("apvsa", "compare"): prop_apvsa_compare,
    ("planetary", "modes"): prop_planetary_modes,
    ("planetary", "time"): prop_planetary_time,
    ("planetary", "campbell"): prop_planetary_campbell,
    ("roller-screw", "kinematics"): prop_screw_kinematics,
    ("roller-screw", "vibration"): prop_screw_vibration,
    ("roller-screw", "clearance-sweep"): prop_screw_clearance,
    ("roller-screw", "fault"): prop_screw_fault,
    ("roller-screw", "modes"): prop_screw_modes,
    ("roller-screw", "mesh-stiffness"): prop_screw_mesh_stiffness,
    ("mechanism", "modes"): prop_mech_modes,
    ("mechanism", "time"): prop_mech_time,
    ("mechanism", "sweep"): prop_mech_sweep,
}

MODULE = {
    "spur-pair": "spur_pair",
    "apvsa": "apvsa",
    "planetary": "planetary",
    "roller-screw": "roller_screw",
    "mechanism": "mechanism",
}

# Where the CLI's -o tables are also compared, column by column (a few: -o draws PNGs too).
COMPARE_CSV = {("spur-pair", "time"), ("planetary", "modes"), ("mechanism", "time")}


@pytest.fixture(scope="module")
def results():
    """Each analysis run once from Python (through its module function)."""
    return {}


@pytest.mark.parametrize("case", sorted(SHORT), ids=lambda c: f"{c[0]}.{c[1]}")
def test_analysis(case, results, cli, tmp_path):
    model, analysis = case
    s = scenario(model, analysis)
    fn = getattr(getattr(geardyn, MODULE[model]), analysis.replace("-", "_"))
    r = fn(s)
    assert isinstance(r, geardyn.Result)
    assert (r.model, r.analysis) == (model, analysis)
    check_tables(r)
    PROPERTY[case](s, r)
    out = tmp_path / "out" if case in COMPARE_CSV else None
    doc = cli_json(cli, s, analysis, tmp_path, out)
    same(r.summary, doc)
    if out is not None:
        for name, table in r.tables.items():
            csv = read_csv(out / f"{name}.csv")
            assert list(csv) == list(table), name
            for col in table:
                np.testing.assert_array_equal(table[col], csv[col], err_msg=f"{name}.{col}")


def test_scenario_run_is_the_module_function():
    s = scenario("spur-pair", "time")
    a = s.run("time")
    b = geardyn.spur_pair.time(s)
    same(a.summary, b.summary)
    for col in a.tables["time"]:
        np.testing.assert_array_equal(a.tables["time"][col], b.tables["time"][col])


def test_overrides_argument_equals_with_overrides():
    o = {"run.duration": 0.006, "run.steady_state_from": 0.002, "mesh.half_backlash_um": 5.0}
    a = geardyn.spur_pair.time(overrides=o)
    b = geardyn.example("spur-pair").with_overrides(o).run("time")
    same(a.summary, b.summary)


def test_same_input_same_bits_across_runs():
    s = scenario("spur-pair", "sweep")
    a, b = geardyn.spur_pair.sweep(s), geardyn.spur_pair.sweep(s)
    same(a.summary, b.summary)
