"""The planetary roller screw of seed 002: ``geardyn roller-screw`` and ``geardyn mesh-stiffness``.

Every function takes a ``Scenario`` of the ``roller-screw`` model (default:
the built-in five-start screw) and optional ``overrides``, and returns a
``geardyn.Result``.
"""
from __future__ import annotations

from typing import Any, Mapping, Optional

from ._geardyn import Scenario
from ._result import Result
from ._run import run as _run

MODEL = "roller-screw"
ANALYSES = ("kinematics", "vibration", "clearance-sweep", "fault", "modes", "mesh-stiffness")


def kinematics(scenario: Optional[Scenario] = None, overrides: Optional[Mapping[str, Any]] = None) -> Result:
    """Carrier/screw velocity ratio [-] from rest at 1 rad/s and 100 N (seed
    §5.1) beside the rigid-body ratio; settling time [s] per screw–roller
    friction value (``cases``); roller spin and ``lead`` [m]."""
    return _run(MODEL, "kinematics", scenario, overrides)


def vibration(scenario: Optional[Scenario] = None, overrides: Optional[Mapping[str, Any]] = None) -> Result:
    """Nut circumferential and axial acceleration [m/s²] at 100 rad/s and their
    spectra, the gear mesh frequency f_m = f_p Z_N [Hz] marked (seed §5.2)."""
    return _run(MODEL, "vibration", scenario, overrides)


def clearance_sweep(scenario: Optional[Scenario] = None, overrides: Optional[Mapping[str, Any]] = None) -> Result:
    """Dominant axial frequency [Hz] and acceleration range [m/s²] per thread
    half clearance [µm] (seed §5.3 table), ``steady`` and ``reversing`` load;
    cases run in parallel."""
    return _run(MODEL, "clearance-sweep", scenario, overrides)


def fault(scenario: Optional[Scenario] = None, overrides: Optional[Mapping[str, Any]] = None) -> Result:
    """Chipped roller-gear tooth and pitted screw flank against the healthy
    screw (``conditions``): spectra, sidebands, features."""
    return _run(MODEL, "fault", scenario, overrides)


def modes(scenario: Optional[Scenario] = None, overrides: Optional[Mapping[str, Any]] = None) -> Result:
    """Natural modes [Hz] of the loaded screw with every flank in contact
    (linearised; ``undamped`` and ``damped``, non-symmetric K)."""
    return _run(MODEL, "modes", scenario, overrides)


def mesh_stiffness(scenario: Optional[Scenario] = None, overrides: Optional[Mapping[str, Any]] = None) -> Result:
    """Potential-energy mesh stiffness [N/m] of the roller–ring gear pair over
    the mesh cycle and the thread-pair stiffness of the scenario (seed 002 §4;
    ``geardyn mesh-stiffness``)."""
    return _run(MODEL, "mesh-stiffness", scenario, overrides)
