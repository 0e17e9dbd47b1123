//! Scenario schema of the APVSA (`geardyn example apvsa`): seed 000 Table 2 and
//! the settings of each analysis. SI unless a field name carries its unit.
use super::solver::{MethodName, SolverSection};
use super::Checker;
use crate::error::FileField;
use crate::identify::FilterKind;
use crate::integrate::Method;
use crate::model::apvsa::analysis::{
    DynamicStiffness, ImpactInput, ImpactTest, NonlinearEffects, StiffnessSweep,
};
use crate::model::apvsa::identification::{FilterSettings, IdentificationExperiment};
use crate::model::apvsa::{ApvsaParams, MeshStiffnessUnit, PulseShape, RingMeshSign};
use crate::Result;

/// The default scenario: Table 2 of seed 000 plus the documented choices.
pub const EXAMPLE_TOML: &str = include_str!("../../../../scenarios/apvsa.toml");

/// The whole APVSA scenario file.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ApvsaScenario {
    /// `[gears]`.
    pub gears: Gears,
    /// `[mesh]`.
    pub mesh: Mesh,
    /// `[spring]`.
    pub spring: Spring,
    /// `[lever]`.
    pub lever: Lever,
    /// `[housing]`.
    pub housing: Housing,
    /// `[drive]`.
    pub drive: Drive,
    /// `[stiffness]`.
    pub stiffness: StiffnessSection,
    /// `[impact]`.
    pub impact: ImpactSection,
    /// `[nonlinear_effects]`.
    pub nonlinear_effects: NonlinearSection,
    /// `[dynamic_stiffness]`.
    pub dynamic_stiffness: DynamicSection,
    /// `[identify]`.
    pub identify: IdentifySection,
    /// `[solver]` (optional, default `method = "rk4"`): the integrator of every
    /// APVSA simulation; each analysis table's `step` is its fixed step (the
    /// largest step for `dopri`).
    #[serde(default = "default_solver")]
    pub solver: SolverSection,
}

fn default_solver() -> SolverSection {
    SolverSection::new(MethodName::Rk4)
}

/// `[gears]` (Table 2).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct Gears {
    pub planets: usize,
    pub sun_teeth: u32,
    pub ring_teeth: u32,
    pub planet_teeth: u32,
    /// [kg·m²]
    pub sun_inertia: f64,
    /// [kg·m²]
    pub ring_inertia: f64,
    /// [kg·m²]
    pub planet_inertia: f64,
    pub sun_radius_mm: f64,
    pub planet_radius_mm: f64,
    pub ring_radius_mm: f64,
}

/// The unit Table 2's mesh stiffnesses are read in (`[mesh] stiffness_unit`;
/// see [`MeshStiffnessUnit`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StiffnessUnitFile {
    /// N/m as printed (the default).
    #[default]
    NPerM,
    /// N/mm (a kN/m ↔ kN/mm misprint).
    NPerMm,
    /// Table A1's N·m/°, at the central gear's radius (r_ty, r_nn).
    NmPerDeg,
}

impl From<StiffnessUnitFile> for MeshStiffnessUnit {
    fn from(u: StiffnessUnitFile) -> Self {
        match u {
            StiffnessUnitFile::NPerM => MeshStiffnessUnit::NewtonPerMetre,
            StiffnessUnitFile::NPerMm => MeshStiffnessUnit::NewtonPerMillimetre,
            StiffnessUnitFile::NmPerDeg => MeshStiffnessUnit::NewtonMetrePerDegree,
        }
    }
}

/// The ring-mesh sign (`[mesh] ring_mesh_sign`; see [`RingMeshSign`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RingMeshSignFile {
    /// Sun and ring turn opposite ways (Willis; default).
    #[default]
    Willis,
    /// Sun and ring turn the same way (the first reconstruction of Eq. 3).
    AsPrinted,
}

impl From<RingMeshSignFile> for RingMeshSign {
    fn from(s: RingMeshSignFile) -> Self {
        match s {
            RingMeshSignFile::Willis => RingMeshSign::Willis,
            RingMeshSignFile::AsPrinted => RingMeshSign::AsPrinted,
        }
    }
}

/// `[mesh]` (Table 2).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct Mesh {
    /// Table 2's number for `K_tyxx`, in `stiffness_unit`.
    pub sun_stiffness: f64,
    /// Table 2's number for `K_nnxx`, in `stiffness_unit`.
    pub ring_stiffness: f64,
    /// `"n-per-mm"` (default), `"n-per-m"` (as printed) or `"nm-per-deg"` (Table A1).
    #[serde(default)]
    pub stiffness_unit: StiffnessUnitFile,
    /// `"willis"` (default) or `"as-printed"`.
    #[serde(default)]
    pub ring_mesh_sign: RingMeshSignFile,
    /// [-]
    pub stiffness_variation: f64,
    /// [N·s/m]
    pub sun_damping: f64,
    /// [N·s/m]
    pub ring_damping: f64,
    pub sun_error_um: f64,
    pub ring_error_um: f64,
    pub sun_backlash_um: f64,
    pub ring_backlash_um: f64,
    pub switching_damping: bool,
    pub backlash_dead_zone: bool,
}

/// `[spring]` (Eq. 1).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct Spring {
    pub stiffness_n_per_mm: f64,
    /// [N·s/m]
    pub damping: f64,
    pub rack_arm_mm: f64,
    pub pinion_radius_mm: f64,
}

/// `[lever]`: sliders and ball screw (Eqs. 21–26).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct Lever {
    pub half_length_mm: f64,
    /// [N/m]
    pub slider_contact_stiffness: f64,
    /// [N·s/m]
    pub slider_contact_damping: f64,
    /// \[kg\]
    pub slider_mass: f64,
    pub screw_lead_mm: f64,
    /// [N·m/A]
    pub motor_torque_constant: f64,
}

/// `[housing]` (Eq. 20).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct Housing {
    /// [kg·m²]
    pub inertia: f64,
    /// [N·m·s/rad]
    pub damping: f64,
    /// [N·m/rad]
    pub stiffness: f64,
}

/// `[drive]`: main-motor servo.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct Drive {
    /// [N·m/rad]
    pub stiffness: f64,
    /// [N·m·s/rad]
    pub damping: f64,
}

/// `[stiffness]`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct StiffnessSection {
    pub h_mm: Vec<f64>,
    pub angle_amplitude_deg: f64,
    /// \[Hz\]
    pub frequency_hz: f64,
    pub cycles: usize,
    /// \[s\]
    pub step: f64,
}

/// `[impact]`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct ImpactSection {
    pub h_mm: f64,
    /// [N·m] (sign: direction)
    pub peak_torque: f64,
    /// \[s\]
    pub pulse_duration: f64,
    /// `"half-sine"` (default), `"rectangle"` or `"triangle"`.
    #[serde(default)]
    pub pulse_shape: PulseShapeFile,
    /// [N·m] after the pulse (default 0).
    #[serde(default)]
    pub residual_torque: f64,
    /// `"torque-controlled"` (default) or `"held"`.
    #[serde(default)]
    pub input: ImpactInputFile,
    /// \[s\]
    pub duration: f64,
    /// \[s\]
    pub step: f64,
}

/// The impact pulse shape (`[impact] pulse_shape`; see [`PulseShape`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PulseShapeFile {
    /// Half sine (default).
    #[default]
    HalfSine,
    /// Constant over the duration.
    Rectangle,
    /// Symmetric triangle.
    Triangle,
}

impl From<PulseShapeFile> for PulseShape {
    fn from(s: PulseShapeFile) -> Self {
        match s {
            PulseShapeFile::HalfSine => PulseShape::HalfSine,
            PulseShapeFile::Rectangle => PulseShape::Rectangle,
            PulseShapeFile::Triangle => PulseShape::Triangle,
        }
    }
}

/// How the input is held in the impact test (`[impact] input`; see [`ImpactInput`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ImpactInputFile {
    /// Torque-controlled, `T_i = 0` (default; the spring is the compliance).
    #[default]
    TorqueControlled,
    /// Held by the servo `[drive]`.
    Held,
}

impl From<ImpactInputFile> for ImpactInput {
    fn from(s: ImpactInputFile) -> Self {
        match s {
            ImpactInputFile::TorqueControlled => ImpactInput::TorqueControlled,
            ImpactInputFile::Held => ImpactInput::Held,
        }
    }
}

/// `[nonlinear_effects]`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct NonlinearSection {
    pub h_mm: f64,
    pub input_amplitude_deg: f64,
    pub frequency_hz: f64,
    /// [N·m/rad]
    pub environment_stiffness: f64,
    /// \[s\]
    pub duration: f64,
    /// \[s\]
    pub step: f64,
    pub backlash_um: [f64; 2],
}

/// `[dynamic_stiffness]`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct DynamicSection {
    /// \[kg\]
    pub load_mass: f64,
    /// \[rad\]
    pub initial_angle: f64,
    pub start_mm: f64,
    pub rate_mm_per_s: f64,
    pub min_mm: f64,
    /// \[s\]
    pub duration: f64,
    /// \[s\]
    pub sample_interval: f64,
    /// \[s\]
    pub step: f64,
}

/// `[identify]`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct IdentifySection {
    pub h_mm: f64,
    /// \[s\]
    pub duration: f64,
    /// \[s\]
    pub step: f64,
    pub snr_db: f64,
    pub seed: u64,
    pub initial_factor: f64,
    pub input_amplitude_deg: f64,
    pub input_frequency_hz: f64,
    /// [N·m]
    pub load_amplitude: f64,
    pub load_frequency_hz: f64,
    pub initial_spread: f64,
    pub q_param: f64,
    pub q_state: f64,
}

const MM: f64 = 1e-3;
const UM: f64 = 1e-6;

impl ApvsaScenario {
    /// The built-in scenario ([`EXAMPLE_TOML`]).
    pub fn example() -> Self {
        // The embedded file is tested to parse.
        super::from_toml_str(EXAMPLE_TOML, "built-in defaults")
            .expect("the built-in APVSA scenario parses")
    }

    /// The model parameters in SI, validated.
    pub fn params(&self) -> Result<ApvsaParams> {
        // Bounds far beyond any actuator, so that a finite value in the file
        // cannot overflow in SI or break the static solve (issue 14).
        let g = &self.gears;
        Checker::new()
            .within("gears.sun_radius_mm", g.sun_radius_mm, "mm", 0.1, 1e4)
            .within("gears.planet_radius_mm", g.planet_radius_mm, "mm", 0.1, 1e4)
            .within("gears.ring_radius_mm", g.ring_radius_mm, "mm", 0.1, 1e4)
            .within(
                "spring.pinion_radius_mm",
                self.spring.pinion_radius_mm,
                "mm",
                0.1,
                1e4,
            )
            .finish()?;
        let (g, m, s, l, h, d) = (
            &self.gears,
            &self.mesh,
            &self.spring,
            &self.lever,
            &self.housing,
            &self.drive,
        );
        let p = ApvsaParams {
            planets: g.planets,
            sun_inertia: g.sun_inertia,
            ring_inertia: g.ring_inertia,
            planet_inertia: g.planet_inertia,
            sun_radius: g.sun_radius_mm * MM,
            planet_radius: g.planet_radius_mm * MM,
            ring_radius: g.ring_radius_mm * MM,
            sun_teeth: g.sun_teeth,
            ring_teeth: g.ring_teeth,
            planet_teeth: g.planet_teeth,
            sun_mesh_stiffness: MeshStiffnessUnit::from(m.stiffness_unit)
                .to_si(m.sun_stiffness, g.sun_radius_mm * MM),
            ring_mesh_stiffness: MeshStiffnessUnit::from(m.stiffness_unit)
                .to_si(m.ring_stiffness, g.ring_radius_mm * MM),
            ring_mesh_sign: m.ring_mesh_sign.into(),
            mesh_stiffness_variation: m.stiffness_variation,
            sun_mesh_damping: m.sun_damping,
            ring_mesh_damping: m.ring_damping,
            sun_error_amplitude: m.sun_error_um * UM,
            ring_error_amplitude: m.ring_error_um * UM,
            sun_backlash: m.sun_backlash_um * UM,
            ring_backlash: m.ring_backlash_um * UM,
            switching_damping: m.switching_damping,
            backlash_dead_zone: m.backlash_dead_zone,
            spring_stiffness: s.stiffness_n_per_mm * 1e3,
            spring_damping: s.damping,
            rack_arm: s.rack_arm_mm * MM,
            pinion_radius: s.pinion_radius_mm * MM,
            lever_half_length: l.half_length_mm * MM,
            slider_contact_stiffness: l.slider_contact_stiffness,
            slider_contact_damping: l.slider_contact_damping,
            slider_mass: l.slider_mass,
            screw_lead: l.screw_lead_mm * MM,
            motor_torque_constant: l.motor_torque_constant,
            housing_inertia: h.inertia,
            housing_damping: h.damping,
            housing_stiffness: h.stiffness,
            drive_stiffness: d.stiffness,
            drive_damping: d.damping,
        };
        p.validate().map_err(|e| e.as_in_file(&APVSA_FILE_FIELDS))?;
        Ok(p)
    }

    fn h_range(&self, field: &str, h_mm: f64) -> Result<f64> {
        let max = 2.0 * self.lever.half_length_mm;
        Checker::new()
            .require(
                h_mm > 0.0 && h_mm < max,
                field,
                h_mm,
                "mm",
                &format!("in (0, {max}) (twice lever.half_length_mm)"),
            )
            .finish()?;
        Ok(h_mm * MM)
    }

    fn run_checks(c: &mut Checker, section: &str, duration: f64, step: f64) {
        c.positive(&format!("{section}.duration"), duration, "s")
            .positive(&format!("{section}.step"), step, "s")
            .require(
                step < duration,
                &format!("{section}.step"),
                step,
                "s",
                "< duration",
            );
    }

    /// The `[solver]` method with fixed step `step` [s] (a `step` in
    /// `[solver]` itself overrides every table's).
    pub fn method(&self, step: f64) -> Result<Method> {
        self.solver.resolve(step)
    }

    /// `[stiffness]` as sweep settings.
    pub fn stiffness_sweep(&self) -> Result<StiffnessSweep> {
        let s = &self.stiffness;
        let mut c = Checker::new();
        c.require(
            !s.h_mm.is_empty(),
            "stiffness.h_mm",
            0.0,
            "mm",
            "at least one value",
        )
        .positive(
            "stiffness.angle_amplitude_deg",
            s.angle_amplitude_deg,
            "deg",
        )
        .within("stiffness.frequency_hz", s.frequency_hz, "Hz", 1e-3, 1e4)
        .require(
            (2..=10_000).contains(&s.cycles),
            "stiffness.cycles",
            s.cycles as f64,
            "",
            "in [2, 10000]",
        );
        Self::run_checks(
            &mut c,
            "stiffness",
            s.cycles as f64 / s.frequency_hz.max(1e-9),
            s.step,
        );
        c.finish()?;
        Ok(StiffnessSweep {
            slider_distances: s
                .h_mm
                .iter()
                .map(|&h| self.h_range("stiffness.h_mm", h))
                .collect::<Result<_>>()?,
            angle_amplitude: s.angle_amplitude_deg.to_radians(),
            frequency_hz: s.frequency_hz,
            cycles: s.cycles,
            method: self.method(s.step)?,
        })
    }

    /// `[impact]` as test settings.
    pub fn impact_test(&self) -> Result<ImpactTest> {
        let s = &self.impact;
        let mut c = Checker::new();
        c.finite("impact.peak_torque", s.peak_torque, "N·m")
            .positive("impact.pulse_duration", s.pulse_duration, "s")
            .finite("impact.residual_torque", s.residual_torque, "N·m");
        Self::run_checks(&mut c, "impact", s.duration, s.step);
        c.finish()?;
        Ok(ImpactTest {
            slider_distance: self.h_range("impact.h_mm", s.h_mm)?,
            peak_torque: s.peak_torque,
            pulse_duration: s.pulse_duration,
            pulse_shape: s.pulse_shape.into(),
            residual_torque: s.residual_torque,
            input: s.input.into(),
            duration: s.duration,
            method: self.method(s.step)?,
            settling_fraction: 0.05,
        })
    }

    /// `[nonlinear_effects]` as study settings.
    pub fn nonlinear_effects(&self) -> Result<NonlinearEffects> {
        let s = &self.nonlinear_effects;
        let mut c = Checker::new();
        c.non_negative(
            "nonlinear_effects.input_amplitude_deg",
            s.input_amplitude_deg,
            "deg",
        )
        .non_negative("nonlinear_effects.frequency_hz", s.frequency_hz, "Hz")
        .positive(
            "nonlinear_effects.environment_stiffness",
            s.environment_stiffness,
            "N·m/rad",
        )
        .non_negative("nonlinear_effects.backlash_um[0]", s.backlash_um[0], "µm")
        .non_negative("nonlinear_effects.backlash_um[1]", s.backlash_um[1], "µm");
        Self::run_checks(&mut c, "nonlinear_effects", s.duration, s.step);
        c.finish()?;
        Ok(NonlinearEffects {
            slider_distance: self.h_range("nonlinear_effects.h_mm", s.h_mm)?,
            input_amplitude: s.input_amplitude_deg.to_radians(),
            frequency_hz: s.frequency_hz,
            environment_stiffness: s.environment_stiffness,
            duration: s.duration,
            method: self.method(s.step)?,
            backlash_values: [s.backlash_um[0] * UM, s.backlash_um[1] * UM],
        })
    }

    /// `[dynamic_stiffness]` as experiment settings.
    pub fn dynamic_stiffness(&self) -> Result<DynamicStiffness> {
        let s = &self.dynamic_stiffness;
        let mut c = Checker::new();
        c.positive("dynamic_stiffness.load_mass", s.load_mass, "kg")
            .within(
                "dynamic_stiffness.initial_angle",
                s.initial_angle,
                "rad",
                1e-4,
                1.5,
            )
            .finite("dynamic_stiffness.rate_mm_per_s", s.rate_mm_per_s, "mm/s")
            .require(
                s.min_mm <= s.start_mm,
                "dynamic_stiffness.min_mm",
                s.min_mm,
                "mm",
                "<= start_mm",
            )
            .require(
                s.sample_interval > 0.0 && s.sample_interval <= s.duration,
                "dynamic_stiffness.sample_interval",
                s.sample_interval,
                "s",
                "in (0, duration]",
            );
        Self::run_checks(&mut c, "dynamic_stiffness", s.duration, s.step);
        c.finish()?;
        Ok(DynamicStiffness {
            load_mass: s.load_mass,
            initial_angle: s.initial_angle,
            start_distance: self.h_range("dynamic_stiffness.start_mm", s.start_mm)?,
            rate: s.rate_mm_per_s * MM,
            min_distance: self.h_range("dynamic_stiffness.min_mm", s.min_mm)?,
            duration: s.duration,
            sample_interval: s.sample_interval,
            method: self.method(s.step)?,
        })
    }

    /// `[identify]` as experiment and filter settings.
    pub fn identification(&self) -> Result<(IdentificationExperiment, FilterSettings)> {
        let s = &self.identify;
        let mut c = Checker::new();
        c.within("identify.snr_db", s.snr_db, "dB", -20.0, 200.0)
            .positive("identify.initial_factor", s.initial_factor, "")
            .non_negative("identify.input_amplitude_deg", s.input_amplitude_deg, "deg")
            .non_negative("identify.input_frequency_hz", s.input_frequency_hz, "Hz")
            .finite("identify.load_amplitude", s.load_amplitude, "N·m")
            .non_negative("identify.load_frequency_hz", s.load_frequency_hz, "Hz")
            .positive("identify.initial_spread", s.initial_spread, "")
            .non_negative("identify.q_param", s.q_param, "")
            .non_negative("identify.q_state", s.q_state, "")
            .require(
                s.duration / s.step >= 100.0,
                "identify.duration",
                s.duration,
                "s",
                ">= 100 steps",
            );
        Self::run_checks(&mut c, "identify", s.duration, s.step);
        c.finish()?;
        Ok((
            IdentificationExperiment {
                slider_distance: self.h_range("identify.h_mm", s.h_mm)?,
                duration: s.duration,
                step: s.step,
                method: self.method(s.step / 2.0)?,
                snr_db: s.snr_db,
                seed: s.seed,
                initial_factor: s.initial_factor,
                input: (s.input_amplitude_deg.to_radians(), s.input_frequency_hz),
                load: (s.load_amplitude, s.load_frequency_hz),
            },
            FilterSettings {
                initial_spread: s.initial_spread,
                q_param: s.q_param,
                q_state: s.q_state,
                snr_db: s.snr_db,
            },
        ))
    }
}

/// Both filters the identification runs, in report order.
pub const FILTERS: [FilterKind; 2] = [FilterKind::Unscented, FilterKind::Cubature];

/// The APVSA parameters' places in the scenario file (issue 14 item 5: a
/// message names the field as written in the file, in the file's unit).
const APVSA_FILE_FIELDS: [FileField; 34] = [
    FileField::si("planets", "gears.planets", ""),
    FileField::si("sun_teeth", "gears.sun_teeth", ""),
    FileField::si("ring_teeth", "gears.ring_teeth", ""),
    FileField::si("planet_teeth", "gears.planet_teeth", ""),
    FileField::si("sun_inertia", "gears.sun_inertia", "kg·m²"),
    FileField::si("ring_inertia", "gears.ring_inertia", "kg·m²"),
    FileField::si("planet_inertia", "gears.planet_inertia", "kg·m²"),
    FileField::scaled("sun_radius", "gears.sun_radius_mm", 1e3, "mm"),
    FileField::scaled("planet_radius", "gears.planet_radius_mm", 1e3, "mm"),
    FileField::scaled("ring_radius", "gears.ring_radius_mm", 1e3, "mm"),
    FileField::si("sun_mesh_stiffness", "mesh.sun_stiffness", "N/m"),
    FileField::si("ring_mesh_stiffness", "mesh.ring_stiffness", "N/m"),
    FileField::si("mesh_stiffness_variation", "mesh.stiffness_variation", ""),
    FileField::si("sun_mesh_damping", "mesh.sun_damping", "N·s/m"),
    FileField::si("ring_mesh_damping", "mesh.ring_damping", "N·s/m"),
    FileField::scaled("sun_error_amplitude", "mesh.sun_error_um", 1e6, "µm"),
    FileField::scaled("ring_error_amplitude", "mesh.ring_error_um", 1e6, "µm"),
    FileField::scaled("sun_backlash", "mesh.sun_backlash_um", 1e6, "µm"),
    FileField::scaled("ring_backlash", "mesh.ring_backlash_um", 1e6, "µm"),
    FileField::scaled(
        "spring_stiffness",
        "spring.stiffness_n_per_mm",
        1e-3,
        "N/mm",
    ),
    FileField::si("spring_damping", "spring.damping", "N·s/m"),
    FileField::scaled("rack_arm", "spring.rack_arm_mm", 1e3, "mm"),
    FileField::scaled("pinion_radius", "spring.pinion_radius_mm", 1e3, "mm"),
    FileField::scaled("lever_half_length", "lever.half_length_mm", 1e3, "mm"),
    FileField::si(
        "slider_contact_stiffness",
        "lever.slider_contact_stiffness",
        "N/m",
    ),
    FileField::si(
        "slider_contact_damping",
        "lever.slider_contact_damping",
        "N·s/m",
    ),
    FileField::si("slider_mass", "lever.slider_mass", "kg"),
    FileField::scaled("screw_lead", "lever.screw_lead_mm", 1e3, "mm"),
    FileField::si(
        "motor_torque_constant",
        "lever.motor_torque_constant",
        "N·m/A",
    ),
    FileField::si("housing_inertia", "housing.inertia", "kg·m²"),
    FileField::si("housing_damping", "housing.damping", "N·m·s/rad"),
    FileField::si("housing_stiffness", "housing.stiffness", "N·m/rad"),
    FileField::si("drive_stiffness", "drive.stiffness", "N·m/rad"),
    FileField::si("drive_damping", "drive.damping", "N·m·s/rad"),
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::from_toml_str;

    #[test]
    fn example_is_table2() {
        let s: ApvsaScenario = from_toml_str(EXAMPLE_TOML, "apvsa.toml").unwrap();
        let p = s.params().unwrap();
        let t = ApvsaParams::table2();
        // Field by field within rounding of the mm/µm conversions.
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * (1.0 + b.abs());
        assert!(
            close(p.sun_radius, t.sun_radius)
                && close(p.ring_backlash, t.ring_backlash)
                && close(p.spring_stiffness, t.spring_stiffness)
        );
        assert!(
            close(p.pinion_radius, t.pinion_radius)
                && close(p.lever_half_length, t.lever_half_length)
                && close(p.screw_lead, t.screw_lead)
        );
        assert_eq!(p.planets, t.planets);
        s.stiffness_sweep().unwrap();
        s.impact_test().unwrap();
        s.nonlinear_effects().unwrap();
        s.dynamic_stiffness().unwrap();
        s.identification().unwrap();
    }

    #[test]
    fn errors_name_the_field() {
        let text = EXAMPLE_TOML.replace("h_mm = 110.0", "h_mm = 250.0");
        let s: ApvsaScenario = from_toml_str(&text, "x.toml").unwrap();
        let e = s.impact_test().unwrap_err().to_string();
        assert!(e.contains("impact.h_mm") && e.contains("250"), "{e}");
        let bad = EXAMPLE_TOML.replace("[housing]", "[housing]\ncolour = 1");
        let e = from_toml_str::<ApvsaScenario>(&bad, "x.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("x.toml") && e.contains("colour"), "{e}");
    }
}
