"""Any mechanism in the model language (docs/mechanisms.md): ``geardyn mechanism``.

A mechanism is bodies connected by force elements, with loads, outputs and
the settings of its analyses — the same document as a mechanism TOML file
(it is the whole mechanism: nothing is merged onto a default). Load one
(``load``, ``loads``, ``from_dict``) or build one in Python::

    from geardyn.mechanism import Mechanism, gear
    m = (Mechanism("my gearbox", reference_speed_rpm=3000.0)
         .body("pinion", dofs="torsional", polar_inertia_kgm2=1.2e-3)
         .body("wheel", dofs="torsional", polar_inertia_kgm2=2.0e-2)
         .gear_mesh("mesh", gear_1=gear("pinion", 23), gear_2=gear("wheel", 61),
                    module_mm=2.5, pressure_angle_deg=20.0, stiffness_n_per_m=3.0e8)
         .speed_drive("motor", body="pinion", stiffness_nm_per_rad=4.0e3))
    r = m.modes()            # or geardyn.mechanism.modes(m.scenario())

Field names and units are those of the file (docs/mechanisms.md §6): SI
unless the name says ``_mm``, ``_um``, ``_deg``, ``_rpm``, ``_hz``, ``_mrad``.
Every field is checked when a scenario is built or run; errors name the
field's dotted path (``element[2].backlash_um``).
"""
from __future__ import annotations

import copy as _copy
import os as _os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Union

from ._geardyn import Scenario
from ._result import Result
from ._run import run as _run

MODEL = "mechanism"
ANALYSES = ("modes", "time", "sweep")


def load(path: Union[str, "_os.PathLike[str]"]) -> Scenario:
    """The mechanism file at ``path`` (``geardyn mechanism ... --params path``)."""
    with open(path, encoding="utf-8") as f:
        text = f.read()
    return Scenario.loads(MODEL, text, _os.fspath(path))


def loads(text: str, label: str = "string") -> Scenario:
    """A mechanism from TOML text (the whole file)."""
    return Scenario.loads(MODEL, text, label)


def from_dict(document: Mapping[str, Any], label: str = "dict") -> Scenario:
    """A mechanism from a dict shaped like the file (``{"mechanism": {...},
    "body": [...], "element": [...], "load": [...], "output": [...], "run": {...}}``)."""
    if isinstance(document, Mechanism):
        document = document.to_dict()
    return Scenario(MODEL, dict(document), label)


def _scenario(s: Any) -> Optional[Scenario]:
    if isinstance(s, Mechanism):
        return s.scenario()
    return s


def modes(scenario: Union[Scenario, "Mechanism", None] = None, overrides: Optional[Mapping[str, Any]] = None) -> Result:
    """Natural modes about the static equilibrium (or q = 0): frequencies
    [Hz], mass-normalised shapes, kinetic-energy split per body, damped
    modes, ``static_outputs``, ``mesh_frequencies_hz``; with
    ``[mechanism.frame]`` gyroscopic modes at carrier speeds and the first
    instability. Table ``modes``: ``hz`` and the shape per coordinate."""
    return _run(MODEL, "modes", _scenario(scenario), overrides)


def time(scenario: Union[Scenario, "Mechanism", None] = None, overrides: Optional[Mapping[str, Any]] = None) -> Result:
    """Time response from the static equilibrium with the ``[solver]``: table
    ``time`` with ``t`` [s] and every ``[[output]]`` (units of its quantity);
    steady statistics (mean, RMS, min, max after ``steady_from_s``) and the
    integrator's step and event counts."""
    return _run(MODEL, "time", _scenario(scenario), overrides)


def sweep(scenario: Union[Scenario, "Mechanism", None] = None, overrides: Optional[Mapping[str, Any]] = None) -> Result:
    """Frequency response (``[sweep]``): speed [rpm] or load frequency [Hz]
    swept up then down with continuation; per point the branch, swept value,
    excitation frequency [Hz], RMS, half peak-to-peak, mean and peak of the
    output and the contact-loss fraction; ``branch_difference`` [-]."""
    return _run(MODEL, "sweep", _scenario(scenario), overrides)


def gear(body: str, teeth: int, axial_position_mm: Optional[float] = None) -> Dict[str, Any]:
    """One gear of a ``gear_mesh``: the ``body`` carrying it, its ``teeth``
    (≥ 5) and its ``axial_position_mm`` on the shaft [mm] (the tilt arm; default 0)."""
    g: Dict[str, Any] = {"body": body, "teeth": int(teeth)}
    if axial_position_mm is not None:
        g["axial_position_mm"] = float(axial_position_mm)
    return g


def _clean(fields: Mapping[str, Any]) -> Dict[str, Any]:
    """Keyword fields without the ones left at None (the file's defaults apply)."""
    return {k: v for k, v in fields.items() if v is not None}


class Mechanism:
    """A mechanism assembled in Python: each method adds one ``[[body]]``,
    ``[[element]]``, ``[[load]]`` or ``[[output]]`` entry or sets a table, with
    the file's field names as keywords, and returns the builder (chainable).
    ``to_dict()`` is the document a TOML file of the same mechanism parses to;
    ``scenario()`` checks nothing until it is validated or run."""

    def __init__(
        self,
        name: str,
        reference_speed_rpm: float,
        reference_body: Optional[str] = None,
    ):
        self._doc: Dict[str, Any] = {
            "mechanism": _clean(
                {
                    "name": name,
                    "reference_speed_rpm": float(reference_speed_rpm),
                    "reference_body": reference_body,
                }
            )
        }

    # ---- bodies -------------------------------------------------------------
    def body(
        self,
        name: str,
        dofs: Union[str, Sequence[str]] = "torsional",
        mass_kg: Optional[float] = None,
        polar_inertia_kgm2: Optional[float] = None,
        diametral_inertia_kgm2: Optional[float] = None,
        position_mm: Optional[Sequence[float]] = None,
        fixed: Optional[Sequence[str]] = None,
        speed_ratio: Optional[float] = None,
    ) -> "Mechanism":
        """A rigid body: ``dofs`` ``"torsional"`` (rz), ``"planar"`` (x, y, rz),
        ``"spatial"`` (all six) or a list of axes; ``mass_kg`` [kg],
        ``polar_inertia_kgm2`` and ``diametral_inertia_kgm2`` [kg·m²],
        ``position_mm`` [mm] of its centre, ``fixed`` axes, ``speed_ratio`` [-]."""
        entry = _clean(
            {
                "name": name,
                "dofs": dofs if isinstance(dofs, str) else list(dofs),
                "mass_kg": mass_kg,
                "polar_inertia_kgm2": polar_inertia_kgm2,
                "diametral_inertia_kgm2": diametral_inertia_kgm2,
                "position_mm": None if position_mm is None else [float(x) for x in position_mm],
                "fixed": None if fixed is None else list(fixed),
                "speed_ratio": speed_ratio,
            }
        )
        self._doc.setdefault("body", []).append(entry)
        return self

    # ---- force elements -----------------------------------------------------
    def element(self, type: str, name: str, **fields: Any) -> "Mechanism":
        """Any force element by its file ``type`` (``"gear-mesh"``,
        ``"rack-pinion"``, ``"bearing"``, ``"shaft"``, ``"speed-drive"``,
        ``"torque-drive"``, ``"friction"``, ``"lever"``) with its fields."""
        entry = {"type": type, "name": name}
        entry.update(_clean(fields))
        self._doc.setdefault("element", []).append(entry)
        return self

    def gear_mesh(
        self,
        name: str,
        gear_1: Mapping[str, Any],
        gear_2: Mapping[str, Any],
        module_mm: float,
        pressure_angle_deg: float,
        stiffness_n_per_m: float,
        kind: str = "external",
        **fields: Any,
    ) -> "Mechanism":
        """A spur or helical gear mesh (``type = "gear-mesh"``): ``gear_1``,
        ``gear_2`` from ``gear(body, teeth)`` (internal: ``gear_1`` is the
        ring), normal ``module_mm`` [mm] and ``pressure_angle_deg`` [deg],
        mean ``stiffness_n_per_m`` [N/m] along the contact normal; optional
        ``helix_angle_deg``, ``stiffness_variation``, ``stiffness_shape``,
        ``contact_ratio``, ``damping_ratio``, ``backlash_um`` (half backlash
        [µm]), ``switching_damping``, ``error_um``, ``error_phase_deg``,
        ``phase_deg``, ``centre_angle_deg``, ``carrier``."""
        return self.element(
            "gear-mesh",
            name,
            kind=kind,
            gear_1=dict(gear_1),
            gear_2=dict(gear_2),
            module_mm=module_mm,
            pressure_angle_deg=pressure_angle_deg,
            stiffness_n_per_m=stiffness_n_per_m,
            **fields,
        )

    def rack_pinion(self, name: str, pinion: str, pinion_teeth: int, rack: str, **fields: Any) -> "Mechanism":
        """A rack and pinion (``type = "rack-pinion"``): the ``pinion`` body
        (with rz), ``pinion_teeth``, the ``rack`` body (x along the rack),
        ``module_mm``, ``pressure_angle_deg``, the contact-law fields."""
        return self.element("rack-pinion", name, pinion=pinion, pinion_teeth=int(pinion_teeth), rack=rack, **fields)

    def bearing(self, name: str, body: str, **fields: Any) -> "Mechanism":
        """A linear bearing of ``body`` on ground (or ``on`` another body):
        ``radial_stiffness_n_per_m`` (or ``stiffness_x/y_n_per_m``),
        ``axial_stiffness_n_per_m`` [N/m], ``tilt_stiffness_nm_per_rad``
        [N·m/rad] and the matching dampings [N·s/m, N·m·s/rad]."""
        return self.element("bearing", name, body=body, **fields)

    def shaft(self, name: str, body_1: str, body_2: Optional[str] = None, **fields: Any) -> "Mechanism":
        """A torsional shaft or coupling between ``body_1`` and ``body_2``
        (default ground): ``stiffness_nm_per_rad``, ``damping_nm_s_per_rad``,
        ``clearance_mrad`` (half clearance [mrad])."""
        return self.element("shaft", name, body_1=body_1, body_2=body_2, **fields)

    def speed_drive(self, name: str, body: str, stiffness_nm_per_rad: float, damping_nm_s_per_rad: Optional[float] = None) -> "Mechanism":
        """A speed-controlled motor holding ``body`` on its nominal motion
        through a coupling of ``stiffness_nm_per_rad`` [N·m/rad] and
        ``damping_nm_s_per_rad`` [N·m·s/rad]."""
        return self.element(
            "speed-drive",
            name,
            body=body,
            stiffness_nm_per_rad=stiffness_nm_per_rad,
            damping_nm_s_per_rad=damping_nm_s_per_rad,
        )

    def torque_drive(self, name: str, body: str, torque_nm: float, slope_nm_s_per_rad: Optional[float] = None) -> "Mechanism":
        """A torque source on ``body``: ``torque_nm`` [N·m] and the torque–speed
        ``slope_nm_s_per_rad`` [N·m·s/rad]."""
        return self.element("torque-drive", name, body=body, torque_nm=torque_nm, slope_nm_s_per_rad=slope_nm_s_per_rad)

    def friction(self, name: str, body: str, torque_nm: float, velocity_width_rad_per_s: Optional[float] = None) -> "Mechanism":
        """Regularised Coulomb friction on ``body``: sliding ``torque_nm``
        [N·m], tanh width ``velocity_width_rad_per_s`` [rad/s]."""
        return self.element("friction", name, body=body, torque_nm=torque_nm, velocity_width_rad_per_s=velocity_width_rad_per_s)

    def lever(self, name: str, body_1: str, body_2: str, **fields: Any) -> "Mechanism":
        """A lever contact δ = a_1 θ_1 − a_2 θ_2: ``arm_1_mm``, ``arm_2_mm``
        [mm], ``stiffness_n_per_m`` [N/m], ``damping_n_s_per_m`` [N·s/m]."""
        return self.element("lever", name, body_1=body_1, body_2=body_2, **fields)

    # ---- loads and outputs ----------------------------------------------------
    def load(self, name: str, body: str, dof: str, **fields: Any) -> "Mechanism":
        """A load on ``body``'s ``dof``: ``force_n`` [N] or ``torque_nm`` [N·m]
        (mean), ``amplitude``, ``frequency_hz``, ``phase_deg`` (harmonic part),
        ``table_times_s``/``table_values``/``table_periodic`` (tabulated)."""
        entry = {"name": name, "body": body, "dof": dof}
        entry.update(_clean(fields))
        self._doc.setdefault("load", []).append(entry)
        return self

    def output(
        self,
        name: str,
        quantity: str,
        element: Optional[str] = None,
        body: Optional[str] = None,
        dof: Optional[str] = None,
    ) -> "Mechanism":
        """A recorded output: an ``element`` (or load) with one of its
        ``quantity`` outputs (``force`` [N], ``deflection`` [m], ...), or a
        ``body``'s ``dof`` with ``quantity`` ``position``, ``velocity`` or
        ``acceleration`` (deviations from the nominal motion)."""
        entry = _clean({"name": name, "element": element, "body": body, "dof": dof, "quantity": quantity})
        # keep the file's field order: name, element/body, dof, quantity
        self._doc.setdefault("output", []).append(entry)
        return self

    # ---- tables ----------------------------------------------------------------
    def frame(self, carrier: str, bodies: Optional[Sequence[str]] = None) -> "Mechanism":
        """``[mechanism.frame]``: translations in the frame turning with the
        ``carrier`` (gyroscopic modes), for ``bodies`` (default: every planar body)."""
        self._doc["mechanism"]["frame"] = _clean({"carrier": carrier, "bodies": None if bodies is None else list(bodies)})
        return self

    def table(self, name: str, **fields: Any) -> "Mechanism":
        """Sets (merges) a settings table: ``"run"``, ``"solver"``, ``"modes"``, ``"sweep"``."""
        self._doc.setdefault(name, {}).update(_clean(fields))
        return self

    def run_settings(self, **fields: Any) -> "Mechanism":
        """``[run]``: ``duration_s`` [s], ``sample_rate_hz`` [Hz], ``steady_from_s`` [s], ``from_static``."""
        return self.table("run", **fields)

    def solver(self, **fields: Any) -> "Mechanism":
        """``[solver]``: ``method`` (``"euler"``, ``"rk4"``, ``"dopri"``, ``"newmark"``), ``step`` [s], ``rtol``, ``atol``, ``hht_alpha``."""
        return self.table("solver", **fields)

    def modes_settings(self, **fields: Any) -> "Mechanism":
        """``[modes]``: ``operating_point``, ``frame_speeds_rpm`` [rpm], ``instability_scan_rpm`` [rpm]."""
        return self.table("modes", **fields)

    def sweep_settings(self, **fields: Any) -> "Mechanism":
        """``[sweep]``: ``parameter``, ``from``/``to`` [rpm or Hz], ``points``,
        ``mesh``, ``load``, ``output``, ``transient_cycles``, ``measured_cycles``,
        ``steps_per_cycle``. (``from`` is a Python keyword: pass ``**{"from": 300.0}``.)"""
        return self.table("sweep", **fields)

    # ---- results ---------------------------------------------------------------
    def to_dict(self) -> Dict[str, Any]:
        """The document (a deep copy), shaped like the TOML file."""
        return _copy.deepcopy(self._doc)

    def scenario(self, label: Optional[str] = None) -> Scenario:
        """The mechanism as a ``Scenario`` of the ``mechanism`` model."""
        return Scenario(MODEL, self.to_dict(), label or f"mechanism {self._doc['mechanism'].get('name', '')!r}")

    def to_toml(self) -> str:
        """The mechanism as a TOML file."""
        return self.scenario().to_toml()

    def modes(self, overrides: Optional[Mapping[str, Any]] = None) -> Result:
        """``geardyn.mechanism.modes`` of this mechanism."""
        return modes(self.scenario(), overrides)

    def time(self, overrides: Optional[Mapping[str, Any]] = None) -> Result:
        """``geardyn.mechanism.time`` of this mechanism."""
        return time(self.scenario(), overrides)

    def sweep(self, overrides: Optional[Mapping[str, Any]] = None) -> Result:
        """``geardyn.mechanism.sweep`` of this mechanism."""
        return sweep(self.scenario(), overrides)

    def __repr__(self) -> str:
        d = self._doc
        return (
            f"Mechanism({d['mechanism'].get('name')!r}: {len(d.get('body', []))} bodies, "
            f"{len(d.get('element', []))} elements, {len(d.get('load', []))} loads, {len(d.get('output', []))} outputs)"
        )


__all__ = ["MODEL", "ANALYSES", "load", "loads", "from_dict", "modes", "time", "sweep", "gear", "Mechanism"]
