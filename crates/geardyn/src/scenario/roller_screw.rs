//! Scenario schema of the planetary roller screw (`geardyn example roller-screw`).
//!
//! The default file [`EXAMPLE_TOML`] describes a standard five-start roller
//! screw of the ideal proportions `d_s : d_c : d_N = (n−2) : 1 : n` (n = 5
//! starts, single-start rollers), 19.5 mm screw pitch diameter, 1 mm pitch,
//! 5 mm lead, module-0.5 roller/ring gears `Z_c = 13`, `Z_N = 65` (seed §5.2).
use super::solver::SolverSection;
use super::Checker;
use crate::element::MeshStiffness;
use crate::model::roller_screw::{
    coordinate_index, ChippedTooth, InitialConditions, MeshPhasing, PittedFlank, RollerScrewParams,
    BODY_DOFS, ROLLER_DOFS,
};
use crate::stiffness::hertz::HertzPointContact;
use crate::stiffness::mesh_energy::{
    FaceWidthProfile, GearKind, GearPair, GearPairParams, GearParams,
};
use crate::stiffness::thread::{
    prs_curvatures, Linearisation as ThreadLinearisation, ThreadBody, ThreadPairParams, ThreadTooth,
};
use crate::stiffness::thread_load::{SupportSide, ThreadLoadDistribution, ThreadLoadModel};
use crate::{Error, Result};
use std::collections::BTreeMap;
use std::f64::consts::{PI, TAU};

/// The default scenario file (every analysis uses exactly this text when no
/// `--params` is given).
pub const EXAMPLE_TOML: &str = include_str!("../../../../scenarios/roller-screw.toml");

/// The whole roller-screw scenario file.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RollerScrewScenario {
    /// `[geometry]`.
    pub geometry: Geometry,
    /// `[mass]`.
    pub mass: Mass,
    /// `[support]`.
    pub support: Support,
    /// `[contact]`.
    pub contact: Contact,
    /// `[operation]`.
    pub operation: Operation,
    /// `[run]`.
    pub run: Run,
    /// `[solver]`.
    pub solver: SolverSection,
    /// `[kinematics]`.
    pub kinematics: Kinematics,
    /// `[clearance_sweep]`.
    pub clearance_sweep: ClearanceSweep,
    /// `[fault]`.
    pub fault: Fault,
    /// `[payload]` (optional): the mass the nut drives; absent, the bare nut
    /// (the seed's model).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub payload: Option<Payload>,
    /// `[thread_stiffness]` (optional): where `K_sca`, `K_Nca` come from;
    /// absent, the `[contact]` values.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thread_stiffness: Option<ThreadStiffnessSection>,
    /// `[initial]` (optional): the initial state of every time-domain
    /// analysis; absent, each analysis's own (kinematics from rest, the
    /// others from rigid-body rolling), as before.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial: Option<Initial>,
}

/// How the payload mass is read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PayloadReading {
    /// No payload: the nut alone (the seed's equations as printed).
    #[default]
    None,
    /// The axial load is the payload's weight: `m_L = |F_a| / g` with
    /// `F_a` = `operation.axial_load` (a vertical axis lifting a mass).
    Weight,
    /// `m_L` = `payload.mass`.
    Given,
}

/// `[payload]`: the load the nut drives (seed §5.1 gives only its force, 100 N).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Payload {
    /// `none`, `weight` or `given` (default `none`).
    #[serde(default)]
    pub reading: PayloadReading,
    /// Payload mass for `reading = "given"` \[kg\] (default 0).
    #[serde(default)]
    pub mass: f64,
    /// Gravity for `reading = "weight"` [m/s²] (default 9.80665, standard gravity).
    #[serde(default = "default_gravity")]
    pub gravity: f64,
}

fn default_gravity() -> f64 {
    9.80665
}

/// Where the thread stiffness of the model comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ThreadStiffnessModel {
    /// `contact.screw_thread_stiffness`, `contact.nut_thread_stiffness`.
    #[default]
    Given,
    /// The `n` engaged pairs in parallel, equal load, each pair with one
    /// pitch of both bodies in series (`ThreadStiffnessReport::roller_parallel`).
    EqualSharing,
    /// The seed's literal "series combination of all n engaged thread pairs"
    /// (`ThreadStiffnessReport::roller_series`).
    Series,
    /// The bar–spring load distribution over the engaged threads
    /// (`stiffness::thread_load`).
    LoadDistribution,
}

/// `[thread_stiffness]`: `K_sca`, `K_Nca` per roller from the thread
/// calculators of seed §4.2 at the operating load.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ThreadStiffnessSection {
    /// `given`, `equal-sharing`, `series` or `load-distribution` (default `given`).
    #[serde(default)]
    pub model: ThreadStiffnessModel,
    /// `secant` (seed §4.2: `K = F_a/δ_x`) or `tangent` (`dF/dδ`, the
    /// stiffness of small vibrations about the loaded state); default `secant`.
    #[serde(default)]
    pub linearisation: ThreadLinearisationChoice,
    /// Screw support relative to the nut's loaded end, `opposite` or `same`
    /// (load distribution only; default `opposite`).
    #[serde(default = "default_support")]
    pub support: SupportSide,
    /// Axial load the stiffness is evaluated at \[N\] (default
    /// `|operation.axial_load|`).
    #[serde(default)]
    pub load: Option<f64>,
}

/// Secant or tangent thread stiffness (file values `secant`, `tangent`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ThreadLinearisationChoice {
    /// `K = F/δ` (seed §4.2).
    #[default]
    Secant,
    /// `K = dF/dδ`.
    Tangent,
}

fn default_support() -> SupportSide {
    SupportSide::Opposite
}

/// Base state of `[initial]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum InitialBase {
    /// Static deflection, rigid-body rolling at the screw speed.
    Rolling,
    /// Static deflection, only the screw turning.
    Rest,
}

/// `[initial]`: initial state of the time-domain analyses, as a base state
/// plus offsets by coordinate name (`x_s`, …, `theta_N`, `x_c1`, …, `theta_c<n_r>`).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Initial {
    /// `rolling` or `rest`; absent, each analysis's own.
    #[serde(default)]
    pub base: Option<InitialBase>,
    /// Carrier angle at `t = 0` [deg] (default 0).
    #[serde(default)]
    pub carrier_angle_deg: f64,
    /// Offsets added to the base positions, by coordinate [m or rad].
    #[serde(default)]
    pub displacement: BTreeMap<String, f64>,
    /// Offsets added to the base velocities, by coordinate [m/s or rad/s].
    #[serde(default)]
    pub velocity: BTreeMap<String, f64>,
}

/// `[geometry]`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Geometry {
    /// Number of rollers `n_r`.
    pub rollers: usize,
    /// Screw pitch diameter [mm].
    pub screw_pitch_diameter_mm: f64,
    /// Roller pitch diameter [mm].
    pub roller_pitch_diameter_mm: f64,
    /// Nut pitch diameter [mm].
    pub nut_pitch_diameter_mm: f64,
    /// Thread pitch [mm].
    pub thread_pitch_mm: f64,
    /// Screw and nut starts (lead = starts × pitch).
    pub starts: u32,
    /// Thread profile angle β [deg].
    pub profile_angle_deg: f64,
    /// Gear module [mm].
    pub module_mm: f64,
    /// Roller gear teeth `Z_c`.
    pub roller_teeth: u32,
    /// Ring gear teeth `Z_N`.
    pub ring_teeth: u32,
    /// Pressure angle α_0 [deg].
    pub pressure_angle_deg: f64,
    /// Gear face width [mm].
    pub gear_face_width_mm: f64,
    /// Addendum coefficient h_a* [-].
    pub addendum_coefficient: f64,
    /// Dedendum coefficient h_f* [-].
    pub dedendum_coefficient: f64,
    /// Young's modulus [Pa].
    pub youngs_modulus: f64,
    /// Poisson ratio [-].
    pub poisson: f64,
    /// Engaged thread pairs per roller and contact `n` [-].
    pub engaged_threads: u32,
}

/// `[mass]` [kg], [kg·m²].
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct Mass {
    pub screw_mass: f64,
    pub screw_inertia: f64,
    pub carrier_mass: f64,
    pub carrier_inertia: f64,
    pub nut_mass: f64,
    pub nut_inertia: f64,
    pub roller_mass: f64,
    pub roller_inertia: f64,
}

/// `[support]`: bearing stiffness [N/m, N·m/rad] and damping [N·s/m, N·m·s/rad]
/// (field meanings as in [`RollerScrewParams`]).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct Support {
    pub screw_radial_stiffness: f64,
    pub screw_radial_damping: f64,
    pub screw_axial_stiffness: f64,
    pub screw_axial_damping: f64,
    pub screw_torsional_damping: f64,
    pub nut_radial_stiffness: f64,
    pub nut_radial_damping: f64,
    pub nut_torsional_stiffness: f64,
    pub nut_torsional_damping: f64,
    pub nut_axial_damping: f64,
    pub carrier_nut_stiffness: f64,
    pub carrier_nut_damping: f64,
    pub carrier_nut_torsional_damping: f64,
    pub pin_stiffness: f64,
    pub pin_damping: f64,
}

/// `[contact]`: thread pairs, gear mesh and friction.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Contact {
    /// `K_sca` [N/m].
    pub screw_thread_stiffness: f64,
    /// `C_sca` [N·s/m].
    pub screw_thread_damping: f64,
    /// `K_Nca` [N/m].
    pub nut_thread_stiffness: f64,
    /// `C_Nca` [N·s/m].
    pub nut_thread_damping: f64,
    /// `b_s` [µm].
    pub screw_half_clearance_um: f64,
    /// `b_N` [µm].
    pub nut_half_clearance_um: f64,
    /// `b_g` [µm].
    pub half_backlash_um: f64,
    /// Mesh damping ratio ζ [-].
    pub mesh_damping_ratio: f64,
    /// `physical` or `sequential`.
    pub phasing: String,
    /// `μ_sc` [-].
    pub friction_coefficient: f64,
    /// `v_ε` [m/s].
    pub friction_velocity_width: f64,
    /// `c_sc` [N·s/m].
    pub viscous_friction: f64,
}

/// `[operation]`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Operation {
    /// Screw speed [rad/s].
    pub screw_speed: f64,
    /// Axial load resisting nut travel [N] (the mean of an alternating load).
    pub axial_load: f64,
    /// Amplitude of an alternating axial load `F_1` [N] (0 when absent):
    /// `F_a(t) = axial_load + F_1 sin(2π f_L t)`.
    #[serde(default)]
    pub axial_load_amplitude: f64,
    /// Frequency of the alternating axial load `f_L` [Hz] (0 when absent).
    #[serde(default)]
    pub axial_load_frequency_hz: f64,
    /// Drive coupling stiffness [N·m/rad].
    pub drive_stiffness: f64,
    /// Drive damping [N·m·s/rad].
    pub drive_damping: f64,
}

/// `[run]`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Run {
    /// Simulated time [s].
    pub duration: f64,
    /// Transient discarded before spectra [s].
    pub settle: f64,
    /// Output sample rate [Hz].
    pub sample_rate_hz: f64,
    /// Oversampling factor before the anti-alias decimation (1 = none) [-];
    /// a file without it takes 10, the built-in example's value.
    #[serde(default = "default_oversample")]
    pub oversample: usize,
}

/// `[kinematics]` (seed §5.1).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Kinematics {
    /// Screw speed [rad/s].
    pub screw_speed: f64,
    /// Axial load [N].
    pub axial_load: f64,
    /// Viscous friction values swept [N·s/m].
    pub viscous_friction: Vec<f64>,
    /// Coulomb friction coefficient for these runs [-].
    pub friction_coefficient: f64,
    /// Simulated time [s].
    pub duration: f64,
    /// RK4 step [s].
    pub step: f64,
    /// Relative band defining settling [-].
    pub settle_band: f64,
}

/// `[clearance_sweep]` (seed §5.3).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClearanceSweep {
    /// Half clearances `b_s = b_N` [µm].
    pub half_clearances_um: Vec<f64>,
    /// Mean axial load of the reversing-load regime [N] (default 0).
    #[serde(default)]
    pub reversing_mean_load: f64,
    /// Amplitude `F_1` of the reversing-load regime [N]: the nut carries
    /// `F_a(t) = mean + F_1 sin(2π f_L t)` (the load reverses when `F_1 > |mean|`);
    /// default 100 N, the seed's load.
    #[serde(default = "default_reversing_amplitude")]
    pub reversing_load_amplitude: f64,
    /// Frequency `f_L` of the reversing load [Hz] (default 20 Hz).
    #[serde(default = "default_reversing_frequency")]
    pub reversing_load_frequency_hz: f64,
}

fn default_oversample() -> usize {
    10
}

fn default_reversing_amplitude() -> f64 {
    100.0
}

fn default_reversing_frequency() -> f64 {
    20.0
}

/// `[fault]` (seed §6 outlook: chipped tooth, pitted flank).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct Fault {
    pub chipped_roller: usize,
    pub chipped_tooth: usize,
    pub chipped_stiffness_loss: f64,
    pub pit_angle_deg: f64,
    pub pit_width_deg: f64,
    pub pit_stiffness_loss: f64,
}

impl RollerScrewScenario {
    /// The built-in default scenario.
    pub fn example() -> Self {
        super::from_toml_str(EXAMPLE_TOML, "built-in defaults")
            .expect("the built-in roller-screw scenario parses")
    }

    /// The roller–ring gear pair for the potential-energy calculator
    /// (pinion = roller end gear, external; gear = nut ring gear, internal).
    pub fn gear_pair_params(&self) -> GearPairParams {
        let g = &self.geometry;
        let gear = |teeth, kind| GearParams {
            teeth,
            kind,
            addendum_coefficient: g.addendum_coefficient,
            dedendum_coefficient: g.dedendum_coefficient,
            youngs_modulus: g.youngs_modulus,
            poisson: g.poisson,
            bore_radius: None,
        };
        GearPairParams {
            module: g.module_mm * 1e-3,
            pressure_angle: g.pressure_angle_deg.to_radians(),
            face_width: g.gear_face_width_mm * 1e-3,
            face_width_profile: FaceWidthProfile::Constant,
            pinion: gear(g.roller_teeth, GearKind::External),
            gear: gear(g.ring_teeth, GearKind::Internal),
        }
    }

    /// Tabulated mesh stiffness over one mesh cycle from the potential-energy
    /// calculator (`samples` points) [N/m].
    pub fn mesh_stiffness(&self, samples: usize) -> Result<MeshStiffness> {
        let pair = GearPair::new(self.gear_pair_params())
            .map_err(|e| Error::from(e).context("geometry: roller–ring gear pair"))?;
        let s = pair
            .mesh_stiffness_samples(samples)
            .map_err(|e| Error::from(e).context("geometry: mesh stiffness"))?;
        let values: Vec<f64> = s.iter().map(|p| p.1).collect();
        MeshStiffness::tabulated(values)
    }

    /// The two thread pairs for the thread-stiffness calculator (seed §4.2):
    /// `(screw–roller, roller–nut)`. Tooth sections are proportioned from the
    /// pitch p (root 0.6 p, at contact 0.35 p, load height 0.25 p, loaded over
    /// a full turn 2πr); bodies are the root-circle cross sections (screw
    /// solid, roller solid, nut ring 3 mm thick). These proportions are a
    /// choice, not the seed's.
    pub fn thread_pairs(&self) -> Result<(ThreadPairParams, ThreadPairParams)> {
        let g = &self.geometry;
        let p = g.thread_pitch_mm * 1e-3;
        let (rs, rc, rn) = (
            0.5e-3 * g.screw_pitch_diameter_mm,
            0.5e-3 * g.roller_pitch_diameter_mm,
            0.5e-3 * g.nut_pitch_diameter_mm,
        );
        let beta = g.profile_angle_deg.to_radians();
        let lead = g.starts as f64 * p;
        let body = |area: f64, r: f64| ThreadBody {
            youngs_modulus: g.youngs_modulus,
            poisson: g.poisson,
            section_area: area,
            tooth: ThreadTooth {
                root_thickness: 0.6 * p,
                contact_thickness: 0.35 * p,
                load_height: 0.25 * p,
                effective_width: TAU * r,
            },
        };
        let pair = |internal: bool| -> Result<ThreadPairParams> {
            let rb = if internal { rn } else { rs };
            let (r11, r12, r21, r22) = prs_curvatures(beta, rb, rc, internal);
            let contact = HertzPointContact::new(
                r11,
                r12,
                r21,
                r22,
                g.youngs_modulus,
                g.poisson,
                g.youngs_modulus,
                g.poisson,
            )
            .map_err(|e| Error::from(e).context("geometry: thread contact"))?;
            let area_1 = if internal {
                PI * ((rn + 3e-3).powi(2) - (rn + 0.3 * p).powi(2))
            } else {
                PI * (rs - 0.3 * p).powi(2)
            };
            Ok(ThreadPairParams {
                profile_angle: beta,
                lead_angle: (lead / (TAU * rb)).atan(),
                pitch: p,
                engaged_threads: g.engaged_threads.max(1),
                rollers: g.rollers.max(1) as u32,
                contact,
                body_1: body(area_1, rb),
                body_2: body(PI * (rc - 0.3 * p).powi(2), rc),
                linearisation: ThreadLinearisation::Secant,
            })
        };
        Ok((pair(false)?, pair(true)?))
    }

    /// The bar–spring load-distribution model of one roller's threads
    /// ([`thread_pairs`](Self::thread_pairs) with the support side of
    /// `[thread_stiffness]`, default `opposite`).
    pub fn thread_load_model(&self) -> Result<ThreadLoadModel> {
        let (screw_pair, nut_pair) = self.thread_pairs()?;
        Ok(ThreadLoadModel {
            screw_pair,
            nut_pair,
            support: self
                .thread_stiffness
                .as_ref()
                .map_or(SupportSide::Opposite, |t| t.support),
        })
    }

    /// Axial load the thread stiffness is evaluated at \[N\]:
    /// `thread_stiffness.load`, else `|operation.axial_load|` (at least 1 N).
    pub fn thread_stiffness_load(&self) -> f64 {
        self.thread_stiffness
            .as_ref()
            .and_then(|t| t.load)
            .unwrap_or(self.operation.axial_load.abs())
            .max(1.0)
    }

    /// The load distribution of one roller at
    /// [`thread_stiffness_load`](Self::thread_stiffness_load).
    pub fn thread_load_distribution(&self) -> Result<ThreadLoadDistribution> {
        self.thread_load_model()?
            .distribution(self.thread_stiffness_load())
            .map_err(|e| Error::from(e).context("thread_stiffness: load distribution"))
    }

    /// Thread stiffness per roller `(K_sca, K_Nca)` [N/m] of the model, as
    /// `[thread_stiffness] model` says (absent or `given`: the `[contact]` values).
    pub fn thread_stiffness_per_roller(&self) -> Result<(f64, f64)> {
        let c = &self.contact;
        let Some(t) = &self.thread_stiffness else {
            return Ok((c.screw_thread_stiffness, c.nut_thread_stiffness));
        };
        if let Some(load) = t.load {
            Checker::new()
                .positive("thread_stiffness.load", load, "N")
                .finish()?;
        }
        let tangent = t.linearisation == ThreadLinearisationChoice::Tangent;
        let load = self.thread_stiffness_load();
        let report = |series: bool| -> Result<(f64, f64)> {
            let (mut sp, mut np) = self.thread_pairs()?;
            let lin = if tangent {
                ThreadLinearisation::Tangent
            } else {
                ThreadLinearisation::Secant
            };
            sp.linearisation = lin;
            np.linearisation = lin;
            let err = |e| Error::from(e).context("thread_stiffness");
            let (a, b) = (
                sp.stiffness(load).map_err(err)?,
                np.stiffness(load).map_err(err)?,
            );
            Ok(if series {
                (a.roller_series, b.roller_series)
            } else {
                (a.roller_parallel, b.roller_parallel)
            })
        };
        match t.model {
            ThreadStiffnessModel::Given => Ok((c.screw_thread_stiffness, c.nut_thread_stiffness)),
            ThreadStiffnessModel::EqualSharing => report(false),
            ThreadStiffnessModel::Series => report(true),
            ThreadStiffnessModel::LoadDistribution => {
                let d = self.thread_load_distribution()?;
                Ok(if tangent {
                    (d.screw_side_tangent, d.nut_side_tangent)
                } else {
                    (d.screw_side_secant, d.nut_side_secant)
                })
            }
        }
    }

    /// Payload mass `m_L` \[kg\] of `[payload]` (0 when absent or `none`).
    pub fn payload_mass(&self) -> Result<f64> {
        let Some(p) = &self.payload else {
            return Ok(0.0);
        };
        Checker::new()
            .non_negative("payload.mass", p.mass, "kg")
            .positive("payload.gravity", p.gravity, "m/s²")
            .finish()?;
        Ok(match p.reading {
            PayloadReading::None => 0.0,
            PayloadReading::Weight => self.operation.axial_load.abs() / p.gravity,
            PayloadReading::Given => p.mass,
        })
    }

    /// The `[initial]` table as model initial conditions (`None` when absent);
    /// coordinate names are checked against the `n_r` rollers of `[geometry]`.
    pub fn initial_conditions(&self) -> Result<Option<InitialConditions>> {
        let Some(i) = &self.initial else {
            return Ok(None);
        };
        let n = self.geometry.rollers;
        let resolve = |table: &BTreeMap<String, f64>, what: &str| -> Result<Vec<(usize, f64)>> {
            table
                .iter()
                .map(|(name, v)| {
                    let field = format!("initial.{what}.{name}");
                    let idx = coordinate_index(name, n).ok_or_else(|| Error::Unsupported {
                        field: field.clone(),
                        value: name.clone(),
                        expected: format!(
                            "a coordinate of the {n}-roller screw: x_s, y_s, z_s, theta_s, x_p, y_p, theta_p, x_N, y_N, z_N, theta_N, x_c1 … theta_c{n} ({} in all)",
                            BODY_DOFS + ROLLER_DOFS * n
                        ),
                    })?;
                    Checker::new().finite(&field, *v, "m or rad (SI)").finish()?;
                    Ok((idx, *v))
                })
                .collect()
        };
        Checker::new()
            .finite("initial.carrier_angle_deg", i.carrier_angle_deg, "deg")
            .finish()?;
        Ok(Some(InitialConditions {
            rolling: i.base.map(|b| b == InitialBase::Rolling),
            carrier_angle: i.carrier_angle_deg.to_radians(),
            displacement: resolve(&i.displacement, "displacement")?,
            velocity: resolve(&i.velocity, "velocity")?,
        }))
    }

    /// Checks that the pitch diameters agree with the gears and with each
    /// other (no pitch mismatch, Jones & Velinsky: a mismatch makes the
    /// rollers slip on the nut and migrate axially, and the model's rigid-body
    /// ratio, which uses both circles, would disagree with the simulated one):
    /// ```text
    /// d_c = m Z_c,   d_N = m Z_N,   d_N = d_s + 2 d_c          (relative tolerance 1e-6)
    /// ```
    pub fn check_pitch_diameters(&self) -> Result<()> {
        let g = &self.geometry;
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-6 * b.abs().max(1e-12);
        let mzc = g.module_mm * g.roller_teeth as f64;
        let mzn = g.module_mm * g.ring_teeth as f64;
        let nut = g.screw_pitch_diameter_mm + 2.0 * g.roller_pitch_diameter_mm;
        Checker::new()
            .require(
                close(g.roller_pitch_diameter_mm, mzc),
                "geometry.roller_pitch_diameter_mm",
                g.roller_pitch_diameter_mm,
                "mm",
                &format!(
                    "= module_mm × roller_teeth = {} × {} = {} mm (the roller's thread and gear pitch circles must coincide)",
                    g.module_mm, g.roller_teeth, mzc
                ),
            )
            .require(
                close(g.nut_pitch_diameter_mm, mzn),
                "geometry.nut_pitch_diameter_mm",
                g.nut_pitch_diameter_mm,
                "mm",
                &format!(
                    "= module_mm × ring_teeth = {} × {} = {} mm (the nut's thread and ring-gear pitch circles must coincide)",
                    g.module_mm, g.ring_teeth, mzn
                ),
            )
            .require(
                close(g.nut_pitch_diameter_mm, nut),
                "geometry.nut_pitch_diameter_mm",
                g.nut_pitch_diameter_mm,
                "mm",
                &format!(
                    "= screw_pitch_diameter_mm + 2 roller_pitch_diameter_mm = {} mm (the roller touches screw and nut on one diameter)",
                    nut
                ),
            )
            .finish()
    }

    /// SI model parameters.
    pub fn params(&self) -> Result<RollerScrewParams> {
        let g = &self.geometry;
        let m = &self.mass;
        let s = &self.support;
        let c = &self.contact;
        let o = &self.operation;
        // Bounds far beyond any roller screw, so that a finite value in the
        // file cannot overflow in SI or make the tooth geometry degenerate
        // before it is checked by name (issue 14).
        let mut bounds = Checker::new();
        bounds
            .require(
                (1..=64).contains(&g.rollers),
                "geometry.rollers",
                g.rollers as f64,
                "",
                "in [1, 64]",
            )
            .within(
                "geometry.thread_pitch_mm",
                g.thread_pitch_mm,
                "mm",
                0.01,
                100.0,
            )
            .within(
                "kinematics.duration",
                self.kinematics.duration,
                "s",
                0.0,
                1e4,
            )
            .within("run.duration", self.run.duration, "s", 0.0, 1e4)
            .within(
                "run.sample_rate_hz",
                self.run.sample_rate_hz,
                "Hz",
                1.0,
                1e9,
            );
        for (name, v) in [
            ("screw_mass", m.screw_mass),
            ("screw_inertia", m.screw_inertia),
            ("carrier_mass", m.carrier_mass),
            ("carrier_inertia", m.carrier_inertia),
            ("nut_mass", m.nut_mass),
            ("nut_inertia", m.nut_inertia),
            ("roller_mass", m.roller_mass),
            ("roller_inertia", m.roller_inertia),
        ] {
            bounds.within(
                &format!("mass.{name}"),
                v,
                if name.ends_with("mass") {
                    "kg"
                } else {
                    "kg·m²"
                },
                0.0,
                1e6,
            );
        }
        bounds.finish()?;
        Checker::new()
            .within(
                "geometry.screw_pitch_diameter_mm",
                g.screw_pitch_diameter_mm,
                "mm",
                0.1,
                1e4,
            )
            .within(
                "geometry.roller_pitch_diameter_mm",
                g.roller_pitch_diameter_mm,
                "mm",
                0.1,
                1e4,
            )
            .within(
                "geometry.nut_pitch_diameter_mm",
                g.nut_pitch_diameter_mm,
                "mm",
                0.1,
                1e4,
            )
            .within("geometry.module_mm", g.module_mm, "mm", 0.01, 100.0)
            .within(
                "geometry.gear_face_width_mm",
                g.gear_face_width_mm,
                "mm",
                0.01,
                1e4,
            )
            .within(
                "geometry.addendum_coefficient",
                g.addendum_coefficient,
                "",
                0.3,
                1.5,
            )
            .within(
                "geometry.dedendum_coefficient",
                g.dedendum_coefficient,
                "",
                0.5,
                2.0,
            )
            .require(
                (5..=10_000).contains(&g.roller_teeth),
                "geometry.roller_teeth",
                g.roller_teeth as f64,
                "",
                "in [5, 10000]",
            )
            .require(
                (5..=10_000).contains(&g.ring_teeth),
                "geometry.ring_teeth",
                g.ring_teeth as f64,
                "",
                "in [5, 10000]",
            )
            .finish()?;
        Checker::new()
            .positive(
                "geometry.screw_pitch_diameter_mm",
                g.screw_pitch_diameter_mm,
                "mm",
            )
            .positive(
                "geometry.roller_pitch_diameter_mm",
                g.roller_pitch_diameter_mm,
                "mm",
            )
            .positive(
                "geometry.nut_pitch_diameter_mm",
                g.nut_pitch_diameter_mm,
                "mm",
            )
            .positive("geometry.thread_pitch_mm", g.thread_pitch_mm, "mm")
            .require(
                g.starts >= 1,
                "geometry.starts",
                g.starts as f64,
                "",
                ">= 1",
            )
            .within(
                "geometry.profile_angle_deg",
                g.profile_angle_deg,
                "deg",
                30.0,
                150.0,
            )
            .positive("geometry.module_mm", g.module_mm, "mm")
            .within(
                "geometry.pressure_angle_deg",
                g.pressure_angle_deg,
                "deg",
                10.0,
                35.0,
            )
            .positive("geometry.gear_face_width_mm", g.gear_face_width_mm, "mm")
            .non_negative(
                "contact.screw_half_clearance_um",
                c.screw_half_clearance_um,
                "µm",
            )
            .non_negative(
                "contact.nut_half_clearance_um",
                c.nut_half_clearance_um,
                "µm",
            )
            .non_negative("contact.half_backlash_um", c.half_backlash_um, "µm")
            .finite("operation.screw_speed", o.screw_speed, "rad/s")
            .finite("operation.axial_load", o.axial_load, "N")
            .alternating(
                "operation.axial_load_amplitude",
                o.axial_load_amplitude,
                "operation.axial_load_frequency_hz",
                o.axial_load_frequency_hz,
            )
            .within(
                "contact.mesh_damping_ratio",
                c.mesh_damping_ratio,
                "",
                0.0,
                1.0,
            )
            .require(
                c.phasing == "physical" || c.phasing == "sequential",
                "contact.phasing",
                f64::NAN,
                "",
                "\"physical\" or \"sequential\"",
            )
            .finish()?;
        self.check_pitch_diameters()?;
        let payload_mass = self.payload_mass()?;
        let (screw_thread_stiffness, nut_thread_stiffness) = self.thread_stiffness_per_roller()?;
        let rs = 0.5e-3 * g.screw_pitch_diameter_mm;
        let rc = 0.5e-3 * g.roller_pitch_diameter_mm;
        let rn = 0.5e-3 * g.nut_pitch_diameter_mm;
        let lead = g.starts as f64 * g.thread_pitch_mm * 1e-3;
        let a0 = g.pressure_angle_deg.to_radians();
        let rcb = 0.5e-3 * g.module_mm * g.roller_teeth as f64 * a0.cos();
        let rnb = 0.5e-3 * g.module_mm * g.ring_teeth as f64 * a0.cos();
        let mesh_stiffness = self.mesh_stiffness(96)?;
        let m_e = m.roller_inertia / (rcb * rcb);
        let mesh_damping = 2.0 * c.mesh_damping_ratio * (mesh_stiffness.mean() * m_e).sqrt();
        Ok(RollerScrewParams {
            rollers: g.rollers,
            screw_radius: rs,
            roller_radius: rc,
            nut_radius: rn,
            carrier_radius: rs + rc,
            lead,
            profile_angle: g.profile_angle_deg.to_radians(),
            screw_lead_angle: (lead / (TAU * rs)).atan(),
            nut_lead_angle: (lead / (TAU * rn)).atan(),
            pressure_angle: a0,
            roller_teeth: g.roller_teeth,
            ring_teeth: g.ring_teeth,
            roller_base_radius: rcb,
            ring_base_radius: rnb,
            screw_mass: m.screw_mass,
            screw_inertia: m.screw_inertia,
            carrier_mass: m.carrier_mass,
            carrier_inertia: m.carrier_inertia,
            nut_mass: m.nut_mass,
            nut_inertia: m.nut_inertia,
            payload_mass,
            roller_mass: m.roller_mass,
            roller_inertia: m.roller_inertia,
            screw_radial_stiffness: s.screw_radial_stiffness,
            screw_radial_damping: s.screw_radial_damping,
            screw_axial_stiffness: s.screw_axial_stiffness,
            screw_axial_damping: s.screw_axial_damping,
            screw_torsional_damping: s.screw_torsional_damping,
            nut_radial_stiffness: s.nut_radial_stiffness,
            nut_radial_damping: s.nut_radial_damping,
            nut_torsional_stiffness: s.nut_torsional_stiffness,
            nut_torsional_damping: s.nut_torsional_damping,
            nut_axial_damping: s.nut_axial_damping,
            carrier_nut_stiffness: s.carrier_nut_stiffness,
            carrier_nut_damping: s.carrier_nut_damping,
            carrier_nut_torsional_damping: s.carrier_nut_torsional_damping,
            pin_stiffness: s.pin_stiffness,
            pin_damping: s.pin_damping,
            screw_thread_stiffness,
            screw_thread_damping: c.screw_thread_damping,
            screw_half_clearance: c.screw_half_clearance_um * 1e-6,
            nut_thread_stiffness,
            nut_thread_damping: c.nut_thread_damping,
            nut_half_clearance: c.nut_half_clearance_um * 1e-6,
            mesh_stiffness,
            mesh_damping,
            half_backlash: c.half_backlash_um * 1e-6,
            phasing: if c.phasing == "physical" {
                MeshPhasing::Physical
            } else {
                MeshPhasing::Sequential
            },
            friction_coefficient: c.friction_coefficient,
            friction_velocity_width: c.friction_velocity_width,
            viscous_friction: c.viscous_friction,
            axial_load: o.axial_load,
            axial_load_amplitude: o.axial_load_amplitude,
            axial_load_frequency: o.axial_load_frequency_hz,
            screw_speed: o.screw_speed,
            drive_stiffness: o.drive_stiffness,
            drive_damping: o.drive_damping,
            chipped_tooth: None,
            pitted_flank: None,
        })
    }

    /// The chipped-tooth fault of `[fault]`.
    pub fn chipped_tooth(&self) -> ChippedTooth {
        ChippedTooth {
            roller: self.fault.chipped_roller,
            tooth: self.fault.chipped_tooth,
            stiffness_loss: self.fault.chipped_stiffness_loss,
        }
    }

    /// The pitted-flank fault of `[fault]`.
    pub fn pitted_flank(&self) -> PittedFlank {
        PittedFlank {
            angle: self.fault.pit_angle_deg * PI / 180.0,
            width: self.fault.pit_width_deg * PI / 180.0,
            stiffness_loss: self.fault.pit_stiffness_loss,
        }
    }

    /// Parameters of the reversing-load regime of the clearance sweep: the
    /// `[operation]` parameters with `F_a(t) = reversing_mean_load +
    /// reversing_load_amplitude · sin(2π reversing_load_frequency_hz t)`.
    pub fn reversing_load_params(&self) -> Result<RollerScrewParams> {
        let mut p = self.params()?;
        let c = &self.clearance_sweep;
        p.axial_load = c.reversing_mean_load;
        p.axial_load_amplitude = c.reversing_load_amplitude;
        p.axial_load_frequency = c.reversing_load_frequency_hz;
        p.validate()?;
        Ok(p)
    }

    /// Checks the run, kinematics and sweep sections.
    pub fn validate_run(&self) -> Result<()> {
        let r = &self.run;
        let k = &self.kinematics;
        let mut c = Checker::new();
        c.positive("run.duration", r.duration, "s")
            .non_negative("run.settle", r.settle, "s")
            .require(
                r.settle < r.duration,
                "run.settle",
                r.settle,
                "s",
                "< run.duration",
            )
            .positive("run.sample_rate_hz", r.sample_rate_hz, "Hz")
            .within("run.oversample", r.oversample as f64, "", 1.0, 1000.0)
            .positive("kinematics.screw_speed", k.screw_speed, "rad/s")
            .finite("kinematics.axial_load", k.axial_load, "N")
            .non_negative(
                "kinematics.friction_coefficient",
                k.friction_coefficient,
                "",
            )
            .positive("kinematics.duration", k.duration, "s")
            .positive("kinematics.step", k.step, "s")
            .within("kinematics.settle_band", k.settle_band, "", 1e-6, 1.0)
            .require(
                !self.clearance_sweep.half_clearances_um.is_empty(),
                "clearance_sweep.half_clearances_um",
                0.0,
                "µm",
                "at least one value",
            );
        for (i, v) in k.viscous_friction.iter().enumerate() {
            c.non_negative(&format!("kinematics.viscous_friction[{i}]"), *v, "N·s/m");
        }
        let cs = &self.clearance_sweep;
        c.finite(
            "clearance_sweep.reversing_mean_load",
            cs.reversing_mean_load,
            "N",
        )
        .alternating(
            "clearance_sweep.reversing_load_amplitude",
            cs.reversing_load_amplitude,
            "clearance_sweep.reversing_load_frequency_hz",
            cs.reversing_load_frequency_hz,
        )
        .within(
            "clearance_sweep.reversing_load_frequency_hz",
            cs.reversing_load_frequency_hz,
            "Hz",
            0.0,
            0.5 * r.sample_rate_hz,
        );
        for (i, v) in self.clearance_sweep.half_clearances_um.iter().enumerate() {
            c.non_negative(
                &format!("clearance_sweep.half_clearances_um[{i}]"),
                *v,
                "µm",
            );
        }
        c.finish()?;
        self.initial_conditions().map(|_| ())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::from_toml_str;

    /// A file written before `run.oversample` and the reversing-load fields
    /// existed still parses, and takes the built-in example's values.
    #[test]
    fn fields_added_later_default_to_the_example() {
        let old: String = EXAMPLE_TOML
            .lines()
            .filter(|l| !l.starts_with("oversample") && !l.starts_with("reversing_"))
            .map(|l| format!("{l}\n"))
            .collect();
        assert!(!old.contains("oversample ="));
        let s: RollerScrewScenario = from_toml_str(&old, "old.toml").unwrap();
        let e = RollerScrewScenario::example();
        assert_eq!(s.run, e.run);
        assert_eq!(s.clearance_sweep, e.clearance_sweep);
    }

    /// An alternating load without a frequency would silently be constant
    /// (`sin 0 = 0`): it is an error naming the field.
    #[test]
    fn alternating_load_needs_a_frequency() {
        let mut s = RollerScrewScenario::example();
        s.operation.axial_load_amplitude = 50.0;
        s.operation.axial_load_frequency_hz = 0.0;
        let e = s.params().unwrap_err().to_string();
        assert!(e.contains("operation.axial_load_frequency_hz"), "{e}");
        s.operation.axial_load_frequency_hz = 10.0;
        assert!(s.params().is_ok());
        let mut s = RollerScrewScenario::example();
        s.clearance_sweep.reversing_load_frequency_hz = 0.0;
        let e = s.validate_run().unwrap_err().to_string();
        assert!(
            e.contains("clearance_sweep.reversing_load_frequency_hz"),
            "{e}"
        );
    }

    /// Issue 13 item 11: a pitch diameter that disagrees with module × teeth
    /// (7 mm against 0.5 mm × 13 = 6.5 mm) is refused, naming the field, its
    /// value and the one it must have; so is a nut circle off d_s + 2 d_c.
    #[test]
    fn pitch_diameters_must_agree_with_module_times_teeth() {
        let mut s = RollerScrewScenario::example();
        s.geometry.roller_pitch_diameter_mm = 7.0;
        let e = s.params().unwrap_err().to_string();
        assert!(e.contains("geometry.roller_pitch_diameter_mm"), "{e}");
        assert!(e.contains('7') && e.contains("6.5 mm"), "{e}");
        let mut s = RollerScrewScenario::example();
        s.geometry.ring_teeth = 64;
        let e = s.params().unwrap_err().to_string();
        assert!(e.contains("geometry.nut_pitch_diameter_mm"), "{e}");
        assert!(e.contains("32 mm"), "{e}");
        let mut s = RollerScrewScenario::example();
        s.geometry.screw_pitch_diameter_mm = 20.0;
        let e = s.params().unwrap_err().to_string();
        assert!(e.contains("geometry.nut_pitch_diameter_mm"), "{e}");
        assert!(e.contains("33 mm"), "{e}");
        assert!(RollerScrewScenario::example().params().is_ok());
    }

    /// `[payload]`: the weight reading is `|F_a|/g` (100 N / 9.80665 m/s² =
    /// 10.197 kg), on `z_N` only; bad values name their field.
    #[test]
    fn payload_readings() {
        let mut s = RollerScrewScenario::example();
        assert_eq!(s.params().unwrap().payload_mass, 0.0);
        let text = format!("{EXAMPLE_TOML}\n[payload]\nreading = \"weight\"\n");
        s = from_toml_str(&text, "t.toml").unwrap();
        let m = s.params().unwrap().payload_mass;
        assert!((m - 100.0 / 9.80665).abs() < 1e-12, "{m}");
        let text = format!("{EXAMPLE_TOML}\n[payload]\nreading = \"given\"\nmass = -1.0\n");
        s = from_toml_str(&text, "t.toml").unwrap();
        let e = s.params().unwrap_err().to_string();
        assert!(e.contains("payload.mass"), "{e}");
    }

    /// `[initial]` names coordinates; an unknown one is refused with the list.
    #[test]
    fn initial_conditions_by_coordinate_name() {
        let text = format!(
            "{EXAMPLE_TOML}\n[initial]\nbase = \"rest\"\ndisplacement = {{ z_N = 1e-6, theta_c5 = 0.01 }}\n"
        );
        let s: RollerScrewScenario = from_toml_str(&text, "t.toml").unwrap();
        let ic = s.initial_conditions().unwrap().unwrap();
        assert_eq!(ic.rolling, Some(false));
        // BTreeMap order: theta_c5 before z_N.
        assert_eq!(
            ic.displacement,
            vec![(BODY_DOFS + 4 * ROLLER_DOFS + 3, 0.01), (9, 1e-6)]
        );
        let text = format!("{EXAMPLE_TOML}\n[initial]\nvelocity = {{ z_c6 = 1.0 }}\n");
        let s: RollerScrewScenario = from_toml_str(&text, "t.toml").unwrap();
        let e = s.validate_run().unwrap_err().to_string();
        assert!(e.contains("initial.velocity.z_c6"), "{e}");
    }
}
