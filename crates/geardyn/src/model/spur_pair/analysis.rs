//! The spur pair's analyses with typed results: the time response at the
//! model's speed and the spectrum of its steady-state DTE. (The frequency
//! sweep is [`super::frequency_sweep`].)
use super::SpurPair;
use crate::integrate::{solve, Method, Monitor, Monitored, Observer, Recorder, Span, Stats};
use crate::signal::{
    amplitude_spectrum, dominant_peak, find_peaks, order_table, OrderPeak, Peak, Spectrum,
    SteadyWindow, Window,
};
use crate::system::StructuralSystem;
use crate::table::{columns, Table, Tables};
use crate::{Error, Result};
use std::f64::consts::TAU;

/// How the time response is run.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TimeSettings {
    /// Simulated time \[s\], `> 0`.
    pub duration: f64,
    /// Output sample rate \[Hz\], `≥ 1/duration` (at least two samples).
    pub sample_rate_hz: f64,
    /// Start of the steady-state window of the statistics and spectrum \[s\].
    pub steady_state_from: f64,
    /// Integrator.
    pub method: Method,
    /// Initial DTE `q(0)` \[m\] and its rate `q'(0)` [m/s]; `None` starts at the
    /// static deflection under the mean load, at rest.
    pub initial_state: Option<[f64; 2]>,
}

impl TimeSettings {
    /// Checks the settings (the method's own fields included).
    pub fn validate(&self) -> Result<()> {
        crate::check::Checker::new()
            .positive("run.duration", self.duration, "s")
            .positive("run.sample_rate_hz", self.sample_rate_hz, "Hz")
            .require(
                self.sample_rate_hz * self.duration >= 1.0,
                "run.sample_rate_hz",
                self.sample_rate_hz,
                "Hz",
                &format!(
                    ">= 1/run.duration = {} Hz (at least two samples)",
                    1.0 / self.duration
                ),
            )
            .require(
                self.sample_rate_hz * self.duration <= crate::integrate::MAX_SAMPLES as f64,
                "run.sample_rate_hz",
                self.sample_rate_hz,
                "Hz",
                &format!(
                    "<= {:e} samples / run.duration = {} Hz",
                    crate::integrate::MAX_SAMPLES as f64,
                    crate::error::show(crate::integrate::MAX_SAMPLES as f64 / self.duration)
                ),
            )
            .require(
                self.steady_state_from >= 0.0 && self.steady_state_from < self.duration,
                "run.steady_state_from",
                self.steady_state_from,
                "s",
                "in [0, run.duration)",
            )
            .finish()?;
        if let Some(x) = self.initial_state {
            crate::check::Checker::new()
                .finite("initial.dte_um", x[0] * 1e6, "µm")
                .finite("initial.dte_velocity", x[1], "m/s")
                .finish()?;
        }
        self.method.validate().map_err(|e| e.in_section("solver"))
    }
}

/// The time response of the spur pair (scalars; the series are its [`Tables`]).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TimeResponse {
    /// Natural frequency at mean stiffness `ω_n/2π` [Hz].
    pub natural_frequency_hz: f64,
    /// Mesh frequency `z_1 Ω_1 / 2π` [Hz].
    pub mesh_frequency_hz: f64,
    /// `ω_m / ω_n` [-].
    pub frequency_ratio: f64,
    /// Static deflection under the mean load, in contact \[m\].
    pub static_deflection: f64,
    /// Start of the steady-state window \[s\].
    pub steady_state_from: f64,
    /// Integrator (`euler`, `rk4`, `dopri`, `newmark`).
    pub method: &'static str,
    /// Mean DTE over the steady window \[m\].
    pub dte_mean: f64,
    /// RMS of the DTE about its mean over the steady window \[m\].
    pub dte_rms_ac: f64,
    /// Peak-to-peak DTE over the steady window \[m\].
    pub dte_peak_to_peak: f64,
    /// Largest mesh force over the steady window \[N\].
    pub mesh_force_max: f64,
    /// Smallest mesh force over the steady window \[N\].
    pub mesh_force_min: f64,
    /// Dynamic factor `F_max / F_m`: largest dynamic mesh force over the mean
    /// (static) mesh force `T_1 / r_b1` [-] (1 for a static mesh).
    pub dynamic_factor: f64,
    /// Fraction of the steady samples with the drive flank not in contact
    /// (teeth apart or on the back flank) [-].
    pub contact_loss_fraction: f64,
    /// Samples recorded.
    pub samples: usize,
    /// Work counters of the run.
    pub stats: Stats,
    /// Where the inertias and the mean mesh stiffness came from, when the
    /// scenario gives a face width or a material (absent otherwise; filled by
    /// [`crate::analysis::spur_pair`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub inputs: Option<crate::scenario::spur_pair::DerivedInputs>,
    /// `t` [s] and every output (`dte` [m], `dte_velocity` [m/s],
    /// `dte_acceleration` [m/s²], `mesh_force` [N], `mesh_stiffness` [N/m],
    /// `contact` [-]: 1 drive flank, 0 apart, −1 back flank).
    #[serde(skip)]
    pub series: Table,
}

impl Tables for TimeResponse {
    fn tables(&self) -> Vec<(String, Table)> {
        vec![("time".into(), self.series.clone())]
    }
}

/// Forwards each sample to a sink and to the steady-window statistics.
/// The steady window holds the DTE (column 0) and the mesh force (column 1)
/// of [`SteadyWindow`]; `apart` counts its samples out of contact.
struct Tee<'a> {
    sink: &'a mut dyn Observer,
    steady: SteadyWindow,
    contact: usize,
    apart: usize,
    samples: usize,
}

impl Observer for Tee<'_> {
    fn observe(&mut self, t: f64, outputs: &[f64]) {
        self.samples += 1;
        let before = self.steady.count();
        self.steady.add(t, outputs);
        if self.steady.count() > before && outputs[self.contact] <= 0.0 {
            self.apart += 1;
        }
        self.sink.observe(t, outputs);
    }
    fn cancelled(&self) -> bool {
        self.sink.cancelled()
    }
}

/// Integrates the spur pair over `settings` and reduces the steady window.
/// A run that does not complete is [`Error::Run`] with its samples.
pub fn time(
    model: &SpurPair,
    settings: &TimeSettings,
    monitor: &dyn Monitor,
) -> Result<TimeResponse> {
    settings.validate()?;
    let span = Span::new(0.0, settings.duration, 1.0 / settings.sample_rate_hz);
    let mut recorder = Recorder::new(model.output_names(), span.sample_count());
    match time_streamed(model, settings, monitor, &mut recorder) {
        Ok(mut r) => {
            r.series = Table::from_recorder(&recorder);
            Ok(r)
        }
        Err(Error::Run { what, status, .. }) => Err(Error::Run {
            what,
            status,
            samples: Box::new(Table::from_recorder(&recorder)),
        }),
        Err(e) => Err(e),
    }
}

/// [`time`] with the samples passed to `sink` as they are computed (in time
/// order; columns [`SpurPair::output_names`] after `t`) instead of being kept:
/// the memory of the run does not grow with its duration. The result's
/// `series` is empty; its statistics equal [`time`]'s bit for bit. A sink
/// that answers `cancelled()` stops the run (e.g. after a failed write).
pub fn time_streamed(
    model: &SpurPair,
    settings: &TimeSettings,
    monitor: &dyn Monitor,
    sink: &mut dyn Observer,
) -> Result<TimeResponse> {
    settings.validate()?;
    let span = Span::new(0.0, settings.duration, 1.0 / settings.sample_rate_hz);
    let [q0, v0] = settings
        .initial_state
        .unwrap_or([model.static_deflection(), 0.0]);
    let names = model.output_names();
    let at = |n: &str| names.iter().position(|x| x == n).unwrap_or(0);
    let mut tee = Tee {
        steady: SteadyWindow::over(
            vec![at("dte"), at("mesh_force")],
            settings.steady_state_from,
        ),
        contact: at("contact"),
        apart: 0,
        sink,
        samples: 0,
    };
    let outcome = {
        let mut observer = Monitored {
            inner: &mut tee,
            monitor,
            label: "spur-pair",
        };
        solve(model, &settings.method, &[q0], &[v0], &span, &mut observer)?
    };
    if !outcome.status.is_completed() {
        return Err(Error::Run {
            what: "spur-pair time".into(),
            status: outcome.status,
            samples: Box::new(Table::new()),
        });
    }
    let (dte, force) = (tee.steady.stats(0), tee.steady.stats(1));
    Ok(TimeResponse {
        natural_frequency_hz: model.natural_frequency() / TAU,
        mesh_frequency_hz: model.mesh_frequency / TAU,
        frequency_ratio: model.mesh_frequency / model.natural_frequency(),
        static_deflection: model.static_deflection(),
        steady_state_from: settings.steady_state_from,
        method: settings.method.name(),
        dte_mean: dte.mean,
        dte_rms_ac: dte.rms_ac,
        dte_peak_to_peak: dte.max - dte.min,
        mesh_force_max: force.max,
        mesh_force_min: force.min,
        dynamic_factor: force.max / model.mean_force,
        contact_loss_fraction: tee.apart as f64 / tee.steady.count().max(1) as f64,
        samples: tee.samples,
        stats: outcome.stats,
        inputs: None,
        series: Table::new(),
    })
}

/// The spectrum of the steady-state DTE beside the time response it comes from.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SpectrumResponse {
    /// The time response (its statistics; its series are a table).
    pub time: TimeResponse,
    /// Mesh frequency [Hz].
    pub mesh_frequency_hz: f64,
    /// Natural frequency [Hz].
    pub natural_frequency_hz: f64,
    /// Sample rate of the spectrum [Hz].
    pub sample_rate_hz: f64,
    /// Nyquist frequency `sample_rate_hz / 2` [Hz].
    pub nyquist_hz: f64,
    /// True when the mesh frequency is at or above Nyquist: the DTE's mesh
    /// line then aliases (raise `run.sample_rate_hz`).
    pub mesh_frequency_aliased: bool,
    /// Largest line (interpolated).
    pub dominant: Option<Peak>,
    /// `dominant.frequency_hz / mesh_frequency_hz` [-].
    pub dominant_mesh_order: Option<f64>,
    /// The eight largest lines at least `f_m / 4` apart, with their mesh orders.
    pub peaks: Vec<OrderPeak>,
    /// One-sided amplitude spectrum of the DTE (Hann, mean removed) [m].
    #[serde(skip)]
    pub spectrum: Spectrum,
}

impl Tables for SpectrumResponse {
    fn tables(&self) -> Vec<(String, Table)> {
        let mut t = self.time.tables();
        t.push((
            "spectrum".into(),
            columns(vec![
                ("frequency_hz", self.spectrum.frequencies_hz.clone()),
                ("dte_amplitude", self.spectrum.amplitude.clone()),
            ]),
        ));
        t
    }
}

/// The time response and the Hann amplitude spectrum of its steady-state DTE.
pub fn spectrum(
    model: &SpurPair,
    settings: &TimeSettings,
    monitor: &dyn Monitor,
) -> Result<SpectrumResponse> {
    let time = time(model, settings, monitor)?;
    let first = time.series.column("t").map_or(0, |t| {
        t.partition_point(|x| *x < settings.steady_state_from)
    });
    let dte = &time.series.column("dte").unwrap_or(&[])[first..];
    let fs = settings.sample_rate_hz;
    let spec = amplitude_spectrum(dte, fs, Window::Hann, true)
        .map_err(|e| Error::from(e).context("spur-pair spectrum of the steady-state DTE"))?;
    let mesh_hz = model.mesh_frequency / TAU;
    let dominant = dominant_peak(&spec, 0.0, fs / 2.0);
    let peaks = order_table(&find_peaks(&spec, 8, mesh_hz / 4.0), mesh_hz);
    Ok(SpectrumResponse {
        mesh_frequency_hz: mesh_hz,
        natural_frequency_hz: model.natural_frequency() / TAU,
        sample_rate_hz: fs,
        nyquist_hz: fs / 2.0,
        mesh_frequency_aliased: mesh_hz >= fs / 2.0,
        dominant_mesh_order: dominant.map(|p| p.frequency_hz / mesh_hz),
        dominant,
        peaks,
        spectrum: spec,
        time,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::{DormandPrince, Silent};
    use crate::model::spur_pair::SpurPairParams;

    fn settings(method: Method) -> TimeSettings {
        TimeSettings {
            duration: 0.02,
            sample_rate_hz: 200_000.0,
            steady_state_from: 0.01,
            method,
            initial_state: None,
        }
    }

    #[test]
    fn linear_pair_without_excitation_stays_at_its_static_deflection() {
        // No stiffness variation, no error, no backlash: the static state
        // q = F_m / k_m is an equilibrium, so the dynamic factor is 1 and
        // the DTE does not move (closed form).
        let mut p = SpurPairParams::example();
        p.mesh_stiffness_amplitude = 0.0;
        p.transmission_error = 0.0;
        p.half_backlash = 0.0;
        let m = SpurPair::new(p).unwrap();
        let r = time(&m, &settings(Method::Rk4 { step: 2e-6 }), &Silent).unwrap();
        assert!(
            (r.dynamic_factor - 1.0).abs() < 1e-9,
            "{}",
            r.dynamic_factor
        );
        assert!(r.dte_rms_ac < 1e-15, "{}", r.dte_rms_ac);
        assert!((r.dte_mean - m.static_deflection()).abs() < 1e-15);
        assert_eq!(r.contact_loss_fraction, 0.0);
    }

    #[test]
    fn streamed_statistics_equal_the_two_pass_statistics_of_the_series() {
        // The one-pass window statistics against `series_stats` (two passes
        // over the recorded steady window, the definition): mean, extremes
        // and contact loss bit for bit, the shifted one-pass RMS to round-off.
        let m = SpurPair::new(SpurPairParams::example()).unwrap();
        let s = settings(Method::Rk4 { step: 2e-6 });
        let r = time(&m, &s, &Silent).unwrap();
        let t = r.series.column("t").unwrap();
        let first = t.partition_point(|x| *x < s.steady_state_from);
        let dte = &r.series.column("dte").unwrap()[first..];
        let two = crate::signal::series_stats(dte);
        assert_eq!(r.dte_mean.to_bits(), two.mean.to_bits());
        assert_eq!(r.dte_peak_to_peak.to_bits(), (two.max - two.min).to_bits());
        assert!(
            (r.dte_rms_ac - two.rms_ac).abs() <= 1e-12 * two.rms_ac,
            "{} vs {}",
            r.dte_rms_ac,
            two.rms_ac
        );
        let mut discard = crate::integrate::Discard;
        let streamed = time_streamed(&m, &s, &Silent, &mut discard).unwrap();
        assert_eq!(streamed.dte_rms_ac.to_bits(), r.dte_rms_ac.to_bits());
        assert_eq!(
            streamed.dynamic_factor.to_bits(),
            r.dynamic_factor.to_bits()
        );
        assert_eq!(streamed.samples, r.samples);
        assert_eq!(streamed.series.rows(), 0);
    }

    #[test]
    fn spectrum_of_the_example_peaks_at_the_mesh_frequency() {
        // The example pair runs at Ω = 0.6 below resonance: the stiffness
        // variation and the error excite the mesh frequency (3750 Hz,
        // z_1 · 9000 rpm / 60) first.
        let m = SpurPair::new(SpurPairParams::example()).unwrap();
        let s = settings(Method::DormandPrince(DormandPrince {
            rtol: 1e-8,
            atol: 1e-14,
            max_step: 2e-6,
            ..Default::default()
        }));
        let r = spectrum(&m, &s, &Silent).unwrap();
        assert!((r.mesh_frequency_hz - 3750.0).abs() < 1e-9);
        let order = r.dominant_mesh_order.unwrap();
        assert!((order - 1.0).abs() < 0.01, "dominant order {order}");
        assert!(!r.mesh_frequency_aliased);
        assert!(r.time.dynamic_factor > 1.0);
        assert_eq!(r.tables().len(), 2);
    }

    #[test]
    fn a_diverging_run_is_a_run_error_with_its_samples() {
        // Forward Euler on an undamped oscillator grows by (1 + (ω h)²)^(1/2)
        // per step: with ω h = 2 it diverges quickly. Not an input error.
        let mut p = SpurPairParams::example();
        p.damping_ratio = 0.0;
        let m = SpurPair::new(p).unwrap();
        let h = 2.0 / m.natural_frequency();
        let s = TimeSettings {
            duration: 0.02,
            sample_rate_hz: 1e5,
            steady_state_from: 0.0,
            method: Method::ForwardEuler { step: h },
            initial_state: None,
        };
        let e = time(&m, &s, &Silent).unwrap_err();
        assert!(!e.is_input(), "{e}");
        assert!(e.to_string().contains("diverged"), "{e}");
        match e {
            Error::Run { samples, .. } => assert!(samples.rows() > 1),
            other => panic!("{other}"),
        }
    }
}
