//! The seed's analyses (§5): kinematic velocity ratio, nut vibration spectra
//! with the mesh frequency, the thread-clearance sweep and the fault
//! signatures. Numbers only; files and plots belong to the CLI. Every result
//! serialises its scalars and hands its series over as [`Tables`].
use super::{roller_index, InitialConditions, RollerScrew, RollerScrewParams, TP, TS, ZN};
use crate::integrate::{solve, solve_recorded, ChannelRecorder, Method, Recorder, Span};
use crate::modal::{nonsymmetric_modes, state_space_modes};
use crate::signal::{
    amplitude_spectrum, decimate, dominant_peak, features, mean_crossing_frequency,
    sideband_amplitudes, spectral_centroid, usable_band_hz, Features, Peak, Sidebands, Spectrum,
    Window,
};
use crate::system::StructuralSystem;
use crate::table::{columns, Table, Tables};
use crate::{Error, Result};
use rayon::prelude::*;
use std::f64::consts::TAU;

/// How a time-domain analysis is run.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RunSettings {
    /// Simulated time \[s\].
    pub duration: f64,
    /// Transient discarded before statistics and spectra \[s\].
    pub settle: f64,
    /// Output sample rate \[Hz\] (of the spectra and time series).
    pub sample_rate_hz: f64,
    /// The run is sampled at `oversample · sample_rate_hz` and brought down to
    /// `sample_rate_hz` by the anti-alias decimation of
    /// [`decimate`], as a data-acquisition system
    /// does; `1` samples directly (content above the Nyquist frequency then
    /// aliases into the spectra) [-].
    pub oversample: usize,
    /// Integrator.
    pub method: Method,
    /// Initial state (scenario `[initial]`); `None`: the rigid-body rolling
    /// state at carrier angle 0 ([`RollerScrew::initial_state`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub initial: Option<InitialConditions>,
}

impl RunSettings {
    /// The initial state of a run of `model` under these settings: `initial`,
    /// else rigid-body rolling at carrier angle 0.
    pub fn initial_state(&self, model: &RollerScrew) -> Result<(Vec<f64>, Vec<f64>)> {
        match &self.initial {
            Some(ic) => model.initial_state_from(ic, true),
            None => Ok(model.initial_state(0.0, true)),
        }
    }
}

/// Runs the model from `(q0, v0)` and records every output.
pub fn run_from(
    model: &RollerScrew,
    q0: &[f64],
    v0: &[f64],
    duration: f64,
    sample_rate_hz: f64,
    method: &Method,
) -> Result<Recorder> {
    let solution = solve_recorded(
        model,
        method,
        q0,
        v0,
        &Span::new(0.0, duration, 1.0 / sample_rate_hz),
    )?
    .completed("roller-screw run")?;
    Ok(solution.samples)
}

/// Runs the model from the rigid-body rolling state (or from rest with
/// `rolling = false`) and records every output.
pub fn run(
    model: &RollerScrew,
    rolling: bool,
    duration: f64,
    sample_rate_hz: f64,
    method: &Method,
) -> Result<Recorder> {
    let (q0, v0) = model.initial_state(0.0, rolling);
    run_from(model, &q0, &v0, duration, sample_rate_hz, method)
}

/// One friction case of the kinematic check (seed §5.1).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct KinematicsCase {
    /// Viscous friction `c_sc` [N·s/m].
    pub viscous_friction: f64,
    /// Mean ratio `θ̇_p/θ̇_s` over the last 20 % of the run [-].
    pub steady_ratio: f64,
    /// `steady_ratio / geometric_ratio − 1` [-].
    pub ratio_error: f64,
    /// Simulated roller-1 spin per screw turn, both relative to the carrier,
    /// `(θ̇_c1 − θ̇_p)/(θ̇_s − θ̇_p)` averaged over the last 20 % [-]
    /// (rigid rolling: `−r_s/r_c`, the roller turning against the screw).
    pub roller_spin_per_screw_turn: f64,
    /// Simulated nut travel per screw turn `2π ż_N/θ̇_s`, averaged over the
    /// last 20 % \[m\] (rigid rolling: the lead `L_p`).
    pub lead: f64,
    /// First time after which the ratio stays within the band of its steady value \[s\].
    pub settling_time: f64,
    /// Sample times \[s\].
    #[serde(skip)]
    pub times: Vec<f64>,
    /// Ratio history [-].
    #[serde(skip)]
    pub ratio: Vec<f64>,
}

/// Result of the kinematic check.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct KinematicsResult {
    /// Screw speed of the runs [rad/s].
    pub screw_speed: f64,
    /// Axial load of the runs \[N\].
    pub axial_load: f64,
    /// Rigid-body ratio `r_s/(2 r_pb)` (see [`RollerScrewParams::geometric_velocity_ratio`]) [-].
    pub geometric_ratio: f64,
    /// Steady ratio of the first case [-].
    pub velocity_ratio: f64,
    /// Roller turns about its own axis per screw turn, both relative to the
    /// carrier, for rolling without slip on the screw: `r_s / r_c` [-]
    /// (`v_rel = 0` of seed §2.1 in the carrier frame:
    /// `r_s (ω_s − ω_p) = −r_c (ω_c − ω_p)`; the sign, opposite rotation, is
    /// in the simulated [`KinematicsCase::roller_spin_per_screw_turn`]).
    pub roller_spin_per_screw_turn: f64,
    /// Nut travel per screw turn, the lead `L_p = n_s p` (rigid rolling, nut
    /// held in rotation, no roller migration: seed Eqs. 8–9) \[m\].
    pub lead: f64,
    /// One case per friction value, in input order.
    pub cases: Vec<KinematicsCase>,
}

impl Tables for KinematicsResult {
    fn tables(&self) -> Vec<(String, Table)> {
        let mut cols = vec![(
            "t".to_string(),
            self.cases
                .first()
                .map(|c| c.times.clone())
                .unwrap_or_default(),
        )];
        for c in &self.cases {
            cols.push((format!("ratio_c{}", c.viscous_friction), c.ratio.clone()));
        }
        vec![("kinematics".into(), columns(cols))]
    }
}

/// Settling time of `x`: the first sample time after which
/// `|x − x_final| ≤ band |x_final|` holds to the end \[s\].
pub fn settling_time(times: &[f64], x: &[f64], final_value: f64, band: f64) -> f64 {
    let tol = band * final_value.abs();
    let last_out = x.iter().rposition(|v| (v - final_value).abs() > tol);
    match last_out {
        Some(k) if k + 1 < times.len() => times[k + 1],
        Some(_) => f64::NAN,
        None => times[0],
    }
}

/// Settings of the kinematic check (seed §5.1).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct KinematicsSettings {
    /// Screw speed [rad/s].
    pub screw_speed: f64,
    /// Axial load \[N\].
    pub axial_load: f64,
    /// Coulomb friction coefficient of these runs [-].
    pub coulomb: f64,
    /// Viscous friction values `c_sc` swept [N·s/m].
    pub viscous: Vec<f64>,
    /// Simulated time \[s\].
    pub duration: f64,
    /// Integrator (its step is the scenario's kinematic step).
    pub method: Method,
    /// Relative band defining settling [-].
    pub band: f64,
    /// Initial state (scenario `[initial]`); `None`: at rest, only the screw
    /// turning (seed §5.1 "from rest").
    #[serde(skip_serializing_if = "Option::is_none")]
    pub initial: Option<InitialConditions>,
}

/// Seed §5.1: carrier/screw velocity ratio from rest at `screw_speed` [rad/s]
/// under `axial_load` \[N\] for each viscous friction `c_sc` [N·s/m]; runs in
/// parallel over the cases (order kept).
pub fn kinematics(params: &RollerScrewParams, s: &KinematicsSettings) -> Result<KinematicsResult> {
    let (screw_speed, axial_load, coulomb, duration, band) =
        (s.screw_speed, s.axial_load, s.coulomb, s.duration, s.band);
    let viscous = &s.viscous;
    let cases = viscous
        .par_iter()
        .map(|c| {
            let mut p = params.clone();
            p.screw_speed = screw_speed;
            p.axial_load = axial_load;
            p.friction_coefficient = coulomb;
            p.viscous_friction = *c;
            let model = RollerScrew::new(p)?;
            let (q0, v0) = match &s.initial {
                Some(ic) => model.initial_state_from(ic, false)?,
                None => model.initial_state(0.0, false),
            };
            let rec = run_from(&model, &q0, &v0, duration, 2000.0 / duration, &s.method)?;
            let ratio = rec.column("velocity_ratio").unwrap_or_default();
            let k = (0.8 * ratio.len() as f64) as usize;
            let tail = |x: &[f64]| x[k..].iter().sum::<f64>() / (x.len() - k) as f64;
            let steady = tail(&ratio);
            let n = model.dofs();
            let rate = |j: usize| rec.column_at(n + j);
            let (ws, wp, wc, vz) = (rate(TS), rate(TP), rate(roller_index(0) + 3), rate(ZN));
            let spin: Vec<f64> = (k..ws.len())
                .map(|i| (wc[i] - wp[i]) / (ws[i] - wp[i]))
                .collect();
            let travel: Vec<f64> = (k..ws.len()).map(|i| TAU * vz[i] / ws[i]).collect();
            let mean = |x: &[f64]| x.iter().sum::<f64>() / x.len().max(1) as f64;
            Ok(KinematicsCase {
                viscous_friction: *c,
                steady_ratio: steady,
                ratio_error: steady / params.geometric_velocity_ratio() - 1.0,
                roller_spin_per_screw_turn: mean(&spin),
                lead: mean(&travel),
                settling_time: settling_time(&rec.times, &ratio, steady, band),
                times: rec.times,
                ratio,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(KinematicsResult {
        screw_speed,
        axial_load,
        geometric_ratio: params.geometric_velocity_ratio(),
        velocity_ratio: cases.first().map_or(f64::NAN, |c| c.steady_ratio),
        roller_spin_per_screw_turn: params.screw_radius / params.roller_radius,
        lead: params.lead,
        cases,
    })
}

/// Result of one vibration run (seed §5.2).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct VibrationResult {
    /// Carrier frequency from the simulated mean carrier speed [Hz].
    pub carrier_frequency_hz: f64,
    /// Mesh frequency `f_m = f_p Z_N` from the simulated carrier speed [Hz].
    pub mesh_frequency_hz: f64,
    /// Mesh frequency of the rigid-body kinematics at the set-point speed [Hz].
    pub rigid_body_mesh_frequency_hz: f64,
    /// Sample times of the steady window [s].
    #[serde(skip)]
    pub times: Vec<f64>,
    /// Nut circumferential acceleration `r_N θ̈_N` [m/s²].
    #[serde(skip)]
    pub circumferential_acceleration: Vec<f64>,
    /// Nut axial acceleration `z̈_N` [m/s²].
    #[serde(skip)]
    pub axial_acceleration: Vec<f64>,
    /// Spectrum of the circumferential acceleration (Hann, mean removed).
    #[serde(skip)]
    pub circumferential_spectrum: Spectrum,
    /// Spectrum of the axial acceleration.
    #[serde(skip)]
    pub axial_spectrum: Spectrum,
    /// Largest circumferential peak within ±10 % of `f_m`.
    pub mesh_peak: Option<Peak>,
    /// Circumferential amplitude at the mesh harmonics `k f_m`, `k = 1 … 20`
    /// within [`usable_band_hz`](Self::usable_band_hz): the largest bin within
    /// ±2 bins of `k f_m` (Hann window, coherent-gain corrected) [m/s²].
    pub mesh_harmonics: Vec<f64>,
    /// The `k` of the largest of [`mesh_harmonics`](Self::mesh_harmonics) [-];
    /// `None` when no harmonic lies in the band.
    pub dominant_mesh_harmonic: Option<usize>,
    /// Upper edge of the band the peaks, harmonics and centroid are read in
    /// [Hz]: the flat pass band of the anti-alias filter, `0.3 ·
    /// sample_rate_hz` when oversampled, else the Nyquist frequency (see
    /// [`usable_band_hz`]).
    pub usable_band_hz: f64,
    /// Largest circumferential peak from 20 Hz to `usable_band_hz`.
    pub dominant_circumferential: Option<Peak>,
    /// Largest axial peak from 20 Hz to `usable_band_hz`.
    pub dominant_axial: Option<Peak>,
    /// Mean share of the `2 n_r` thread pairs whose flanks are apart
    /// (`|δ| ≤ b`, no contact) over the steady window [-]: 0 when every
    /// flank stays loaded.
    pub open_thread_fraction: f64,
}

impl VibrationResult {
    /// The steady nut accelerations and their spectra, as tables named
    /// `{prefix}acceleration` and `{prefix}spectrum`.
    pub fn tables_with_prefix(&self, prefix: &str) -> Vec<(String, Table)> {
        vec![
            (
                format!("{prefix}acceleration"),
                columns(vec![
                    ("t", self.times.clone()),
                    (
                        "nut_circumferential_acceleration",
                        self.circumferential_acceleration.clone(),
                    ),
                    ("nut_axial_acceleration", self.axial_acceleration.clone()),
                ]),
            ),
            (
                format!("{prefix}spectrum"),
                columns(vec![
                    (
                        "frequency_hz",
                        self.circumferential_spectrum.frequencies_hz.clone(),
                    ),
                    (
                        "circumferential_amplitude",
                        self.circumferential_spectrum.amplitude.clone(),
                    ),
                    ("axial_amplitude", self.axial_spectrum.amplitude.clone()),
                ]),
            ),
        ]
    }
}

impl Tables for VibrationResult {
    fn tables(&self) -> Vec<(String, Table)> {
        self.tables_with_prefix("")
    }
}

/// Seed §5.2: the nut's accelerations and spectra in steady state. The
/// accelerations are sampled at `oversample · sample_rate_hz` and decimated
/// through the anti-alias filter before the spectra (see [`RunSettings`]).
pub fn vibration(model: &RollerScrew, settings: &RunSettings) -> Result<VibrationResult> {
    let factor = settings.oversample.max(1);
    let (q0, v0) = settings.initial_state(model)?;
    let dt = 1.0 / (settings.sample_rate_hz * factor as f64);
    let span = Span::new(0.0, settings.duration, dt);
    let names = model.output_names();
    let channels = [
        "d_theta_p",
        "open_thread_pairs",
        "nut_circumferential_acceleration",
        "nut_axial_acceleration",
    ];
    debug_assert_eq!(names[model.dofs() + TP], "d_theta_p");
    let mut rec = ChannelRecorder::new(&names, &channels, span.sample_count())
        .expect("the roller-screw model has every channel it records");
    let out = solve(model, &settings.method, &q0, &v0, &span, &mut rec)?;
    if !out.status.is_completed() {
        return Err(Error::run("roller-screw vibration", out.status));
    }
    let first_raw = rec.times.partition_point(|t| *t < settings.settle);
    let raw_mean = |c: usize| {
        let x = &rec.data[c][first_raw..];
        x.iter().sum::<f64>() / x.len().max(1) as f64
    };
    let carrier_frequency_hz = raw_mean(0) / TAU;
    let mesh_frequency_hz = carrier_frequency_hz * model.params.ring_teeth as f64;
    let open_thread_fraction = raw_mean(1) / (2 * model.params.rollers) as f64;
    let times: Vec<f64> = rec.times.iter().step_by(factor).copied().collect();
    let first = times.partition_point(|t| *t < settings.settle);
    let filtered = |c: usize| -> Result<Vec<f64>> {
        let y = decimate(&rec.data[c], factor)?;
        Ok(y[first..].to_vec())
    };
    let circ = filtered(2)?;
    let axial = filtered(3)?;
    let spec = |x: &[f64]| -> Result<Spectrum> {
        amplitude_spectrum(x, settings.sample_rate_hz, Window::Hann, true)
            .map_err(|e| Error::from(e).context("roller-screw vibration: spectrum"))
    };
    let cs = spec(&circ)?;
    let ax = spec(&axial)?;
    let band = usable_band_hz(settings.sample_rate_hz, factor);
    let df = cs.bin_spacing_hz();
    let mesh_harmonics: Vec<f64> = (1..=20)
        .map(|k| k as f64 * mesh_frequency_hz)
        .take_while(|f| *f <= band)
        .map(|f| {
            cs.frequencies_hz
                .iter()
                .zip(&cs.amplitude)
                .filter(|(x, _)| (**x - f).abs() <= 2.0 * df)
                .map(|(_, a)| *a)
                .fold(0.0, f64::max)
        })
        .collect();
    let dominant_mesh_harmonic = (0..mesh_harmonics.len())
        .max_by(|a, b| mesh_harmonics[*a].total_cmp(&mesh_harmonics[*b]))
        .map(|k| k + 1);
    Ok(VibrationResult {
        mesh_harmonics,
        dominant_mesh_harmonic,
        carrier_frequency_hz,
        mesh_frequency_hz,
        rigid_body_mesh_frequency_hz: model.mesh_frequency_hz(),
        times: times[first..].to_vec(),
        mesh_peak: dominant_peak(&cs, 0.9 * mesh_frequency_hz, 1.1 * mesh_frequency_hz),
        dominant_circumferential: dominant_peak(&cs, 20.0, band),
        dominant_axial: dominant_peak(&ax, 20.0, band),
        usable_band_hz: band,
        open_thread_fraction,
        circumferential_acceleration: circ,
        axial_acceleration: axial,
        circumferential_spectrum: cs,
        axial_spectrum: ax,
    })
}

/// One case of the clearance sweep (seed §5.3 table).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ClearanceCase {
    /// `b_s = b_N` [µm].
    pub half_clearance_um: f64,
    /// Dominant axial vibration frequency of the nut [Hz].
    pub dominant_axial_hz: f64,
    /// Smallest axial acceleration in the steady window [m/s²].
    pub accel_min: f64,
    /// Largest axial acceleration in the steady window [m/s²].
    pub accel_max: f64,
    /// Mean share of thread pairs out of contact (see [`VibrationResult`]) [-].
    pub open_thread_fraction: f64,
    /// Power-weighted spectral centroid of the axial acceleration from
    /// 20 Hz to the usable band edge, `Σ f A² / Σ A²` (see [`spectral_centroid`]) [Hz]: where the
    /// energy of a broadband (impact) spectrum sits.
    pub axial_centroid_hz: f64,
    /// Mean-crossing ("apparent") frequency of the steady axial acceleration,
    /// the cycle count a time trace shows (see [`mean_crossing_frequency`])
    /// [Hz]: under impacts it follows the energy, not the largest line.
    pub apparent_axial_hz: f64,
    /// The run.
    #[serde(skip)]
    pub vibration: VibrationResult,
}

/// The clearance cases as one table (one row per half clearance).
pub fn clearance_table(cases: &[ClearanceCase]) -> Table {
    let col = |f: &dyn Fn(&ClearanceCase) -> f64| cases.iter().map(f).collect::<Vec<f64>>();
    columns(vec![
        ("half_clearance_um", col(&|c| c.half_clearance_um)),
        ("dominant_axial_hz", col(&|c| c.dominant_axial_hz)),
        ("accel_min", col(&|c| c.accel_min)),
        ("accel_max", col(&|c| c.accel_max)),
        ("open_thread_fraction", col(&|c| c.open_thread_fraction)),
        ("axial_centroid_hz", col(&|c| c.axial_centroid_hz)),
        ("apparent_axial_hz", col(&|c| c.apparent_axial_hz)),
    ])
}

/// Seed §5.3: the vibration run for each half clearance `b_s = b_N` [µm], in
/// parallel (rayon); the result is in input order and independent of the
/// number of threads (each case is a deterministic serial run). The axial
/// load regime is the one of `params` (steady `F_a`, or reversing with
/// [`axial_load_amplitude`](RollerScrewParams::axial_load_amplitude) `> |F_a|`).
pub fn clearance_sweep(
    params: &RollerScrewParams,
    half_clearances_um: &[f64],
    settings: &RunSettings,
) -> Result<Vec<ClearanceCase>> {
    half_clearances_um
        .par_iter()
        .map(|b| {
            let mut p = params.clone();
            p.screw_half_clearance = b * 1e-6;
            p.nut_half_clearance = b * 1e-6;
            let v = vibration(&RollerScrew::new(p)?, settings)?;
            let min = v
                .axial_acceleration
                .iter()
                .cloned()
                .fold(f64::INFINITY, f64::min);
            let max = v
                .axial_acceleration
                .iter()
                .cloned()
                .fold(f64::NEG_INFINITY, f64::max);
            Ok(ClearanceCase {
                half_clearance_um: *b,
                dominant_axial_hz: v.dominant_axial.map(|p| p.frequency_hz).unwrap_or(f64::NAN),
                accel_min: min,
                accel_max: max,
                open_thread_fraction: v.open_thread_fraction,
                axial_centroid_hz: spectral_centroid(&v.axial_spectrum, 20.0, v.usable_band_hz)
                    .unwrap_or(f64::NAN),
                apparent_axial_hz: mean_crossing_frequency(
                    &v.axial_acceleration,
                    settings.sample_rate_hz,
                )
                .unwrap_or(f64::NAN),
                vibration: v,
            })
        })
        .collect()
}

/// Vibration signature of one condition (healthy or faulty).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Signature {
    /// Condition label.
    pub condition: String,
    /// The run.
    #[serde(flatten)]
    pub vibration: VibrationResult,
    /// Time-domain features of the circumferential acceleration.
    pub circumferential_features: Option<Features>,
    /// Time-domain features of the axial acceleration.
    pub axial_features: Option<Features>,
    /// Sidebands of the mesh frequency spaced by the fault frequency (3 orders).
    pub sidebands: Sidebands,
    /// Fault characteristic frequency used for the sidebands [Hz].
    pub fault_frequency_hz: f64,
}

/// Characteristic frequencies of the two faults at carrier frequency `f_p`
/// and screw frequency `f_s` [Hz]:
/// ```text
/// chipped roller tooth: f_m / Z_c        (the tooth meshes once per roller turn relative to the carrier)
/// pitted screw flank:   n_r |f_s − f_p|  (each roller contact passes the pit once per relative turn)
/// ```
pub fn fault_frequencies(params: &RollerScrewParams, carrier_hz: f64) -> (f64, f64) {
    let fs = params.screw_speed / TAU;
    (
        carrier_hz * params.ring_teeth as f64 / params.roller_teeth as f64,
        params.rollers as f64 * (fs - carrier_hz).abs(),
    )
}

/// Seed §6 outlook: healthy, chipped-tooth and pitted-flank signatures, in
/// parallel (order: healthy, chipped tooth, pitted flank).
pub fn fault_signatures(
    params: &RollerScrewParams,
    chipped: super::ChippedTooth,
    pitted: super::PittedFlank,
    settings: &RunSettings,
) -> Result<Vec<Signature>> {
    let mut healthy = params.clone();
    healthy.chipped_tooth = None;
    healthy.pitted_flank = None;
    let mut c = healthy.clone();
    c.chipped_tooth = Some(chipped);
    let mut pf = healthy.clone();
    pf.pitted_flank = Some(pitted);
    let cases = [
        ("healthy", healthy, 0usize),
        ("chipped roller tooth", c, 1),
        ("pitted screw flank", pf, 2),
    ];
    cases
        .par_iter()
        .map(|(name, p, kind)| {
            let v = vibration(&RollerScrew::new(p.clone())?, settings)?;
            let (f_tooth, f_pit) = fault_frequencies(p, v.carrier_frequency_hz);
            let ff = if *kind == 2 { f_pit } else { f_tooth };
            let sidebands =
                sideband_amplitudes(&v.circumferential_spectrum, v.mesh_frequency_hz, ff, 3)
                    .unwrap_or_default();
            Ok(Signature {
                condition: name.to_string(),
                circumferential_features: features(&v.circumferential_acceleration).ok(),
                axial_features: features(&v.axial_acceleration).ok(),
                sidebands,
                fault_frequency_hz: ff,
                vibration: v,
            })
        })
        .collect()
}

/// One natural mode of the linearised loaded screw (see
/// [`RollerScrew::linearise`](super::RollerScrew)).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ScrewMode {
    /// Natural frequency [Hz]: `sqrt(max(Re λ, 0))/2π` undamped, `|s|/2π` damped.
    pub frequency_hz: f64,
    /// Damped natural frequency `Im s / 2π` [Hz] (equal to `frequency_hz` undamped).
    pub damped_frequency_hz: f64,
    /// Damping ratio `−Re s/|s|` [-] (0 undamped).
    pub damping_ratio: f64,
    /// Share of the modal kinetic energy in the axial coordinates
    /// `z_s, z_N, z_ci`: `Σ_z m_i |φ_i|²` (`Σ m_i |φ_i|² = 1`) [-].
    pub axial_fraction: f64,
    /// Share in the rotations `θ_s, θ_p, θ_N, θ_ci` [-].
    pub torsional_fraction: f64,
    /// The coordinate with the largest kinetic energy share.
    pub dominant_coordinate: String,
}

/// Modes of the loaded screw with every flank in contact.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ScrewModes {
    /// Axial load the screw is linearised under \[N\].
    pub axial_load: f64,
    /// Number of coordinates `11 + 4 n_r` [-].
    pub dofs: usize,
    /// `K φ = λ M φ` (damping ignored), ascending.
    pub undamped: Vec<ScrewMode>,
    /// Oscillating modes of `M q'' + C q' + K q = 0`, ascending damped frequency.
    /// The regularised screw–roller friction (`∂f/∂v = μ |F_R| / v_ε`) is a
    /// stiff damper that acts almost as a rolling constraint, so these are
    /// the modes a rolling screw shows.
    pub damped: Vec<ScrewMode>,
    /// Largest `|Im λ| / |λ|` of the undamped problem (`λ = ω²`) [-]: 0 when
    /// the non-symmetric `K` still has real eigenvalues, 1 at most.
    pub max_non_conservative_ratio: f64,
}

/// Natural modes of the loaded screw with every flank in contact:
/// ```text
/// K φ = λ M φ,  λ ∈ ℂ,  f = sqrt(max(Re λ, 0))/2π          undamped
/// [0 I; −M⁻¹K −M⁻¹C] x = s x,  f = |s|/2π,  ζ = −Re s/|s|   damped
/// ```
/// `K`, `C` from [`RollerScrew::linearise`](super::RollerScrew) (clearances
/// closed, mean mesh stiffness). `K` is not symmetric (the seed's radial
/// thrust `F_sr = F_sa tan(β/2)` and `F_Nd = F_Na tan λ_N` do not derive from
/// a potential), so the non-symmetric solvers of [`crate::modal`] are used.
pub fn modes(model: &RollerScrew) -> Result<ScrewModes> {
    let lin = model.linearise();
    let n = model.dofs();
    let full = |a: &crate::system::DenseMatrix| -> Vec<f64> {
        (0..n * n).map(|idx| a[(idx % n, idx / n)]).collect()
    };
    let (k, c) = (full(&lin.stiffness), full(&lin.damping));
    let m: Vec<f64> = (0..n).map(|i| lin.mass[(i, i)]).collect();
    let err = |e: crate::modal::ModalError| Error::from(e).context("roller-screw modes");
    let names: Vec<String> = (0..n).map(|i| model.dof_name(i)).collect();
    let describe = |shape: &[f64], f: f64, fd: f64, zeta: f64| {
        let energy: Vec<f64> = (0..n).map(|i| m[i] * shape[i] * shape[i]).collect();
        let share = |prefix: &str| {
            (0..n)
                .filter(|i| names[*i].starts_with(prefix))
                .map(|i| energy[i])
                .sum::<f64>()
        };
        let dominant = (0..n)
            .max_by(|a, b| energy[*a].total_cmp(&energy[*b]))
            .unwrap_or(0);
        ScrewMode {
            frequency_hz: f,
            damped_frequency_hz: fd,
            damping_ratio: zeta,
            axial_fraction: share("z_"),
            torsional_fraction: share("theta_"),
            dominant_coordinate: names[dominant].clone(),
        }
    };
    let undamped_modes = nonsymmetric_modes(&m, &k, n).map_err(err)?;
    let max_non_conservative_ratio = undamped_modes
        .iter()
        .map(|md| {
            md.eigenvalue_im.abs()
                / md.eigenvalue_re
                    .hypot(md.eigenvalue_im)
                    .max(f64::MIN_POSITIVE)
        })
        .fold(0.0, f64::max);
    let undamped = undamped_modes
        .iter()
        .map(|md| describe(&md.shape_modulus, md.frequency_hz, md.frequency_hz, 0.0))
        .collect();
    let damped = state_space_modes(&m, &c, &k, n)
        .map_err(err)?
        .iter()
        .map(|md| {
            describe(
                &md.shape_modulus,
                md.natural_frequency_hz,
                md.damped_frequency_hz,
                md.damping_ratio,
            )
        })
        .collect();
    Ok(ScrewModes {
        axial_load: model.params.axial_load,
        dofs: n,
        undamped,
        damped,
        max_non_conservative_ratio,
    })
}
