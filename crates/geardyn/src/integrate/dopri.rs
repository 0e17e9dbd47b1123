//! Adaptive Dormand–Prince 5(4) with dense output and event location.
use super::fixed::crossed;
use super::{find_divergence, positive, Observer, Outcome, Span, Stats, Status};
use crate::system::OdeSystem;
use crate::{Error, Result};

/// Settings of the adaptive Dormand–Prince 5(4) method (Hairer, Nørsett &
/// Wanner, *Solving ODEs I*, §II.5, code `DOPRI5`).
///
/// ```text
/// error norm  ‖e‖ = sqrt( (1/n) Σ_i ( e_i / (atol + rtol · max(|x_i|, |x̂_i|)) )² )
/// step update h_new = h · min(5, max(0.2, 0.9 ‖e‖^(−1/5)))      accepted when ‖e‖ ≤ 1
/// ```
/// Dense output is the 4th-order continuous extension of DOPRI5. With
/// `locate_events`, every sign change of the system's switching functions
/// within a step is bracketed on the dense output by the Illinois method to
/// `event_tolerance` [s], the step is cut there and the integration restarts on
/// the far side of the surface, so a backlash contact is never stepped over.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DormandPrince {
    /// Relative tolerance, `> 0` (default 1e-6).
    pub rtol: f64,
    /// Absolute tolerance [state units], `> 0` (default 1e-9).
    pub atol: f64,
    /// First trial step [s]; `0` chooses it automatically (default 0).
    pub initial_step: f64,
    /// Largest step [s] (default: unbounded). Set it below the shortest
    /// excitation period so that a smooth-looking start does not skip forcing.
    pub max_step: f64,
    /// Step budget (accepted plus rejected), `≥ 1` (default 10 000 000).
    pub max_steps: u64,
    /// Locate switching events (default true).
    pub locate_events: bool,
    /// Width of the final event bracket [s], `> 0` (default 1e-12).
    pub event_tolerance: f64,
}

impl Default for DormandPrince {
    fn default() -> Self {
        DormandPrince {
            rtol: 1e-6,
            atol: 1e-9,
            initial_step: 0.0,
            max_step: f64::INFINITY,
            max_steps: 10_000_000,
            locate_events: true,
            event_tolerance: 1e-12,
        }
    }
}

impl DormandPrince {
    /// Checks the settings.
    pub fn validate(&self) -> Result<()> {
        positive("rtol", self.rtol, "")?;
        positive("atol", self.atol, "")?;
        if !(self.initial_step >= 0.0) || !self.initial_step.is_finite() {
            return Err(Error::out_of_range(
                "initial_step",
                self.initial_step,
                "s",
                ">= 0 (0 = automatic)",
            ));
        }
        if !(self.max_step > 0.0) {
            return Err(Error::out_of_range("max_step", self.max_step, "s", "> 0"));
        }
        if self.max_steps == 0 {
            return Err(Error::out_of_range("max_steps", 0.0, "", ">= 1"));
        }
        positive("event_tolerance", self.event_tolerance, "s")
    }
}

// Dormand–Prince 5(4) tableau.
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// Workspace: every buffer the method needs, allocated once per run.
struct Work {
    k: [Vec<f64>; 7],
    y: Vec<f64>,
    y_new: Vec<f64>,
    tmp: Vec<f64>,
    err: Vec<f64>,
    /// Dense-output coefficients r1..r5.
    r: [Vec<f64>; 5],
    xs: Vec<f64>,
    fs: Vec<f64>,
    out: Vec<f64>,
    g_old: Vec<f64>,
    g_new: Vec<f64>,
    g_tmp: Vec<f64>,
}

impl Work {
    fn new(n: usize, n_out: usize, n_g: usize) -> Self {
        let v = || vec![0.0; n];
        Work {
            k: [v(), v(), v(), v(), v(), v(), v()],
            y: v(),
            y_new: v(),
            tmp: v(),
            err: v(),
            r: [v(), v(), v(), v(), v()],
            xs: v(),
            fs: v(),
            out: vec![0.0; n_out],
            g_old: vec![0.0; n_g],
            g_new: vec![0.0; n_g],
            g_tmp: vec![0.0; n_g],
        }
    }
}

/// Coefficients `r1..r5` of the 4th-order continuous extension of the step
/// of length `h` from `y` to `y_new` (HNW I §II.6, `DOPRI5`'s `CONTD5`).
#[inline]
fn build_dense(
    r: &mut [Vec<f64>; 5],
    h: f64,
    y: &[f64],
    y_new: &[f64],
    [k1, k3, k4, k5, k6, k7]: [&[f64]; 6],
) {
    for i in 0..y.len() {
        let dy = y_new[i] - y[i];
        let bspl = h * k1[i] - dy;
        r[0][i] = y[i];
        r[1][i] = dy;
        r[2][i] = bspl;
        r[3][i] = dy - h * k7[i] - bspl;
        r[4][i] = h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
    }
}

/// Dense output at fraction `theta` of the last step.
#[inline]
fn dense(r: &[Vec<f64>; 5], theta: f64, out: &mut [f64]) {
    let t1 = 1.0 - theta;
    for i in 0..out.len() {
        out[i] = r[0][i] + theta * (r[1][i] + t1 * (r[2][i] + theta * (r[3][i] + t1 * r[4][i])));
    }
}

fn initial_step<S: OdeSystem + ?Sized>(
    system: &S,
    s: &DormandPrince,
    t: f64,
    w: &mut Work,
    span: &Span,
) -> f64 {
    // Hairer's heuristic (HNW I, §II.4): h = 0.01 ‖y‖/‖f‖, refined by a second derivative estimate.
    let n = w.y.len() as f64;
    let scale = |y: f64| s.atol + s.rtol * y.abs();
    let d0 = (w.y.iter().map(|y| (y / scale(*y)).powi(2)).sum::<f64>() / n).sqrt();
    let d1 =
        (w.y.iter()
            .zip(&w.k[0])
            .map(|(y, f)| (f / scale(*y)).powi(2))
            .sum::<f64>()
            / n)
            .sqrt();
    let mut h0 = if d0 < 1e-5 || d1 < 1e-5 {
        1e-6
    } else {
        0.01 * d0 / d1
    };
    h0 = h0.min(span.t_end - t).min(s.max_step);
    for i in 0..w.y.len() {
        w.tmp[i] = w.y[i] + h0 * w.k[0][i];
    }
    system.rhs(t + h0, &w.tmp, &mut w.k[1]);
    let d2 =
        (w.y.iter()
            .zip(w.k[1].iter().zip(&w.k[0]))
            .map(|(y, (f1, f0))| ((f1 - f0) / scale(*y)).powi(2))
            .sum::<f64>()
            / n)
            .sqrt()
            / h0;
    let h1 = if d1.max(d2) <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / d1.max(d2)).powf(0.2)
    };
    (100.0 * h0).min(h1).min(span.t_end - t).min(s.max_step)
}

pub(crate) fn integrate_dopri<S: OdeSystem + ?Sized>(
    system: &S,
    s: &DormandPrince,
    x0: &[f64],
    span: &Span,
    observer: &mut dyn Observer,
) -> Outcome {
    let n = system.dimension();
    let n_out = system.output_names().len();
    let n_g = system.switching_count();
    let mut w = Work::new(n, n_out, n_g);
    let mut stats = Stats {
        events: vec![0; n_g],
        ..Stats::default()
    };
    let n_samples = span.sample_count();
    let locate = s.locate_events && n_g > 0;

    let mut t = span.t0;
    w.y.copy_from_slice(x0);
    system.rhs(t, &w.y, &mut w.k[0]);
    stats.rhs_evaluations += 1;
    system.outputs(t, &w.y, &w.k[0], &mut w.out);
    observer.observe(t, &w.out);
    stats.samples += 1;
    let mut next_sample = 1;
    if n_g > 0 {
        system.switching_functions(t, &w.y, &mut w.g_old);
    }
    let mut h = if s.initial_step > 0.0 {
        s.initial_step.min(s.max_step)
    } else {
        stats.rhs_evaluations += 1;
        initial_step(system, s, t, &mut w, span)
    };
    let mut status = Status::Completed;
    let mut attempts: u64 = 0;
    let mut last_progress = 0.0;
    let mut rejected_last = false;
    // The step size of the smooth dynamics before a trial straddled a
    // switching surface: where the integration restarts after the event.
    let mut h_regime: Option<f64> = None;
    // One event-aimed retry per step: a retry that is rejected again falls
    // back to the blind shrink (repeated retries could creep the step down
    // by the interpolant's misplacement of the surface, a step at a time).
    let mut event_retried = false;

    while t < span.t_end {
        if attempts >= s.max_steps {
            status = Status::MaxStepsReached {
                t,
                steps: stats.steps,
            };
            break;
        }
        attempts += 1;
        let mut last = false;
        if t + h >= span.t_end || t + 1.01 * h >= span.t_end {
            h = span.t_end - t;
            last = true;
        }
        if h <= 16.0 * f64::EPSILON * t.abs().max(1e-300) {
            status = Status::StepSizeTooSmall { t, step: h };
            break;
        }
        // Stages.
        let y = &w.y;
        let [k1, k2, k3, k4, k5, k6, k7] = &mut w.k;
        for i in 0..n {
            w.tmp[i] = y[i] + h * A21 * k1[i];
        }
        system.rhs(t + C2 * h, &w.tmp, k2);
        for i in 0..n {
            w.tmp[i] = y[i] + h * (A31 * k1[i] + A32 * k2[i]);
        }
        system.rhs(t + C3 * h, &w.tmp, k3);
        for i in 0..n {
            w.tmp[i] = y[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
        }
        system.rhs(t + C4 * h, &w.tmp, k4);
        for i in 0..n {
            w.tmp[i] = y[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
        }
        system.rhs(t + C5 * h, &w.tmp, k5);
        for i in 0..n {
            w.tmp[i] =
                y[i] + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
        }
        let t_new = if last { span.t_end } else { t + h };
        system.rhs(t_new, &w.tmp, k6);
        for i in 0..n {
            w.y_new[i] =
                y[i] + h * (A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i]);
        }
        system.rhs(t_new, &w.y_new, k7);
        stats.rhs_evaluations += 6;
        let mut err_sum = 0.0;
        for i in 0..n {
            let e =
                h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
            w.err[i] = e;
            let sc = s.atol + s.rtol * y[i].abs().max(w.y_new[i].abs());
            err_sum += (e / sc) * (e / sc);
        }
        let err = (err_sum / n as f64).sqrt();
        if !err.is_finite() {
            // Non-finite trial: shrink hard and retry; a finite-state model recovers.
            stats.rejected_steps += 1;
            h *= 0.1;
            rejected_last = true;
            continue;
        }
        if err > 1.0 {
            stats.rejected_steps += 1;
            let shrunk = h * (0.9 * err.powf(-0.2)).clamp(0.2, 1.0);
            rejected_last = true;
            // A trial that straddles a switching surface fails on the kink,
            // not on the smooth dynamics: retry with the step that ends just
            // past the surface as the trial's dense output places it, instead
            // of shrinking blindly (one retry instead of several).
            if locate && !event_retried {
                system.switching_functions(t_new, &w.y_new, &mut w.g_new);
                if w.g_old.iter().zip(&w.g_new).any(|(a, b)| crossed(*a, *b)) {
                    stats.event_rejected_steps += 1;
                    build_dense(&mut w.r, h, y, &w.y_new, [k1, k3, k4, k5, k6, k7]);
                    let mut best = 1.0_f64;
                    for gi in 0..n_g {
                        if crossed(w.g_old[gi], w.g_new[gi]) {
                            best = best.min(locate_root(
                                system,
                                &w.r,
                                t,
                                h,
                                gi,
                                w.g_old[gi],
                                w.g_new[gi],
                                s.event_tolerance / h,
                                &mut w.xs,
                                &mut w.g_tmp,
                            ));
                        }
                    }
                    if h_regime.is_none() {
                        h_regime = Some(h);
                    }
                    // A surface at the very start of the trial (a restart on
                    // it, or a trial so long that its interpolant is no
                    // guide) gets the blind shrink instead: the retries must
                    // not walk the step down to nothing.
                    h = if best >= 1e-3 { best * h } else { shrunk };
                    event_retried = true;
                    continue;
                }
            }
            h = shrunk;
            continue;
        }
        // Accepted: build the dense output.
        build_dense(&mut w.r, h, y, &w.y_new, [k1, k3, k4, k5, k6, k7]);
        let mut t_end_step = t_new;
        let mut theta_end = 1.0;
        let mut event_index: Option<usize> = None;
        if n_g > 0 {
            system.switching_functions(t_new, &w.y_new, &mut w.g_new);
            if locate {
                // Earliest crossing among all switching functions.
                let mut best = f64::INFINITY;
                for gi in 0..n_g {
                    if crossed(w.g_old[gi], w.g_new[gi]) {
                        let theta = locate_root(
                            system,
                            &w.r,
                            t,
                            h,
                            gi,
                            w.g_old[gi],
                            w.g_new[gi],
                            s.event_tolerance / h,
                            &mut w.xs,
                            &mut w.g_tmp,
                        );
                        if theta < best {
                            best = theta;
                            event_index = Some(gi);
                        }
                    }
                }
                if let Some(_gi) = event_index {
                    theta_end = best;
                    t_end_step = if best >= 1.0 { t_new } else { t + best * h };
                }
            } else {
                super::fixed::count_sign_changes(&w.g_old, &w.g_new, &mut stats.events);
            }
        }
        // Samples in (t, t_end_step].
        while next_sample < n_samples {
            let ts = span.sample_time(next_sample);
            if ts > t_end_step + 1e-12 * h {
                break;
            }
            let theta = ((ts - t) / h).min(1.0);
            dense(&w.r, theta, &mut w.xs);
            system.rhs(ts, &w.xs, &mut w.fs);
            stats.rhs_evaluations += 1;
            system.outputs(ts, &w.xs, &w.fs, &mut w.out);
            observer.observe(ts, &w.out);
            stats.samples += 1;
            next_sample += 1;
        }
        stats.steps += 1;
        event_retried = false;
        let mut event_here = false;
        if let Some(gi) = event_index.filter(|_| theta_end < 1.0) {
            event_here = true;
            // Restart just past the surface: the state from the dense output.
            dense(&w.r, theta_end, &mut w.y);
            t = t_end_step;
            system.rhs(t, &w.y, &mut w.k[0]);
            stats.rhs_evaluations += 1;
            w.g_tmp.copy_from_slice(&w.g_old);
            system.switching_functions(t, &w.y, &mut w.g_old);
            // Count the located function and any other that crossed within the bracket.
            for j in 0..n_g {
                if j == gi || crossed(w.g_tmp[j], w.g_old[j]) {
                    stats.events[j] += 1;
                    observer.event(t, j, &w.y);
                }
            }
        } else {
            if locate {
                // A crossing located at the step end (θ = 1): the end state is past it.
                for j in 0..n_g {
                    if crossed(w.g_old[j], w.g_new[j]) {
                        event_here = true;
                        stats.events[j] += 1;
                        observer.event(t_new, j, &w.y_new);
                    }
                }
            }
            std::mem::swap(&mut w.y, &mut w.y_new);
            w.k.swap(0, 6);
            t = t_new;
            if n_g > 0 {
                std::mem::swap(&mut w.g_old, &mut w.g_new);
            }
        }
        if let Some((i, value)) = find_divergence(&w.y, span.divergence_limit) {
            status = Status::Diverged {
                t,
                coordinate: system.state_name(i),
                value,
            };
            break;
        }
        // Next step size (no growth right after a rejection, HNW).
        let mut factor = (0.9 * err.max(1e-10).powf(-0.2)).clamp(0.2, 5.0);
        if rejected_last && !event_here {
            factor = factor.min(1.0);
        }
        h *= factor;
        if event_here {
            // Restart from the event with the step of the smooth dynamics
            // before the surface (the kink, not the flow, cut the steps).
            if let Some(hr) = h_regime.take() {
                h = h.max(hr);
            }
        } else if !rejected_last {
            h_regime = None;
        }
        rejected_last = false;
        h = h.min(s.max_step);
        let frac = (t - span.t0) / (span.t_end - span.t0);
        let report = frac - last_progress >= 0.01;
        if report {
            observer.progress(frac);
            last_progress = frac;
        }
        if (report || attempts.is_multiple_of(super::fixed::CANCEL_POLL_STEPS))
            && observer.cancelled()
        {
            status = Status::Cancelled { t };
            break;
        }
    }
    Outcome {
        status,
        stats,
        t,
        state: w.y,
    }
}

/// Brackets the root of switching function `gi` on the dense output of the
/// step `[t, t + h]` by the Illinois (modified regula falsi) method, and
/// returns the right end `θ_b ∈ (0, 1]` of the final bracket (just past the
/// surface), with `θ_b − θ_a ≤ tol`.
#[allow(clippy::too_many_arguments)]
fn locate_root<S: OdeSystem + ?Sized>(
    system: &S,
    r: &[Vec<f64>; 5],
    t: f64,
    h: f64,
    gi: usize,
    g_a0: f64,
    g_b0: f64,
    tol: f64,
    xs: &mut [f64],
    g: &mut [f64],
) -> f64 {
    let (mut a, mut b) = (0.0_f64, 1.0_f64);
    let (mut ga, mut gb) = (g_a0, g_b0);
    let mut side = 0i32;
    for _ in 0..200 {
        if b - a <= tol.max(4.0 * f64::EPSILON) {
            break;
        }
        let mut c = if gb != ga {
            b - gb * (b - a) / (gb - ga)
        } else {
            0.5 * (a + b)
        };
        if !(c > a && c < b) {
            c = 0.5 * (a + b);
        }
        dense(r, c, xs);
        system.switching_functions(t + c * h, xs, g);
        let gc = g[gi];
        if crossed(ga, gc) {
            b = c;
            gb = gc;
            if side == -1 {
                ga *= 0.5;
            }
            side = -1;
        } else {
            a = c;
            ga = gc;
            if side == 1 {
                gb *= 0.5;
            }
            side = 1;
        }
    }
    b
}
