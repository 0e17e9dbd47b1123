//! Analyses of the planetary roller screw of seed 002 (`geardyn roller-screw ...`,
//! `geardyn mesh-stiffness`).
use crate::integrate::Method;
use crate::model::roller_screw::analysis::{
    self, clearance_table, ClearanceCase, KinematicsResult, KinematicsSettings, RunSettings,
    ScrewModes, Signature, VibrationResult,
};
use crate::model::roller_screw::RollerScrew;
use crate::scenario::roller_screw::{
    Payload, PayloadReading, RollerScrewScenario, ThreadLinearisationChoice, ThreadStiffnessModel,
    ThreadStiffnessSection,
};
use crate::stiffness::mesh_energy::GearPair;
use crate::stiffness::thread::ThreadStiffnessReport;
use crate::stiffness::thread_load::SupportSide;
use crate::stiffness::thread_load::ThreadLoadDistribution;
use crate::table::{columns, Table, Tables};
use crate::{Error, Result};

/// The `[solver]` method (fixed-step default 1 µs). Newmark is refused: the
/// roller screw's thread forces switch too fast for its Newton loop.
pub fn method(s: &RollerScrewScenario) -> Result<Method> {
    let m = s.solver.resolve(1e-6)?;
    if let Method::Newmark(_) = m {
        return Err(Error::Unsupported {
            field: "solver.method".into(),
            value: "newmark".into(),
            expected: "rk4, euler or dopri for the roller screw".into(),
        });
    }
    Ok(m)
}

/// `[run]` and `[solver]` as run settings.
pub fn run_settings(s: &RollerScrewScenario) -> Result<RunSettings> {
    s.validate_run()?;
    Ok(RunSettings {
        duration: s.run.duration,
        settle: s.run.settle,
        sample_rate_hz: s.run.sample_rate_hz,
        oversample: s.run.oversample,
        method: method(s)?,
        initial: s.initial_conditions()?,
    })
}

/// The model of the scenario.
pub fn model(s: &RollerScrewScenario) -> Result<RollerScrew> {
    RollerScrew::new(s.params()?)
}

/// Natural modes of the loaded screw with every flank in contact.
pub fn modes(s: &RollerScrewScenario) -> Result<ScrewModes> {
    s.validate_run()?;
    analysis::modes(&model(s)?)
}

impl Tables for ScrewModes {
    fn tables(&self) -> Vec<(String, Table)> {
        let m = &self.damped;
        vec![(
            "modes".into(),
            columns(vec![
                ("frequency_hz", m.iter().map(|x| x.frequency_hz).collect()),
                (
                    "damped_frequency_hz",
                    m.iter().map(|x| x.damped_frequency_hz).collect(),
                ),
                ("damping_ratio", m.iter().map(|x| x.damping_ratio).collect()),
                (
                    "axial_fraction",
                    m.iter().map(|x| x.axial_fraction).collect(),
                ),
                (
                    "torsional_fraction",
                    m.iter().map(|x| x.torsional_fraction).collect(),
                ),
            ]),
        )]
    }
}

/// Carrier/screw velocity ratio from rest (seed §5.1), one run per viscous friction.
pub fn kinematics(s: &RollerScrewScenario) -> Result<KinematicsResult> {
    s.validate_run()?;
    let k = &s.kinematics;
    let settings = KinematicsSettings {
        screw_speed: k.screw_speed,
        axial_load: k.axial_load,
        coulomb: k.friction_coefficient,
        viscous: k.viscous_friction.clone(),
        duration: k.duration,
        method: method(s)?.with_step(k.step),
        band: k.settle_band,
        initial: s.initial_conditions()?,
    };
    analysis::kinematics(&s.params()?, &settings)
}

/// Nut accelerations and their spectra at the operating speed (seed §5.2).
pub fn vibration(s: &RollerScrewScenario) -> Result<VibrationResult> {
    analysis::vibration(&model(s)?, &run_settings(s)?)
}

/// One load regime of the clearance sweep.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LoadRegime {
    /// Mean axial load \[N\].
    pub mean: f64,
    /// Amplitude of the alternating part \[N\].
    pub amplitude: f64,
    /// Its frequency [Hz].
    pub frequency_hz: f64,
    /// One case per half clearance.
    pub cases: Vec<ClearanceCase>,
}

/// The clearance sweep under the steady load and under a reversing load (seed §5.3).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ClearanceSweepResult {
    /// The steady load of the seed's table.
    pub steady: LoadRegime,
    /// The reversing load (`[clearance_sweep] reversing_*`).
    pub reversing: LoadRegime,
}

impl Tables for ClearanceSweepResult {
    fn tables(&self) -> Vec<(String, Table)> {
        vec![
            (
                "clearance_sweep".into(),
                clearance_table(&self.steady.cases),
            ),
            (
                "clearance_sweep_reversing".into(),
                clearance_table(&self.reversing.cases),
            ),
        ]
    }
}

/// Dominant axial frequency and acceleration range per thread half clearance,
/// under the steady and the reversing load, cases in parallel.
pub fn clearance_sweep(s: &RollerScrewScenario) -> Result<ClearanceSweepResult> {
    let params = s.params()?;
    let reversing = s.reversing_load_params()?;
    let set = run_settings(s)?;
    let b = &s.clearance_sweep.half_clearances_um;
    let regime = |p: &crate::model::roller_screw::RollerScrewParams| -> Result<LoadRegime> {
        Ok(LoadRegime {
            mean: p.axial_load,
            amplitude: p.axial_load_amplitude,
            frequency_hz: p.axial_load_frequency,
            cases: analysis::clearance_sweep(p, b, &set)?,
        })
    };
    Ok(ClearanceSweepResult {
        steady: regime(&params)?,
        reversing: regime(&reversing)?,
    })
}

/// Healthy, chipped-tooth and pitted-flank signatures.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FaultResult {
    /// Healthy, chipped roller tooth, pitted screw flank.
    pub conditions: Vec<Signature>,
}

/// File-name tags of the three conditions.
pub const FAULT_TAGS: [&str; 3] = ["healthy", "chipped", "pitted"];

impl Tables for FaultResult {
    fn tables(&self) -> Vec<(String, Table)> {
        self.conditions
            .iter()
            .zip(FAULT_TAGS)
            .flat_map(|(c, tag)| c.vibration.tables_with_prefix(&format!("{tag}_")))
            .collect()
    }
}

/// Chipped roller-gear tooth and pitted screw flank against the healthy screw.
pub fn fault(s: &RollerScrewScenario) -> Result<FaultResult> {
    let conditions = analysis::fault_signatures(
        &s.params()?,
        s.chipped_tooth(),
        s.pitted_flank(),
        &run_settings(s)?,
    )?;
    Ok(FaultResult { conditions })
}

/// Thread stiffness of the model, per roller [N/m].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ModelThreadStiffness {
    /// Screw–roller pair.
    pub screw_roller: f64,
    /// Roller–nut pair.
    pub roller_nut: f64,
}

/// Potential-energy mesh stiffness of the roller–ring gear pair and the
/// Hertzian thread-pair stiffness (seed §4).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MeshStiffnessResult {
    /// The gear pair, in words.
    pub gear_pair: String,
    /// Transverse contact ratio [-].
    pub contact_ratio: f64,
    /// Largest meshing stiffness over a cycle [N/m].
    pub mesh_stiffness_max: f64,
    /// Smallest [N/m].
    pub mesh_stiffness_min: f64,
    /// Mean [N/m].
    pub mesh_stiffness_mean: f64,
    /// Mesh frequency at the set-point speed [Hz].
    pub mesh_frequency_hz: f64,
    /// Axial load the thread stiffness is evaluated at \[N\].
    pub thread_load: f64,
    /// Screw–roller thread pair (seed §4.2).
    pub screw_roller_thread: ThreadStiffnessReport,
    /// Roller–nut thread pair.
    pub roller_nut_thread: ThreadStiffnessReport,
    /// Load distribution over the engaged threads of one roller (bar–spring
    /// model, `stiffness::thread_load`) at `thread_load`, with its secant and
    /// tangent per-roller stiffness.
    pub thread_load_distribution: ThreadLoadDistribution,
    /// What the model uses (`[thread_stiffness]`, else `[contact]`).
    pub model_thread_stiffness_per_roller: ModelThreadStiffness,
    /// Stiffness over one mesh cycle: `roller_angle_rad`, `time_s`, `mesh_stiffness` [N/m].
    #[serde(skip)]
    pub cycle: Table,
}

impl Tables for MeshStiffnessResult {
    fn tables(&self) -> Vec<(String, Table)> {
        let d = &self.thread_load_distribution;
        vec![
            ("mesh_stiffness".into(), self.cycle.clone()),
            (
                "thread_load_distribution".into(),
                columns(vec![
                    (
                        "station",
                        (0..d.screw_thread_loads.len()).map(|j| j as f64).collect(),
                    ),
                    ("screw_thread_load", d.screw_thread_loads.clone()),
                    ("nut_thread_load", d.nut_thread_loads.clone()),
                ]),
            ),
        ]
    }
}

/// The roller–ring pair's potential-energy mesh stiffness over a cycle (360
/// points) and the thread-pair stiffness at the operating load.
pub fn mesh_stiffness(s: &RollerScrewScenario) -> Result<MeshStiffnessResult> {
    s.validate_run()?;
    let pair = GearPair::new(s.gear_pair_params())
        .map_err(|e| Error::from(e).context("geometry: roller–ring gear pair"))?;
    let samples = pair.mesh_stiffness_samples(360)?;
    let sum = pair.mesh_summary(360)?;
    let params = s.params()?;
    let fm = params.mesh_frequency_hz();
    let period = std::f64::consts::TAU / s.geometry.roller_teeth as f64;
    let angle: Vec<f64> = samples.iter().map(|p| p.0).collect();
    let time: Vec<f64> = angle.iter().map(|a| a / period / fm).collect();
    let k: Vec<f64> = samples.iter().map(|p| p.1).collect();
    let (screw_pair, nut_pair) = s.thread_pairs()?;
    let load = s.thread_stiffness_load();
    let thread = |p: &crate::stiffness::thread::ThreadPairParams| {
        p.stiffness(load)
            .map_err(|e| Error::from(e).context("thread stiffness"))
    };
    Ok(MeshStiffnessResult {
        gear_pair: format!(
            "roller Z_c = {} (external) / ring Z_N = {} (internal), m = {} mm",
            s.geometry.roller_teeth, s.geometry.ring_teeth, s.geometry.module_mm
        ),
        contact_ratio: sum.contact_ratio,
        mesh_stiffness_max: sum.max,
        mesh_stiffness_min: sum.min,
        mesh_stiffness_mean: sum.mean,
        mesh_frequency_hz: fm,
        thread_load: load,
        screw_roller_thread: thread(&screw_pair)?,
        roller_nut_thread: thread(&nut_pair)?,
        thread_load_distribution: s.thread_load_distribution()?,
        model_thread_stiffness_per_roller: ModelThreadStiffness {
            screw_roller: params.screw_thread_stiffness,
            roller_nut: params.nut_thread_stiffness,
        },
        cycle: columns(vec![
            ("roller_angle_rad", angle),
            ("time_s", time),
            ("mesh_stiffness", k),
        ]),
    })
}

/// One reading of the nut's axial dynamics (issue 13 item 5): which mass the
/// nut drives and where the per-roller thread stiffness comes from, with the
/// axial modes of the loaded screw it gives.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct AxialReading {
    /// Short name, `<payload>/<thread stiffness>[/<linearisation>]`.
    pub name: String,
    /// `[payload] reading` (`none`, `weight`, `given`).
    pub payload: PayloadReading,
    /// Payload mass on `z_N` `m_L` \[kg\].
    pub payload_mass: f64,
    /// `[thread_stiffness] model`.
    pub thread_model: ThreadStiffnessModel,
    /// `[thread_stiffness] linearisation`.
    pub linearisation: ThreadLinearisationChoice,
    /// Screw–roller stiffness per roller `K_sca` [N/m].
    pub screw_thread_stiffness: f64,
    /// Roller–nut stiffness per roller `K_Nca` [N/m].
    pub nut_thread_stiffness: f64,
    /// Screw-to-nut axial stiffness of the `n_r` rollers in parallel,
    /// `n_r (1/K_sca + 1/K_Nca)⁻¹` [N/m].
    pub screw_to_nut_stiffness: f64,
    /// Damped frequency of the lowest mode dominated by `z_N` (nut axial) [Hz].
    pub nut_axial_mode_hz: f64,
    /// Damped frequency of the lowest mode dominated by `z_s` (screw axial) [Hz].
    pub screw_axial_mode_hz: f64,
    /// Damped frequency of the lowest mode with more than half its kinetic
    /// energy in the axial coordinates [Hz].
    pub lowest_axial_mode_hz: f64,
}

/// Every reading of item 5 on one scenario (its `[payload]` and
/// `[thread_stiffness]` sections replaced reading by reading).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct AxialReadingsResult {
    /// Axial load the modes and the thread stiffness are evaluated at \[N\].
    pub axial_load: f64,
    /// The readings, bare nut first.
    pub readings: Vec<AxialReading>,
}

impl Tables for AxialReadingsResult {
    fn tables(&self) -> Vec<(String, Table)> {
        let r = &self.readings;
        let col = |f: fn(&AxialReading) -> f64| r.iter().map(f).collect::<Vec<f64>>();
        vec![(
            "axial_readings".into(),
            columns(vec![
                ("payload_mass", col(|x| x.payload_mass)),
                ("screw_thread_stiffness", col(|x| x.screw_thread_stiffness)),
                ("nut_thread_stiffness", col(|x| x.nut_thread_stiffness)),
                ("screw_to_nut_stiffness", col(|x| x.screw_to_nut_stiffness)),
                ("nut_axial_mode_hz", col(|x| x.nut_axial_mode_hz)),
                ("screw_axial_mode_hz", col(|x| x.screw_axial_mode_hz)),
                ("lowest_axial_mode_hz", col(|x| x.lowest_axial_mode_hz)),
            ]),
        )]
    }
}

/// The file spelling of a unit enum (`"weight"`, `"load-distribution"`, …).
fn file_name<T: serde::Serialize>(v: &T) -> String {
    serde_json::to_value(v)
        .ok()
        .and_then(|v| v.as_str().map(str::to_string))
        .unwrap_or_default()
}

/// `s` with `[payload]` and `[thread_stiffness]` set to one reading.
pub fn with_reading(
    s: &RollerScrewScenario,
    payload: PayloadReading,
    thread_model: ThreadStiffnessModel,
    linearisation: ThreadLinearisationChoice,
) -> RollerScrewScenario {
    let mut r = s.clone();
    let mut p = r.payload.clone().unwrap_or(Payload {
        reading: PayloadReading::None,
        mass: 0.0,
        gravity: 9.80665,
    });
    p.reading = payload;
    r.payload = Some(p);
    let mut t = r
        .thread_stiffness
        .clone()
        .unwrap_or(ThreadStiffnessSection {
            model: ThreadStiffnessModel::Given,
            linearisation: ThreadLinearisationChoice::Secant,
            support: SupportSide::Opposite,
            load: None,
        });
    t.model = thread_model;
    t.linearisation = linearisation;
    r.thread_stiffness = Some(t);
    r
}

/// The axial modes of the loaded screw under each reading of item 5:
/// payload `none` (bare nut, seed as printed) or `weight` (`m_L = |F_a|/g`,
/// the 100 N as the payload's weight), times the thread stiffness `given`
/// (`[contact]`), `series` (seed literal), `equal-sharing` and
/// `load-distribution` (bar–spring model), secant and tangent.
/// ```text
/// K_axial = n_r (1/K_sca + 1/K_Nca)⁻¹,   f ≈ sqrt(K_axial / (m_N + m_L)) / 2π  (nut on rigid screw)
/// ```
/// The frequencies are the modes of the full linearised model
/// ([`analysis::modes`]), not this estimate.
pub fn axial_readings(s: &RollerScrewScenario) -> Result<AxialReadingsResult> {
    s.validate_run()?;
    use ThreadLinearisationChoice as L;
    use ThreadStiffnessModel as T;
    let thread = [
        (T::Given, L::Secant),
        (T::Series, L::Secant),
        (T::EqualSharing, L::Secant),
        (T::EqualSharing, L::Tangent),
        (T::LoadDistribution, L::Secant),
        (T::LoadDistribution, L::Tangent),
    ];
    let mut readings = Vec::new();
    for payload in [PayloadReading::None, PayloadReading::Weight] {
        for (tm, lin) in thread {
            let r = with_reading(s, payload, tm, lin);
            let (ks, kn) = r.thread_stiffness_per_roller()?;
            let m = analysis::modes(&model(&r)?)?;
            let first = |pred: &dyn Fn(&analysis::ScrewMode) -> bool| {
                m.damped
                    .iter()
                    .find(|x| pred(x))
                    .map_or(f64::NAN, |x| x.damped_frequency_hz)
            };
            let lin_name = if matches!(tm, T::Given | T::Series) {
                String::new()
            } else {
                format!("/{}", file_name(&lin))
            };
            readings.push(AxialReading {
                name: format!("{}/{}{}", file_name(&payload), file_name(&tm), lin_name),
                payload,
                payload_mass: r.payload_mass()?,
                thread_model: tm,
                linearisation: lin,
                screw_thread_stiffness: ks,
                nut_thread_stiffness: kn,
                screw_to_nut_stiffness: s.geometry.rollers as f64 / (1.0 / ks + 1.0 / kn),
                nut_axial_mode_hz: first(&|x| x.dominant_coordinate == "z_N"),
                screw_axial_mode_hz: first(&|x| x.dominant_coordinate == "z_s"),
                lowest_axial_mode_hz: first(&|x| x.axial_fraction > 0.5),
            });
        }
    }
    Ok(AxialReadingsResult {
        axial_load: s.operation.axial_load,
        readings,
    })
}
