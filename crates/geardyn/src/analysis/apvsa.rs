//! Analyses of the APVSA of seed 000 (`geardyn apvsa ...`).
use crate::identify::FilterKind;
use crate::model::apvsa::analysis::{
    self, DynamicStiffnessResult, ImpactResult, NonlinearEffectsResult, StiffnessResult,
};
use crate::model::apvsa::identification::{
    identify_apvsa, simulate_experiment, IdentificationData, StageResult,
};
use crate::reference::seed_000::{PeerActuator, TABLE_1};
use crate::scenario::apvsa::ApvsaScenario;
use crate::table::{columns, Table, Tables};
use crate::Result;

/// Stiffness and flexible angle versus slider distance (seed Figs. 9, 22).
pub fn stiffness(s: &ApvsaScenario) -> Result<StiffnessResult> {
    analysis::stiffness_sweep(&s.params()?, &s.stiffness_sweep()?)
}

/// Impact test at minimum stiffness (seed Fig. 10).
pub fn impact(s: &ApvsaScenario) -> Result<ImpactResult> {
    analysis::impact(&s.params()?, &s.impact_test()?)
}

/// Output torque with linear and nonlinear backlash and damping (seed Figs. 13–17).
pub fn nonlinear_effects(s: &ApvsaScenario) -> Result<NonlinearEffectsResult> {
    analysis::nonlinear_effects(&s.params()?, &s.nonlinear_effects()?)
}

/// The dynamic-stiffness experiment (seed §4.3, Eqs. 50–52, Fig. 24).
pub fn dynamic_stiffness(s: &ApvsaScenario) -> Result<DynamicStiffnessResult> {
    analysis::dynamic_stiffness(&s.params()?, &s.dynamic_stiffness()?)
}

/// Both identification stages with one filter.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FilterRun {
    /// The filter.
    pub filter: FilterKind,
    /// Internal gear / planet stage (Eq. 31).
    pub ring_planet: StageResult,
    /// Sun / planet stage (Eq. 43).
    pub sun_planet: StageResult,
}

/// Identification of the mesh parameters (seed Eqs. 27–49).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct IdentifyResult {
    /// `"simulated (Table 2)"` or `"measured"`.
    pub data: String,
    /// SNR of the simulated noise \[dB\] (of the filter's `R` for measured data).
    pub snr_db: f64,
    /// Noise seed of the simulated record.
    pub noise_seed: u64,
    /// Samples of the record.
    pub samples: usize,
    /// Sampling step \[s\].
    pub step_s: f64,
    /// One run per filter.
    pub runs: Vec<FilterRun>,
    /// Largest relative error against the truth (simulated data only) [-].
    pub max_rel_error: Option<f64>,
    /// The simulated record (`None` for measured data).
    #[serde(skip)]
    pub record: Option<IdentificationData>,
}

impl Tables for IdentifyResult {
    fn tables(&self) -> Vec<(String, Table)> {
        let mut out = Vec::new();
        if let Some(d) = &self.record {
            out.push(("data".to_string(), d.table()));
        }
        for r in &self.runs {
            let tag = match r.filter {
                FilterKind::Unscented => "ukf",
                FilterKind::Cubature => "ckf",
            };
            out.push((format!("ring_{tag}"), r.ring_planet.history_table()));
            out.push((format!("sun_{tag}"), r.sun_planet.history_table()));
        }
        out
    }
}

/// Identifies the mesh parameters with each of `filters`: from `data` when
/// given (measured), else from a simulated noisy record of the scenario's
/// parameters at `[identify] snr_db`.
pub fn identify(
    s: &ApvsaScenario,
    data: Option<IdentificationData>,
    filters: &[FilterKind],
) -> Result<IdentifyResult> {
    let params = s.params()?;
    let (exp, settings) = s.identification()?;
    let (record, truth, source) = match data {
        Some(d) => (d, None, "measured".to_string()),
        None => (
            simulate_experiment(&params, &exp)?,
            Some(&params),
            "simulated (Table 2)".to_string(),
        ),
    };
    let mut runs = Vec::new();
    for &kind in filters {
        let r = identify_apvsa(&record, &params, truth, kind, &settings, exp.initial_factor)?;
        runs.push(FilterRun {
            filter: kind,
            ring_planet: r.ring,
            sun_planet: r.sun,
        });
    }
    let max_rel = runs
        .iter()
        .flat_map(|r| {
            r.ring_planet
                .estimates
                .iter()
                .chain(&r.sun_planet.estimates)
        })
        .map(|e| e.rel_error)
        .fold(0.0, f64::max);
    Ok(IdentifyResult {
        data: source,
        snr_db: exp.snr_db,
        noise_seed: exp.seed,
        samples: record.theta_sun.len(),
        step_s: record.step,
        runs,
        max_rel_error: truth.map(|_| max_rel),
        record: truth.map(|_| record),
    })
}

/// The APVSA's row of seed 000 Table 1, computed by the model.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ApvsaRow {
    /// Smallest static stiffness over the sweep's slider distances [N·m/rad].
    pub stiffness_min_nm_per_rad: f64,
    /// Largest [N·m/rad].
    pub stiffness_max_nm_per_rad: f64,
    /// Largest |output angle| under the impact test [°]: the absolute housing
    /// angle with the input torque-controlled, the flexible angle with it held.
    pub max_flexible_angle_deg: f64,
    /// What the flexible angle is.
    pub flexible_angle_note: String,
}

/// Seed 000 Table 1 with the APVSA row computed by the model.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CompareResult {
    /// The peer actuators as printed.
    pub peers: Vec<PeerActuator>,
    /// The APVSA row.
    pub apvsa: ApvsaRow,
}

impl Tables for CompareResult {}

/// Seed Table 1 (peer actuators) with the APVSA row computed by the model.
pub fn compare(s: &ApvsaScenario) -> Result<CompareResult> {
    let params = s.params()?;
    let sweep = s.stiffness_sweep()?;
    let ks = sweep
        .slider_distances
        .iter()
        .map(|&h| analysis::static_stiffness(&params, h).map(|k| k.0))
        .collect::<Result<Vec<f64>>>()?;
    let (kmin, kmax) = ks
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), k| (a.min(*k), b.max(*k)));
    let test = s.impact_test()?;
    let imp = analysis::impact(&params, &test)?;
    Ok(CompareResult {
        peers: TABLE_1.to_vec(),
        apvsa: ApvsaRow {
            stiffness_min_nm_per_rad: kmin,
            stiffness_max_nm_per_rad: kmax,
            max_flexible_angle_deg: match test.input {
                analysis::ImpactInput::TorqueControlled => imp.output.peak,
                analysis::ImpactInput::Held => imp.max_flexible_angle,
            }
            .abs()
            .to_degrees(),
            flexible_angle_note: match test.input {
                analysis::ImpactInput::TorqueControlled => format!(
                    "largest |θ_wk| (absolute output angle) under the {} N·m impact at H = {} mm, input torque-controlled",
                    test.peak_torque,
                    test.slider_distance * 1e3
                ),
                analysis::ImpactInput::Held => format!(
                    "largest |ρ| under the {} N·m impact at H = {} mm, input held",
                    test.peak_torque,
                    test.slider_distance * 1e3
                ),
            },
        },
    })
}

/// Columns of the identification CSV, in order (`t` [s], angles [rad],
/// rates [rad/s], torques [N·m]).
pub const IDENTIFY_CSV_COLUMNS: [&str; 9] = [
    "t",
    "theta_sun",
    "omega_sun",
    "theta_ring",
    "omega_ring",
    "theta_planet",
    "omega_planet",
    "spring_torque",
    "planet_output_torque",
];

/// An identification record from the columns of [`IDENTIFY_CSV_COLUMNS`]
/// (in that order); the step is `t[1] − t[0]`.
pub fn identification_data(cols: Vec<Vec<f64>>, label: &str) -> Result<IdentificationData> {
    let err = |message: String| crate::Error::Scenario {
        file: label.into(),
        message,
    };
    if cols.len() != IDENTIFY_CSV_COLUMNS.len() {
        return Err(err(format!(
            "{} columns, need {}",
            cols.len(),
            IDENTIFY_CSV_COLUMNS.join(", ")
        )));
    }
    if cols[0].len() < 100 {
        return Err(err(format!("{} rows, need >= 100", cols[0].len())));
    }
    // Every value finite (row r of the file is sample r − 2: row 1 is the header).
    for (name, col) in IDENTIFY_CSV_COLUMNS.iter().zip(&cols) {
        if let Some(k) = col.iter().position(|x| !x.is_finite()) {
            return Err(err(format!(
                "row {}, column {name}: {} is not a finite number",
                k + 2,
                col[k]
            )));
        }
    }
    let step = cols[0][1] - cols[0][0];
    if !(step > 0.0) {
        return Err(err(format!(
            "row 3, column t: step t[1] − t[0] = {} s, must be > 0",
            crate::error::show(step)
        )));
    }
    // Uniform sampling: the filters step by `step`; each row's step may
    // differ from it by 1 % (the decimal rounding of a written file), not
    // more (a gap, a repeated or a reversed row).
    let t = &cols[0];
    if let Some(k) = (2..t.len()).find(|&k| !((t[k] - t[k - 1] - step).abs() <= 0.01 * step)) {
        return Err(err(format!(
            "row {}, column t: step t[{k}] − t[{}] = {} s, expected the first rows' step {} s (uniform sampling)",
            k + 2,
            k - 1,
            crate::error::show(t[k] - t[k - 1]),
            crate::error::show(step)
        )));
    }
    let mut it = cols.into_iter().skip(1);
    let mut next = || it.next().unwrap_or_default();
    Ok(IdentificationData {
        step,
        slider_distance: f64::NAN,
        theta_sun: next(),
        omega_sun: next(),
        theta_ring: next(),
        omega_ring: next(),
        theta_planet: next(),
        omega_planet: next(),
        spring_torque: next(),
        planet_output_torque: next(),
    })
}

impl IdentificationData {
    /// The record in the layout of [`IDENTIFY_CSV_COLUMNS`] (round trip).
    pub fn table(&self) -> Table {
        let t: Vec<f64> = (0..self.theta_sun.len())
            .map(|k| k as f64 * self.step)
            .collect();
        columns(vec![
            ("t", t),
            ("theta_sun", self.theta_sun.clone()),
            ("omega_sun", self.omega_sun.clone()),
            ("theta_ring", self.theta_ring.clone()),
            ("omega_ring", self.omega_ring.clone()),
            ("theta_planet", self.theta_planet.clone()),
            ("omega_planet", self.omega_planet.clone()),
            ("spring_torque", self.spring_torque.clone()),
            ("planet_output_torque", self.planet_output_torque.clone()),
        ])
    }
}
