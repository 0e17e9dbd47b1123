//! Mechanisms from a file: the model language's analyses.
//!
//! A [`MechanismFile`] (`scenario::mechanism`, `docs/mechanisms.md`) builds a
//! [`Mechanism`]: the [`Assembly`], the nominal speed of every body and the
//! mesh records. Three analyses return serialisable results (SI units unless
//! the field name says otherwise):
//!
//! | function | what | result |
//! |---|---|---|
//! | [`modes`] | linearise about the static equilibrium (or `q = 0`), natural frequencies, mode shapes, kinetic-energy split per body, damped modes; gyroscopic modes at carrier speeds and the first instability | [`MechanismModes`] |
//! | [`time`] | time response from the static equilibrium with the file's integrator, every `[[output]]` as a column | [`MechanismTime`] |
//! | [`sweep`] | frequency response, speed or load frequency swept up then down with continuation | [`MechanismSweep`] |
mod kinematics;
mod modes;
mod sweep;
mod time;

pub use kinematics::{kinematics, Kinematics};
pub use modes::{
    modes, DampedModeRecord, GyroscopicSpeed, InstabilityRecord, MechanismModes, ModeRecord,
    NamedValue,
};
pub use sweep::{sweep, MechanismSweep, SweepRecord};
pub use time::{output_names, time, time_streamed, ColumnStats, MechanismTime};

pub use crate::scenario::mechanism::MechanismFile;
use crate::system::assembly::Assembly;

/// A mesh of the mechanism (gear mesh or rack–pinion).
#[derive(Debug, Clone, PartialEq)]
pub struct MeshRecord {
    /// Element name.
    pub name: String,
    /// Mesh phase per radian of the reference motion `ρ` [-] (`ω_m = ρ Ω_ref`).
    pub phase_rate: f64,
    /// Half backlash `b` [m].
    pub half_backlash: f64,
}

/// A built mechanism.
#[derive(Debug, Clone)]
pub struct Mechanism {
    /// Label from the file.
    pub name: String,
    /// The assembly.
    pub assembly: Assembly,
    /// Reference speed `Ω_ref` [rad/s].
    pub reference_speed: f64,
    /// Nominal speed of each body over the reference speed [-].
    pub speed_ratios: Vec<(String, f64)>,
    /// The meshes.
    pub meshes: Vec<MeshRecord>,
    /// Rotating frame speed over the reference speed [-] (0 without a frame).
    pub frame_rate: f64,
}

impl Mechanism {
    /// Mesh frequency of mesh `name` `ρ Ω_ref / 2π` [Hz].
    pub fn mesh_frequency_hz(&self, name: &str) -> Option<f64> {
        self.meshes
            .iter()
            .find(|m| m.name == name)
            .map(|m| m.phase_rate * self.reference_speed / std::f64::consts::TAU)
    }
}
