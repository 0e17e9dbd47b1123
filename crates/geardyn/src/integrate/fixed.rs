//! Fixed-step explicit methods: forward Euler and classical RK4.
use super::{find_divergence, Observer, Outcome, Span, Stats, Status};
use crate::system::{OdeSystem, TimeTerms};

/// Steps between two stop requests ([`Observer::cancelled`]) besides the
/// ~100 progress reports of a run, so that a long run (hours of simulated
/// time in 1 % chunks of minutes) stops within a fraction of a second of a
/// request, e.g. Ctrl-C in Python. A counter test and a virtual call: no
/// allocation, and the numbers do not change unless the run is stopped.
/// A power of two, so the `% CANCEL_POLL_STEPS` test is a mask.
pub(super) const CANCEL_POLL_STEPS: u64 = 2048;

/// Steps between two divergence checks of a fixed-step run (and the last step).
pub(crate) const DIVERGENCE_CHECK_EVERY: u64 = 16;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Scheme {
    Euler,
    Rk4,
}

/// Cubic Hermite interpolation on `[0, 1]` of a step of length `h`:
/// ```text
/// x(θ) = (2θ³−3θ²+1) x0 + (θ³−2θ²+θ) h f0 + (−2θ³+3θ²) x1 + (θ³−θ²) h f1
/// ```
#[inline]
pub(crate) fn hermite(
    theta: f64,
    h: f64,
    x0: &[f64],
    f0: &[f64],
    x1: &[f64],
    f1: &[f64],
    out: &mut [f64],
) {
    let t2 = theta * theta;
    let t3 = t2 * theta;
    let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
    let h10 = (t3 - 2.0 * t2 + theta) * h;
    let h01 = -2.0 * t3 + 3.0 * t2;
    let h11 = (t3 - t2) * h;
    for i in 0..out.len() {
        out[i] = h00 * x0[i] + h10 * f0[i] + h01 * x1[i] + h11 * f1[i];
    }
}

/// Counts sign changes between `g_old` and `g_new` into `events`.
#[inline]
pub(crate) fn count_sign_changes(g_old: &[f64], g_new: &[f64], events: &mut [u64]) {
    for i in 0..g_old.len() {
        if crossed(g_old[i], g_new[i]) {
            events[i] += 1;
        }
    }
}

/// True when a switching function changed sign (a zero counts as the side it moved to).
#[inline]
pub(crate) fn crossed(old: f64, new: f64) -> bool {
    (old < 0.0 && new >= 0.0) || (old > 0.0 && new <= 0.0)
}

pub(crate) fn integrate_fixed<S: OdeSystem + ?Sized>(
    system: &S,
    scheme: Scheme,
    h: f64,
    x0: &[f64],
    span: &Span,
    observer: &mut dyn Observer,
) -> Outcome {
    // The spur pairs (two states, two or no switching functions) run on
    // stack arrays whose length the compiler knows: the element loops unroll
    // and lose their bounds checks; every other size on vectors. The same
    // arithmetic in the same order either way.
    match (system.dimension(), system.switching_count()) {
        (2, 2) => run_fixed::<S, [f64; 2], [f64; 2]>(system, scheme, h, x0, span, observer),
        (2, 0) => run_fixed::<S, [f64; 2], [f64; 0]>(system, scheme, h, x0, span, observer),
        _ => run_fixed::<S, Vec<f64>, Vec<f64>>(system, scheme, h, x0, span, observer),
    }
}

/// A work buffer of `f64`: a vector, or an array of a length known at compile time.
trait Buf: AsRef<[f64]> + AsMut<[f64]> {
    /// `n` zeros (`n == N` for an array).
    fn zeros(n: usize) -> Self;
}

impl<const N: usize> Buf for [f64; N] {
    #[inline]
    fn zeros(n: usize) -> Self {
        debug_assert_eq!(n, N);
        [0.0; N]
    }
}

impl Buf for Vec<f64> {
    #[inline]
    fn zeros(n: usize) -> Self {
        vec![0.0; n]
    }
}

fn run_fixed<S: OdeSystem + ?Sized, V: Buf, G: Buf>(
    system: &S,
    scheme: Scheme,
    h: f64,
    x0: &[f64],
    span: &Span,
    observer: &mut dyn Observer,
) -> Outcome {
    let n = system.dimension();
    let n_out = system.output_names().len();
    let n_g = system.switching_count();
    let mut x = V::zeros(n);
    x.as_mut().copy_from_slice(x0);
    let mut f = V::zeros(n);
    let mut x_new = V::zeros(n);
    let mut f_new = V::zeros(n);
    let mut k2 = V::zeros(n);
    let mut k3 = V::zeros(n);
    let mut k4 = V::zeros(n);
    let mut tmp = V::zeros(n);
    let mut out = vec![0.0; n_out];
    let mut g_old = G::zeros(n_g);
    let mut g_new = G::zeros(n_g);
    // Event location on the Hermite interpolant, only for observers that ask.
    let locate = n_g > 0 && observer.wants_events();
    let mut g_tmp = vec![0.0; if locate { n_g } else { 0 }];
    let mut x_event = vec![0.0; if locate { n } else { 0 }];
    let mut located: Vec<(f64, usize)> = Vec::with_capacity(if locate { n_g } else { 0 });
    let mut stats = Stats {
        events: vec![0; n_g],
        ..Stats::default()
    };
    let n_samples = span.sample_count();

    let mut t = span.t0;
    system.rhs(t, x.as_ref(), f.as_mut());
    stats.rhs_evaluations += 1;
    system.outputs(t, x.as_ref(), f.as_ref(), &mut out);
    observer.observe(t, &out);
    stats.samples += 1;
    let mut next_sample = 1;
    if n_g > 0 {
        system.switching_functions(t, x.as_ref(), g_old.as_mut());
    }

    let total = ((span.t_end - span.t0) / h - 1e-9).ceil().max(1.0) as u64;
    let progress_every = (total / 100).max(1);
    let mut until_progress = progress_every;
    let mut until_check = DIVERGENCE_CHECK_EVERY;
    let mut status = Status::Completed;
    let next_sample_time = |k: usize| {
        if k < n_samples {
            span.sample_time(k)
        } else {
            f64::INFINITY
        }
    };
    let mut t_sample = next_sample_time(next_sample);
    for k in 0..total {
        let t_next = if k + 1 == total {
            span.t_end
        } else {
            span.t0 + (k + 1) as f64 * h
        };
        let hh = t_next - t;
        let end_terms: TimeTerms = system.time_terms(t_next);
        match scheme {
            Scheme::Euler => {
                for ((xn, xi), fi) in x_new.as_mut().iter_mut().zip(x.as_ref()).zip(f.as_ref()) {
                    *xn = xi + hh * fi;
                }
            }
            Scheme::Rk4 => {
                // Two stage times per step, each state's time terms computed
                // once: k2 and k3 share t + h/2, k4 and the next f share t + h.
                let half = 0.5 * hh;
                let t_half = t + half;
                let terms_half = system.time_terms(t_half);
                for ((ti, xi), fi) in tmp.as_mut().iter_mut().zip(x.as_ref()).zip(f.as_ref()) {
                    *ti = xi + half * fi;
                }
                system.rhs_with(t_half, &terms_half, tmp.as_ref(), k2.as_mut());
                for ((ti, xi), ki) in tmp.as_mut().iter_mut().zip(x.as_ref()).zip(k2.as_ref()) {
                    *ti = xi + half * ki;
                }
                system.rhs_with(t_half, &terms_half, tmp.as_ref(), k3.as_mut());
                for ((ti, xi), ki) in tmp.as_mut().iter_mut().zip(x.as_ref()).zip(k3.as_ref()) {
                    *ti = xi + hh * ki;
                }
                system.rhs_with(t_next, &end_terms, tmp.as_ref(), k4.as_mut());
                stats.rhs_evaluations += 3;
                let sixth = hh / 6.0;
                for (((((xn, xi), fi), a), b), c) in x_new
                    .as_mut()
                    .iter_mut()
                    .zip(x.as_ref())
                    .zip(f.as_ref())
                    .zip(k2.as_ref())
                    .zip(k3.as_ref())
                    .zip(k4.as_ref())
                {
                    *xn = xi + sixth * (fi + 2.0 * (a + b) + c);
                }
            }
        }
        // Divergence: every DIVERGENCE_CHECK_EVERY steps and on the last one
        // (a non-finite state stays non-finite, so nothing is missed; the
        // reported time is at most that many steps late).
        until_check -= 1;
        if until_check == 0 || k + 1 == total {
            until_check = DIVERGENCE_CHECK_EVERY;
            if let Some((i, value)) = find_divergence(x_new.as_ref(), span.divergence_limit) {
                status = Status::Diverged {
                    t: t_next,
                    coordinate: system.state_name(i),
                    value,
                };
                break;
            }
        }
        system.rhs_with(t_next, &end_terms, x_new.as_ref(), f_new.as_mut());
        stats.rhs_evaluations += 1;
        stats.steps += 1;
        if n_g > 0 {
            system.switching_functions(t_next, x_new.as_ref(), g_new.as_mut());
        }
        if locate {
            located.clear();
            for gi in 0..n_g {
                if crossed(g_old.as_ref()[gi], g_new.as_ref()[gi]) {
                    let theta = locate_on_hermite(
                        system,
                        t,
                        hh,
                        [x.as_ref(), f.as_ref(), x_new.as_ref(), f_new.as_ref()],
                        gi,
                        g_old.as_ref()[gi],
                        g_new.as_ref()[gi],
                        &mut x_event,
                        &mut g_tmp,
                    );
                    located.push((theta, gi));
                }
            }
            // Time order (a handful of entries: insertion sort, no allocation).
            for i in 1..located.len() {
                let mut j = i;
                while j > 0 && located[j - 1].0 > located[j].0 {
                    located.swap(j - 1, j);
                    j -= 1;
                }
            }
        }
        let mut next_event = 0;
        while t_sample <= t_next + 1e-9 * hh {
            let ts = t_sample;
            let theta = (ts - t) / hh;
            while next_event < located.len() && located[next_event].0 <= theta {
                let (th, gi) = located[next_event];
                hermite(
                    th,
                    hh,
                    x.as_ref(),
                    f.as_ref(),
                    x_new.as_ref(),
                    f_new.as_ref(),
                    &mut x_event,
                );
                observer.event(t + th * hh, gi, &x_event);
                next_event += 1;
            }
            if theta >= 1.0 - 1e-9 {
                system.outputs(ts, x_new.as_ref(), f_new.as_ref(), &mut out);
            } else {
                hermite(
                    theta,
                    hh,
                    x.as_ref(),
                    f.as_ref(),
                    x_new.as_ref(),
                    f_new.as_ref(),
                    tmp.as_mut(),
                );
                system.rhs(ts, tmp.as_ref(), k2.as_mut());
                stats.rhs_evaluations += 1;
                system.outputs(ts, tmp.as_ref(), k2.as_ref(), &mut out);
            }
            observer.observe(ts, &out);
            stats.samples += 1;
            next_sample += 1;
            t_sample = next_sample_time(next_sample);
        }
        while next_event < located.len() {
            let (th, gi) = located[next_event];
            hermite(
                th,
                hh,
                x.as_ref(),
                f.as_ref(),
                x_new.as_ref(),
                f_new.as_ref(),
                &mut x_event,
            );
            observer.event(t + th * hh, gi, &x_event);
            next_event += 1;
        }
        if n_g > 0 {
            count_sign_changes(g_old.as_ref(), g_new.as_ref(), &mut stats.events);
            std::mem::swap(&mut g_old, &mut g_new);
        }
        std::mem::swap(&mut x, &mut x_new);
        std::mem::swap(&mut f, &mut f_new);
        t = t_next;
        until_progress -= 1;
        let report = until_progress == 0;
        if report {
            until_progress = progress_every;
            observer.progress((t - span.t0) / (span.t_end - span.t0));
        }
        if (report || (k + 1) % CANCEL_POLL_STEPS == 0) && observer.cancelled() {
            status = Status::Cancelled { t };
            break;
        }
    }
    Outcome {
        status,
        stats,
        t,
        state: x.as_ref().to_vec(),
    }
}

/// Brackets the root of switching function `gi` within the step `[t, t + h]`
/// on the cubic Hermite interpolant of `[x0, f0, x1, f1]` by the Illinois
/// (modified regula falsi) method and returns the right end `θ_b ∈ (0, 1]`
/// of the final bracket (just past the surface), `θ_b − θ_a ≤ 1e-12`.
#[allow(clippy::too_many_arguments)]
fn locate_on_hermite<S: OdeSystem + ?Sized>(
    system: &S,
    t: f64,
    h: f64,
    [x0, f0, x1, f1]: [&[f64]; 4],
    gi: usize,
    g_a0: f64,
    g_b0: f64,
    xs: &mut [f64],
    g: &mut [f64],
) -> f64 {
    let (mut a, mut b) = (0.0_f64, 1.0_f64);
    let (mut ga, mut gb) = (g_a0, g_b0);
    let mut side = 0i32;
    for _ in 0..200 {
        if b - a <= 1e-12 {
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
        hermite(c, h, x0, f0, x1, f1, xs);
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

#[cfg(test)]
mod cancel_poll_tests {
    use super::CANCEL_POLL_STEPS;
    use crate::integrate::{
        integrate, solve, DormandPrince, Method, Newmark, Observer, Span, Status,
    };
    use crate::reference::ForcedOscillator;
    use crate::system::FirstOrder;
    use std::cell::Cell;

    /// Asks to stop at the first poll and counts the polls.
    struct StopAtOnce {
        polls: Cell<u64>,
        progress: u64,
    }

    impl Observer for StopAtOnce {
        fn observe(&mut self, _t: f64, _outputs: &[f64]) {}
        fn progress(&mut self, _fraction: f64) {
            self.progress += 1;
        }
        fn cancelled(&self) -> bool {
            self.polls.set(self.polls.get() + 1);
            true
        }
    }

    #[test]
    fn a_stop_request_is_seen_within_the_poll_interval_not_only_at_1_percent() {
        // 10^6 fixed steps: the first 1 % report is at step 10 000, the first
        // poll at step 2048, where the run must stop (t = 2048 h exactly as
        // the integrator computes it).
        let osc = ForcedOscillator::standard();
        let sys = FirstOrder::new(osc).unwrap();
        let h = 1e-6;
        let span = Span::new(0.0, 1.0, 1e-3);
        for m in [Method::ForwardEuler { step: h }, Method::Rk4 { step: h }] {
            let mut obs = StopAtOnce {
                polls: Cell::new(0),
                progress: 0,
            };
            let out = integrate(&sys, &m, &[0.01, 0.0], &span, &mut obs).unwrap();
            assert_eq!(
                out.status,
                Status::Cancelled {
                    t: CANCEL_POLL_STEPS as f64 * h
                }
            );
            assert_eq!((obs.polls.get(), obs.progress), (1, 0));
        }
        let mut obs = StopAtOnce {
            polls: Cell::new(0),
            progress: 0,
        };
        let nm = Method::Newmark(Newmark::average_acceleration(h));
        let out = solve(&osc, &nm, &[0.01], &[0.0], &span, &mut obs).unwrap();
        assert!(
            matches!(out.status, Status::Cancelled { t } if (t - CANCEL_POLL_STEPS as f64 * h).abs() < 1e-12)
        );
        assert_eq!((obs.polls.get(), obs.progress), (1, 0));
        // Dormand–Prince: stopped after at most 2048 attempts, long before 1 %.
        let dp = Method::DormandPrince(DormandPrince {
            max_step: 1e-5,
            ..DormandPrince::default()
        });
        let mut obs = StopAtOnce {
            polls: Cell::new(0),
            progress: 0,
        };
        let out = integrate(
            &sys,
            &dp,
            &[0.01, 0.0],
            &Span::new(0.0, 100.0, 1.0),
            &mut obs,
        )
        .unwrap();
        assert!(matches!(out.status, Status::Cancelled { .. }));
        assert!(out.stats.steps + out.stats.rejected_steps <= CANCEL_POLL_STEPS);
        assert_eq!(obs.polls.get(), 1);
    }
}
