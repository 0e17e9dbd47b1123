use super::*;
use crate::integrate::{
    integrate, newmark_integrate, simulate, Discard, DormandPrince, Method, Newmark, Span,
};
use crate::reference::ForcedOscillator;
use crate::system::FirstOrder;

fn quiet() -> SpurPairParams {
    SpurPairParams {
        mesh_stiffness_amplitude: 0.0,
        transmission_error: 0.0,
        ..SpurPairParams::example()
    }
}

fn dopri() -> Method {
    Method::DormandPrince(DormandPrince {
        rtol: 1e-9,
        atol: 1e-15,
        ..Default::default()
    })
}

#[test]
fn settles_at_the_static_deflection() {
    // Closed form: k_m (q − b) = F_m  →  q = F_m/k_m + b.
    let model = SpurPair::new(quiet()).unwrap();
    let sys = FirstOrder::new(model.clone()).unwrap();
    let out = integrate(
        &sys,
        &dopri(),
        &[0.0, 0.0],
        &Span::new(0.0, 0.05, 0.05),
        &mut Discard,
    )
    .unwrap();
    let expected = model.mean_force / model.stiffness.mean() + model.backlash.half_clearance;
    assert!(
        (out.state[0] - expected).abs() < 1e-6 * expected,
        "{} vs {expected}",
        out.state[0]
    );
}

#[test]
fn zero_backlash_reduces_to_the_linear_forced_oscillator() {
    // b = 0, k_a = 0, e = 0: m_e q'' + c q' + k_m q = F_m + F_a cos(Ω t), whose
    // closed form is ForcedOscillator (plus the static part F_m/k_m).
    let p = SpurPairParams {
        half_backlash: 0.0,
        fluctuating_torque: 5.0,
        fluctuating_frequency: 20_000.0,
        ..quiet()
    };
    let model = SpurPair::new(p).unwrap();
    let osc = ForcedOscillator {
        mass: model.equivalent_mass,
        damping: model.damping,
        stiffness: model.stiffness.mean(),
        force_amplitude: model.fluctuating_force,
        force_frequency: model.params.fluctuating_frequency,
    };
    let q_static = model.mean_force / model.stiffness.mean();
    let sys = FirstOrder::new(model).unwrap();
    let t_end = 2e-3;
    let out = integrate(
        &sys,
        &dopri(),
        &[q_static, 0.0],
        &Span::new(0.0, t_end, t_end),
        &mut Discard,
    )
    .unwrap();
    let (q, _) = osc.exact(t_end, 0.0, 0.0);
    assert!(
        (out.state[0] - q_static - q).abs() < 1e-6 * q.abs().max(1e-9),
        "{} vs {}",
        out.state[0] - q_static,
        q
    );
}

#[test]
fn energy_is_conserved_through_backlash_impacts() {
    // Undamped, unloaded, constant stiffness: ½ m_e v² + ½ k_m g(q)² is invariant.
    let p = SpurPairParams {
        damping_ratio: 0.0,
        pinion_torque: 0.0,
        ..quiet()
    };
    let model = SpurPair::new(p).unwrap();
    let (m, k, bl) = (
        model.equivalent_mass,
        model.stiffness.mean(),
        model.backlash,
    );
    let sys = FirstOrder::new(model).unwrap();
    let x0 = [25e-6, 0.0];
    let e0 = bl.energy(k, x0[0]);
    let (rec, out) = simulate(&sys, &dopri(), &x0, &Span::new(0.0, 0.01, 1e-5)).unwrap();
    assert!(
        out.stats.total_events() > 20,
        "events {:?}",
        out.stats.events
    );
    for kk in 0..rec.len() {
        let r = rec.row(kk);
        let e = 0.5 * m * r[1] * r[1] + bl.energy(k, r[0]);
        // DP5 at rtol 1e-9 over ~40 located impacts: drift stays at the 1e-5 level.
        assert!(
            (e - e0).abs() < 1e-5 * e0,
            "energy drift at t = {}: {e} vs {e0}",
            rec.times[kk]
        );
    }
}

#[test]
fn dimensionless_form_reproduces_the_dimensional_one() {
    let model = SpurPair::new(SpurPairParams::example()).unwrap();
    let nd = model.dimensionless();
    let (b, wn) = (model.length_scale(), model.natural_frequency());
    let t_end = 4e-3;
    let sys = FirstOrder::new(model.clone()).unwrap();
    let q0 = model.static_deflection();
    let a = integrate(
        &sys,
        &dopri(),
        &[q0, 0.0],
        &Span::new(0.0, t_end, t_end),
        &mut Discard,
    )
    .unwrap();
    let d = integrate(
        &nd,
        &dopri(),
        &[q0 / b, 0.0],
        &Span::new(0.0, t_end * wn, t_end * wn),
        &mut Discard,
    )
    .unwrap();
    assert!(
        (a.state[0] / b - d.state[0]).abs() < 1e-5,
        "{} vs {}",
        a.state[0] / b,
        d.state[0]
    );
    assert!((a.state[1] / (b * wn) - d.state[1]).abs() < 1e-5);
}

#[test]
fn newmark_and_dormand_prince_agree_on_the_nonlinear_response() {
    let model = SpurPair::new(SpurPairParams::example()).unwrap();
    let q0 = model.static_deflection();
    let t_end = 3e-3;
    let nm = newmark_integrate(
        &model,
        &Newmark::average_acceleration(2e-7),
        &[q0],
        &[0.0],
        &Span::new(0.0, t_end, t_end),
        &mut Discard,
    )
    .unwrap();
    let sys = FirstOrder::new(model).unwrap();
    let dp = integrate(
        &sys,
        &dopri(),
        &[q0, 0.0],
        &Span::new(0.0, t_end, t_end),
        &mut Discard,
    )
    .unwrap();
    assert!(nm.status.is_completed());
    assert!(
        (nm.state[0] - dp.state[0]).abs() < 1e-3 * q0.abs(),
        "{} vs {}",
        nm.state[0],
        dp.state[0]
    );
}

#[test]
fn backlash_sweep_shows_a_softening_jump() {
    // Kahraman & Singh (1990): with backlash the primary resonance bends to
    // lower frequency; the up and down sweeps follow different branches over
    // a band below Ω ≈ 1 (hysteresis), and the teeth separate there.
    let p = SpurPairParams {
        transmission_error: 4e-6,
        damping_ratio: 0.03,
        ..SpurPairParams::example()
    };
    let model = SpurPair::new(p).unwrap();
    let s = SweepSettings {
        frequency_ratio_start: 0.6,
        frequency_ratio_end: 1.3,
        points: 29,
        transient_cycles: 200,
        measured_cycles: 40,
        steps_per_cycle: 64,
    };
    let pts = frequency_sweep(&model, &s, &Method::Rk4 { step: 1.0 })
        .unwrap()
        .points;
    let (up, down): (Vec<_>, Vec<_>) = pts.iter().partition(|p| p.direction == SweepDirection::Up);
    let mut worst = 0.0_f64;
    for u in &up {
        let d = down
            .iter()
            .find(|d| (d.frequency_ratio - u.frequency_ratio).abs() < 1e-12)
            .unwrap();
        worst = worst
            .max((u.dte_amplitude - d.dte_amplitude).abs() / u.dte_amplitude.max(d.dte_amplitude));
    }
    assert!(
        worst > 0.3,
        "no hysteresis between branches: largest relative difference {worst}"
    );
    assert!(
        pts.iter().any(|p| p.contact_loss_fraction > 0.0),
        "teeth never separate"
    );
    // The largest response lies below Ω = 1 (softening).
    let top = up
        .iter()
        .chain(down.iter())
        .max_by(|a, b| a.dte_amplitude.total_cmp(&b.dte_amplitude))
        .unwrap();
    assert!(
        top.frequency_ratio < 1.0,
        "peak at Ω = {}",
        top.frequency_ratio
    );
}

#[test]
fn invalid_parameters_name_the_field() {
    let p = SpurPairParams {
        pinion_inertia: -1.0,
        ..SpurPairParams::example()
    };
    let e = SpurPair::new(p).unwrap_err().to_string();
    assert!(
        e.contains("pinion_inertia") && e.contains("kg·m²") && e.contains("> 0"),
        "{e}"
    );
    let p = SpurPairParams {
        mesh_stiffness_amplitude: 5e8,
        ..SpurPairParams::example()
    };
    assert!(SpurPair::new(p).is_err());
}

#[test]
fn switching_damping_changes_only_the_gap_phase() {
    // Fully in contact (large load, no backlash crossing) the switch is inert.
    let p = SpurPairParams {
        pinion_torque: 400.0,
        ..SpurPairParams::example()
    };
    let a = SpurPair::new(p.clone()).unwrap();
    let b = SpurPair::new(SpurPairParams {
        switching_damping: true,
        ..p
    })
    .unwrap();
    let q0 = a.static_deflection();
    let run = |m: SpurPair| {
        integrate(
            &FirstOrder::new(m).unwrap(),
            &dopri(),
            &[q0, 0.0],
            &Span::new(0.0, 2e-3, 2e-3),
            &mut Discard,
        )
        .unwrap()
        .state
    };
    let (sa, sb) = (run(a), run(b));
    assert!((sa[0] - sb[0]).abs() < 1e-12 && sa.iter().all(|v| v.is_finite()));
}

#[test]
fn analytic_tangent_matches_finite_differences() {
    // ∂F/∂q and ∂F/∂v of the spur pair against central differences, in contact
    // and in the gap (STYLE: analytic Jacobians checked against differences).
    use crate::system::{DenseMatrix, StructuralSystem};
    let model = SpurPair::new(SpurPairParams::example()).unwrap();
    for (t, q, v) in [
        (1.3e-4, 25e-6, 0.01),
        (2.0e-4, 3e-6, -0.02),
        (7.7e-4, -18e-6, 0.05),
    ] {
        let (mut dq, mut dv) = (DenseMatrix::zeros(1, 1), DenseMatrix::zeros(1, 1));
        assert!(model.tangent(t, &[q], &[v], &mut dq, &mut dv));
        let f = |q: f64, v: f64| {
            let mut out = [0.0];
            model.force(t, &[q], &[v], &mut out);
            out[0]
        };
        let (hq, hv) = (1e-10, 1e-6);
        let fd_q = (f(q + hq, v) - f(q - hq, v)) / (2.0 * hq);
        let fd_v = (f(q, v + hv) - f(q, v - hv)) / (2.0 * hv);
        assert!(
            (dq[(0, 0)] - fd_q).abs() <= 1e-5 * fd_q.abs().max(1.0),
            "{} vs {fd_q}",
            dq[(0, 0)]
        );
        assert!(
            (dv[(0, 0)] - fd_v).abs() <= 1e-5 * fd_v.abs().max(1.0),
            "{} vs {fd_v}",
            dv[(0, 0)]
        );
    }
}

/// The fused right-hand side (one `sin_cos` of the mesh phase) equals the
/// element-by-element form `excitation − mesh_force`: bit for bit with the
/// example's zero error phase (`sin(ψ + 0) = sin ψ · 1 + cos ψ · 0`), to round-off
/// with a phase (the angle-sum identity), for every stiffness law.
#[test]
fn fused_force_equals_the_element_sum() {
    use crate::system::StructuralSystem;
    for (shape, phase) in [
        (StiffnessShape::Harmonic, 0.0),
        (StiffnessShape::Harmonic, 0.7),
        (StiffnessShape::Rectangular, 0.3),
    ] {
        let mut p = SpurPairParams::example();
        p.stiffness_shape = shape;
        p.transmission_error_phase = phase;
        p.fluctuating_torque = 3.0;
        p.fluctuating_frequency = 400.0;
        let m = SpurPair::new(p).unwrap();
        let mut f = [0.0];
        for k in 0..200 {
            let t = 1e-5 * k as f64;
            let q = (k as f64 * 0.37).sin() * 2e-5;
            let v = (k as f64 * 0.91).cos() * 1e-2;
            m.force(t, &[q], &[v], &mut f);
            let reference = m.excitation(t) - m.mesh_force(t, q, v);
            if phase == 0.0 && shape == StiffnessShape::Harmonic {
                assert_eq!(f[0].to_bits(), reference.to_bits(), "t = {t}");
            } else {
                assert!(
                    (f[0] - reference).abs() <= 1e-12 * reference.abs().max(1.0),
                    "t = {t}: {} vs {reference}",
                    f[0]
                );
            }
        }
    }
}
