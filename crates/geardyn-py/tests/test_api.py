"""The scenario API, results, spectrum, modes_compare, reproduce, pandas."""
from __future__ import annotations

import math

import numpy as np
import pytest

import geardyn
from conftest import same

SHORT_TIME = {"run.duration": 0.006, "run.steady_state_from": 0.002}


def test_models_list_every_model_and_analysis():
    m = geardyn.models()
    assert list(m) == ["spur-pair", "apvsa", "planetary", "roller-screw", "mechanism"]
    assert m["spur-pair"]["analyses"] == ["time", "sweep", "spectrum"]
    assert m["mechanism"]["merge_defaults"] is False
    assert "[mesh]" in m["spur-pair"]["defaults"]


@pytest.mark.parametrize(
    "name", ["spur-pair", "apvsa", "planetary", "reducer", "roller-screw", "mechanism",
             "mechanism-gearbox", "mechanism-rack-pinion", "mechanism-planetary"]
)
def test_every_example_validates(name):
    s = geardyn.example(name)
    s.validate()
    assert s.model == ("planetary" if name == "reducer" else name.split("-")[0] if name.startswith("mechanism") else name)


def test_scenario_sources_agree():
    text = "[mesh]\nhalf_backlash_um = 5.0\n"
    a = geardyn.loads("spur-pair", text)
    b = geardyn.Scenario("spur-pair", {"mesh": {"half_backlash_um": 5.0}})
    c = geardyn.example("spur-pair").with_overrides({"mesh.half_backlash_um": 5.0})
    assert a.to_dict() == b.to_dict() == c.to_dict()
    assert a.to_dict()["mesh"]["damping_ratio"] == geardyn.example("spur-pair").to_dict()["mesh"]["damping_ratio"]
    # to_toml round-trips
    assert geardyn.loads("spur-pair", a.to_toml()).to_dict() == a.to_dict()


def test_load_reads_a_file_and_names_it(tmp_path):
    p = tmp_path / "mine.toml"
    p.write_text("[mesh]\ndamping_ratio = 2.0\n")
    s = geardyn.load("spur-pair", p)
    assert s.label == str(p)
    with pytest.raises(geardyn.InputError, match="mine.toml"):
        s.validate()


def test_set_in_place_and_with_overrides_new():
    s = geardyn.example("spur-pair")
    t = s.with_overrides({"load.speed_rpm": 4500.0})
    assert s.to_dict()["load"]["speed_rpm"] == 9000.0
    assert t.to_dict()["load"]["speed_rpm"] == 4500.0
    assert s.set("load.speed_rpm", 3000) is s
    assert s.to_dict()["load"]["speed_rpm"] == 3000
    assert s != t and s.copy() == s
    # numpy scalars and arrays are accepted
    u = geardyn.example("roller-screw").with_overrides(
        {"clearance_sweep.half_clearances_um": np.array([10.0, 20.0]), "run.duration": np.float64(0.2)}
    )
    assert u.to_dict()["clearance_sweep"]["half_clearances_um"] == [10.0, 20.0]
    u.validate()


def test_result_attributes_summary_tables_and_dict():
    r = geardyn.spur_pair.time(overrides=SHORT_TIME)
    assert r.dynamic_factor == r.summary["dynamic_factor"] == r["dynamic_factor"]
    assert r.stats.steps == r.summary["stats"]["steps"] > 0
    assert "dynamic_factor" in dir(r)
    with pytest.raises(AttributeError):
        r.no_such_field
    d = r.to_dict()
    assert d["summary"] is r.summary and d["tables"]["time"]["dte"] == r.tables["time"]["dte"].tolist()
    import json

    json.dumps(d)  # JSON-serialisable


def test_to_pandas():
    pd = pytest.importorskip("pandas")
    r = geardyn.spur_pair.time(overrides=SHORT_TIME)
    frames = r.to_pandas()
    df = frames["time"]
    assert isinstance(df, pd.DataFrame)
    assert list(df.columns) == list(r.tables["time"])
    np.testing.assert_array_equal(df["dte"].to_numpy(), r.tables["time"]["dte"])


def test_spectrum_of_a_sinusoid_reads_its_amplitude():
    # closed form: a sinusoid of amplitude A on a bin reads A (window gain corrected)
    fs, n, k, amp = 1000.0, 1000, 50, 0.7
    t = np.arange(n) / fs
    x = amp * np.sin(2 * math.pi * k * fs / n * t)
    for window in ["rectangular", "hann", "flat-top"]:
        r = geardyn.spectrum(x, fs, window=window)
        f, a = r.tables["spectrum"]["frequency_hz"], r.tables["spectrum"]["amplitude"]
        assert f[k] == pytest.approx(k * fs / n, rel=1e-12)
        assert a[k] == pytest.approx(amp, rel=1e-9 if window == "rectangular" else 1e-3)
        # interpolated line (within a hundredth of a bin of 50 Hz)
        assert r.dominant.frequency_hz == pytest.approx(50.0, abs=0.01)
    assert r.features.rms == pytest.approx(amp / math.sqrt(2), rel=1e-9)
    r = geardyn.spectrum(list(x), fs, mesh_hz=25.0)
    assert r.peaks[0].order == pytest.approx(2.0, abs=1e-6)


def test_modes_compare_with_itself():
    r = geardyn.planetary.modes()
    c = geardyn.modes_compare(r, r)
    rows = c.tables["frequency_table"]
    np.testing.assert_array_equal(rows["reference_hz"], rows["model_hz"])
    assert np.all(rows["rel_error"] == 0.0)
    # MAC of a mode set with itself: 1 on the diagonal (closed form)
    mac = c.tables["mac"]
    diag = np.array([mac[f"model_{j + 1}"][j] for j in range(len(mac))])
    assert np.allclose(diag, 1.0, atol=1e-9)
    # plain frequency lists, divided by the model frequency (seed 001 Table 1)
    c = geardyn.modes_compare([1200.54], [1165.32])
    assert c.rows[0].rel_error == pytest.approx(35.22 / 1165.32, rel=1e-4)
    c = geardyn.modes_compare([1200.54], [1165.32], relative_to="reference")
    assert c.rows[0].rel_error == pytest.approx(35.22 / 1200.54, rel=1e-4)


def test_reproduce_spur_pair_returns_rows_and_results():
    sections = geardyn.reproduce("spur-pair")
    assert [s.id for s in sections] == ["spur-pair"]
    sec = sections[0]
    assert sec.comparisons and sec.comparisons[0].quantity
    assert set(sec.results) == {"spectrum", "sweep"}
    assert isinstance(sec.results["sweep"], geardyn.Result)
    # the same numbers as the analysis on the built-in scenario
    same(sec.results["spectrum"].summary, geardyn.spur_pair.spectrum().summary)


def test_identify_from_measured_data():
    # The simulated record of the default scenario (seed 000 Table 2, 40 dB noise),
    # fed back as measured data: the measured path has no truth of its own, so
    # its estimates are checked against the simulated run's truth (within 10 %).
    sim = geardyn.apvsa.identify(filters="ukf")
    assert sim.max_rel_error < 0.1
    data = sim.tables["data"]
    assert set(geardyn.apvsa.IDENTIFY_COLUMNS) <= set(data)
    meas = geardyn.apvsa.identify(data=data, filters=["ukf"])
    assert meas.data == "measured" and meas.max_rel_error is None
    assert meas.samples == sim.samples
    for stage in ("ring_planet", "sun_planet"):
        truth = {e.name: e.truth for e in sim.runs[0][stage].estimates}
        for e in meas.runs[0][stage].estimates:
            assert e.estimated == pytest.approx(truth[e.name], rel=0.1), (stage, e.name)
