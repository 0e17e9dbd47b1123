//! Parameter identification of the APVSA gear meshes (seed 000 §3.1, Eqs. 27–49).
//!
//! Two forward-Euler discretised, augmented-state models, each estimated with
//! an unscented or a cubature Kalman filter from [`crate::identify`]:
//!
//! ```text
//! internal gear / planet (Eqs. 27–38), x = [θ_nn, θ̇_nn, α_1 … α_5], u = [−s θ_xx, −s θ̇_xx, T_s], z = [θ_nn, θ̇_nn]
//!   θ̈_nn = −α_1 θ_nn − α_2 θ̇_nn + α_3 (−s θ_xx) + α_4 (−s θ̇_xx) + α_5 T_s
//!   s = +1 with the Willis ring-mesh sign (δ_n = r_nn θ_nn + r_xx θ_xx), −1 as first printed
//!   (the printed Eq. 29's "+ α_3 θ_xx" is the s = −1 form)
//!   α = [n_p K_nn r_nn², n_p C_nn r_nn², n_p K_nn r_nn r_xx, n_p C_nn r_nn r_xx, 1] / J_nn     (Eq. 30)
//!   J_nn = 1/α_5, K_1 = α_1/(n_p r_nn² α_5), K_2 = α_3/(n_p r_nn r_xx α_5),
//!                C_1 = α_2/(n_p r_nn² α_5), C_2 = α_4/(n_p r_nn r_xx α_5)                     (Eq. 31)
//! sun / planet (Eqs. 39–49), x = [θ_xx, θ̇_xx, β_1 … β_5], u = [θ_m, θ̇_m, T], z = [θ_xx, θ̇_xx]
//!   θ̈_xx = −β_1 θ_xx − β_2 θ̇_xx + β_3 θ_m + β_4 θ̇_m + β_5 T
//!   T = −s r_xx (K̂_nn δ_n + Ĉ_nn δ̇_n) − T_hk,  δ_n = r_nn θ_nn + s r_xx θ_xx   (identified K̂_nn, Ĉ_nn; Eq. 40)
//!   β = [K_ty r_xx², C_ty r_xx², K_ty r_xx r_ty, C_ty r_xx r_ty, 1] / J_xx                     (Eq. 42)
//!   J_xx = 1/β_5, K_1 = β_1/(r_xx² β_5), K_2 = β_3/(r_xx r_ty β_5), C_1, C_2 alike            (Eq. 43)
//! both: s_{k+1} = s_k + h ṡ(s_k, θ_k, u_k),  θ_{k+1} = θ_k                                      (Eqs. 37–38, 49)
//! ```
use super::analysis::col;
use super::{analysis, Apvsa, ApvsaParams, InputDrive, Load, Sine, SliderSchedule};
use crate::identify::{add_noise_at_snr, identify, DiscreteModel, FilterKind};
use crate::integrate::Method;
use crate::linalg::DenseMatrix;
use crate::table::{columns, Table};
use crate::{Error, Result};

/// The forward-Euler augmented model shared by both stages:
/// `x = [s, ṡ, c_1 … c_5]`, `s̈ = −c_1 s − c_2 ṡ + c_3 u_1 + c_4 u_2 + c_5 u_3`, `z = [s, ṡ]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EulerAugmented {
    /// Sampling step `h` \[s\].
    pub step: f64,
}

impl DiscreteModel for EulerAugmented {
    fn state_dim(&self) -> usize {
        7
    }
    fn measurement_dim(&self) -> usize {
        2
    }
    fn transition(&self, x: &[f64], u: &[f64], xn: &mut [f64]) {
        let acc = -x[2] * x[0] - x[3] * x[1] + x[4] * u[0] + x[5] * u[1] + x[6] * u[2];
        xn[0] = x[0] + self.step * x[1];
        xn[1] = x[1] + self.step * acc;
        xn[2..7].copy_from_slice(&x[2..7]);
    }
    fn measurement(&self, x: &[f64], _u: &[f64], z: &mut [f64]) {
        z[0] = x[0];
        z[1] = x[1];
    }
}

/// Measured (or simulated) signals of one planet, sampled every `step` \[s\]; the
/// CSV columns of `geardyn apvsa identify --data` in this order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct IdentificationData {
    /// Sampling step `h` \[s\].
    pub step: f64,
    /// Slider distance `H` during the record \[m\] (for `T_hk` lever arm: not needed when `T_hk` is given).
    pub slider_distance: f64,
    /// `θ_m` \[rad\].
    pub theta_sun: Vec<f64>,
    /// `θ̇_m` [rad/s].
    pub omega_sun: Vec<f64>,
    /// `θ_nn` \[rad\].
    pub theta_ring: Vec<f64>,
    /// `θ̇_nn` [rad/s].
    pub omega_ring: Vec<f64>,
    /// `θ_xx` of planet 1 \[rad\].
    pub theta_planet: Vec<f64>,
    /// `θ̇_xx` of planet 1 [rad/s].
    pub omega_planet: Vec<f64>,
    /// Spring torque `T_s` [N·m].
    pub spring_torque: Vec<f64>,
    /// Slider torque on planet 1 `T_hk,1` [N·m].
    pub planet_output_torque: Vec<f64>,
}

impl IdentificationData {
    /// Number of samples; checks that all columns have it and that there are at least 100.
    pub fn sample_count(&self) -> Result<usize> {
        let n = self.theta_sun.len();
        for (name, c) in [
            ("omega_sun", &self.omega_sun),
            ("theta_ring", &self.theta_ring),
            ("omega_ring", &self.omega_ring),
            ("theta_planet", &self.theta_planet),
            ("omega_planet", &self.omega_planet),
            ("spring_torque", &self.spring_torque),
            ("planet_output_torque", &self.planet_output_torque),
        ] {
            if c.len() != n {
                return Err(Error::Dimension {
                    what: format!("identification column {name}"),
                    expected: n,
                    actual: c.len(),
                });
            }
        }
        if n < 100 {
            return Err(Error::out_of_range("samples", n as f64, "", ">= 100"));
        }
        if self.step.is_nan() || self.step <= 0.0 {
            return Err(Error::out_of_range("step", self.step, "s", "> 0"));
        }
        Ok(n)
    }
}

/// Filter settings of the identification (dimensionless multipliers on the
/// truth-free scales below, so that one setting fits both stages).
///
/// ```text
/// x̂_0 params = initial_factor × (a-priori guess),   P_0 = diag(σ_s², σ_ṡ², (initial_spread c_j)²)
/// Q = diag(q_state σ_s², q_state σ_ṡ², (q_param c_j)²),  R = diag(P_z/10^(snr/10))
/// ```
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FilterSettings {
    /// Relative 1-σ spread of the initial parameter guess [-].
    pub initial_spread: f64,
    /// Relative process-noise 1-σ of the parameters per step [-].
    pub q_param: f64,
    /// Process-noise variance of the physical states relative to the measurement variance [-].
    pub q_state: f64,
    /// SNR the measurement covariance `R` assumes \[dB\].
    pub snr_db: f64,
}

impl Default for FilterSettings {
    fn default() -> Self {
        FilterSettings {
            initial_spread: 0.5,
            q_param: 1e-6,
            q_state: 1e-2,
            snr_db: 40.0,
        }
    }
}

/// One identified physical parameter.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Estimate {
    /// Name (`J_nn`, `K1_nnxx`, …).
    pub name: String,
    /// Unit.
    pub unit: String,
    /// True value (NaN for measured data without a truth).
    pub truth: f64,
    /// Estimate at the end of the record.
    pub estimated: f64,
    /// `|estimated − truth| / |truth|`.
    pub rel_error: f64,
}

/// Result of one stage with one filter.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StageResult {
    /// Filter used.
    pub filter: FilterKind,
    /// The five physical parameters of Eq. 31 or Eq. 43.
    pub estimates: Vec<Estimate>,
    /// Times of the history rows \[s\].
    #[serde(skip)]
    pub history_times: Vec<f64>,
    /// Physical parameter estimates over time (one row of 5 per history time).
    #[serde(skip)]
    pub history: Vec<[f64; 5]>,
}

impl StageResult {
    /// The estimate history: `t` [s] and one column per parameter.
    pub fn history_table(&self) -> Table {
        let mut cols = vec![("t".to_string(), self.history_times.clone())];
        for (j, e) in self.estimates.iter().enumerate() {
            cols.push((e.name.clone(), self.history.iter().map(|h| h[j]).collect()));
        }
        columns(cols)
    }
}

/// Both stages for one filter.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct IdentificationResult {
    /// Internal gear / planet (Eq. 31).
    pub ring: StageResult,
    /// Sun / planet (Eq. 43).
    pub sun: StageResult,
}

/// Names and units of the parameters of Eq. 31 and Eq. 43.
pub const RING_NAMES: [(&str, &str); 5] = [
    ("J_nn", "kg·m²"),
    ("K1_nnxx", "N/m"),
    ("K2_nnxx", "N/m"),
    ("C1_nnxx", "N·s/m"),
    ("C2_nnxx", "N·s/m"),
];
/// See [`RING_NAMES`].
pub const SUN_NAMES: [(&str, &str); 5] = [
    ("J_xx", "kg·m²"),
    ("K1_tyxx", "N/m"),
    ("K2_tyxx", "N/m"),
    ("C1_tyxx", "N·s/m"),
    ("C2_tyxx", "N·s/m"),
];

fn physical_ring(c: &[f64], p: &ApvsaParams) -> [f64; 5] {
    let np = p.planets as f64;
    let (rn, rx) = (p.ring_radius, p.planet_radius);
    [
        1.0 / c[4],
        c[0] / (np * rn * rn * c[4]),
        c[2] / (np * rn * rx * c[4]),
        c[1] / (np * rn * rn * c[4]),
        c[3] / (np * rn * rx * c[4]),
    ]
}

fn physical_sun(c: &[f64], p: &ApvsaParams) -> [f64; 5] {
    let (rt, rx) = (p.sun_radius, p.planet_radius);
    [
        1.0 / c[4],
        c[0] / (rx * rx * c[4]),
        c[2] / (rx * rt * c[4]),
        c[1] / (rx * rx * c[4]),
        c[3] / (rx * rt * c[4]),
    ]
}

/// `α` of Eq. 30 from physical values `(J, K, C)`.
pub fn ring_alpha(p: &ApvsaParams, j: f64, k: f64, c: f64) -> [f64; 5] {
    let np = p.planets as f64;
    let (rn, rx) = (p.ring_radius, p.planet_radius);
    [
        np * k * rn * rn / j,
        np * c * rn * rn / j,
        np * k * rn * rx / j,
        np * c * rn * rx / j,
        1.0 / j,
    ]
}

/// `β` of Eq. 42 from physical values `(J, K, C)`.
pub fn sun_beta(p: &ApvsaParams, j: f64, k: f64, c: f64) -> [f64; 5] {
    let (rt, rx) = (p.sun_radius, p.planet_radius);
    [
        k * rx * rx / j,
        c * rx * rx / j,
        k * rx * rt / j,
        c * rx * rt / j,
        1.0 / j,
    ]
}

fn power(s: &[f64]) -> f64 {
    s.iter().map(|v| v * v).sum::<f64>() / s.len().max(1) as f64
}

#[allow(clippy::too_many_arguments)]
fn run_stage(
    kind: FilterKind,
    step: f64,
    s: &[f64],
    ds: &[f64],
    u: &[[f64; 3]],
    guess: [f64; 5],
    settings: &FilterSettings,
    to_physical: &dyn Fn(&[f64]) -> [f64; 5],
    truth: [f64; 5],
    names: &[(&str, &str); 5],
) -> Result<StageResult> {
    let r = [
        power(s) / 10f64.powf(settings.snr_db / 10.0),
        power(ds) / 10f64.powf(settings.snr_db / 10.0),
    ];
    let mut x0 = vec![s[0], ds[0]];
    x0.extend_from_slice(&guess);
    // Diagonal covariances as column-major DenseMatrix values (the identify convention).
    let mut p0_diag = vec![r[0], r[1]];
    let mut q_diag = vec![settings.q_state * r[0], settings.q_state * r[1]];
    for g in &guess {
        p0_diag.push((settings.initial_spread * g).powi(2));
        q_diag.push((settings.q_param * g).powi(2));
    }
    let p0 = DenseMatrix::from_diagonal(&p0_diag);
    let q = DenseMatrix::from_diagonal(&q_diag);
    let rm = DenseMatrix::from_diagonal(&r);
    let z: Vec<[f64; 2]> = s.iter().zip(ds).map(|(a, b)| [*a, *b]).collect();
    let model = EulerAugmented { step };
    let id = identify(&model, &x0, &p0, &q, &rm, u, &z, kind)
        .map_err(|e| Error::from(e).context("apvsa identify: filter run"))?;
    let every = (u.len() / 400).max(1);
    let mut history_times = Vec::new();
    let mut history = Vec::new();
    for (k, x) in id.states.iter().enumerate().step_by(every) {
        history_times.push(k as f64 * step);
        history.push(to_physical(&x[2..]));
    }
    let last = id
        .states
        .last()
        .map(|x| to_physical(&x[2..]))
        .unwrap_or([f64::NAN; 5]);
    let estimates = (0..5)
        .map(|j| Estimate {
            name: names[j].0.into(),
            unit: names[j].1.into(),
            truth: truth[j],
            estimated: last[j],
            rel_error: ((last[j] - truth[j]) / truth[j]).abs(),
        })
        .collect();
    Ok(StageResult {
        filter: kind,
        estimates,
        history_times,
        history,
    })
}

/// Identifies both stages from `data` with filter `kind`. `prior` supplies the
/// radii and planet count and, scaled by `initial_factor`, the initial guess;
/// `truth` (if known) the reference values for the relative errors.
pub fn identify_apvsa(
    data: &IdentificationData,
    prior: &ApvsaParams,
    truth: Option<&ApvsaParams>,
    kind: FilterKind,
    settings: &FilterSettings,
    initial_factor: f64,
) -> Result<IdentificationResult> {
    let n = data.sample_count()?;
    let p = prior;
    let f = initial_factor;
    let nan = [f64::NAN; 5];
    let ring_truth = truth
        .map(|t| {
            [
                t.ring_inertia,
                t.ring_mesh_stiffness,
                t.ring_mesh_stiffness,
                t.ring_mesh_damping,
                t.ring_mesh_damping,
            ]
        })
        .unwrap_or(nan);
    let sun_truth = truth
        .map(|t| {
            [
                t.planet_inertia,
                t.sun_mesh_stiffness,
                t.sun_mesh_stiffness,
                t.sun_mesh_damping,
                t.sun_mesh_damping,
            ]
        })
        .unwrap_or(nan);
    // Stage 1: internal gear / planet; the planet enters with −s (Willis: −θ_xx).
    let sr = p.ring_mesh_sign.planet_coefficient();
    let u1: Vec<[f64; 3]> = (0..n)
        .map(|k| {
            [
                -sr * data.theta_planet[k],
                -sr * data.omega_planet[k],
                data.spring_torque[k],
            ]
        })
        .collect();
    let g1 = ring_alpha(
        p,
        p.ring_inertia * f,
        p.ring_mesh_stiffness * f,
        p.ring_mesh_damping * f,
    );
    let ring = run_stage(
        kind,
        data.step,
        &data.theta_ring,
        &data.omega_ring,
        &u1,
        g1,
        settings,
        &|c| physical_ring(c, p),
        ring_truth,
        &RING_NAMES,
    )?;
    // Stage 2: sun / planet, with the ring-mesh torque from the stage-1 estimates (Eq. 40).
    let kn = 0.5 * (ring.estimates[1].estimated + ring.estimates[2].estimated);
    let cn = 0.5 * (ring.estimates[3].estimated + ring.estimates[4].estimated);
    let (rn, rx) = (p.ring_radius, p.planet_radius);
    let u2: Vec<[f64; 3]> = (0..n)
        .map(|k| {
            let d = rn * data.theta_ring[k] + sr * rx * data.theta_planet[k];
            let dd = rn * data.omega_ring[k] + sr * rx * data.omega_planet[k];
            [
                data.theta_sun[k],
                data.omega_sun[k],
                -sr * rx * (kn * d + cn * dd) - data.planet_output_torque[k],
            ]
        })
        .collect();
    let g2 = sun_beta(
        p,
        p.planet_inertia * f,
        p.sun_mesh_stiffness * f,
        p.sun_mesh_damping * f,
    );
    let sun = run_stage(
        kind,
        data.step,
        &data.theta_planet,
        &data.omega_planet,
        &u2,
        g2,
        settings,
        &|c| physical_sun(c, p),
        sun_truth,
        &SUN_NAMES,
    )?;
    Ok(IdentificationResult { ring, sun })
}

/// The built-in identification experiment (seed §3.1/§3.3).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct IdentificationExperiment {
    /// `H` \[m\].
    pub slider_distance: f64,
    /// Record length \[s\].
    pub duration: f64,
    /// Sampling step `h` of data and filter \[s\].
    pub step: f64,
    /// Measurement SNR \[dB\] (issue: 40).
    pub snr_db: f64,
    /// Noise seed.
    pub seed: u64,
    /// Initial guess as a multiple of the truth [-].
    pub initial_factor: f64,
    /// Input reference: amplitude \[rad\] and frequency \[Hz\] of the servo angle.
    pub input: (f64, f64),
    /// Output load torque: amplitude [N·m] and frequency \[Hz\].
    pub load: (f64, f64),
    /// Integrator of the simulated record; its fixed step is `step / 2`.
    pub method: Method,
}

impl Default for IdentificationExperiment {
    fn default() -> Self {
        IdentificationExperiment {
            slider_distance: 0.080,
            duration: 2.0,
            step: 2.5e-5,
            snr_db: 40.0,
            seed: 2025,
            initial_factor: 0.7,
            input: (0.3, 10.0),
            load: (2.0, 40.0),
            method: Method::Rk4 { step: 1.25e-5 },
        }
    }
}

/// Simulates the full nonlinear model and returns noisy data at the experiment's SNR
/// (every channel gets independent noise from `seed`, `seed + 1`, …).
pub fn simulate_experiment(
    params: &ApvsaParams,
    exp: &IdentificationExperiment,
) -> Result<IdentificationData> {
    let drive = InputDrive {
        reference: Sine {
            amplitude: exp.input.0,
            frequency_hz: exp.input.1,
            ..Default::default()
        },
        ..Default::default()
    };
    let load = Load {
        torque: Sine {
            amplitude: exp.load.0,
            frequency_hz: exp.load.1,
            ..Default::default()
        },
        ..Default::default()
    };
    let model = Apvsa::new(
        params.clone(),
        SliderSchedule::Constant(exp.slider_distance),
        drive,
        load,
    )?;
    let substeps = 2.0;
    let method = exp.method.with_step(exp.step / substeps);
    let rec = analysis::run(model, exp.duration, &method, exp.step)?;
    let noisy = |name: &str, k: u64| add_noise_at_snr(&col(&rec, name), exp.snr_db, exp.seed + k);
    Ok(IdentificationData {
        step: exp.step,
        slider_distance: exp.slider_distance,
        theta_sun: noisy("theta_sun", 0),
        omega_sun: noisy("d_theta_sun", 1),
        theta_ring: noisy("theta_ring", 2),
        omega_ring: noisy("d_theta_ring", 3),
        theta_planet: noisy("theta_planet_1", 4),
        omega_planet: noisy("d_theta_planet_1", 5),
        spring_torque: noisy("spring_torque", 6),
        planet_output_torque: noisy("planet_output_torque_1", 7),
    })
}
