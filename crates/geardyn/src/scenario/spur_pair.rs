//! Scenario schema of the single-DOF spur pair (`geardyn example spur-pair`).
use super::solver::SolverSection;
use super::Checker;
use crate::integrate::Method;
use crate::model::spur_pair::analysis::TimeSettings;
use crate::model::spur_pair::{SpurPair, SpurPairParams, StiffnessShape, SweepSettings};
use crate::Result;
use std::f64::consts::TAU;

/// The whole spur-pair scenario file.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpurPairScenario {
    /// `[gears]`.
    pub gears: Gears,
    /// `[mesh]`.
    pub mesh: Mesh,
    /// `[load]`.
    pub load: Load,
    /// `[run]`.
    pub run: Run,
    /// `[solver]`.
    pub solver: SolverSection,
    /// `[sweep]`.
    pub sweep: SweepSettings,
    /// `[initial]` (optional): the initial state of the time response; absent,
    /// the run starts at the static deflection under the mean load, at rest.
    #[serde(default)]
    pub initial: Option<Initial>,
    /// `[bifurcation]` (optional; absent: the Kahraman & Singh set of
    /// [`BifurcationSection::default`]): `geardyn spur-pair bifurcation`.
    #[serde(default)]
    pub bifurcation: BifurcationSection,
}

/// Which pair `[bifurcation]` studies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BifurcationModel {
    /// The dimensionless pair given by the `[bifurcation]` fields
    /// (default: Kahraman & Singh 1990 at light mean load, docs/nonlinear.md).
    Dimensionless,
    /// The dimensionless form of this scenario's `[gears]`, `[mesh]`, `[load]`
    /// (`load.fluctuating_torque` must be 0).
    Scenario,
}

/// `[bifurcation]`: the spur pair's bifurcation diagram (docs/nonlinear.md).
/// The model is the dimensionless pair
/// ```text
/// x̄'' + 2ζ f_c x̄' + (1 + κ cos Ωτ) ḡ(x̄) = F̄_m + ē Ω² sin Ωτ,   ḡ: dead zone |x̄| ≤ 1
/// ```
/// (time `τ = ω_n t`, displacement over the half backlash), sampled at the
/// mesh period `2π/Ω`. The default set is that of docs/nonlinear.md:
/// Kahraman & Singh (1990) at light mean load, `ζ = 0.05`, `F̄_m = 0.1`,
/// `ē = 0.25` (our choice), `κ = 0.2` (Blankenship & Kahraman 1995).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BifurcationSection {
    /// `dimensionless` (the fields below) or `scenario`.
    pub model: BifurcationModel,
    /// `ζ` [-], in `[0, 1]` (0.05).
    pub damping_ratio: f64,
    /// `κ`, the harmonic stiffness variation over the mean [-], in `[0, 1)` (0.2).
    pub stiffness_variation: f64,
    /// `F̄_m = F_m/(k_m b)` [-], finite (0.1).
    pub mean_force: f64,
    /// `ē = e/b`, static transmission error amplitude [-], `≥ 0` (0.25).
    pub error_amplitude: f64,
    /// `Ω = ω_m/ω_n` when the parameter is not `frequency_ratio` [-], `> 0` (1.0).
    pub frequency_ratio: f64,
    /// Mesh damping off in the gap (false).
    pub switching_damping: bool,
    /// Parameter value of the Poincaré-map plot (the nearest grid point) (1.3).
    pub poincare_at: f64,
    /// `frequency_ratio`, `mean_force` or `damping_ratio`.
    pub parameter: String,
    /// First parameter value [-] (0.3).
    pub start: f64,
    /// Last parameter value [-] (1.5).
    pub end: f64,
    /// Grid points per branch, `≥ 2` (121).
    pub points: usize,
    /// `both`, `up` or `down`.
    pub branches: crate::nonlinear::Branches,
    /// Mesh periods discarded per point (300).
    pub transient_periods: usize,
    /// Section samples per point (200).
    pub sampled_periods: usize,
    /// Largest Lyapunov exponent at each point (true).
    pub lyapunov: bool,
    /// `|λT|` counted as zero [1/period] (0.02).
    pub lyapunov_zero_tolerance: f64,
    /// `[bifurcation.period]`: period-detection tolerances.
    pub period: crate::nonlinear::PeriodSettings,
    /// `[bifurcation.integrator]`: the event-locating Dormand–Prince flow.
    pub integrator: crate::nonlinear::FlowSettings,
}

impl Default for BifurcationSection {
    fn default() -> Self {
        let d = crate::nonlinear::BifurcationSettings::default();
        BifurcationSection {
            model: BifurcationModel::Dimensionless,
            damping_ratio: 0.05,
            stiffness_variation: 0.2,
            mean_force: 0.1,
            error_amplitude: 0.25,
            frequency_ratio: 1.0,
            switching_damping: false,
            poincare_at: 1.3,
            parameter: d.parameter,
            start: 0.3,
            end: 1.5,
            points: 121,
            branches: d.branches,
            transient_periods: d.transient_periods,
            sampled_periods: d.sampled_periods,
            lyapunov: true,
            lyapunov_zero_tolerance: d.lyapunov_zero_tolerance,
            period: d.period,
            integrator: d.integrator,
        }
    }
}

impl BifurcationSection {
    /// The diagram's settings (checked; errors name `bifurcation.<field>`).
    pub fn settings(&self) -> Result<crate::nonlinear::BifurcationSettings> {
        let s = crate::nonlinear::BifurcationSettings {
            parameter: self.parameter.clone(),
            start: self.start,
            end: self.end,
            points: self.points,
            branches: self.branches,
            transient_periods: self.transient_periods,
            sampled_periods: self.sampled_periods,
            lyapunov: self.lyapunov,
            lyapunov_zero_tolerance: self.lyapunov_zero_tolerance,
            period: self.period.clone(),
            integrator: self.integrator.clone(),
        };
        s.validate().map_err(|e| e.in_section("bifurcation"))?;
        Checker::new()
            .finite("bifurcation.poincare_at", self.poincare_at, "")
            .finish()?;
        Ok(s)
    }

    /// The dimensionless pair (`model = "dimensionless"`), checked.
    pub fn pair(&self) -> Result<crate::model::spur_pair::SpurPairDimensionless> {
        Checker::new()
            .within(
                "bifurcation.damping_ratio",
                self.damping_ratio,
                "",
                0.0,
                1.0,
            )
            .require(
                (0.0..1.0).contains(&self.stiffness_variation),
                "bifurcation.stiffness_variation",
                self.stiffness_variation,
                "",
                "in [0, 1)",
            )
            .finite("bifurcation.mean_force", self.mean_force, "")
            .non_negative("bifurcation.error_amplitude", self.error_amplitude, "")
            .positive("bifurcation.frequency_ratio", self.frequency_ratio, "")
            .finish()?;
        Ok(crate::model::spur_pair::SpurPairDimensionless {
            damping_ratio: self.damping_ratio,
            stiffness: crate::element::MeshStiffness::harmonic(1.0, self.stiffness_variation)?,
            mean_stiffness: 1.0,
            frequency_ratio: self.frequency_ratio,
            mean_force: self.mean_force,
            fluctuating_force: 0.0,
            fluctuating_frequency_ratio: 0.0,
            error_amplitude: self.error_amplitude,
            error_phase: 0.0,
            backlash: crate::element::Backlash {
                half_clearance: 1.0,
            },
            switching_damping: self.switching_damping,
        })
    }
}

/// `[initial]`: initial state of the time response.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Initial {
    /// Initial DTE `q(0)` [µm].
    pub dte_um: f64,
    /// Initial DTE rate `q'(0)` [m/s] (default 0).
    #[serde(default)]
    pub dte_velocity: f64,
}

/// `[gears]`: geometry and inertia.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gears {
    /// Pinion teeth.
    pub pinion_teeth: u32,
    /// Gear teeth.
    pub gear_teeth: u32,
    /// Module [mm].
    pub module_mm: f64,
    /// Pressure angle [deg].
    pub pressure_angle_deg: f64,
    /// Pinion inertia [kg·m²].
    pub pinion_inertia: f64,
    /// Gear inertia [kg·m²].
    pub gear_inertia: f64,
}

/// `[mesh]`: stiffness, damping, backlash, error.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mesh {
    /// Mean mesh stiffness [N/m].
    pub stiffness_mean: f64,
    /// Stiffness variation amplitude [N/m].
    pub stiffness_amplitude: f64,
    /// `harmonic` or `rectangular`.
    pub stiffness_shape: StiffnessShape,
    /// Contact ratio (rectangular shape) [-].
    pub contact_ratio: f64,
    /// Damping ratio [-].
    pub damping_ratio: f64,
    /// Switch damping off in the gap (seed 000 Eq. 5).
    pub switching_damping: bool,
    /// Half backlash [µm].
    pub half_backlash_um: f64,
    /// Static transmission error amplitude [µm].
    pub transmission_error_um: f64,
    /// Its phase [deg].
    pub transmission_error_phase_deg: f64,
}

/// `[load]`: torque and speed.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Load {
    /// Mean pinion torque [N·m].
    pub pinion_torque: f64,
    /// Fluctuating torque amplitude [N·m].
    pub fluctuating_torque: f64,
    /// Fluctuating torque frequency [Hz].
    pub fluctuating_frequency_hz: f64,
    /// Pinion speed [rpm].
    pub speed_rpm: f64,
}

/// `[run]`: duration and sampling of the time response.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Run {
    /// Simulated time [s].
    pub duration: f64,
    /// Output sample rate [Hz].
    pub sample_rate_hz: f64,
    /// Start of the steady-state window used for spectra and statistics [s].
    pub steady_state_from: f64,
}

impl SpurPairScenario {
    /// The built-in scenario ([`EXAMPLE_TOML`]).
    pub fn example() -> Self {
        // The embedded file is tested to parse.
        super::from_toml_str(EXAMPLE_TOML, "built-in defaults")
            .expect("the built-in spur-pair scenario parses")
    }

    /// SI model parameters.
    pub fn params(&self) -> Result<SpurPairParams> {
        let g = &self.gears;
        let m = &self.mesh;
        let l = &self.load;
        // Upper bounds far beyond any gear (issue 14 item 2: a finite value
        // in the file must not overflow in SI, e.g. 1e308 rpm → inf rad/s).
        Checker::new()
            .within("gears.module_mm", g.module_mm, "mm", 0.01, 1000.0)
            .within(
                "gears.pressure_angle_deg",
                g.pressure_angle_deg,
                "deg",
                10.0,
                35.0,
            )
            .require(
                g.pinion_teeth >= 5,
                "gears.pinion_teeth",
                g.pinion_teeth as f64,
                "",
                ">= 5",
            )
            .require(
                g.gear_teeth >= 5,
                "gears.gear_teeth",
                g.gear_teeth as f64,
                "",
                ">= 5",
            )
            .positive("gears.pinion_inertia", g.pinion_inertia, "kg·m²")
            .positive("gears.gear_inertia", g.gear_inertia, "kg·m²")
            .within("mesh.stiffness_mean", m.stiffness_mean, "N/m", 1.0, 1e15)
            .non_negative("mesh.stiffness_amplitude", m.stiffness_amplitude, "N/m")
            .within("mesh.contact_ratio", m.contact_ratio, "", 1.0, 1.999)
            .within("mesh.damping_ratio", m.damping_ratio, "", 0.0, 1.0)
            .non_negative("mesh.half_backlash_um", m.half_backlash_um, "µm")
            .non_negative("mesh.transmission_error_um", m.transmission_error_um, "µm")
            .finite(
                "mesh.transmission_error_phase_deg",
                m.transmission_error_phase_deg,
                "deg",
            )
            .within("load.pinion_torque", l.pinion_torque, "N·m", -1e9, 1e9)
            .non_negative("load.fluctuating_torque", l.fluctuating_torque, "N·m")
            .within(
                "load.fluctuating_frequency_hz",
                l.fluctuating_frequency_hz,
                "Hz",
                0.0,
                1e9,
            )
            .within("load.speed_rpm", l.speed_rpm, "rpm", 0.0, 1e7)
            .finish()?;
        let base =
            |z: u32| 0.5 * g.module_mm * 1e-3 * z as f64 * g.pressure_angle_deg.to_radians().cos();
        let p = SpurPairParams {
            pinion_teeth: g.pinion_teeth,
            gear_teeth: g.gear_teeth,
            pinion_inertia: g.pinion_inertia,
            gear_inertia: g.gear_inertia,
            pinion_base_radius: base(g.pinion_teeth),
            gear_base_radius: base(g.gear_teeth),
            mesh_stiffness_mean: m.stiffness_mean,
            mesh_stiffness_amplitude: m.stiffness_amplitude,
            stiffness_shape: m.stiffness_shape,
            contact_ratio: m.contact_ratio,
            damping_ratio: m.damping_ratio,
            switching_damping: m.switching_damping,
            half_backlash: m.half_backlash_um * 1e-6,
            transmission_error: m.transmission_error_um * 1e-6,
            transmission_error_phase: m.transmission_error_phase_deg.to_radians(),
            pinion_torque: l.pinion_torque,
            fluctuating_torque: l.fluctuating_torque,
            fluctuating_frequency: l.fluctuating_frequency_hz * std::f64::consts::TAU,
            pinion_speed: l.speed_rpm * std::f64::consts::PI / 30.0,
        };
        p.validate()?;
        Ok(p)
    }

    /// The model of these parameters.
    pub fn model(&self) -> Result<SpurPair> {
        SpurPair::new(self.params()?)
    }

    /// The integrator of `[solver]`; without a `step`, fixed-step methods take
    /// 1/100 of the shorter of the mesh and natural periods.
    pub fn method(&self, model: &SpurPair) -> Result<Method> {
        let mesh_period = TAU / model.mesh_frequency.max(1e-9);
        let natural_period = TAU / model.natural_frequency();
        self.solver.resolve(mesh_period.min(natural_period) / 100.0)
    }

    /// Settings of the time response (`[run]`, `[solver]`, `[initial]`).
    pub fn time_settings(&self, model: &SpurPair) -> Result<TimeSettings> {
        self.validate_run()?;
        let s = TimeSettings {
            duration: self.run.duration,
            sample_rate_hz: self.run.sample_rate_hz,
            steady_state_from: self.run.steady_state_from,
            method: self.method(model)?,
            initial_state: self
                .initial
                .as_ref()
                .map(|i| [i.dte_um * 1e-6, i.dte_velocity]),
        };
        s.validate()?;
        Ok(s)
    }

    /// Checks the `[run]` table.
    pub fn validate_run(&self) -> Result<()> {
        Checker::new()
            .positive("run.duration", self.run.duration, "s")
            .positive("run.sample_rate_hz", self.run.sample_rate_hz, "Hz")
            .require(
                self.run.steady_state_from >= 0.0 && self.run.steady_state_from < self.run.duration,
                "run.steady_state_from",
                self.run.steady_state_from,
                "s",
                "in [0, run.duration)",
            )
            .finish()
    }
}

/// The built-in spur-pair scenario (the text `geardyn example spur-pair` prints).
pub const EXAMPLE_TOML: &str = include_str!("../../../../scenarios/spur-pair.toml");

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::from_toml_str;

    #[test]
    fn example_parses_and_matches_the_library_example() {
        let s: SpurPairScenario = from_toml_str(EXAMPLE_TOML, "spur-pair.toml").unwrap();
        let p = s.params().unwrap();
        let e = SpurPairParams::example();
        assert!((p.pinion_base_radius - e.pinion_base_radius).abs() < 1e-12);
        assert!((p.pinion_speed - e.pinion_speed).abs() < 1e-9);
        assert!((p.half_backlash - e.half_backlash).abs() < 1e-15);
    }

    #[test]
    fn errors_name_file_line_and_field() {
        let bad = EXAMPLE_TOML.replace("[mesh]", "[mesh]\nstifness_mean = 1.0");
        let e = from_toml_str::<SpurPairScenario>(&bad, "s.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("s.toml: line") && e.contains("stifness_mean"),
            "{e}"
        );
        let missing = EXAMPLE_TOML.replace("damping_ratio = 0.05\n", "");
        let e = from_toml_str::<SpurPairScenario>(&missing, "s.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("damping_ratio"), "{e}");
        let neg = EXAMPLE_TOML.replace("pinion_inertia = 4.8769e-4", "pinion_inertia = -1.0");
        let s: SpurPairScenario = from_toml_str(&neg, "s.toml").unwrap();
        let e = s.params().unwrap_err().to_string();
        assert!(e.contains("pinion_inertia") && e.contains("kg·m²"), "{e}");
    }
}
