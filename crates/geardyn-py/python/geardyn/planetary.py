"""Planetary trains and the two-stage reducer of seed 001: ``geardyn planetary``.

Every function takes a ``Scenario`` of the ``planetary`` model (default: the
built-in reducer, seed 001 Table 3) and optional ``overrides``, and returns
a ``geardyn.Result``. ``geardyn.modes_compare`` builds seed 001 Tables 1–2.
"""
from __future__ import annotations

from typing import Any, Mapping, Optional

from ._geardyn import Scenario
from ._result import Result
from ._run import run as _run

MODEL = "planetary"
ANALYSES = ("modes", "time", "campbell")


def modes(scenario: Optional[Scenario] = None, overrides: Optional[Mapping[str, Any]] = None) -> Result:
    """Natural frequencies [Hz] at mean mesh stiffness, mode shapes, strain
    energy over meshes and bearings, each mode's class (rotational /
    translational / planet) and multiplicity (seed 001 Table 1 layout).
    Table ``modes``: ``hz`` and one column per coordinate (the shape)."""
    return _run(MODEL, "modes", scenario, overrides)


def time(scenario: Optional[Scenario] = None, overrides: Optional[Mapping[str, Any]] = None) -> Result:
    """Transient at the scenario speed with every nonlinear factor (seed 001
    §5.2, Figs. 8–9): mesh forces [N], DTE [m], input/output and housing
    accelerations [m/s²], the sensor aliasing check, steady-state spectra
    with mesh frequencies [Hz] and sidebands."""
    return _run(MODEL, "time", scenario, overrides)


def campbell(scenario: Optional[Scenario] = None, overrides: Optional[Mapping[str, Any]] = None) -> Result:
    """Campbell diagram (natural frequencies [Hz] against input speed [rpm]
    with mesh-frequency orders, ``crossings``) and a slow run-up (RMS
    housing acceleration [m/s²] against speed)."""
    return _run(MODEL, "campbell", scenario, overrides)
