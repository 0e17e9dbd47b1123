//! Scenario schema of the single-DOF spur pair (`geardyn example spur-pair`).
use super::solver::SolverSection;
use super::Checker;
use crate::integrate::Method;
use crate::model::spur_pair::analysis::TimeSettings;
use crate::model::spur_pair::{SpurPair, SpurPairParams, StiffnessShape, SweepSettings};
use crate::stiffness::iso6336::IsoPair;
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
    /// Folder of the scenario file, for `mesh.stiffness_table` (set by the
    /// caller that read the file; `None`: the working directory, then the
    /// repository).
    #[serde(skip)]
    pub base_dir: Option<std::path::PathBuf>,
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

/// `[gears]`: geometry, inertia and (optionally) face width and material.
///
/// With `face_width_mm` and a material (`material = "steel"` and/or
/// `youngs_modulus_gpa`, `poisson_ratio`, `density_kg_m3`), an inertia not
/// given is the solid disc on the pitch circle,
/// `J = ½ m r_p² = ½ ρ π r_p⁴ b`, `r_p = m z / 2` (web, bore and teeth ignored),
/// and a `[mesh] stiffness_mean` not given is derived by
/// `[mesh] stiffness_method` (docs/models/spur-pair.md). Given values win.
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
    /// Pinion inertia [kg·m²] (optional with `face_width_mm` and a material).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pinion_inertia: Option<f64>,
    /// Gear inertia [kg·m²] (optional with `face_width_mm` and a material).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gear_inertia: Option<f64>,
    /// Face width `b` [mm] (optional), in `[0.1, 10000]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub face_width_mm: Option<f64>,
    /// A named material (optional): its `E`, `ν`, `ρ` unless given below.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<MaterialName>,
    /// Young's modulus `E` [GPa] (optional; overrides the named material), in `[1, 1000]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub youngs_modulus_gpa: Option<f64>,
    /// Poisson's ratio `ν` [-] (optional; overrides the named material), in `[0, 0.5)`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub poisson_ratio: Option<f64>,
    /// Density `ρ` [kg/m³] (optional; overrides the named material), in `[100, 100000]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density_kg_m3: Option<f64>,
}

/// A named gear material.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MaterialName {
    /// Steel: `E` = 206 GPa (ISO 6336-1's `E_st`), `ν` = 0.3, `ρ` = 7850 kg/m³.
    Steel,
}

/// An isotropic gear material (SI).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Material {
    /// Young's modulus `E` [Pa].
    pub youngs_modulus: f64,
    /// Poisson's ratio `ν` [-].
    pub poisson_ratio: f64,
    /// Density `ρ` [kg/m³].
    pub density: f64,
}

impl MaterialName {
    /// The documented values of this material.
    pub fn material(self) -> Material {
        match self {
            MaterialName::Steel => Material {
                youngs_modulus: crate::stiffness::iso6336::STEEL_MODULUS,
                poisson_ratio: 0.3,
                density: 7850.0,
            },
        }
    }
}

/// How `[mesh] stiffness_mean` is derived when the file does not give it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StiffnessMethod {
    /// ISO 6336-1 Method B: `k_m = c_γα b`, `c_γα = c′ (0.75 ε_α + 0.25)`
    /// ([`crate::stiffness::iso6336`]).
    #[default]
    Iso6336,
    /// Potential energy (Hertz, bending, shear, axial, Sainsot fillet
    /// foundation with a bore 0.4 r_f): the mean of `K(θ)` over a mesh cycle
    /// ([`crate::stiffness::mesh_energy`]).
    PotentialEnergy,
}

/// Where one model input came from.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct InputSource {
    /// The value used (SI: kg·m² or N/m).
    pub value: f64,
    /// `"given"` or the derivation used (`"solid disc on the pitch circle"`,
    /// `"ISO 6336-1 Method B"`, `"potential energy"`).
    pub source: &'static str,
    /// The derived value when the file also gives the input (the given one
    /// was used), else `None`.
    pub derived_not_used: Option<f64>,
}

/// The inputs of a spur pair derived from face width and material (or given).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct DerivedInputs {
    /// Face width `b` [m], if given.
    pub face_width: Option<f64>,
    /// The material, if any was given.
    pub material: Option<Material>,
    /// Pinion inertia [kg·m²].
    pub pinion_inertia: InputSource,
    /// Gear inertia [kg·m²].
    pub gear_inertia: InputSource,
    /// Mean mesh stiffness [N/m].
    pub mesh_stiffness_mean: InputSource,
    /// ISO 6336-1 Method B for the pair (with face width and material).
    pub iso6336: Option<crate::stiffness::iso6336::IsoStiffness>,
}

/// `[mesh]`: stiffness, damping, backlash, error.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mesh {
    /// Mean mesh stiffness [N/m] (optional with `[gears] face_width_mm` and a
    /// material: then derived by `stiffness_method`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stiffness_mean: Option<f64>,
    /// `iso-6336` (default) or `potential-energy`: how a missing
    /// `stiffness_mean` is derived.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stiffness_method: Option<StiffnessMethod>,
    /// Stiffness variation amplitude [N/m].
    pub stiffness_amplitude: f64,
    /// `harmonic`, `rectangular` or `table` (`stiffness_table`).
    pub stiffness_shape: StiffnessShape,
    /// CSV of `k(ψ)` for `stiffness_shape = "table"`, relative to the scenario
    /// file: columns mesh phase [-] in `[0, 1)` (increasing) and stiffness
    /// [N/m]; an optional header line; periodic linear interpolation.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stiffness_table: Option<String>,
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

    /// Checks the `[gears]` geometry and material fields (errors name `gears.<field>`).
    fn validate_gears(&self) -> Result<()> {
        let g = &self.gears;
        let mut c = Checker::new();
        c.within("gears.module_mm", g.module_mm, "mm", 0.01, 1000.0)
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
            );
        // Upper bounds far beyond any gear (issue 14 item 2: a finite value
        // in the file must not overflow in SI) on the new fields.
        if let Some(j) = g.pinion_inertia {
            c.positive("gears.pinion_inertia", j, "kg·m²");
        }
        if let Some(j) = g.gear_inertia {
            c.positive("gears.gear_inertia", j, "kg·m²");
        }
        if let Some(b) = g.face_width_mm {
            c.within("gears.face_width_mm", b, "mm", 0.1, 1e4);
        }
        if let Some(e) = g.youngs_modulus_gpa {
            c.within("gears.youngs_modulus_gpa", e, "GPa", 1.0, 1000.0);
        }
        if let Some(v) = g.poisson_ratio {
            c.require(
                (0.0..0.5).contains(&v),
                "gears.poisson_ratio",
                v,
                "",
                "in [0, 0.5)",
            );
        }
        if let Some(r) = g.density_kg_m3 {
            c.within("gears.density_kg_m3", r, "kg/m³", 100.0, 1e5);
        }
        c.finish()
    }

    /// The material of `[gears]`: the named `material` with any of
    /// `youngs_modulus_gpa`, `poisson_ratio`, `density_kg_m3` over it (each
    /// `None` when neither gives it). Call after the gears are validated.
    fn material_fields(&self) -> (Option<f64>, Option<f64>, Option<f64>) {
        let g = &self.gears;
        let base = g.material.map(|m| m.material());
        (
            g.youngs_modulus_gpa
                .map(|e| e * 1e9)
                .or(base.map(|m| m.youngs_modulus)),
            g.poisson_ratio.or(base.map(|m| m.poisson_ratio)),
            g.density_kg_m3.or(base.map(|m| m.density)),
        )
    }

    /// The inertias and mean mesh stiffness of this file, given or derived
    /// from face width and material (see [`Gears`]), with where each came from.
    ///
    /// ```text
    /// J_i = ½ ρ π r_pi⁴ b,  r_pi = m z_i / 2                        (solid disc, pitch circle)
    /// k_m = c_γα b   (ISO 6336-1 Method B, crate::stiffness::iso6336)    or
    /// k_m = (1/T) ∫ K(θ) dθ   (potential energy, crate::stiffness::mesh_energy)
    /// ```
    pub fn derived_inputs(&self) -> Result<DerivedInputs> {
        Ok(self.derive()?.0)
    }

    /// [`Self::derived_inputs`] with the samples of the stiffness table (empty
    /// unless `stiffness_shape = "table"`).
    fn derive(&self) -> Result<(DerivedInputs, Vec<f64>)> {
        self.validate_gears()?;
        if let Some(k) = self.mesh.stiffness_mean {
            Checker::new()
                .within("mesh.stiffness_mean", k, "N/m", 1.0, 1e15)
                .finish()?;
        }
        let g = &self.gears;
        let (e, nu, rho) = self.material_fields();
        let b = g.face_width_mm.map(|b| b * 1e-3);
        let m = g.module_mm * 1e-3;
        let alpha = g.pressure_angle_deg.to_radians();
        let material = match (e, nu, rho) {
            (Some(youngs_modulus), Some(poisson_ratio), Some(density)) => Some(Material {
                youngs_modulus,
                poisson_ratio,
                density,
            }),
            _ => None,
        };
        let inertia = |field: &str, given: Option<f64>, z: u32| -> Result<InputSource> {
            let derived = match (b, rho) {
                (Some(b), Some(rho)) => {
                    let r = 0.5 * m * z as f64;
                    Some(0.5 * rho * std::f64::consts::PI * r.powi(4) * b)
                }
                _ => None,
            };
            match (given, derived) {
                (Some(value), d) => Ok(InputSource {
                    value,
                    source: "given",
                    derived_not_used: d,
                }),
                (None, Some(value)) => Ok(InputSource {
                    value,
                    source: "solid disc on the pitch circle",
                    derived_not_used: None,
                }),
                (None, None) => Err(crate::Error::Model {
                    context: format!("gears.{field}"),
                    message: "missing: give it, or gears.face_width_mm and a density \
                              (gears.material or gears.density_kg_m3)"
                        .into(),
                }),
            }
        };
        let pinion_inertia = inertia("pinion_inertia", g.pinion_inertia, g.pinion_teeth)?;
        let gear_inertia = inertia("gear_inertia", g.gear_inertia, g.gear_teeth)?;
        let iso = match (b, e) {
            (Some(b), Some(e)) => {
                let mut p = IsoPair::spur(m, alpha, [g.pinion_teeth, g.gear_teeth], b);
                p.youngs_modulus = [e; 2];
                Some(p.stiffness().map_err(|err| crate::Error::Model {
                    context: "gears (ISO 6336-1 mesh stiffness)".into(),
                    message: err.to_string(),
                })?)
            }
            _ => None,
        };
        let method = self.mesh.stiffness_method.unwrap_or_default();
        let derived_k = match (method, &iso, b, e, nu) {
            (StiffnessMethod::Iso6336, Some(iso), ..) => {
                Some((iso.mesh_stiffness, "ISO 6336-1 Method B"))
            }
            (StiffnessMethod::PotentialEnergy, _, Some(b), Some(e), Some(nu)) => {
                Some((potential_energy_mean(g, b, e, nu)?, "potential energy"))
            }
            _ => None,
        };
        let table =
            if self.mesh.stiffness_shape == StiffnessShape::Table {
                let path = self.mesh.stiffness_table.as_deref().ok_or_else(|| {
                    crate::Error::Unsupported {
                    field: "mesh.stiffness_table".into(),
                    value: String::new(),
                    expected:
                        "a CSV file (phase [-], stiffness [N/m]) with stiffness_shape = \"table\""
                            .into(),
                }
                })?;
                if let Some(k) = self.mesh.stiffness_mean {
                    return Err(crate::Error::out_of_range(
                        "mesh.stiffness_mean",
                        k,
                        "N/m",
                        "left out with stiffness_shape = \"table\" (the table's mean is k_m)",
                    ));
                }
                let base = self.base_dir.clone().unwrap_or_else(|| ".".into());
                let file =
                    super::housing::resolve_path(&base, path, "mesh.stiffness_table", "scenario")?;
                read_stiffness_table(&file)?
            } else {
                Vec::new()
            };
        let mesh_stiffness_mean = match (self.mesh.stiffness_mean, derived_k) {
            _ if !table.is_empty() => InputSource {
                value: table.iter().sum::<f64>() / table.len() as f64,
                source: "table",
                derived_not_used: derived_k.map(|d| d.0),
            },
            (Some(value), d) => InputSource {
                value,
                source: "given",
                derived_not_used: d.map(|d| d.0),
            },
            (None, Some((value, source))) => InputSource {
                value,
                source,
                derived_not_used: None,
            },
            (None, None) => {
                return Err(crate::Error::Model {
                    context: "mesh.stiffness_mean".into(),
                    message: "missing: give it, or gears.face_width_mm and a Young's modulus \
                              (gears.material or gears.youngs_modulus_gpa; the potential-energy \
                              method also needs gears.poisson_ratio)"
                        .into(),
                })
            }
        };
        Ok((
            DerivedInputs {
                face_width: b,
                material,
                pinion_inertia,
                gear_inertia,
                mesh_stiffness_mean,
                iso6336: iso,
            },
            table,
        ))
    }

    /// True when the file uses the face-width/material inputs (then the
    /// analyses report [`DerivedInputs`]).
    pub fn uses_derived_inputs(&self) -> bool {
        let g = &self.gears;
        g.face_width_mm.is_some()
            || g.material.is_some()
            || g.youngs_modulus_gpa.is_some()
            || g.poisson_ratio.is_some()
            || g.density_kg_m3.is_some()
            || self.mesh.stiffness_method.is_some()
            || self.mesh.stiffness_shape == StiffnessShape::Table
    }

    /// SI model parameters.
    pub fn params(&self) -> Result<SpurPairParams> {
        let g = &self.gears;
        let m = &self.mesh;
        let l = &self.load;
        let (d, stiffness_table) = self.derive()?;
        // Upper bounds far beyond any gear (issue 14 item 2: a finite value
        // in the file must not overflow in SI, e.g. 1e308 rpm → inf rad/s).
        Checker::new()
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
            pinion_inertia: d.pinion_inertia.value,
            gear_inertia: d.gear_inertia.value,
            pinion_base_radius: base(g.pinion_teeth),
            gear_base_radius: base(g.gear_teeth),
            mesh_stiffness_mean: d.mesh_stiffness_mean.value,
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
            stiffness_table,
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

/// Samples of a mesh-stiffness table at `ψ_j = j/n` of a mesh cycle [N/m].
///
/// The CSV has two columns, mesh phase [-] in `[0, 1)` (strictly increasing)
/// and stiffness [N/m] (finite, `> 0`), at least 2 rows; an optional header
/// line, `#` comments and blank lines are skipped. Equally spaced phases
/// starting at 0 are used as they are; other phases are resampled to 4096
/// equal steps by periodic linear interpolation
/// `k(φ) = k_j + (k_{j+1} − k_j)(φ − φ_j)/(φ_{j+1} − φ_j)` (the last row
/// wrapping to the first at `φ_0 + 1`). Errors name the file, row and column.
pub fn read_stiffness_table(path: &std::path::Path) -> Result<Vec<f64>> {
    let file = path.display().to_string();
    let err = |message: String| crate::Error::Scenario {
        file: file.clone(),
        message,
    };
    let text = std::fs::read_to_string(path).map_err(|e| err(format!("cannot read: {e}")))?;
    let mut rows: Vec<(f64, f64)> = Vec::new();
    let mut header_seen = false;
    for (i, line) in text.lines().enumerate() {
        let row = i + 1;
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        if rows.is_empty() && !header_seen && cells[0].parse::<f64>().is_err() {
            header_seen = true;
            continue;
        }
        if cells.len() != 2 {
            return Err(err(format!(
                "row {row}: {} columns, expected 2 (phase [-], stiffness [N/m])",
                cells.len()
            )));
        }
        let num = |c: usize, name: &str| -> Result<f64> {
            cells[c].parse::<f64>().map_err(|_| {
                err(format!(
                    "row {row}, column {} ({name}): {:?} is not a number",
                    c + 1,
                    cells[c]
                ))
            })
        };
        let phase = num(0, "phase")?;
        let k = num(1, "stiffness")?;
        let lo = rows.last().map(|r| r.0);
        if !((0.0..1.0).contains(&phase) && lo.is_none_or(|lo| phase > lo)) {
            return Err(err(format!(
                "row {row}, column 1 (phase): {phase} must be in [0, 1) and above the previous row's{}",
                lo.map(|l| format!(" {l}")).unwrap_or_default()
            )));
        }
        if !(k > 0.0 && k < 1e15) {
            return Err(err(format!(
                "row {row}, column 2 (stiffness): {k} N/m must be in (0, 1e15)"
            )));
        }
        rows.push((phase, k));
    }
    let n = rows.len();
    if n < 2 {
        return Err(err(format!("{n} data rows: at least 2 needed")));
    }
    let uniform = rows
        .iter()
        .enumerate()
        .all(|(j, r)| (r.0 - j as f64 / n as f64).abs() < 1e-9);
    if uniform {
        return Ok(rows.into_iter().map(|r| r.1).collect());
    }
    const N: usize = 4096;
    let mut out = Vec::with_capacity(N);
    for j in 0..N {
        let phi = j as f64 / N as f64;
        // The segment [φ_a, φ_b) holding φ, wrapping over the cycle end.
        let b = rows.partition_point(|r| r.0 <= phi);
        let (a, b) = if b == 0 { (n - 1, 0) } else { (b - 1, b % n) };
        let (pa, ka) = rows[a];
        let (mut pb, kb) = rows[b];
        let mut x = phi;
        if pb <= pa {
            pb += 1.0;
            if x < pa {
                x += 1.0;
            }
        }
        out.push(ka + (kb - ka) * (x - pa) / (pb - pa));
    }
    Ok(out)
}

/// Mean of the potential-energy mesh stiffness over a mesh cycle [N/m] of the
/// `[gears]` pair: standard teeth (h_a* = 1, h_f* = 1.25), Hertz, bending,
/// shear, axial and the Sainsot fillet foundation with a bore of 0.4 r_f on
/// both gears (the configuration compared with ISO 6336-1 in
/// docs/models/stiffness.md: 7–16 % below Method B), 360 samples.
fn potential_energy_mean(g: &Gears, b: f64, e: f64, nu: f64) -> Result<f64> {
    use crate::stiffness::mesh_energy::{
        FaceWidthProfile, GearKind, GearPair, GearPairParams, GearParams,
    };
    let m = g.module_mm * 1e-3;
    let gear = |z: u32| GearParams {
        teeth: z,
        kind: GearKind::External,
        addendum_coefficient: 1.0,
        dedendum_coefficient: 1.25,
        youngs_modulus: e,
        poisson: nu,
        bore_radius: Some(0.4 * (0.5 * m * z as f64 - 1.25 * m)),
    };
    let err = |e: crate::stiffness::StiffnessError| crate::Error::Model {
        context: "gears (potential-energy mesh stiffness)".into(),
        message: e.to_string(),
    };
    let pair = GearPair::new(GearPairParams {
        module: m,
        pressure_angle: g.pressure_angle_deg.to_radians(),
        face_width: b,
        face_width_profile: FaceWidthProfile::Constant,
        pinion: gear(g.pinion_teeth),
        gear: gear(g.gear_teeth),
    })
    .map_err(err)?;
    Ok(pair.mesh_summary(360).map_err(err)?.mean)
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

    /// The example with its inertias and mean stiffness removed and the face
    /// width and material given instead (`extra` lines added to `[gears]`).
    fn derived(extra: &str) -> SpurPairScenario {
        let text = EXAMPLE_TOML
            .replace("pinion_inertia = 4.8769e-4", "")
            .replace("gear_inertia = 4.8769e-4", "")
            .replace("stiffness_mean = 3.0e8", "")
            .replace(
                "[gears]\n",
                &format!("[gears]\nface_width_mm = 20.0\n{extra}\n"),
            );
        from_toml_str(&text, "derived.toml").unwrap()
    }

    #[test]
    fn inertia_of_the_solid_disc_on_the_pitch_circle() {
        let s = derived("material = \"steel\"");
        let d = s.derived_inputs().unwrap();
        // Closed form: m = ρ π r² b, J = ½ m r², r = m z/2 = 37.5 mm, b = 20 mm,
        // ρ = 7850 kg/m³ (the example's 4.8769e-4 kg·m² is this disc).
        let (rho, r, b) = (7850.0, 0.0375, 0.020);
        let mass = rho * std::f64::consts::PI * r * r * b;
        let j = 0.5 * mass * r * r;
        assert!((d.pinion_inertia.value / j - 1.0).abs() < 1e-12);
        assert!((j / 4.8769e-4 - 1.0).abs() < 1e-4, "{j}");
        assert_eq!(d.pinion_inertia.source, "solid disc on the pitch circle");
        assert_eq!(d.gear_inertia.value, d.pinion_inertia.value);
        let p = s.params().unwrap();
        assert_eq!(p.pinion_inertia, d.pinion_inertia.value);
        assert_eq!(p.mesh_stiffness_mean, d.mesh_stiffness_mean.value);
    }

    #[test]
    fn mean_stiffness_from_iso_6336_method_b() {
        let s = derived("material = \"steel\"");
        let d = s.derived_inputs().unwrap();
        assert_eq!(d.mesh_stiffness_mean.source, "ISO 6336-1 Method B");
        // Hand calculation (ISO 6336-1 Method B, x = 0, β = 0, steel, 25/25, m = 3 mm,
        // b = 20 mm): q′ = 0.04723 + 0.15551/25 + 0.25791/25 [mm·µm/N],
        // c′ = 0.8 · 0.975 / q′, c_γα = c′ (0.75 ε_α + 0.25) with the
        // closed-form ε_α of a standard pair, k_m = c_γα b.
        let q = 0.04723 + 0.15551 / 25.0 + 0.25791 / 25.0;
        let c = 0.8 * 0.975 / q;
        let a0 = 20f64.to_radians();
        let (rp, rb, ra) = (0.0375, 0.0375 * a0.cos(), 0.0405);
        let eps = (2.0 * (ra * ra - rb * rb).sqrt() - 2.0 * rp * a0.sin())
            / (std::f64::consts::PI * 3e-3 * a0.cos());
        let k = c * (0.75 * eps + 0.25) * 1e9 * 0.020;
        assert!((d.mesh_stiffness_mean.value / k - 1.0).abs() < 1e-9, "{k}");
        // c′ = 12.2 N/(mm·µm): the textbook c′ ≈ 14 within 15 % (ISO 6336-1's
        // usual value for solid steel spur gears).
        assert!((c / 14.0 - 1.0).abs() < 0.15);
        // Aluminium (E = 70 GPa): k_m scales by E/E_st, the inertia by ρ.
        let al = derived("youngs_modulus_gpa = 70.0\ndensity_kg_m3 = 2700.0\npoisson_ratio = 0.33")
            .derived_inputs()
            .unwrap();
        assert!((al.mesh_stiffness_mean.value / k - 70.0 / 206.0).abs() < 1e-9);
        assert!((al.pinion_inertia.value / d.pinion_inertia.value - 2700.0 / 7850.0).abs() < 1e-12);
    }

    #[test]
    fn potential_energy_within_the_band_of_iso() {
        let s = derived("material = \"steel\"");
        let iso = s.derived_inputs().unwrap().mesh_stiffness_mean.value;
        let mut pe = s.clone();
        pe.mesh.stiffness_method = Some(StiffnessMethod::PotentialEnergy);
        let d = pe.derived_inputs().unwrap();
        assert_eq!(d.mesh_stiffness_mean.source, "potential energy");
        // Band of docs/models/stiffness.md (PE with the Sainsot foundation, bore
        // 0.4 r_f, against ISO 6336-1 c_γα): ±20 %; measured there −10 … −16 %.
        let ratio = d.mesh_stiffness_mean.value / iso;
        assert!((ratio - 1.0).abs() < 0.2, "PE/ISO = {ratio}");
    }

    #[test]
    fn given_values_win_and_the_result_says_so() {
        let text = EXAMPLE_TOML.replace(
            "[gears]\n",
            "[gears]\nface_width_mm = 20.0\nmaterial = \"steel\"\n",
        );
        let s: SpurPairScenario = from_toml_str(&text, "both.toml").unwrap();
        assert!(s.uses_derived_inputs());
        let d = s.derived_inputs().unwrap();
        assert_eq!(d.pinion_inertia.source, "given");
        assert_eq!(d.pinion_inertia.value, 4.8769e-4);
        assert!(d.pinion_inertia.derived_not_used.is_some());
        assert_eq!(d.mesh_stiffness_mean.value, 3.0e8);
        assert!(d.mesh_stiffness_mean.derived_not_used.unwrap() > 3.0e8);
        // Same parameters as the example: the explicit values are the model's.
        assert_eq!(
            s.params().unwrap(),
            SpurPairScenario::example().params().unwrap()
        );
        assert!(!SpurPairScenario::example().uses_derived_inputs());
    }

    #[test]
    fn missing_inputs_name_the_field() {
        let text = EXAMPLE_TOML.replace("pinion_inertia = 4.8769e-4", "");
        let s: SpurPairScenario = from_toml_str(&text, "m.toml").unwrap();
        let e = s.params().unwrap_err().to_string();
        assert!(
            e.contains("gears.pinion_inertia") && e.contains("face_width_mm"),
            "{e}"
        );
        let text = EXAMPLE_TOML.replace("stiffness_mean = 3.0e8", "");
        let s: SpurPairScenario = from_toml_str(&text, "m.toml").unwrap();
        let e = s.params().unwrap_err().to_string();
        assert!(e.contains("mesh.stiffness_mean"), "{e}");
        let s = derived("density_kg_m3 = 7850.0");
        let e = s.params().unwrap_err().to_string();
        assert!(
            e.contains("mesh.stiffness_mean") && e.contains("youngs_modulus_gpa"),
            "{e}"
        );
        let s = derived("material = \"steel\"\npoisson_ratio = 0.5");
        let e = s.params().unwrap_err().to_string();
        assert!(e.contains("gears.poisson_ratio"), "{e}");
    }

    fn temp_csv(name: &str, text: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("geardyn-table-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p
    }

    /// A table sampled from the harmonic law (k_m + k_a cos 2πφ, 256 rows)
    /// reproduces the harmonic run: periodic linear interpolation errs by at
    /// most k_a (1 − cos(π/256)) = 7.5e-5 k_a, so the DTE statistics agree to 1e-4.
    #[test]
    fn table_sampled_from_the_harmonic_shape_reproduces_the_harmonic_run() {
        let (km, ka, n) = (3.0e8, 0.6e8, 256);
        let mut csv = String::from("phase,stiffness_n_per_m\n");
        for j in 0..n {
            let phi = j as f64 / n as f64;
            csv += &format!("{phi},{}\n", km + ka * (TAU * phi).cos());
        }
        let path = temp_csv("harmonic.csv", &csv);
        let text = EXAMPLE_TOML.replace("stiffness_mean = 3.0e8", "").replace(
            "stiffness_shape = \"harmonic\"",
            &format!(
                "stiffness_shape = \"table\"\nstiffness_table = \"{}\"",
                path.file_name().unwrap().to_str().unwrap()
            ),
        );
        let mut t: SpurPairScenario = from_toml_str(&text, "table.toml").unwrap();
        t.base_dir = Some(path.parent().unwrap().to_path_buf());
        let h = SpurPairScenario::example();
        let never = crate::integrate::Silent;
        let rt = crate::analysis::spur_pair::time(&t, &never).unwrap();
        let rh = crate::analysis::spur_pair::time(&h, &never).unwrap();
        let rel = |a: f64, b: f64| ((a - b) / b).abs();
        assert!(
            rel(rt.dte_mean, rh.dte_mean) < 1e-4,
            "{} {}",
            rt.dte_mean,
            rh.dte_mean
        );
        assert!(
            rel(rt.dte_rms_ac, rh.dte_rms_ac) < 1e-3,
            "{} {}",
            rt.dte_rms_ac,
            rh.dte_rms_ac
        );
        assert!(rel(rt.dte_peak_to_peak, rh.dte_peak_to_peak) < 1e-3);
        assert!(rel(rt.natural_frequency_hz, rh.natural_frequency_hz) < 1e-12);
        let inputs = rt.inputs.unwrap();
        assert_eq!(inputs.mesh_stiffness_mean.source, "table");
        assert!(rh.inputs.is_none());
    }

    #[test]
    fn table_errors_name_file_row_and_column() {
        let p = temp_csv("bad.csv", "phase,k\n0.0,3e8\n0.5,-1\n");
        let e = read_stiffness_table(&p).unwrap_err().to_string();
        assert!(
            e.contains("bad.csv") && e.contains("row 3, column 2"),
            "{e}"
        );
        let p = temp_csv("order.csv", "0.5,3e8\n0.25,3e8\n");
        let e = read_stiffness_table(&p).unwrap_err().to_string();
        assert!(e.contains("row 2, column 1"), "{e}");
        let p = temp_csv("text.csv", "0.0,3e8\n0.5,abc\n");
        let e = read_stiffness_table(&p).unwrap_err().to_string();
        assert!(e.contains("row 2, column 2") && e.contains("abc"), "{e}");
        // Unequal phases are resampled: a two-level table keeps its levels
        // and interpolates linearly between them, across the cycle end too.
        let p = temp_csv("steps.csv", "0.0,1e8\n0.25,3e8\n");
        let k = read_stiffness_table(&p).unwrap();
        assert_eq!(k.len(), 4096);
        assert!((k[0] - 1e8).abs() < 1e-3 && (k[1024] - 3e8).abs() < 1e-3);
        // φ = 0.625: halfway from (0.25, 3e8) to (1.0, 1e8).
        assert!((k[2560] - 2e8).abs() < 1e-3, "{}", k[2560]);
        let text = EXAMPLE_TOML.replace(
            "stiffness_shape = \"harmonic\"",
            "stiffness_shape = \"table\"",
        );
        let s: SpurPairScenario = from_toml_str(&text, "t.toml").unwrap();
        let e = s.params().unwrap_err().to_string();
        assert!(e.contains("stiffness_table"), "{e}");
    }
}
