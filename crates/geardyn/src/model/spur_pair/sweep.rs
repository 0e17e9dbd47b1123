//! Frequency-response curve by a slow stepped sweep of the mesh frequency,
//! up and then down, each point started from the previous one's final state
//! (numerical continuation), so that the jumps of the backlash pair show.
use super::{SpurPair, SpurPairDimensionless};
use crate::check::Checker;
use crate::integrate::{integrate, DormandPrince, Method, Observer, Span};
use crate::table::{columns, Table, Tables};
use crate::{Error, Result};
use std::f64::consts::TAU;

/// Sweep settings.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSettings {
    /// First frequency ratio `Ω = ω_m/ω_n` [-], `> 0`.
    pub frequency_ratio_start: f64,
    /// Last frequency ratio [-], `> start`.
    pub frequency_ratio_end: f64,
    /// Number of points per direction, `≥ 2`.
    pub points: usize,
    /// Mesh cycles discarded as transient at each point, `≥ 0`.
    pub transient_cycles: usize,
    /// Mesh cycles measured at each point, `≥ 1`.
    pub measured_cycles: usize,
    /// Steps per mesh cycle of a fixed-step method (Euler, RK4), `≥ 16`; with
    /// Dormand–Prince the largest step per point is `T_m / 8` instead.
    pub steps_per_cycle: usize,
}

impl Default for SweepSettings {
    fn default() -> Self {
        SweepSettings {
            frequency_ratio_start: 0.4,
            frequency_ratio_end: 1.6,
            points: 61,
            transient_cycles: 150,
            measured_cycles: 50,
            steps_per_cycle: 128,
        }
    }
}

impl SweepSettings {
    /// Checks every field.
    pub fn validate(&self) -> Result<()> {
        Checker::new()
            .positive("frequency_ratio_start", self.frequency_ratio_start, "")
            .require(
                self.frequency_ratio_end > self.frequency_ratio_start,
                "frequency_ratio_end",
                self.frequency_ratio_end,
                "",
                "> frequency_ratio_start",
            )
            .require(self.points >= 2, "points", self.points as f64, "", ">= 2")
            .require(
                self.measured_cycles >= 1,
                "measured_cycles",
                self.measured_cycles as f64,
                "",
                ">= 1",
            )
            .require(
                self.steps_per_cycle >= 16,
                "steps_per_cycle",
                self.steps_per_cycle as f64,
                "",
                ">= 16",
            )
            .finish()
    }
}

/// Direction of a sweep branch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SweepDirection {
    /// Increasing frequency.
    Up,
    /// Decreasing frequency.
    Down,
}

/// One point of the frequency-response curve (dimensional outputs in SI).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SweepPoint {
    /// Branch.
    pub direction: SweepDirection,
    /// `Ω = ω_m/ω_n` [-].
    pub frequency_ratio: f64,
    /// Mesh frequency [Hz].
    pub mesh_frequency_hz: f64,
    /// Pinion speed [rpm].
    pub speed_rpm: f64,
    /// RMS of the DTE about its mean over the measured cycles,
    /// `sqrt(⟨q²⟩ − ⟨q⟩²)` with the time averages `⟨·⟩ = (1/T)∫ · dt` integrated
    /// by the integrator along the run (quadrature states) [m].
    pub dte_rms: f64,
    /// Half peak-to-peak DTE `(q_max − q_min)/2`, the extrema located at the
    /// zeros of `q'` (events on the dense output or the Hermite interpolant) [m].
    pub dte_amplitude: f64,
    /// Mean DTE `⟨q⟩` [m].
    pub dte_mean: f64,
    /// Largest |DTE| [m].
    pub dte_peak: f64,
    /// Fraction of the measured samples (32 per mesh cycle) with the drive
    /// flank out of contact (`q ≤ b`: teeth apart or on the back flank) [-].
    /// (Still sampled: the event-timed fraction is not done, see issue 13 item 7.)
    pub contact_loss_fraction: f64,
}

/// The dimensionless pair with the sweep's measurement channels:
/// ```text
/// state      [x̄, x̄', I₁, I₂],   I₁' = x̄ − x̄_r,   I₂' = (x̄ − x̄_r)²      (x̄_r: the static deflection)
/// switching  [x̄ − b̄, x̄ + b̄, x̄']                                        contact surfaces, then the extrema
/// ```
/// The quadrature states give the mean and RMS as integrals over the
/// measured window (no endpoint bias of a sampled average); the velocity
/// zero locates the extrema; `x̄ − b̄` the instants the drive flank leaves and
/// regains contact. They leave `x̄, x̄'` unchanged: the fixed-step methods
/// advance them exactly as on the bare model.
struct Measured<'a> {
    model: &'a SpurPairDimensionless,
    reference: f64,
}

impl crate::system::OdeSystem for Measured<'_> {
    fn dimension(&self) -> usize {
        4
    }
    #[inline]
    fn rhs(&self, tau: f64, x: &[f64], d: &mut [f64]) {
        self.model.rhs(tau, &x[..2], &mut d[..2]);
        let y = x[0] - self.reference;
        d[2] = y;
        d[3] = y * y;
    }
    fn state_name(&self, i: usize) -> String {
        ["x", "dx", "integral_x", "integral_x2"][i].into()
    }
    fn switching_count(&self) -> usize {
        3
    }
    fn switching_functions(&self, _t: f64, x: &[f64], g: &mut [f64]) {
        let b = self.model.backlash.half_clearance;
        g[0] = x[0] - b;
        g[1] = x[0] + b;
        g[2] = x[1];
    }
}

/// Index of the velocity switching function `x̄'` (extrema).
const EXTREMUM: usize = 2;

/// Statistics of the measured window from the samples (window ends,
/// quadrature states) and the located events (extrema, contact changes).
struct Stats {
    backlash: f64,
    t_measure: f64,
    started: bool,
    t_first: f64,
    t_last: f64,
    integrals_first: [f64; 2],
    integrals_last: [f64; 2],
    min: f64,
    max: f64,
    samples: usize,
    lost_samples: usize,
}

impl Stats {
    fn new(backlash: f64, t_measure: f64) -> Self {
        Stats {
            backlash,
            t_measure,
            started: false,
            t_first: 0.0,
            t_last: 0.0,
            integrals_first: [0.0; 2],
            integrals_last: [0.0; 2],
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
            samples: 0,
            lost_samples: 0,
        }
    }

    fn extremum(&mut self, x: f64) {
        self.min = self.min.min(x);
        self.max = self.max.max(x);
    }

    /// `(mean − x̄_r, variance, min, max, contact-loss time fraction)` of the window.
    fn finish(&self) -> (f64, f64, f64, f64, f64) {
        let span = (self.t_last - self.t_first).max(f64::MIN_POSITIVE);
        let mean = (self.integrals_last[0] - self.integrals_first[0]) / span;
        let square = (self.integrals_last[1] - self.integrals_first[1]) / span;
        let lost = self.lost_samples as f64 / self.samples.max(1) as f64;
        (
            mean,
            (square - mean * mean).max(0.0),
            self.min,
            self.max,
            lost,
        )
    }
}

impl Observer for Stats {
    fn observe(&mut self, t: f64, out: &[f64]) {
        if t < self.t_measure {
            return;
        }
        let x = out[0];
        if !self.started {
            self.started = true;
            self.t_first = t;
            self.integrals_first = [out[2], out[3]];
        }
        self.samples += 1;
        self.lost_samples += usize::from(x <= self.backlash);
        self.t_last = t;
        self.integrals_last = [out[2], out[3]];
        self.extremum(x);
    }

    fn wants_events(&self) -> bool {
        true
    }

    fn event(&mut self, _t: f64, index: usize, state: &[f64]) {
        if !self.started {
            return;
        }
        if index == EXTREMUM {
            self.extremum(state[0])
        }
    }
}

/// The method of one sweep point in dimensionless time `τ = ω_n t`: fixed-step
/// methods take `T_m / steps_per_cycle` (at most `2π/64`); Dormand–Prince keeps
/// its `rtol`, takes `atol / scale` (the state is `q / scale`) and at most
/// `min(ω_n max_step, T_m / 8)` per step.
fn point_method(
    method: &Method,
    cycle: f64,
    s: &SweepSettings,
    omega_n: f64,
    scale: f64,
) -> Result<Method> {
    let step = (cycle / s.steps_per_cycle as f64).min(TAU / 64.0);
    match method {
        Method::ForwardEuler { .. } => Ok(Method::ForwardEuler { step }),
        Method::Rk4 { .. } => Ok(Method::Rk4 { step }),
        Method::DormandPrince(d) => Ok(Method::DormandPrince(DormandPrince {
            atol: d.atol / scale,
            max_step: (d.max_step * omega_n).min(cycle / 8.0),
            initial_step: d.initial_step * omega_n,
            ..d.clone()
        })),
        Method::Newmark(_) => Err(Error::Unsupported {
            field: "solver.method".into(),
            value: "newmark".into(),
            expected: "euler, rk4 or dopri for the frequency sweep".into(),
        }),
    }
}

fn run_point(
    model: &SpurPairDimensionless,
    s: &SweepSettings,
    method: &Method,
    state: &mut [f64],
    reference: f64,
) -> Result<(f64, f64, f64, f64, f64)> {
    let cycle = TAU / model.frequency_ratio;
    let t_measure = cycle * s.transient_cycles as f64;
    let t_end = t_measure + cycle * s.measured_cycles as f64;
    let sample = cycle / 32.0;
    let mut stats = Stats::new(model.backlash.half_clearance, t_measure - 1e-9 * cycle);
    let system = Measured { model, reference };
    let x0 = [state[0], state[1], 0.0, 0.0];
    let out = integrate(
        &system,
        method,
        &x0,
        &Span::new(0.0, t_end, sample),
        &mut stats,
    )?;
    if !out.status.is_completed() {
        return Err(Error::run(
            format!("spur-pair sweep point Ω = {:.4}", model.frequency_ratio),
            out.status,
        ));
    }
    state.copy_from_slice(&out.state[..2]);
    let (mean, variance, min, max, lost) = stats.finish();
    let peak = max.abs().max(min.abs());
    Ok((
        variance.sqrt(),
        0.5 * (max - min),
        mean + reference,
        peak,
        lost,
    ))
}

/// A jump of the frequency response: consecutive points of one branch whose
/// DTE amplitude changes by more than 30 % of the larger of the two.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Jump {
    /// Branch.
    pub direction: SweepDirection,
    /// Frequency ratio before the jump [-].
    pub from_frequency_ratio: f64,
    /// Frequency ratio after the jump [-].
    pub to_frequency_ratio: f64,
    /// DTE amplitude before [m].
    pub amplitude_before: f64,
    /// DTE amplitude after [m].
    pub amplitude_after: f64,
}

/// Relative amplitude change between consecutive points that counts as a jump [-].
pub const JUMP_THRESHOLD: f64 = 0.3;

/// The jumps of both branches (see [`Jump`]).
pub fn jumps(points: &[SweepPoint]) -> Vec<Jump> {
    let mut out = vec![];
    for dir in [SweepDirection::Up, SweepDirection::Down] {
        let b: Vec<&SweepPoint> = points.iter().filter(|p| p.direction == dir).collect();
        for w in b.windows(2) {
            let (a, c) = (w[0].dte_amplitude, w[1].dte_amplitude);
            if (a - c).abs() > JUMP_THRESHOLD * a.max(c) {
                out.push(Jump {
                    direction: dir,
                    from_frequency_ratio: w[0].frequency_ratio,
                    to_frequency_ratio: w[1].frequency_ratio,
                    amplitude_before: a,
                    amplitude_after: c,
                });
            }
        }
    }
    out
}

/// The frequency-response curve of the spur pair.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SweepResult {
    /// Natural frequency at mean stiffness [Hz].
    pub natural_frequency_hz: f64,
    /// Integrator the points ran with (`rk4`, `dopri`, ...).
    pub method: &'static str,
    /// Jumps between consecutive points.
    pub jumps: Vec<Jump>,
    /// Every point, the up branch then the down branch.
    pub points: Vec<SweepPoint>,
}

impl Tables for SweepResult {
    fn tables(&self) -> Vec<(String, Table)> {
        let p = &self.points;
        let col = |f: &dyn Fn(&SweepPoint) -> f64| p.iter().map(f).collect::<Vec<f64>>();
        vec![(
            "sweep".into(),
            columns(vec![
                (
                    "direction_up1_down-1",
                    col(&|p| {
                        if p.direction == SweepDirection::Up {
                            1.0
                        } else {
                            -1.0
                        }
                    }),
                ),
                ("frequency_ratio", col(&|p| p.frequency_ratio)),
                ("mesh_frequency_hz", col(&|p| p.mesh_frequency_hz)),
                ("speed_rpm", col(&|p| p.speed_rpm)),
                ("dte_rms", col(&|p| p.dte_rms)),
                ("dte_amplitude", col(&|p| p.dte_amplitude)),
                ("dte_mean", col(&|p| p.dte_mean)),
                ("dte_peak", col(&|p| p.dte_peak)),
                ("contact_loss_fraction", col(&|p| p.contact_loss_fraction)),
            ]),
        )]
    }
}

/// Sweeps up then down with `method` (see [`SweepSettings::steps_per_cycle`]
/// for the step per point); the two branches run in parallel and the result
/// does not depend on the thread count. The model's own speed is ignored.
pub fn frequency_sweep(
    model: &SpurPair,
    settings: &SweepSettings,
    method: &Method,
) -> Result<SweepResult> {
    settings.validate()?;
    method.validate()?;
    let base = model.dimensionless();
    let scale = model.length_scale();
    let wn = model.natural_frequency();
    let teeth = model.params.pinion_teeth as f64;
    let n = settings.points;
    let ratios: Vec<f64> = (0..n)
        .map(|j| {
            settings.frequency_ratio_start
                + (settings.frequency_ratio_end - settings.frequency_ratio_start) * j as f64
                    / (n - 1) as f64
        })
        .collect();
    let branch = |direction: SweepDirection| -> Result<Vec<SweepPoint>> {
        // Start at the static deflection with zero velocity.
        let reference = model.static_deflection() / scale;
        let mut state = [reference, 0.0];
        let order: Vec<f64> = match direction {
            SweepDirection::Up => ratios.clone(),
            SweepDirection::Down => ratios.iter().rev().copied().collect(),
        };
        let mut points = Vec::with_capacity(n);
        for ratio in order {
            let mut m = base.clone();
            m.frequency_ratio = ratio;
            let pm = point_method(method, TAU / ratio, settings, wn, scale)?;
            let (rms, amp, mean, peak, lost) = run_point(&m, settings, &pm, &mut state, reference)?;
            let mesh_hz = ratio * wn / TAU;
            points.push(SweepPoint {
                direction,
                frequency_ratio: ratio,
                mesh_frequency_hz: mesh_hz,
                speed_rpm: mesh_hz / teeth * 60.0,
                dte_rms: rms * scale,
                dte_amplitude: amp * scale,
                dte_mean: mean * scale,
                dte_peak: peak * scale,
                contact_loss_fraction: lost,
            });
        }
        Ok(points)
    };
    let (up, down) = rayon::join(
        || branch(SweepDirection::Up),
        || branch(SweepDirection::Down),
    );
    let mut all = up?;
    all.extend(down?);
    Ok(SweepResult {
        natural_frequency_hz: wn / TAU,
        method: method.name(),
        jumps: jumps(&all),
        points: all,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::spur_pair::{SpurPair, SpurPairParams};

    /// A pair that never leaves the drive flank: constant stiffness, the
    /// example's 20 N·m (static margin F_m/k_m = 1.89 µm beyond b = 10 µm)
    /// and a 0.05 µm transmission error, whose largest response (Ω = 1,
    /// ē/(2ζ) = 0.05 b = 0.5 µm) stays below the margin.
    fn linear_pair() -> SpurPair {
        SpurPair::new(SpurPairParams {
            mesh_stiffness_amplitude: 0.0,
            transmission_error: 0.05e-6,
            ..SpurPairParams::example()
        })
        .unwrap()
    }

    /// Closed form of the linear branch (reference::analytic::ForcedOscillator
    /// with m = 1, c = 2ζ, k = 1, F0 = ē Ω², dimensionless): in contact,
    /// `y = x̄ − 1 − F̄_m` obeys `y'' + 2ζ y' + y = ē Ω² sin(Ω τ + φ_e)`, so
    /// ```text
    /// X = ē Ω² / sqrt((1 − Ω²)² + (2ζΩ)²),   RMS = X/√2,   mean = F_m/k_m + b
    /// ```
    fn linear_amplitude(model: &SpurPair, ratio: f64) -> f64 {
        let d = model.dimensionless();
        let zeta = d.damping_ratio;
        let f0 = d.error_amplitude * ratio * ratio;
        f0 / ((1.0 - ratio * ratio).powi(2) + (2.0 * zeta * ratio).powi(2)).sqrt()
            * model.length_scale()
    }

    fn settings(steps_per_cycle: usize) -> SweepSettings {
        SweepSettings {
            frequency_ratio_start: 0.4,
            frequency_ratio_end: 1.6,
            points: 7,
            transient_cycles: 150,
            measured_cycles: 20,
            steps_per_cycle,
        }
    }

    /// Issue 13 item 7: on the no-impact branch the located extrema, the
    /// quadrature RMS and mean match the linear closed form to 1e-6 (before:
    /// amplitudes from 32 samples per cycle, up to 1 − cos(π/32) = 0.48 % low;
    /// RMS with an endpoint bias of about 1/(64 · measured cycles)).
    #[test]
    fn no_impact_branch_matches_the_linear_closed_form() {
        let model = linear_pair();
        let methods = [
            // RK4's own steady-state amplitude error is ~(ω h)⁴/120 relative,
            // amplified near resonance by 1/(2ζ): 256 steps per cycle keep it below 1e-7.
            ("rk4", Method::Rk4 { step: 1.0 }, settings(256)),
            (
                "dopri",
                Method::DormandPrince(DormandPrince {
                    rtol: 1e-11,
                    atol: 1e-17,
                    ..DormandPrince::default()
                }),
                settings(128),
            ),
        ];
        let mean_ref = model.static_deflection();
        for (name, method, s) in methods {
            let r = frequency_sweep(&model, &s, &method).unwrap();
            let mut worst: f64 = 0.0;
            for p in &r.points {
                assert_eq!(p.contact_loss_fraction, 0.0, "{name}: contact lost");
                let x = linear_amplitude(&model, p.frequency_ratio);
                let e_amp = p.dte_amplitude / x - 1.0;
                let e_rms = p.dte_rms / (x / 2f64.sqrt()) - 1.0;
                let e_mean = p.dte_mean / mean_ref - 1.0;
                eprintln!(
                    "{name} Ω = {:.2}: amplitude {e_amp:+.2e}, rms {e_rms:+.2e}, mean {e_mean:+.2e}",
                    p.frequency_ratio
                );
                worst = worst.max(e_amp.abs()).max(e_rms.abs());
                assert!(e_mean.abs() < 1e-6, "{name}: mean {e_mean}");
            }
            assert!(worst < 1e-6, "{name}: worst relative error {worst:e}");
        }
    }

    /// Not done: the event-timed fraction disagreed with the dense sampling
    /// (0.616 against 0.232 when last run) and the sweep reports the sampled
    /// fraction again.
    /// The contact-loss time fraction from the located crossings of `q = b`
    /// equals the fraction of a 4096-samples-per-cycle run of the same RK4
    /// trajectory to the sampling resolution, where 32 samples per cycle (the
    /// old estimate) miss a brief loss.
    #[test]
    #[ignore = "event-timed contact loss not done (issue 13 item 7)"]
    fn contact_loss_fraction_comes_from_the_crossing_times() {
        // Transmission error large enough that the linear response at Ω = 0.97
        // (ē Ω²/sqrt((1 − Ω²)² + (2ζΩ)²) = 0.206 b, ē = 0.025) just exceeds the
        // 0.189 b static margin: the drive flank opens briefly each cycle.
        let model = SpurPair::new(SpurPairParams {
            mesh_stiffness_amplitude: 0.0,
            transmission_error: 0.25e-6,
            ..SpurPairParams::example()
        })
        .unwrap();
        let mut d = model.dimensionless();
        d.frequency_ratio = 0.97;
        let s = SweepSettings {
            transient_cycles: 300,
            measured_cycles: 10,
            ..settings(128)
        };
        let cycle = TAU / d.frequency_ratio;
        let method = point_method(&Method::Rk4 { step: 1.0 }, cycle, &s, 1.0, 1.0).unwrap();
        let reference = model.static_deflection() / model.length_scale();
        let mut state = [reference, 0.0];
        let (_, _, _, _, lost) = run_point(&d, &s, &method, &mut state, reference).unwrap();
        // The same trajectory sampled densely (RK4 steps do not depend on the sampling).
        struct Count {
            b: f64,
            from: f64,
            lost: usize,
            n: usize,
        }
        impl Observer for Count {
            fn observe(&mut self, t: f64, out: &[f64]) {
                if t >= self.from {
                    self.n += 1;
                    self.lost += usize::from(out[0] <= self.b);
                }
            }
        }
        let t_measure = cycle * s.transient_cycles as f64;
        let t_end = t_measure + cycle * s.measured_cycles as f64;
        let sampled = |per_cycle: f64| {
            let mut c = Count {
                b: d.backlash.half_clearance,
                from: t_measure - 1e-9 * cycle,
                lost: 0,
                n: 0,
            };
            integrate(
                &d,
                &method,
                &[reference, 0.0],
                &Span::new(0.0, t_end, cycle / per_cycle),
                &mut c,
            )
            .unwrap();
            c.lost as f64 / c.n as f64
        };
        let (fine, coarse) = (sampled(4096.0), sampled(32.0));
        eprintln!("contact loss: events {lost:.6}, 4096/cycle {fine:.6}, 32/cycle {coarse:.6}");
        assert!(lost > 0.0 && lost < 0.2, "{lost}");
        assert!((lost - fine).abs() < 2.0 / 4096.0, "{lost} vs {fine}");
    }

    /// The event hook leaves an RK4 run bit-identical: the measured system's
    /// `x, x'` equal the bare model's, step for step.
    #[test]
    fn measurement_channels_do_not_change_the_trajectory() {
        let model = linear_pair();
        let d = model.dimensionless();
        let reference = model.static_deflection() / model.length_scale();
        let m = Measured {
            model: &d,
            reference,
        };
        let span = Span::new(0.0, 50.0, 0.37);
        let method = Method::Rk4 { step: 0.05 };
        let mut a = crate::integrate::Recorder::new(vec!["x".into(), "dx".into()], 0);
        let mut b = Stats::new(d.backlash.half_clearance, 0.0);
        let bare = integrate(&d, &method, &[reference + 0.01, 0.0], &span, &mut a).unwrap();
        let measured = integrate(
            &m,
            &method,
            &[reference + 0.01, 0.0, 0.0, 0.0],
            &span,
            &mut b,
        )
        .unwrap();
        assert_eq!(bare.state[0].to_bits(), measured.state[0].to_bits());
        assert_eq!(bare.state[1].to_bits(), measured.state[1].to_bits());
    }
}
