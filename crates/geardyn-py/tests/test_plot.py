"""geardyn.plot draws each standard figure (Agg backend) from real results."""
from __future__ import annotations

import sys

import pytest

mpl = pytest.importorskip("matplotlib")
mpl.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import geardyn  # noqa: E402


def test_optional_dependencies_are_imported_only_when_used():
    import subprocess

    code = (
        "import sys, geardyn, geardyn.plot; "
        "geardyn.spur_pair.time(overrides={'run.duration': 0.002, 'run.steady_state_from': 0.001}); "
        "assert 'matplotlib' not in sys.modules and 'pandas' not in sys.modules, sorted(sys.modules)"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


def test_standard_figures(tmp_path):
    import geardyn.plot as gp

    t = geardyn.spur_pair.spectrum(overrides={"run.duration": 0.012, "run.steady_state_from": 0.004})
    r = geardyn.spur_pair.time(overrides={"run.duration": 0.005, "run.steady_state_from": 0.002})
    ax = gp.time_series(r, ["dte"], scale=1e6, unit="µm")
    assert len(ax.lines) == 1 and ax.get_xlabel() == "t [ms]"
    ax = gp.spectrum(t, scale=1e6, unit="µm")
    # the spectrum line plus five mesh-order markers
    assert len(ax.lines) == 1 + 5
    s = geardyn.spur_pair.sweep(overrides={"sweep.points": 7, "sweep.transient_cycles": 30, "sweep.measured_cycles": 10})
    ax = gp.frequency_response(s, scale=1e6, unit="µm")
    assert [l.get_label() for l in ax.lines] == ["sweep up", "sweep down"]
    assert all(len(l.get_xdata()) == 7 for l in ax.lines)
    m = geardyn.planetary.modes()
    ax = gp.mode_shapes(m, modes=[0, 1])
    assert len(ax.patches) == 2 * (len(m.tables["modes"]) - 4)
    c = geardyn.planetary.campbell(overrides={"campbell.runup_duration_s": 0.2})
    ax = gp.campbell(c)
    assert len(ax.lines) >= len(c.natural) + len(c.mesh_orders_hz_per_rpm) * c.harmonics
    ax.figure.savefig(tmp_path / "campbell.png")
    assert (tmp_path / "campbell.png").stat().st_size > 0
    plt.close("all")
