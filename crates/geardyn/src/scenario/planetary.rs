//! Scenario file of planetary trains (`geardyn example reducer`): the TOML
//! schema and its conversion into [`PlanetaryParams`].
//!
//! Units are in the field names where they are not SI (`module_mm`,
//! `pressure_angle_deg`, `speed_rpm`, `backlash_um`, `stiffness_gn_per_m`).
//! Radii default to module and teeth; inertias default to disc or rim rules
//! (see [`BodyFile`]); both can be given explicitly.
use crate::error::FileField;
use crate::integrate::Method;
use crate::model::planetary::analysis::{CampbellSettings, TransientSettings};
use crate::model::planetary::{solver_defaults, PlanetaryTrain};
use crate::model::planetary::{
    CentralBody, Factors, Formulation, Member, MeshParams, PlanetBody, PlanetaryParams,
    RingErrorRate, SpeedProfile, StageParams,
};
use crate::scenario::solver::{MethodName, SolverSection};
use crate::scenario::Checker;
use crate::{Error, Result};
use serde::{Deserialize, Serialize};

/// The seed 001 reducer (Table 3), the built-in default scenario.
pub const REDUCER_TOML: &str = include_str!("../../../../scenarios/reducer.toml");

/// Lumped form in the file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FormulationFile {
    /// Translational–torsional (Lin & Parker 1999).
    TranslationalTorsional,
    /// Purely torsional.
    Torsional,
}

/// A central member in the file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MemberFile {
    /// Sun.
    Sun,
    /// Ring.
    Ring,
    /// Carrier.
    Carrier,
}

impl From<MemberFile> for Member {
    fn from(m: MemberFile) -> Self {
        match m {
            MemberFile::Sun => Member::Sun,
            MemberFile::Ring => Member::Ring,
            MemberFile::Carrier => Member::Carrier,
        }
    }
}

/// Ring-eccentricity rate in Eq. 5.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RingErrorRateFile {
    /// `ω_sc z_s / z_r` = ring speed relative to the carrier.
    Relative,
    /// `ω_sc z_r / z_s` as printed in the seed.
    AsPrinted,
}

/// A body in the file. Defaults when omitted:
/// ```text
/// radius   gears: base radius m z cos α / 2;  carrier: (r_s + r_r)/2 at pitch = m (z_s + z_r)/4
/// inertia  sun, planet: solid disc m r_pitch²/2;  ring: rim m r_pitch²;  carrier: disc m r_c²/2
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyFile {
    /// Mass [kg].
    pub mass: f64,
    /// Polar inertia [kg·m²] (optional).
    #[serde(default)]
    pub inertia: Option<f64>,
    /// Radius of the rotation coordinate [mm] (optional).
    #[serde(default)]
    pub radius_mm: Option<f64>,
    /// Translational bearing stiffness [N/m].
    #[serde(default)]
    pub bearing_stiffness: f64,
    /// Translational bearing damping [N·s/m].
    #[serde(default)]
    pub bearing_damping: f64,
    /// Torsional support stiffness [N·m/rad] (held member: large; driven input: motor coupling).
    #[serde(default)]
    pub torsional_stiffness: f64,
    /// Torsional support damping [N·m·s/rad].
    #[serde(default)]
    pub torsional_damping: f64,
}

/// A mesh type in the file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeshFile {
    /// Mean stiffness `k_m` [GN/m].
    pub stiffness_gn_per_m: f64,
    /// Variation `k_a` as a fraction of `k_m` [-].
    pub stiffness_variation: f64,
    /// Half backlash `b` [µm].
    pub backlash_um: f64,
    /// Damping ratio `ζ` [-].
    pub damping_ratio: f64,
    /// STE amplitude `A` [µm].
    pub ste_um: f64,
    /// Operating pressure angle of this mesh [deg] (optional; default the
    /// stage's `pressure_angle_deg`): the direction of its line of action.
    /// Sun and ring meshes of profile-shifted gears work at different
    /// operating pressure angles; base radii stay on the stage's (tool)
    /// pressure angle.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pressure_angle_deg: Option<f64>,
}

/// A stage in the file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StageFile {
    /// Sun teeth.
    pub sun_teeth: u32,
    /// Planet teeth.
    pub planet_teeth: u32,
    /// Ring teeth.
    pub ring_teeth: u32,
    /// Number of equally spaced planets (ignored when `planet_angles_deg` is given).
    #[serde(default)]
    pub planets: Option<usize>,
    /// Explicit planet angles [deg].
    #[serde(default)]
    pub planet_angles_deg: Option<Vec<f64>>,
    /// Module [mm].
    pub module_mm: f64,
    /// Pressure angle [deg] (both meshes unless a mesh gives its own).
    pub pressure_angle_deg: f64,
    /// The gears are profile-shifted, so that a ring with
    /// `z_r ≠ z_s + 2 z_p` (by at most 2 teeth) still assembles coaxially
    /// (default false: the coaxial condition `z_r = z_s + 2 z_p` of
    /// unshifted gears is required). Radii stay at the nominal pitch circles
    /// `m z / 2`, the carrier radius at their mean `(r_s + r_r)/2`.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub profile_shifted: bool,
    /// Held member (its `torsional_stiffness` must be > 0: the support that
    /// holds it).
    pub held: MemberFile,
    /// Sun eccentricity `E_s` [µm].
    #[serde(default)]
    pub sun_eccentricity_um: f64,
    /// Ring eccentricity `E_r` [µm].
    #[serde(default)]
    pub ring_eccentricity_um: f64,
    /// `η_s` [deg].
    #[serde(default)]
    pub sun_eccentricity_phase_deg: f64,
    /// `η_r` [deg].
    #[serde(default)]
    pub ring_eccentricity_phase_deg: f64,
    /// Ring–sun mesh phase `γ_sr` [deg].
    #[serde(default)]
    pub ring_sun_phase_deg: f64,
    /// Housing accelerometer radius [mm].
    pub sensor_radius_mm: f64,
    /// Its angle [deg].
    #[serde(default)]
    pub sensor_angle_deg: f64,
    /// Sun.
    pub sun: BodyFile,
    /// Ring.
    pub ring: BodyFile,
    /// Carrier.
    pub carrier: BodyFile,
    /// Planets (all alike).
    pub planet: BodyFile,
    /// Sun–planet meshes.
    pub sun_mesh: MeshFile,
    /// Ring–planet meshes.
    pub ring_mesh: MeshFile,
}

/// Nonlinear factor switches.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FactorsFile {
    /// Eq. 1 variation.
    pub mesh_stiffness_variation: bool,
    /// Eqs. 3–5.
    pub composite_error: bool,
    /// Eqs. 6–7.
    pub backlash: bool,
    /// Eq. 8.
    pub mesh_damping: bool,
    /// Mesh damping only in contact.
    pub switching_damping: bool,
}

/// Transient settings (`geardyn planetary time`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeFile {
    /// End time [s].
    pub t_end_s: f64,
    /// Start of the steady-state window [s].
    pub steady_after_s: f64,
    /// Virtual accelerometer sampling rate [Hz] (seed: 512).
    pub sensor_rate_hz: f64,
    /// Sample rate of the spectra [Hz]: the record (`time.csv`, curves and
    /// steady statistics) is at `oversample · output_rate_hz`, the spectra at
    /// `output_rate_hz` after the anti-alias decimation.
    pub output_rate_hz: f64,
    /// The run is recorded at `oversample · output_rate_hz`; the spectra are
    /// taken after anti-alias decimation to `output_rate_hz`
    /// (`geardyn::signal::decimate`) [-]. 1 (the default) records at
    /// `output_rate_hz` directly, without an anti-alias filter.
    #[serde(default = "default_oversample")]
    pub oversample: usize,
    /// Moved to `[solver] method` (kept only to name the move in the error).
    #[serde(default, skip_serializing)]
    pub integrator: Option<toml::Value>,
    /// Moved to `[solver] step`.
    #[serde(default, skip_serializing)]
    pub step_s: Option<toml::Value>,
    /// Moved to `[solver] hht_alpha`.
    #[serde(default, skip_serializing)]
    pub hht_alpha: Option<toml::Value>,
    /// Moved to `[solver] rtol`.
    #[serde(default, skip_serializing)]
    pub rtol: Option<toml::Value>,
}

fn default_oversample() -> usize {
    1
}

fn default_solver() -> SolverSection {
    SolverSection {
        step: Some(2e-5),
        ..SolverSection::new(MethodName::Newmark)
    }
}

/// Campbell settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CampbellFile {
    /// Highest input speed [rpm].
    pub max_speed_rpm: f64,
    /// Mesh harmonics drawn.
    pub harmonics: usize,
    /// Highest natural frequency drawn [Hz].
    pub max_frequency_hz: f64,
    /// Run-up: start speed [rpm].
    pub runup_from_rpm: f64,
    /// Run-up: end speed [rpm].
    pub runup_to_rpm: f64,
    /// Run-up duration [s].
    pub runup_duration_s: f64,
}

/// The whole file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanetaryFile {
    /// Lumped form.
    pub formulation: FormulationFile,
    /// Input member of stage 1.
    pub input: MemberFile,
    /// Input speed [rpm].
    pub speed_rpm: f64,
    /// Output load torque [N·m].
    pub output_torque_nm: f64,
    /// Ring error rate choice.
    pub ring_error_rate: RingErrorRateFile,
    /// Shaft stiffness carrier j → sun j+1 [N·m/rad].
    #[serde(default)]
    pub shaft_stiffness: Vec<f64>,
    /// Shaft damping [N·m·s/rad].
    #[serde(default)]
    pub shaft_damping: Vec<f64>,
    /// Factor switches.
    pub factors: FactorsFile,
    /// Stages, input first.
    pub stage: Vec<StageFile>,
    /// Transient settings.
    pub time: TimeFile,
    /// Campbell settings.
    pub campbell: CampbellFile,
    /// `[solver]`: the integrator of the transient and the run-up (default
    /// Newmark average acceleration, 20 µs; Newton settings of
    /// [`solver_defaults`]).
    #[serde(default = "default_solver")]
    pub solver: SolverSection,
}

/// rpm → rad/s.
pub fn rpm(v: f64) -> f64 {
    v * std::f64::consts::PI / 30.0
}

impl PlanetaryFile {
    /// Parses TOML (errors name the file and line).
    pub fn parse(text: &str, file: &str) -> Result<Self> {
        super::from_toml_str::<Self>(text, file)
    }

    /// The built-in reducer.
    pub fn reducer() -> Self {
        // The embedded file is tested to parse.
        Self::parse(REDUCER_TOML, "<built-in reducer>").expect("built-in reducer scenario parses")
    }

    /// Converts into model parameters, validating every field.
    pub fn to_params(&self) -> Result<PlanetaryParams> {
        let mut c = Checker::new();
        c.require(
            !self.stage.is_empty(),
            "stage",
            0.0,
            "",
            ">= 1 [[stage]] table",
        )
        .finite("speed_rpm", self.speed_rpm, "rpm");
        // Upper and lower bounds far beyond any gearbox, so that a finite
        // value in the file cannot overflow or underflow in SI (issue 14).
        c.within("speed_rpm", self.speed_rpm, "rpm", -1e7, 1e7)
            .within("output_torque_nm", self.output_torque_nm, "N·m", -1e9, 1e9);
        for (j, s) in self.stage.iter().enumerate() {
            c.require(
                s.planets.unwrap_or(1) <= 64,
                &format!("stage[{j}].planets"),
                s.planets.unwrap_or(1) as f64,
                "",
                "<= 64",
            )
            .within(
                &format!("stage[{j}].sensor_radius_mm"),
                s.sensor_radius_mm,
                "mm",
                1e-3,
                1e5,
            )
            .within(
                &format!("stage[{j}].sensor_angle_deg"),
                s.sensor_angle_deg,
                "deg",
                -3600.0,
                3600.0,
            );
            for (name, b) in [("sun", &s.sun), ("ring", &s.ring), ("carrier", &s.carrier)] {
                c.within(&format!("stage[{j}].{name}.mass"), b.mass, "kg", 1e-6, 1e7)
                    .within(
                        &format!("stage[{j}].{name}.bearing_stiffness"),
                        b.bearing_stiffness,
                        "N/m",
                        0.0,
                        1e15,
                    )
                    .within(
                        &format!("stage[{j}].{name}.torsional_stiffness"),
                        b.torsional_stiffness,
                        "N·m/rad",
                        0.0,
                        1e15,
                    );
            }
            // A planet turns freely on its carrier pin: a torsional support
            // would tie it to ground, which no planetary has (issue 13 item 9:
            // it was accepted and ignored).
            for (name, v, unit) in [
                (
                    "torsional_stiffness",
                    s.planet.torsional_stiffness,
                    "N·m/rad",
                ),
                ("torsional_damping", s.planet.torsional_damping, "N·m·s/rad"),
            ] {
                c.require(
                    v == 0.0,
                    &format!("stage[{j}].planet.{name}"),
                    v,
                    unit,
                    "0 (a planet turns freely on its carrier pin; its support is bearing_stiffness)",
                );
            }
            // The held member needs the support that holds it: without one
            // the train has a second rigid-body rotation.
            let held = match s.held {
                MemberFile::Sun => ("sun", &s.sun),
                MemberFile::Ring => ("ring", &s.ring),
                MemberFile::Carrier => ("carrier", &s.carrier),
            };
            c.require(
                held.1.torsional_stiffness > 0.0,
                &format!("stage[{j}].{}.torsional_stiffness", held.0),
                held.1.torsional_stiffness,
                "N·m/rad",
                &format!(
                    "> 0 for the held {} (0 leaves it free: a second rigid-body rotation; \
                     a clamped member is a support much stiffer than the meshes, e.g. 1e9)",
                    held.0
                ),
            );
            // Geometry and assembly (Müller, "Epicyclic drive trains", 1982):
            // coaxial sun, planets and ring, z_r = z_s + 2 z_p, unless the
            // gears are profile-shifted; N equally spaced planets assemble
            // only when (z_s + z_r)/N is an integer, and a planet at angle ψ
            // only when (z_s + z_r) ψ/2π is; neighbouring planets must not
            // touch: 2 r_c sin(π/N) > d_a,p = m (z_p + 2).
            let (zs, zp, zr) = (
                s.sun_teeth as i64,
                s.planet_teeth as i64,
                s.ring_teeth as i64,
            );
            let coaxial = zs + 2 * zp;
            c.require(
                zr == coaxial || (s.profile_shifted && (zr - coaxial).abs() <= 2),
                &format!("stage[{j}].ring_teeth"),
                zr as f64,
                "",
                &if s.profile_shifted {
                    format!(
                        "within 2 teeth of sun_teeth + 2 planet_teeth = {coaxial} \
                         (profile-shifted gears)"
                    )
                } else {
                    format!(
                        "= sun_teeth + 2 planet_teeth = {coaxial} for a coaxial train \
                         (or set stage[{j}].profile_shifted = true when the gears are profile-shifted)"
                    )
                },
            );
            let zsum = (zs + zr) as f64;
            match &s.planet_angles_deg {
                None => {
                    let n = s.planets.unwrap_or(1).max(1) as i64;
                    c.require(
                        (zs + zr) % n == 0,
                        &format!("stage[{j}].planets"),
                        n as f64,
                        "",
                        &format!(
                            "a divisor of sun_teeth + ring_teeth = {} for equally spaced \
                             planets to assemble (or give planet_angles_deg)",
                            zs + zr
                        ),
                    );
                    if n >= 2 && (0.01..=1000.0).contains(&s.module_mm) {
                        let rc = s.module_mm * zsum / 4.0;
                        let tip = s.module_mm * (zp as f64 + 2.0);
                        let gap = 2.0 * rc * (std::f64::consts::PI / n as f64).sin();
                        c.require(
                            gap > tip,
                            &format!("stage[{j}].planets"),
                            n as f64,
                            "",
                            &format!(
                                "few enough that neighbouring planets clear: centre spacing \
                                 {gap:.1} mm must exceed the planet tip diameter {tip:.1} mm"
                            ),
                        );
                    }
                }
                Some(angles) => {
                    for (i, a) in angles.iter().enumerate() {
                        let teeth = zsum * a / 360.0;
                        c.require(
                            a.is_finite() && (teeth - teeth.round()).abs() < 1e-3,
                            &format!("stage[{j}].planet_angles_deg[{i}]"),
                            *a,
                            "deg",
                            &format!(
                                "a multiple of 360°/(sun_teeth + ring_teeth) = {:.6}° for the \
                                 planet to assemble",
                                360.0 / zsum
                            ),
                        );
                    }
                }
            }
            c.within(
                &format!("stage[{j}].planet.mass"),
                s.planet.mass,
                "kg",
                1e-6,
                1e7,
            )
            .within(
                &format!("stage[{j}].planet.bearing_stiffness"),
                s.planet.bearing_stiffness,
                "N/m",
                0.0,
                1e15,
            );
            c.within(
                &format!("stage[{j}].module_mm"),
                s.module_mm,
                "mm",
                0.01,
                1000.0,
            )
            .within(
                &format!("stage[{j}].pressure_angle_deg"),
                s.pressure_angle_deg,
                "deg",
                1.0,
                59.0,
            );
            for (name, m) in [("sun_mesh", &s.sun_mesh), ("ring_mesh", &s.ring_mesh)] {
                if let Some(a) = m.pressure_angle_deg {
                    c.within(
                        &format!("stage[{j}].{name}.pressure_angle_deg"),
                        a,
                        "deg",
                        1.0,
                        59.0,
                    );
                }
                c.within(
                    &format!("stage[{j}].{name}.stiffness_variation"),
                    m.stiffness_variation,
                    "",
                    0.0,
                    0.99,
                );
            }
            if s.planet_angles_deg.is_none() {
                c.require(
                    s.planets.unwrap_or(0) >= 1,
                    &format!("stage[{j}].planets"),
                    s.planets.unwrap_or(0) as f64,
                    "",
                    ">= 1 (or give planet_angles_deg)",
                );
            }
        }
        c.finish()?;
        let mut stages = Vec::new();
        for s in &self.stage {
            let m = s.module_mm * 1e-3;
            let alpha = s.pressure_angle_deg.to_radians();
            let pitch = |z: u32| m * z as f64 / 2.0;
            let (rs, rp, rr) = (
                pitch(s.sun_teeth),
                pitch(s.planet_teeth),
                pitch(s.ring_teeth),
            );
            let rc = 0.5 * (rs + rr);
            let central = |b: &BodyFile, base: f64, inertia_rule: f64| CentralBody {
                mass: b.mass,
                inertia: b.inertia.unwrap_or(inertia_rule * b.mass),
                radius: b.radius_mm.map(|r| r * 1e-3).unwrap_or(base),
                bearing_stiffness: b.bearing_stiffness,
                bearing_damping: b.bearing_damping,
                torsional_stiffness: b.torsional_stiffness,
                torsional_damping: b.torsional_damping,
            };
            let mesh = |f: &MeshFile| MeshParams {
                stiffness_mean: f.stiffness_gn_per_m * 1e9,
                stiffness_amplitude: f.stiffness_variation * f.stiffness_gn_per_m * 1e9,
                pressure_angle: f.pressure_angle_deg.map_or(alpha, f64::to_radians),
                half_backlash: f.backlash_um * 1e-6,
                damping_ratio: f.damping_ratio,
                ste_amplitude: f.ste_um * 1e-6,
            };
            let angles = match &s.planet_angles_deg {
                Some(a) => a.iter().map(|d| d.to_radians()).collect(),
                None => StageParams::equally_spaced(s.planets.unwrap_or(1)),
            };
            stages.push(StageParams {
                sun_teeth: s.sun_teeth,
                planet_teeth: s.planet_teeth,
                ring_teeth: s.ring_teeth,
                planet_angles: angles,
                sun: central(&s.sun, rs * alpha.cos(), 0.5 * rs * rs),
                ring: central(&s.ring, rr * alpha.cos(), rr * rr),
                carrier: central(&s.carrier, rc, 0.5 * rc * rc),
                planet: PlanetBody {
                    mass: s.planet.mass,
                    inertia: s.planet.inertia.unwrap_or(0.5 * rp * rp * s.planet.mass),
                    radius: s
                        .planet
                        .radius_mm
                        .map(|r| r * 1e-3)
                        .unwrap_or(rp * alpha.cos()),
                    bearing_stiffness: s.planet.bearing_stiffness,
                    bearing_damping: s.planet.bearing_damping,
                },
                sun_mesh: mesh(&s.sun_mesh),
                ring_mesh: mesh(&s.ring_mesh),
                sun_eccentricity: s.sun_eccentricity_um * 1e-6,
                ring_eccentricity: s.ring_eccentricity_um * 1e-6,
                sun_eccentricity_phase: s.sun_eccentricity_phase_deg.to_radians(),
                ring_eccentricity_phase: s.ring_eccentricity_phase_deg.to_radians(),
                ring_sun_phase: s.ring_sun_phase_deg.to_radians(),
                held: s.held.into(),
                sensor_radius: s.sensor_radius_mm * 1e-3,
                sensor_angle: s.sensor_angle_deg.to_radians(),
            });
        }
        let f = self.factors;
        let params = PlanetaryParams {
            formulation: match self.formulation {
                FormulationFile::TranslationalTorsional => Formulation::TranslationalTorsional,
                FormulationFile::Torsional => Formulation::Torsional,
            },
            stages,
            shaft_stiffness: self.shaft_stiffness.clone(),
            shaft_damping: self.shaft_damping.clone(),
            input: self.input.into(),
            output_torque: self.output_torque_nm,
            speed: SpeedProfile {
                initial: rpm(self.speed_rpm),
                ramp: 0.0,
            },
            ring_error_rate: match self.ring_error_rate {
                RingErrorRateFile::Relative => RingErrorRate::Relative,
                RingErrorRateFile::AsPrinted => RingErrorRate::AsPrinted,
            },
            factors: Factors {
                mesh_stiffness_variation: f.mesh_stiffness_variation,
                composite_error: f.composite_error,
                backlash: f.backlash,
                mesh_damping: f.mesh_damping,
                switching_damping: f.switching_damping,
            },
        };
        params
            .validate()
            .map_err(|e| e.as_in_file(&PLANETARY_FILE_FIELDS))?;
        Ok(params)
    }

    /// The train of this file.
    pub fn train(&self) -> Result<PlanetaryTrain> {
        self.validate_settings()?;
        PlanetaryTrain::new(self.to_params()?)
    }

    /// The `[solver]` method.
    pub fn method(&self) -> Result<Method> {
        self.solver.resolve_with(&solver_defaults(2e-5))
    }

    /// Settings of the transient (`[time]`, `[solver]`, `speed_rpm`).
    pub fn transient_settings(&self) -> Result<TransientSettings> {
        self.validate_settings()?;
        let t = &self.time;
        Ok(TransientSettings {
            speed_rpm: self.speed_rpm,
            duration: t.t_end_s,
            steady_after: t.steady_after_s,
            sensor_rate_hz: t.sensor_rate_hz,
            output_rate_hz: t.output_rate_hz,
            oversample: t.oversample,
            method: self.method()?,
        })
    }

    /// Settings of the Campbell diagram and run-up (`[campbell]`, `[solver]`,
    /// the run-up recorded at `time.output_rate_hz`).
    pub fn campbell_settings(&self) -> Result<CampbellSettings> {
        self.validate_settings()?;
        let c = &self.campbell;
        Ok(CampbellSettings {
            max_speed_rpm: c.max_speed_rpm,
            harmonics: c.harmonics,
            max_frequency_hz: c.max_frequency_hz,
            runup_from_rpm: c.runup_from_rpm,
            runup_to_rpm: c.runup_to_rpm,
            runup_duration: c.runup_duration_s,
            output_rate_hz: self.time.output_rate_hz,
            method: self.method()?,
        })
    }

    /// Checks the analysis settings.
    pub fn validate_settings(&self) -> Result<()> {
        for (field, v, to) in [
            (
                "time.integrator",
                &self.time.integrator,
                "[solver] method (\"newmark\", \"dopri\", ...)",
            ),
            ("time.step_s", &self.time.step_s, "[solver] step"),
            (
                "time.hht_alpha",
                &self.time.hht_alpha,
                "[solver] hht_alpha (with method = \"newmark\")",
            ),
            (
                "time.rtol",
                &self.time.rtol,
                "[solver] rtol (with method = \"dopri\")",
            ),
        ] {
            if let Some(v) = v {
                return Err(Error::Unsupported {
                    field: field.into(),
                    value: v.to_string(),
                    expected: format!("this field moved to {to}"),
                });
            }
        }
        let t = &self.time;
        Checker::new()
            .positive("time.t_end_s", t.t_end_s, "s")
            .require(
                t.steady_after_s >= 0.0 && t.steady_after_s < t.t_end_s,
                "time.steady_after_s",
                t.steady_after_s,
                "s",
                &format!("in [0, t_end_s = {})", t.t_end_s),
            )
            .positive("time.sensor_rate_hz", t.sensor_rate_hz, "Hz")
            .positive("time.output_rate_hz", t.output_rate_hz, "Hz")
            .within("time.oversample", t.oversample as f64, "", 1.0, 1000.0)
            .positive("campbell.max_speed_rpm", self.campbell.max_speed_rpm, "rpm")
            .require(
                self.campbell.harmonics >= 1,
                "campbell.harmonics",
                self.campbell.harmonics as f64,
                "",
                ">= 1",
            )
            .positive(
                "campbell.max_frequency_hz",
                self.campbell.max_frequency_hz,
                "Hz",
            )
            .non_negative(
                "campbell.runup_from_rpm",
                self.campbell.runup_from_rpm,
                "rpm",
            )
            .require(
                self.campbell.runup_to_rpm > self.campbell.runup_from_rpm,
                "campbell.runup_to_rpm",
                self.campbell.runup_to_rpm,
                "rpm",
                "> runup_from_rpm",
            )
            .positive(
                "campbell.runup_duration_s",
                self.campbell.runup_duration_s,
                "s",
            )
            .finish()
    }
}

/// The planetary parameters' places in the scenario file (issue 14 item 5:
/// a message names the field as written in the file, in the file's unit).
/// Parameters derived from several fields (radii from module and teeth, the
/// stiffness amplitude from the mean and the variation) keep their names.
const PLANETARY_FILE_FIELDS: [FileField; 10] = [
    FileField::scaled(
        "stages[*].sun_mesh.stiffness_mean",
        "stage[*].sun_mesh.stiffness_gn_per_m",
        1e-9,
        "GN/m",
    ),
    FileField::scaled(
        "stages[*].ring_mesh.stiffness_mean",
        "stage[*].ring_mesh.stiffness_gn_per_m",
        1e-9,
        "GN/m",
    ),
    FileField::scaled(
        "stages[*].sun_mesh.half_backlash",
        "stage[*].sun_mesh.backlash_um",
        1e6,
        "µm",
    ),
    FileField::scaled(
        "stages[*].ring_mesh.half_backlash",
        "stage[*].ring_mesh.backlash_um",
        1e6,
        "µm",
    ),
    FileField::scaled(
        "stages[*].sun_mesh.ste_amplitude",
        "stage[*].sun_mesh.ste_um",
        1e6,
        "µm",
    ),
    FileField::scaled(
        "stages[*].ring_mesh.ste_amplitude",
        "stage[*].ring_mesh.ste_um",
        1e6,
        "µm",
    ),
    FileField::scaled(
        "stages[*].sun_eccentricity",
        "stage[*].sun_eccentricity_um",
        1e6,
        "µm",
    ),
    FileField::scaled(
        "stages[*].ring_eccentricity",
        "stage[*].ring_eccentricity_um",
        1e6,
        "µm",
    ),
    FileField::si("output_torque", "output_torque_nm", "N·m"),
    FileField::prefix("stages[*].", "stage[*]."),
];

#[cfg(test)]
mod tests {
    use super::*;

    fn reducer_with(edit: impl FnOnce(&mut PlanetaryFile)) -> Result<PlanetaryParams> {
        let mut f = PlanetaryFile::reducer();
        edit(&mut f);
        f.to_params()
    }

    fn message(r: Result<PlanetaryParams>) -> String {
        r.expect_err("must be rejected").to_string()
    }

    #[test]
    fn the_seed_reducer_passes_the_geometry_checks() {
        // Seed 001 Table 3: 19/36/92 (profile-shifted, 19 + 72 = 91) and
        // 20/19/58 (20 + 38 = 58), three planets, (z_s + z_r)/3 = 37 and 26.
        reducer_with(|_| {}).unwrap();
    }

    #[test]
    fn a_ring_that_is_not_coaxial_is_rejected_unless_profile_shifted() {
        // z_r = z_s + 2 z_p for unshifted gears: 19 + 2·36 = 91 ≠ 92.
        let m = message(reducer_with(|f| f.stage[0].profile_shifted = false));
        assert!(m.contains("stage[0].ring_teeth = 92"), "{m}");
        assert!(m.contains("= 91"), "{m}");
        assert!(m.contains("profile_shifted"), "{m}");
        // Profile shifts make up at most 2 teeth: 95 is 4 off.
        let m = message(reducer_with(|f| f.stage[0].ring_teeth = 95));
        assert!(m.contains("stage[0].ring_teeth = 95"), "{m}");
    }

    #[test]
    fn planets_that_cannot_be_assembled_are_rejected() {
        // The issue's case: 24/36/97 with 4 planets: 24 + 72 = 96 ≠ 97 and
        // (24 + 97)/4 = 30.25, not an integer.
        let m = message(reducer_with(|f| {
            let s = &mut f.stage[0];
            (s.sun_teeth, s.planet_teeth, s.ring_teeth, s.planets) = (24, 36, 97, Some(4));
            s.profile_shifted = false;
        }));
        assert!(m.contains("stage[0].ring_teeth = 97"), "{m}");
        // 24/36/96: coaxial, (24 + 96)/4 = 30 assembles; /7 does not.
        reducer_with(|f| {
            let s = &mut f.stage[0];
            (s.sun_teeth, s.planet_teeth, s.ring_teeth, s.planets) = (24, 36, 96, Some(4));
            s.profile_shifted = false;
        })
        .unwrap();
        let m = message(reducer_with(|f| {
            let s = &mut f.stage[0];
            (s.sun_teeth, s.planet_teeth, s.ring_teeth, s.planets) = (24, 36, 96, Some(7));
        }));
        assert!(m.contains("stage[0].planets = 7"), "{m}");
        assert!(
            m.contains("a divisor of sun_teeth + ring_teeth = 120"),
            "{m}"
        );
        // Explicit angles: multiples of 360°/(z_s + z_r) = 360°/111 for stage 1.
        let step = 360.0 / 111.0;
        reducer_with(|f| f.stage[0].planet_angles_deg = Some(vec![0.0, 37.0 * step, 75.0 * step]))
            .unwrap();
        let m = message(reducer_with(|f| {
            f.stage[0].planet_angles_deg = Some(vec![0.0, 120.0, 200.0]);
        }));
        assert!(m.contains("stage[0].planet_angles_deg[2] = 200 deg"), "{m}");
    }

    #[test]
    fn neighbouring_planets_must_clear() {
        // Stage 2: 20/19/58, m = 8 mm, r_c = m (z_s + z_r)/4 = 156 mm, planet
        // tip diameter m (z_p + 2) = 168 mm; 6 planets (78/6 = 13) are spaced
        // 2 r_c sin(π/6) = 156 mm < 168 mm apart: they would overlap.
        let m = message(reducer_with(|f| f.stage[1].planets = Some(6)));
        assert!(m.contains("stage[1].planets = 6"), "{m}");
        assert!(m.contains("156.0 mm") && m.contains("168.0 mm"), "{m}");
    }

    #[test]
    fn planet_torsional_support_and_a_free_held_member_are_rejected() {
        let m = message(reducer_with(|f| {
            f.stage[0].planet.torsional_stiffness = 1e6
        }));
        assert!(m.contains("stage[0].planet.torsional_stiffness"), "{m}");
        let m = message(reducer_with(|f| f.stage[1].ring.torsional_stiffness = 0.0));
        assert!(m.contains("stage[1].ring.torsional_stiffness = 0"), "{m}");
        assert!(m.contains("held ring"), "{m}");
    }

    #[test]
    fn each_mesh_can_have_its_own_pressure_angle() {
        let p = reducer_with(|f| f.stage[0].ring_mesh.pressure_angle_deg = Some(22.5)).unwrap();
        assert_eq!(p.stages[0].ring_mesh.pressure_angle, 22.5f64.to_radians());
        assert_eq!(p.stages[0].sun_mesh.pressure_angle, 20f64.to_radians());
        let m = message(reducer_with(|f| {
            f.stage[0].sun_mesh.pressure_angle_deg = Some(70.0)
        }));
        assert!(
            m.contains("stage[0].sun_mesh.pressure_angle_deg = 70 deg"),
            "{m}"
        );
    }

    #[test]
    fn fault_frequencies_follow_the_willis_kinematics() {
        let p = reducer_with(|_| {}).unwrap();
        let f = crate::model::planetary::fault_frequencies_hz(&p, 1470.0);
        let close = |a: f64, b: f64| assert!((a - b).abs() <= 1e-12 * b.abs(), "{a} vs {b}");
        // Stage 1, ring held, sun in at 1470 rpm: Willis f_c = f_s z_s/(z_s + z_r).
        let fs = 1470.0 / 60.0;
        let fc = fs * 19.0 / 111.0;
        close(f[0].carrier_hz, fc);
        close(f[0].mesh_hz, 92.0 * fc);
        // A sun tooth meets the 3 planets once per revolution relative to the
        // carrier; a ring tooth (ring fixed) once per carrier revolution.
        close(f[0].sun_fault_hz, 3.0 * (fs - fc));
        close(f[0].ring_fault_hz, 3.0 * fc);
        // Planet spin relative to the carrier: (z_s/z_p)(f_s − f_c).
        close(f[0].planet_fault_hz, 19.0 / 36.0 * (fs - fc));
        close(
            f[0].planet_fault_both_flanks_hz,
            2.0 * 19.0 / 36.0 * (fs - fc),
        );
        // Stage 2's sun turns with carrier 1.
        let fc2 = fc * 20.0 / 78.0;
        close(f[1].sun_fault_hz, 3.0 * (fc - fc2));
        close(f[1].ring_fault_hz, 3.0 * fc2);
    }
}
