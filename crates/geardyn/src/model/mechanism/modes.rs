//! `mechanism modes`: linearisation, natural modes, damped modes, gyroscopic
//! modes and the first instability.
use super::{Mechanism, MechanismFile};
use crate::modal::{generalized_eigen, nonsymmetric_modes, state_space_modes, InstabilityKind};
use crate::scenario::mechanism::{rpm, OperatingFile};
use crate::system::assembly::{EvalMode, OperatingPoint};
use crate::{Error, Result};
use serde::Serialize;
use std::f64::consts::TAU;

/// A named scalar (unit in the field that holds it).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NamedValue {
    /// Name.
    pub name: String,
    /// Value.
    pub value: f64,
}

/// One undamped natural mode.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeRecord {
    /// Natural frequency [Hz].
    pub frequency_hz: f64,
    /// Mass-normalised shape `φ` (`φᵀ M φ = 1`), one entry per coordinate [1/sqrt(kg)].
    pub shape: Vec<f64>,
    /// Kinetic-energy fraction `Σ_axes m φ² / φᵀMφ` of each body [-].
    pub kinetic_energy: Vec<NamedValue>,
}

/// One damped mode (state space, `C` included).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DampedModeRecord {
    /// Undamped-equivalent natural frequency `|s|/2π` [Hz].
    pub natural_frequency_hz: f64,
    /// Damping ratio `ζ = −Re s/|s|` [-].
    pub damping_ratio: f64,
}

/// Gyroscopic modes at one carrier speed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GyroscopicSpeed {
    /// Carrier speed [rpm].
    pub speed_rpm: f64,
    /// `Im s / 2π` of every eigenvalue with `Im s ≥ 0` [Hz], ascending.
    pub frequencies_hz: Vec<f64>,
    /// Largest `Re s` [1/s] (> 0: unstable).
    pub largest_growth_rate: f64,
}

/// The first instability of the carrier-speed scan.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InstabilityRecord {
    /// Carrier speed at onset [rpm].
    pub speed_rpm: f64,
    /// Reference (input) speed at onset [rpm].
    pub reference_speed_rpm: f64,
    /// `divergence` or `flutter`.
    pub kind: InstabilityKind,
    /// Frequency of the unstable mode at onset [Hz] (0 for divergence).
    pub frequency_hz: f64,
}

/// Result of [`modes`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MechanismModes {
    /// Mechanism name.
    pub name: String,
    /// Coordinate names (`body.axis`), the order of every shape.
    pub coordinates: Vec<String>,
    /// `static` or `reference` (the one actually used).
    pub operating_point: String,
    /// Newton iterations of the static solve.
    pub newton_iterations: usize,
    /// Coordinates at the operating point [m, rad].
    pub static_state: Vec<NamedValue>,
    /// Every `[[output]]` at the operating point with mean laws (unit of the output).
    pub static_outputs: Vec<NamedValue>,
    /// Nominal speed of each body over the reference speed [-].
    pub speed_ratios: Vec<NamedValue>,
    /// Mesh frequency of each mesh at the reference speed [Hz].
    pub mesh_frequencies_hz: Vec<NamedValue>,
    /// Undamped modes, ascending.
    pub modes: Vec<ModeRecord>,
    /// `true` when `K` was not symmetric (non-symmetric solver; shapes are moduli).
    pub nonsymmetric: bool,
    /// Damped (oscillating) modes, ascending.
    pub damped: Vec<DampedModeRecord>,
    /// Gyroscopic modes at the requested carrier speeds (with `[mechanism.frame]`).
    pub gyroscopic: Vec<GyroscopicSpeed>,
    /// First instability up to `modes.instability_scan_rpm`, if any.
    pub instability: Option<InstabilityRecord>,
}

/// Modes of the mechanism of `file` (see [`MechanismModes`]).
pub fn modes(file: &MechanismFile) -> Result<MechanismModes> {
    file.validate_modes()?;
    let m = file.build()?;
    modes_of(&m, file)
}

/// Modes of a built mechanism with the settings of `file.modes`.
pub fn modes_of(m: &Mechanism, file: &MechanismFile) -> Result<MechanismModes> {
    let a = &m.assembly;
    let n = a.free_dofs();
    let (op, used) = match file.modes.operating_point {
        OperatingFile::Static => match a.linearise_at(&OperatingPoint::static_equilibrium()) {
            Ok(op) => (op, "static"),
            Err(_) => (
                a.linearise_at(&OperatingPoint::Reference { t: 0.0 })?,
                "reference",
            ),
        },
        OperatingFile::Reference => (
            a.linearise_at(&OperatingPoint::Reference { t: 0.0 })?,
            "reference",
        ),
    };
    let coordinates: Vec<String> = (0..n)
        .map(|i| crate::system::StructuralSystem::dof_name(a, i))
        .collect();
    let lin = &op.linearisation;
    let masses = a.masses();
    let nonsymmetric = lin.stiffness.asymmetry() > 1e-10;
    let modes = if nonsymmetric {
        nonsymmetric_modes(masses, &lin.stiffness.data, n)
            .map_err(|e| Error::mechanism(format!("eigen solve: {e}")))?
            .into_iter()
            .map(|c| ModeRecord {
                frequency_hz: c.frequency_hz,
                kinetic_energy: energy_split(m, &c.shape_modulus),
                shape: c.shape_modulus,
            })
            .collect()
    } else {
        let e = generalized_eigen(&lin.mass.data, &lin.stiffness.data, n)
            .map_err(|e| Error::mechanism(format!("eigen solve: {e}")))?;
        (0..e.mode_count())
            .map(|j| {
                let shape = e.shape(j).unwrap_or(&[]).to_vec();
                ModeRecord {
                    frequency_hz: e.frequencies_hz[j],
                    kinetic_energy: energy_split(m, &shape),
                    shape,
                }
            })
            .collect()
    };
    let damped = state_space_modes(masses, &lin.damping.data, &lin.stiffness.data, n)
        .map_err(|e| Error::mechanism(format!("damped eigen solve: {e}")))?
        .into_iter()
        .map(|d| DampedModeRecord {
            natural_frequency_hz: d.natural_frequency_hz,
            damping_ratio: d.damping_ratio,
        })
        .collect();
    let outputs = a.outputs_with(EvalMode::Mean, op.t, &op.q, &op.v);
    let static_outputs = a
        .registered_output_names()
        .iter()
        .zip(outputs)
        .map(|(name, value)| NamedValue {
            name: name.clone(),
            value,
        })
        .collect();
    let mut gyroscopic = Vec::new();
    let mut instability = None;
    if m.frame_rate != 0.0 {
        // Speed-independent parts and the frame matrices; solved at each speed.
        let gl = a.linearise_gyroscopic(&OperatingPoint::Reference { t: 0.0 })?;
        let sys = gl.system();
        for &s in &file.modes.frame_speeds_rpm {
            let modes = sys
                .modes(rpm(s))
                .map_err(|e| Error::mechanism(format!("gyroscopic eigen solve: {e}")))?;
            gyroscopic.push(GyroscopicSpeed {
                speed_rpm: s,
                frequencies_hz: modes.iter().map(|x| x.frequency_hz).collect(),
                largest_growth_rate: modes.iter().map(|x| x.re).fold(f64::NEG_INFINITY, f64::max),
            });
        }
        if file.modes.instability_scan_rpm > 0.0 {
            instability = sys
                .first_instability(rpm(file.modes.instability_scan_rpm), 81)
                .map_err(|e| Error::mechanism(format!("instability scan: {e}")))?
                .map(|i| InstabilityRecord {
                    speed_rpm: i.speed * 30.0 / std::f64::consts::PI,
                    reference_speed_rpm: i.speed * 30.0 / std::f64::consts::PI / m.frame_rate,
                    kind: i.kind,
                    frequency_hz: i.frequency_hz,
                });
        }
    }
    Ok(MechanismModes {
        name: m.name.clone(),
        operating_point: used.to_string(),
        newton_iterations: op.iterations,
        static_state: coordinates
            .iter()
            .zip(&op.q)
            .map(|(c, q)| NamedValue {
                name: c.clone(),
                value: *q,
            })
            .collect(),
        coordinates,
        static_outputs,
        speed_ratios: m
            .speed_ratios
            .iter()
            .map(|(n, r)| NamedValue {
                name: n.clone(),
                value: *r,
            })
            .collect(),
        mesh_frequencies_hz: m
            .meshes
            .iter()
            .map(|r| NamedValue {
                name: r.name.clone(),
                value: r.phase_rate * m.reference_speed / TAU,
            })
            .collect(),
        modes,
        nonsymmetric,
        damped,
        gyroscopic,
        instability,
    })
}

/// Kinetic-energy fraction of each body in a shape.
fn energy_split(m: &Mechanism, shape: &[f64]) -> Vec<NamedValue> {
    let a = &m.assembly;
    let masses = a.masses();
    let total: f64 = shape
        .iter()
        .zip(masses)
        .map(|(p, m)| m * p * p)
        .sum::<f64>()
        .max(f64::MIN_POSITIVE);
    let mut per = vec![0.0; a.bodies().len()];
    for (i, (p, mass)) in shape.iter().zip(masses).enumerate() {
        // Mechanism files hold rigid bodies only; a flexible body's coordinates are not split.
        if let crate::system::assembly::CoordinateOwner::Body(b, _) = a.coordinate_owner(i) {
            per[b.index()] += mass * p * p / total;
        }
    }
    a.bodies()
        .iter()
        .zip(per)
        .map(|(b, e)| NamedValue {
            name: b.body.name.clone(),
            value: e,
        })
        .collect()
}

impl crate::table::Tables for MechanismModes {
    fn tables(&self) -> Vec<(String, crate::table::Table)> {
        let mut cols = vec![
            (
                "mode".to_string(),
                (1..=self.modes.len())
                    .map(|i| i as f64)
                    .collect::<Vec<f64>>(),
            ),
            (
                "frequency_hz".to_string(),
                self.modes.iter().map(|m| m.frequency_hz).collect(),
            ),
        ];
        for (c, name) in self.coordinates.iter().enumerate() {
            cols.push((
                name.clone(),
                self.modes
                    .iter()
                    .map(|m| m.shape.get(c).copied().unwrap_or(0.0))
                    .collect(),
            ));
        }
        vec![("modes".into(), crate::table::columns(cols))]
    }
}
