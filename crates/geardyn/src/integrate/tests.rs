//! Integrator verification against closed forms.
use super::*;
use crate::reference::ForcedOscillator;
use crate::system::{FirstOrder, OdeSystem};

fn final_error(method: &Method, t_end: f64) -> f64 {
    let osc = ForcedOscillator::standard();
    let sys = FirstOrder::new(osc).unwrap();
    let (q0, v0) = (0.01, 0.0);
    let span = Span::new(0.0, t_end, t_end);
    let mut rec = Recorder::default();
    let out = integrate(&sys, method, &[q0, v0], &span, &mut rec).unwrap();
    assert!(out.status.is_completed());
    let (q, v) = osc.exact(t_end, q0, v0);
    ((out.state[0] - q).powi(2) + ((out.state[1] - v) / 10.0).powi(2)).sqrt()
}

/// Observed order p = log2(e(h) / e(h/2)) over three halvings.
fn observed_order(errors: &[f64]) -> f64 {
    let n = errors.len();
    let p = (errors[n - 2] / errors[n - 1]).log2();
    eprintln!("observed order {p:.4} from errors {errors:?}");
    p
}

#[test]
fn forward_euler_converges_at_order_one() {
    // Closed form: ForcedOscillator::exact (Rao §4). Expected order 1.
    let errors: Vec<f64> = [1e-4, 5e-5, 2.5e-5]
        .iter()
        .map(|&h| final_error(&Method::ForwardEuler { step: h }, 1.0))
        .collect();
    let p = observed_order(&errors);
    assert!((p - 1.0).abs() < 0.05, "Euler order {p}, errors {errors:?}");
}

#[test]
fn rk4_converges_at_order_four() {
    // Closed form: ForcedOscillator::exact. Expected order 4.
    let errors: Vec<f64> = [2e-2, 1e-2, 5e-3]
        .iter()
        .map(|&h| final_error(&Method::Rk4 { step: h }, 2.0))
        .collect();
    let p = observed_order(&errors);
    assert!((p - 4.0).abs() < 0.15, "RK4 order {p}, errors {errors:?}");
}

#[test]
fn dormand_prince_error_tracks_tolerance() {
    // The global error stays within a small multiple of the tolerance and
    // shrinks as the tolerance does (closed form: ForcedOscillator::exact).
    let mut previous = f64::INFINITY;
    for tol in [1e-6, 1e-8, 1e-10] {
        let m = Method::DormandPrince(DormandPrince {
            rtol: tol,
            atol: tol * 1e-2,
            ..Default::default()
        });
        let e = final_error(&m, 2.0);
        assert!(
            e < 50.0 * tol * 0.01 + 1e-12 + 50.0 * tol,
            "tol {tol}: error {e}"
        );
        assert!(e < previous);
        previous = e;
    }
}

#[test]
fn newmark_average_acceleration_converges_at_order_two() {
    let osc = ForcedOscillator::standard();
    let (q0, v0) = (0.01, 0.0);
    let t_end = 2.0;
    let errors: Vec<f64> = [2e-2, 1e-2, 5e-3]
        .iter()
        .map(|&h| {
            let span = Span::new(0.0, t_end, t_end);
            let out = newmark_integrate(
                &osc,
                &Newmark::average_acceleration(h),
                &[q0],
                &[v0],
                &span,
                &mut Discard,
            )
            .unwrap();
            assert!(out.status.is_completed());
            let (q, v) = osc.exact(t_end, q0, v0);
            ((out.state[0] - q).powi(2) + ((out.state[1] - v) / 10.0).powi(2)).sqrt()
        })
        .collect();
    let p = observed_order(&errors);
    assert!(
        (p - 2.0).abs() < 0.1,
        "Newmark order {p}, errors {errors:?}"
    );
}

#[test]
fn hht_alpha_converges_at_order_two_and_dissipates() {
    let mut osc = ForcedOscillator::standard();
    let (q0, v0) = (0.01, 0.0);
    let errors: Vec<f64> = [1e-2, 5e-3, 2.5e-3]
        .iter()
        .map(|&h| {
            let span = Span::new(0.0, 2.0, 2.0);
            let out = newmark_integrate(
                &osc,
                &Newmark::hht(h, -0.1),
                &[q0],
                &[v0],
                &span,
                &mut Discard,
            )
            .unwrap();
            let (q, _) = osc.exact(2.0, q0, v0);
            (out.state[0] - q).abs()
        })
        .collect();
    let p = observed_order(&errors);
    assert!((p - 2.0).abs() < 0.2, "HHT order {p}, errors {errors:?}");
    // Undamped, unforced, large step: HHT-α loses energy, average acceleration keeps it.
    osc.damping = 0.0;
    osc.force_amplitude = 0.0;
    let span = Span::new(0.0, 10.0, 10.0);
    let e0 = osc.energy(q0, v0);
    let hht = newmark_integrate(
        &osc,
        &Newmark::hht(0.05, -0.3),
        &[q0],
        &[v0],
        &span,
        &mut Discard,
    )
    .unwrap();
    assert!(osc.energy(hht.state[0], hht.state[1]) < 0.9 * e0);
}

#[test]
fn undamped_energy_drift() {
    // Free undamped oscillator: energy is constant (closed form ½kq0²).
    let osc = ForcedOscillator {
        damping: 0.0,
        force_amplitude: 0.0,
        ..ForcedOscillator::standard()
    };
    let (q0, v0) = (0.01, 0.0);
    let e0 = osc.energy(q0, v0);
    let span = Span::new(0.0, 100.0, 100.0);
    // Average acceleration: conserved to round-off for a linear model.
    let nm = newmark_integrate(
        &osc,
        &Newmark::average_acceleration(0.01),
        &[q0],
        &[v0],
        &span,
        &mut Discard,
    )
    .unwrap();
    let drift_nm = (osc.energy(nm.state[0], nm.state[1]) - e0).abs() / e0;
    assert!(drift_nm < 1e-9, "Newmark drift {drift_nm}");
    // RK4 at 160 steps per period: drift O((ωh)^5 · cycles) — small but nonzero.
    let sys = FirstOrder::new(osc).unwrap();
    let rk = integrate(
        &sys,
        &Method::Rk4 { step: 0.004 },
        &[q0, v0],
        &span,
        &mut Discard,
    )
    .unwrap();
    let drift_rk = (osc.energy(rk.state[0], rk.state[1]) - e0).abs() / e0;
    assert!(drift_rk < 1e-4, "RK4 drift {drift_rk}");
    // Forward Euler gains energy: |1 + iωh|² > 1 per step.
    let eu = integrate(
        &sys,
        &Method::ForwardEuler { step: 1e-4 },
        &[q0, v0],
        &Span::new(0.0, 1.0, 1.0),
        &mut Discard,
    )
    .unwrap();
    assert!(osc.energy(eu.state[0], eu.state[1]) > e0);
}

#[test]
fn output_sampling_is_independent_of_step() {
    // Samples at 100 Hz from runs with different steps agree with the closed form.
    let osc = ForcedOscillator::standard();
    let sys = FirstOrder::new(osc).unwrap();
    let span = Span::new(0.0, 1.0, 0.01);
    for step in [1e-3, 7e-4] {
        let (rec, out) = simulate(&sys, &Method::Rk4 { step }, &[0.01, 0.0], &span).unwrap();
        assert_eq!(rec.len(), 101);
        assert_eq!(out.stats.samples, 101);
        for k in 0..rec.len() {
            let (q, _) = osc.exact(rec.times[k], 0.01, 0.0);
            assert!(
                (rec.row(k)[0] - q).abs() < 1e-8,
                "t {} step {step}",
                rec.times[k]
            );
        }
    }
}

/// A mass between two walls with a gap: a smooth-free flight with contact
/// springs beyond |q| > b. Switching functions q − b and q + b.
struct GapOscillator {
    b: f64,
    k: f64,
}

impl OdeSystem for GapOscillator {
    fn dimension(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, x: &[f64], d: &mut [f64]) {
        d[0] = x[1];
        d[1] = -self.k
            * crate::element::Backlash {
                half_clearance: self.b,
            }
            .deflection(x[0]);
    }
    fn switching_count(&self) -> usize {
        2
    }
    fn switching_functions(&self, _t: f64, x: &[f64], g: &mut [f64]) {
        g[0] = x[0] - self.b;
        g[1] = x[0] + self.b;
    }
}

#[test]
fn dormand_prince_locates_every_contact() {
    // Start at q = 0 with v = 1: flight to the wall takes b/v; in contact the
    // motion is a half sine of period π/sqrt(k). Closed form of the period:
    // T = 4 b / v + 2 π / sqrt(k)  →  each period crosses each surface twice.
    let sys = GapOscillator { b: 0.1, k: 400.0 };
    let period = 4.0 * 0.1 / 1.0 + 2.0 * std::f64::consts::PI / 20.0;
    let periods = 10.0;
    let span = Span::new(0.0, periods * period - 0.01, 0.001);
    let m = Method::DormandPrince(DormandPrince {
        rtol: 1e-9,
        atol: 1e-12,
        ..Default::default()
    });
    let (rec, out) = simulate(&sys, &m, &[0.0, 1.0], &span).unwrap();
    assert!(out.status.is_completed());
    assert_eq!(out.stats.events, vec![20, 20]);
    // The period of the motion matches: the state returns to (0, 1).
    let (_, o2) = simulate(&sys, &m, &[0.0, 1.0], &Span::new(0.0, period, period)).unwrap();
    assert!(
        (o2.state[0]).abs() < 1e-7 && (o2.state[1] - 1.0).abs() < 1e-7,
        "{:?}",
        o2.state
    );
    assert!(rec.len() > 100);
}

/// Collects the located events `(t, index, q)` and can ask the fixed-step
/// methods for them.
#[derive(Default)]
struct Events {
    want: bool,
    events: Vec<(f64, usize, f64)>,
    samples: Vec<f64>,
}

impl Observer for Events {
    fn observe(&mut self, _t: f64, out: &[f64]) {
        self.samples.push(out[0]);
    }
    fn wants_events(&self) -> bool {
        self.want
    }
    fn event(&mut self, t: f64, index: usize, state: &[f64]) {
        self.events.push((t, index, state[0]));
    }
}

/// The event hook: from (q, v) = (0, 1) the mass reaches the wall q = b at
/// t₁ = b/v (free flight) and leaves it after half a contact period,
/// t₂ = t₁ + π/sqrt(k) (closed form); both Dormand–Prince (located events)
/// and RK4 (located on its Hermite interpolant) report them there, in time
/// order, with the state just past the surface.
#[test]
fn event_hook_reports_located_crossings() {
    let sys = GapOscillator { b: 0.1, k: 400.0 };
    let (t1, t2) = (0.1, 0.1 + std::f64::consts::PI / 20.0);
    let span = Span::new(0.0, 0.3, 0.01);
    let methods = [
        Method::DormandPrince(DormandPrince {
            rtol: 1e-10,
            atol: 1e-13,
            ..Default::default()
        }),
        Method::Rk4 { step: 1e-4 },
    ];
    for m in methods {
        let mut obs = Events {
            want: true,
            ..Default::default()
        };
        let out = integrate(&sys, &m, &[0.0, 1.0], &span, &mut obs).unwrap();
        assert!(out.status.is_completed());
        let first: Vec<_> = obs.events.iter().filter(|e| e.1 == 0).collect();
        assert!(first.len() >= 2, "{:?}", obs.events);
        assert!(
            (first[0].0 - t1).abs() < 1e-8,
            "{} {:?}",
            m.name(),
            first[0]
        );
        assert!(
            (first[1].0 - t2).abs() < 1e-8,
            "{} {:?}",
            m.name(),
            first[1]
        );
        assert!(first[0].2 >= 0.1 && first[1].2 <= 0.1);
        assert!(obs.events.windows(2).all(|w| w[0].0 <= w[1].0));
        assert_eq!(obs.events.len() as u64, out.stats.total_events());
    }
}

/// Asking for events leaves a fixed-step run bit-identical (location only
/// evaluates switching functions on the interpolant).
#[test]
fn event_location_keeps_fixed_step_runs_bit_identical() {
    let sys = GapOscillator { b: 0.1, k: 400.0 };
    let span = Span::new(0.0, 1.0, 0.003);
    for m in [
        Method::Rk4 { step: 7e-4 },
        Method::ForwardEuler { step: 1e-4 },
    ] {
        let mut with = Events {
            want: true,
            ..Default::default()
        };
        let mut without = Events::default();
        let a = integrate(&sys, &m, &[0.0, 1.0], &span, &mut with).unwrap();
        let b = integrate(&sys, &m, &[0.0, 1.0], &span, &mut without).unwrap();
        assert_eq!(a.stats, b.stats);
        assert_eq!(a.state, b.state);
        assert_eq!(with.samples, without.samples);
        assert!(!with.events.is_empty() && without.events.is_empty());
    }
}

struct Explode;
impl OdeSystem for Explode {
    fn dimension(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, x: &[f64], d: &mut [f64]) {
        d[0] = 0.0;
        d[1] = x[1] * x[1];
    }
    fn state_name(&self, i: usize) -> String {
        ["calm", "blowup"][i].into()
    }
}

#[test]
fn divergence_names_time_and_coordinate() {
    // x' = x², x(0) = 1 blows up at t = 1 (closed form x = 1/(1 − t)).
    for m in [
        Method::Rk4 { step: 1e-3 },
        Method::DormandPrince(DormandPrince::default()),
    ] {
        let mut rec = Recorder::default();
        let out = integrate(
            &Explode,
            &m,
            &[0.0, 1.0],
            &Span::new(0.0, 2.0, 0.1),
            &mut rec,
        )
        .unwrap();
        match &out.status {
            Status::Diverged { t, coordinate, .. } => {
                assert_eq!(coordinate, "blowup");
                assert!(*t > 0.9 && *t <= 1.01, "t = {t}");
            }
            other => panic!("expected divergence, got {other}"),
        }
        assert!(rec.values.iter().all(|v| v.is_finite()));
    }
}

#[test]
fn invalid_settings_are_errors() {
    let sys = FirstOrder::new(ForcedOscillator::standard()).unwrap();
    let span = Span::new(0.0, 1.0, 0.1);
    assert!(integrate(
        &sys,
        &Method::Rk4 { step: 0.0 },
        &[0.0, 0.0],
        &span,
        &mut Discard
    )
    .is_err());
    assert!(integrate(
        &sys,
        &Method::Rk4 { step: f64::NAN },
        &[0.0, 0.0],
        &span,
        &mut Discard
    )
    .is_err());
    assert!(integrate(
        &sys,
        &Method::Rk4 { step: 0.1 },
        &[0.0],
        &span,
        &mut Discard
    )
    .is_err());
    assert!(integrate(
        &sys,
        &Method::Rk4 { step: 0.1 },
        &[0.0, f64::NAN],
        &span,
        &mut Discard
    )
    .is_err());
    assert!(integrate(
        &sys,
        &Method::Rk4 { step: 0.1 },
        &[0.0, 0.0],
        &Span::new(1.0, 0.0, 0.1),
        &mut Discard
    )
    .is_err());
}

#[test]
fn dense_output_matches_closed_form_between_steps() {
    // Samples far denser than the steps: every one within tolerance of the closed form.
    let osc = ForcedOscillator::standard();
    let sys = FirstOrder::new(osc).unwrap();
    let m = Method::DormandPrince(DormandPrince {
        rtol: 1e-10,
        atol: 1e-12,
        ..Default::default()
    });
    let (rec, out) = simulate(&sys, &m, &[0.01, 0.0], &Span::new(0.0, 1.0, 1e-3)).unwrap();
    assert!(out.stats.steps < 500, "steps {}", out.stats.steps);
    let mut worst = 0.0_f64;
    for k in 0..rec.len() {
        let (q, _) = osc.exact(rec.times[k], 0.01, 0.0);
        worst = worst.max((rec.row(k)[0] - q).abs());
    }
    assert!(worst < 1e-9, "worst dense-output error {worst}");
}

/// The example spur pair, dimensionless, at Ω = 0.9 (near the primary
/// resonance of the softening dead zone: the mesh separates and recontacts
/// every mesh period, two located switches per period), from the static
/// deflection in contact, over `periods` mesh periods: `(model, x0, t_end)`.
fn impacting_pair(
    periods: f64,
) -> (
    crate::model::spur_pair::SpurPairDimensionless,
    [f64; 2],
    f64,
) {
    use crate::model::spur_pair::{SpurPair, SpurPairParams};
    let mut model = SpurPair::new(SpurPairParams::example())
        .unwrap()
        .dimensionless();
    model.frequency_ratio = 0.9;
    let x0 = [model.mean_force + model.backlash.half_clearance, 0.0];
    let t_end = periods * std::f64::consts::TAU / model.frequency_ratio;
    (model, x0, t_end)
}

fn final_state(model: &dyn OdeSystem, method: &Method, x0: &[f64], t_end: f64) -> Outcome {
    let out = integrate(
        model,
        method,
        x0,
        &Span::new(0.0, t_end, t_end),
        &mut Discard,
    )
    .unwrap();
    assert!(out.status.is_completed(), "{}", out.status);
    out
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn dormand_prince_with_events_needs_5x_fewer_rhs_than_rk4_at_equal_accuracy_on_the_backlash_pair() {
    // Issue 16 item 3. Reference: DP5 at rtol = atol = 1e-12, confirmed by
    // fixed-step RK4 at 2^14 steps per mesh period (two independent methods
    // agreeing to 1e-8 over the run). DP5 at rtol = atol = 1e-8 sets the
    // accuracy; RK4's step halves from 64 steps per period until its final
    // state is at least as close to the reference; then the RHS counts
    // (every evaluation, samples and event restarts included) are compared.
    let (model, x0, t_end) = impacting_pair(20.0);
    let period = std::f64::consts::TAU / model.frequency_ratio;
    let dp = |tol: f64| {
        Method::DormandPrince(DormandPrince {
            rtol: tol,
            atol: tol,
            max_step: period / 4.0,
            ..DormandPrince::default()
        })
    };
    let reference = final_state(&model, &dp(1e-12), &x0, t_end);
    // Separation and recontact once per mesh period after the first (which
    // starts in contact): 2 per period, measured 39 over 20 periods.
    assert!(
        reference.stats.total_events() >= 2 * 19,
        "{:?}",
        reference.stats
    );
    let fine = final_state(
        &model,
        &Method::Rk4 {
            step: period / 16384.0,
        },
        &x0,
        t_end,
    );
    let check = distance(&fine.state, &reference.state);
    assert!(check < 1e-8, "reference and fine RK4 differ by {check:e}");
    let adaptive = final_state(&model, &dp(1e-8), &x0, t_end);
    let target = distance(&adaptive.state, &reference.state);
    assert!(target < 1e-5, "DP5 error {target:e}");
    let mut per_period = 64.0;
    let rk4 = loop {
        let out = final_state(
            &model,
            &Method::Rk4 {
                step: period / per_period,
            },
            &x0,
            t_end,
        );
        if distance(&out.state, &reference.state) <= target {
            break out;
        }
        per_period *= 2.0;
        assert!(
            per_period <= 16384.0,
            "RK4 never reached DP5's accuracy {target:e}"
        );
    };
    let ratio = rk4.stats.rhs_evaluations as f64 / adaptive.stats.rhs_evaluations as f64;
    eprintln!(
        "backlash pair, 20 periods: DP5 rtol 1e-8 error {target:.2e} with {} RHS ({} steps, {} rejected, {} at events, {} events); \
         RK4 at {per_period} steps/period {} RHS: ratio {ratio:.1}",
        adaptive.stats.rhs_evaluations,
        adaptive.stats.steps,
        adaptive.stats.rejected_steps,
        adaptive.stats.event_rejected_steps,
        adaptive.stats.total_events(),
        rk4.stats.rhs_evaluations
    );
    assert!(ratio >= 5.0, "RK4/DP5 RHS ratio {ratio:.2}");
}

#[test]
fn an_event_costs_at_most_one_rejected_step_on_the_backlash_pair() {
    // The straddling trial is retried once with the step that ends at the
    // surface, so the rejections that events cause stay at about one per
    // located event (the blind shrink of a plain controller needs several).
    let (model, x0, t_end) = impacting_pair(100.0);
    let period = std::f64::consts::TAU / model.frequency_ratio;
    let m = Method::DormandPrince(DormandPrince {
        rtol: 1e-8,
        atol: 1e-8,
        max_step: period / 4.0,
        ..DormandPrince::default()
    });
    let out = final_state(&model, &m, &x0, t_end);
    let s = &out.stats;
    assert!(s.total_events() >= 2 * 99, "{s:?}");
    assert!(s.event_rejected_steps <= s.rejected_steps);
    assert!(
        (s.event_rejected_steps as f64) <= 1.1 * s.total_events() as f64,
        "{} event rejections for {} events",
        s.event_rejected_steps,
        s.total_events()
    );
}
