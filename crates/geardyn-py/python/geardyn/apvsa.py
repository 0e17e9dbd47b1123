"""The active–passive variable stiffness actuator of seed 000: ``geardyn apvsa``.

Every function takes a ``Scenario`` of the ``apvsa`` model (default: the
built-in one, seed 000 Table 2) and optional ``overrides``, and returns a
``geardyn.Result``.
"""
from __future__ import annotations

from typing import Any, Mapping, Optional, Sequence

from . import _geardyn
from ._geardyn import Scenario
from ._result import Result
from ._run import run as _run
from ._run import scenario_for as _scenario_for

MODEL = "apvsa"
ANALYSES = ("stiffness", "impact", "identify", "nonlinear-effects", "dynamic-stiffness", "compare")

#: Columns of measured identification data, in order: ``t`` [s], angles
#: [rad], rates [rad/s], ``spring_torque`` and ``planet_output_torque`` [N·m].
IDENTIFY_COLUMNS = tuple(_geardyn.IDENTIFY_COLUMNS)


def stiffness(scenario: Optional[Scenario] = None, overrides: Optional[Mapping[str, Any]] = None) -> Result:
    """Actuator stiffness [N·m/rad] and flexible angle versus slider distance
    H [m] (seed Figs. 9, 22): static and simulated mean ± spread per H (``points``)."""
    return _run(MODEL, "stiffness", scenario, overrides)


def impact(scenario: Optional[Scenario] = None, overrides: Optional[Mapping[str, Any]] = None) -> Result:
    """Impact torque at minimum stiffness (seed Fig. 10): ``max_flexible_angle``
    [rad], ``oscillations``, ``decay_time`` [s], ``steady_state`` [rad]."""
    return _run(MODEL, "impact", scenario, overrides)


def identify(
    scenario: Optional[Scenario] = None,
    overrides: Optional[Mapping[str, Any]] = None,
    data: Any = None,
    filters: Sequence[str] = ("ukf", "ckf"),
) -> Result:
    """UKF/CKF identification of the mesh parameters (seed Eqs. 27–49).

    Without ``data``: simulate the scenario (Table 2), add noise at
    ``[identify] snr_db``, identify. With ``data``: measured signals, a dict
    (or DataFrame) with the columns of ``IDENTIFY_COLUMNS`` (``t`` [s],
    angles [rad], rates [rad/s], torques [N·m]; the step is t[1] − t[0]); the
    scenario's values seed the initial guess. ``filters``: ``"ukf"``, ``"ckf"``.
    Scalars: ``runs`` (per filter: estimates and errors), ``max_rel_error``.
    """
    s = _scenario_for(MODEL, scenario, overrides)
    cols = None
    if data is not None:
        import numpy as np

        missing = [c for c in IDENTIFY_COLUMNS if c not in data]
        if missing:
            raise _geardyn.InputError(
                f"data: missing column(s) {', '.join(missing)} (need {', '.join(IDENTIFY_COLUMNS)})"
            )
        cols = [np.asarray(data[c], dtype=np.float64).ravel().tolist() for c in IDENTIFY_COLUMNS]
    if isinstance(filters, str):
        filters = [filters]
    return _geardyn.apvsa_identify(s, cols, list(filters))


def nonlinear_effects(scenario: Optional[Scenario] = None, overrides: Optional[Mapping[str, Any]] = None) -> Result:
    """Output torque [N·m] at H = 80 mm with linear/nonlinear backlash and
    damping (seed Figs. 13–17): ``max_difference``, ``separation_fraction``, ..."""
    return _run(MODEL, "nonlinear-effects", scenario, overrides)


def dynamic_stiffness(scenario: Optional[Scenario] = None, overrides: Optional[Mapping[str, Any]] = None) -> Result:
    """Dynamic-stiffness experiment (seed §4.3, Eqs. 50–52, Fig. 24): 2 kg load,
    H = 110 − 4.29 t mm; secant and theoretical stiffness [N·m/rad], ``max_error``."""
    return _run(MODEL, "dynamic-stiffness", scenario, overrides)


def compare(scenario: Optional[Scenario] = None, overrides: Optional[Mapping[str, Any]] = None) -> Result:
    """Seed Table 1 (peer actuators, ``peers``) with the ``apvsa`` row computed
    by the model (stiffness [N·m/rad], flexible angle [°])."""
    return _run(MODEL, "compare", scenario, overrides)
