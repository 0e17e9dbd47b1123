"""The single-DOF nonlinear spur pair (Kahraman & Singh 1990 form): ``geardyn spur-pair``.

Every function takes a ``Scenario`` of the ``spur-pair`` model (default: the
built-in one, ``geardyn.example("spur-pair")``) and optional ``overrides``
(``{"mesh.half_backlash_um": 5.0}``), and returns a ``geardyn.Result``.
"""
from __future__ import annotations

from typing import Any, Mapping, Optional

from ._geardyn import Scenario
from ._result import Result
from ._run import run as _run

MODEL = "spur-pair"
ANALYSES = ("time", "sweep", "spectrum")


def time(scenario: Optional[Scenario] = None, overrides: Optional[Mapping[str, Any]] = None) -> Result:
    """Time response at the scenario's speed (``[run]``, ``[solver]``, ``[initial]``).

    Table ``time``: ``t`` [s], ``dte`` (dynamic transmission error along the
    line of action [m], positive on the drive flank), ``mesh_force`` [N],
    contact state. Scalars: ``natural_frequency_hz``, ``mesh_frequency_hz``
    [Hz], ``frequency_ratio`` [-], ``static_deflection`` [m], steady-state
    ``dte_mean``, ``dte_rms_ac``, ``dte_peak_to_peak`` [m], ``mesh_force_max``/
    ``_min`` [N], ``dynamic_factor`` F_max/F_m [-], ``contact_loss_fraction``
    [-], ``stats`` (integrator work counters).
    """
    return _run(MODEL, "time", scenario, overrides)


def sweep(scenario: Optional[Scenario] = None, overrides: Optional[Mapping[str, Any]] = None) -> Result:
    """Frequency-response curve (Kahraman & Singh 1990 Fig. 6): the mesh
    frequency swept up then down with continuation (``[sweep]``, ``[solver]``
    method). Table ``sweep``: per point the branch (``direction``: +1 up, −1
    down), ``frequency_ratio`` [-], DTE RMS and half peak-to-peak amplitude
    [m]; ``jumps`` lists the jumps between consecutive points."""
    return _run(MODEL, "sweep", scenario, overrides)


def spectrum(scenario: Optional[Scenario] = None, overrides: Optional[Mapping[str, Any]] = None) -> Result:
    """Amplitude spectrum [m] of the steady-state DTE with the time response
    it comes from (``time``), the mesh frequency [Hz] and the ``dominant``
    line and ``peaks`` (orders of the mesh frequency)."""
    return _run(MODEL, "spectrum", scenario, overrides)
