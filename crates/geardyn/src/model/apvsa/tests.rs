//! Physics tests of the APVSA model (short spans).
use super::analysis::*;
use super::*;
use crate::integrate::Method;
use crate::system::StructuralSystem;

/// The RK4 step of the APVSA scenarios (50 µs).
const RK4: Method = Method::Rk4 { step: 5e-5 };

fn held_with_load(p: ApvsaParams, h: f64, torque: f64) -> Apvsa {
    let load = Load {
        torque: Sine::constant(torque),
        ..Default::default()
    };
    Apvsa::new(p, SliderSchedule::Constant(h), InputDrive::default(), load).unwrap()
}

/// Static equilibrium under a constant output load (input held): the damped
/// run settles on the linear static solution `K q = F`, and the flexible angle
/// is `T / K_held(H)` (closed form of the condensed stiffness, plus the small
/// servo compliance).
#[test]
fn static_equilibrium_under_constant_load() {
    let mut p = ApvsaParams::table2();
    p.sun_error_amplitude = 0.0;
    p.ring_error_amplitude = 0.0;
    // The static solution is linear: no dead zone (1 µm shifts the planets by b/r_xx = 2.6e-5 rad).
    p.sun_backlash = 0.0;
    p.ring_backlash = 0.0;
    let (h, torque) = (0.080, -0.5);
    let model = held_with_load(p.clone(), h, torque);
    let q_static = static_state(&model, 0.0).unwrap();
    let rec = run(model.clone(), 1.5, &RK4, 1e-2).unwrap();
    let last = rec.row(rec.len() - 1);
    for i in 0..model.dofs() {
        let tol = 2e-3 * q_static[i].abs() + 1e-5;
        assert!(
            (last[i] - q_static[i]).abs() < tol,
            "{}: {} vs static {}",
            model.dof_name(i),
            last[i],
            q_static[i]
        );
    }
    let (k_held, _) = static_stiffness(&p, h).unwrap();
    let rho = last[rec.index_of("flexible_angle").unwrap()];
    assert!(
        (rho - torque / k_held).abs() < 0.01 * (torque / k_held).abs(),
        "rho {rho} vs T/K {}",
        torque / k_held
    );
    // The slider torque balances the load.
    let t_out = last[rec.index_of("output_torque").unwrap()];
    assert!((t_out + torque).abs() < 1e-3, "output torque {t_out}");
}

/// Identical planets stay identical (the seed's symmetry, Eq. 15), and
/// swapping their initial conditions swaps their trajectories.
#[test]
fn planets_are_symmetric() {
    let drive = InputDrive {
        reference: Sine {
            amplitude: 0.3,
            frequency_hz: 5.0,
            ..Default::default()
        },
        ..Default::default()
    };
    let load = Load {
        torque: Sine {
            amplitude: 1.0,
            frequency_hz: 13.0,
            ..Default::default()
        },
        ..Default::default()
    };
    let model = Apvsa::new(
        ApvsaParams::table2(),
        SliderSchedule::Constant(0.06),
        drive,
        load,
    )
    .unwrap();
    let rec = run(model.clone(), 0.3, &RK4, 1e-3).unwrap();
    let (a, b) = (col(&rec, "theta_planet_1"), col(&rec, "theta_planet_2"));
    assert!(a.iter().zip(&b).all(|(x, y)| x == y));
    let mut q0 = vec![0.0; model.dofs()];
    q0[planet(0)] = 0.01;
    let r1 = run_from(model.clone(), Some(q0.clone()), 0.2, &RK4, 1e-3).unwrap();
    q0.swap(planet(0), planet(1));
    let r2 = run_from(model, Some(q0), 0.2, &RK4, 1e-3).unwrap();
    let (a1, b2) = (col(&r1, "theta_planet_1"), col(&r2, "theta_planet_2"));
    assert!(a1
        .iter()
        .zip(&b2)
        .all(|(x, y)| (x - y).abs() <= 1e-12 * (1.0 + x.abs())));
    let (w1, w2) = (col(&r1, "theta_housing"), col(&r2, "theta_housing"));
    // Equal up to the rounding of the sum over planets.
    assert!(w1
        .iter()
        .zip(&w2)
        .all(|(x, y)| (x - y).abs() <= 1e-12 * (1.0 + x.abs())));
}

/// Zero backlash, damping switch off, no transmission error and constant mesh
/// stiffness: the nonlinear force equals the independently assembled linear
/// model `F = F_ext − K q − C q'` for arbitrary states.
#[test]
fn zero_backlash_without_switching_is_the_linear_model() {
    let mut p = ApvsaParams::table2();
    p.sun_backlash = 0.0;
    p.ring_backlash = 0.0;
    p.switching_damping = false;
    p.sun_error_amplitude = 0.0;
    p.ring_error_amplitude = 0.0;
    p.mesh_stiffness_variation = 0.0;
    p.housing_stiffness = 3.0;
    p.planets = 3;
    let h = 0.07;
    let model = held_with_load(p, h, 0.7);
    let n = model.dofs();
    let (k, c) = model.linear_matrices(h);
    let mut seed = 12345u64;
    let mut rnd = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
    };
    let mut f = vec![0.0; n];
    for _ in 0..20 {
        let q: Vec<f64> = (0..n).map(|_| rnd()).collect();
        let v: Vec<f64> = (0..n).map(|_| 10.0 * rnd()).collect();
        model.force(0.3, &q, &v, &mut f);
        let mut kq = vec![0.0; n];
        let mut cv = vec![0.0; n];
        k.mul_vec(&q, &mut kq);
        c.mul_vec(&v, &mut cv);
        for i in 0..n {
            let mut ext = 0.0;
            if i == model.housing() {
                ext = 0.7;
            }
            let lin = ext - kq[i] - cv[i];
            assert!(
                (f[i] - lin).abs() < 1e-9 * (1.0 + lin.abs()),
                "dof {i}: {} vs {lin}",
                f[i]
            );
        }
    }
    assert_eq!(model.switching_count(), 0);
    assert!(k.asymmetry() < 1e-12 && c.asymmetry() < 1e-12);
}

/// With backlash, forces inside the gap carry no elastic term and no damping
/// when the switch is on (seed Eqs. 4–5).
#[test]
fn gap_has_no_mesh_force() {
    let mut p = ApvsaParams::table2();
    p.sun_backlash = 1e-3;
    let model = Apvsa::at_slider_distance(p.clone(), 0.08).unwrap();
    let mut q = vec![0.0; model.dofs()];
    let v = vec![0.0; model.dofs()];
    q[SUN] = 0.5e-3 / p.sun_radius;
    let (d, _, f) = model.sun_mesh(&q, &v, 0.0, 0.0);
    assert!(d.abs() < 1e-3 && f == 0.0);
}

/// Stiffness falls monotonically with H and the servo-held stiffness exceeds
/// the torque-input one.
#[test]
fn stiffness_decreases_with_slider_distance() {
    let p = ApvsaParams::table2();
    let ks: Vec<(f64, f64)> = (0..9)
        .map(|i| static_stiffness(&p, 0.03 + 0.01 * i as f64).unwrap())
        .collect();
    for w in ks.windows(2) {
        assert!(w[1].0 < w[0].0 && w[1].1 < w[0].1);
    }
    assert!(ks.iter().all(|(held, free)| held > free));
}

#[test]
fn invalid_slider_distance_is_rejected() {
    let err = Apvsa::at_slider_distance(ApvsaParams::table2(), 0.25)
        .unwrap_err()
        .to_string();
    assert!(err.contains("slider_distance"), "{err}");
}

/// Throughput figures for the report (`cargo test -p geardyn --lib apvsa::tests::throughput -- --ignored --nocapture`).
#[test]
#[ignore]
fn throughput() {
    use crate::integrate::{integrate, Discard, Span};
    use crate::system::FirstOrder;
    let drive = InputDrive {
        reference: Sine {
            amplitude: 0.3,
            frequency_hz: 5.0,
            ..Default::default()
        },
        ..Default::default()
    };
    let model = Apvsa::new(
        ApvsaParams::table2(),
        SliderSchedule::Constant(0.08),
        drive,
        Load::default(),
    )
    .unwrap();
    let sys = FirstOrder::new(model).unwrap();
    let step = 5e-5;
    let steps = 400_000.0;
    let t = std::time::Instant::now();
    let o = integrate(
        &sys,
        &Method::Rk4 { step },
        &[0.0; 10],
        &Span::new(0.0, steps * step, 1.0),
        &mut Discard,
    )
    .unwrap();
    eprintln!(
        "RK4: {:.3e} steps/s",
        o.stats.steps as f64 / t.elapsed().as_secs_f64()
    );
    let p = ApvsaParams::table2();
    let exp = super::identification::IdentificationExperiment::default();
    let data = super::identification::simulate_experiment(&p, &exp).unwrap();
    for kind in [
        crate::identify::FilterKind::Unscented,
        crate::identify::FilterKind::Cubature,
    ] {
        let t = std::time::Instant::now();
        super::identification::identify_apvsa(
            &data,
            &p,
            Some(&p),
            kind,
            &Default::default(),
            exp.initial_factor,
        )
        .unwrap();
        let per_step = t.elapsed().as_secs_f64() / (2.0 * data.theta_sun.len() as f64);
        eprintln!("{kind:?}: {:.3e} updates/s (both stages)", 1.0 / per_step);
    }
}

/// Issue 13 item 1, the Willis equation with the carrier grounded,
/// `z_s ω_s + z_r ω_r = (z_s + z_r) ω_c = 0`, so `ω_nn/ω_m = −z_ty/z_nn`:
/// the rigid-gear motion (sun 1 rad, planets `r_ty/r_xx`, ring `−z_ty/z_nn`)
/// leaves every mesh undeflected with the Willis sign; the as-printed sign
/// needs the ring to turn the same way as the sun.
#[test]
fn willis_kinematics_with_the_carrier_grounded() {
    for (sign, ring_ratio) in [
        (RingMeshSign::Willis, -17.0 / 73.0),
        (RingMeshSign::AsPrinted, 17.0 / 73.0),
    ] {
        let mut p = ApvsaParams::table2();
        p.ring_mesh_sign = sign;
        p.sun_error_amplitude = 0.0;
        p.ring_error_amplitude = 0.0;
        let model = Apvsa::at_slider_distance(p.clone(), 0.08).unwrap();
        let mut q = vec![0.0; model.dofs()];
        q[SUN] = 1.0;
        q[RING] = ring_ratio;
        for i in 0..p.planets {
            q[planet(i)] = p.sun_radius / p.planet_radius;
        }
        let v = vec![0.0; model.dofs()];
        for i in 0..p.planets {
            let x = planet(i);
            let (dt, _, _) = model.sun_mesh(&q, &v, q[x], v[x]);
            let (dn, _, _) = model.ring_mesh(&q, &v, q[x], v[x]);
            // Table 2: r_ty/r_nn = 25.5/109.5 = 17/73 (module 3 mm), so exact to round-off.
            assert!(dt.abs() < 1e-15 && dn.abs() < 1e-15, "{sign:?}: {dt} {dn}");
        }
    }
}

/// The same kinematics in a run: the servo turns the input slowly (0.2 rad at
/// 0.5 Hz), the rack spring is made negligible (so that nothing resists the
/// rigid-gear motion), and the ring follows `θ_nn/θ_m = −z_ty/z_nn = −17/73`
/// (Willis, closed form) to within the mesh compliance.
#[test]
fn willis_kinematics_in_a_run() {
    let mut p = ApvsaParams::table2_in(MeshStiffnessUnit::NewtonPerMillimetre);
    p.spring_stiffness = 1e-3;
    p.sun_error_amplitude = 0.0;
    p.ring_error_amplitude = 0.0;
    let drive = InputDrive {
        reference: Sine {
            amplitude: 0.2,
            frequency_hz: 0.5,
            ..Default::default()
        },
        ..Default::default()
    };
    let model = Apvsa::new(p, SliderSchedule::Constant(0.08), drive, Load::default()).unwrap();
    let rec = run(model, 0.6, &RK4, 1e-2).unwrap();
    let (sun, ring) = (col(&rec, "theta_sun"), col(&rec, "theta_ring"));
    let k = rec.len() - 1;
    assert!(sun[k].abs() > 0.1, "the input turned: {}", sun[k]);
    let ratio = ring[k] / sun[k];
    assert!(
        (ratio + 17.0 / 73.0).abs() < 1e-3 * 17.0 / 73.0,
        "ring/sun {ratio} vs −17/73"
    );
}

/// The torque-input stiffness in the rigid-mesh limit (meshes and sliders at
/// 1e10 N/m: their compliance changes K by k_s/(k r²) ≈ 1e-6), closed form from the spring energy `½ k_s (θ_m − θ_nn)²` with the
/// rigid kinematics `θ_wk = G θ_m`, `θ_nn = −s (r_ty/r_nn) θ_m`:
/// ```text
/// K_free = k_s (1 + s r_ty/r_nn)² / G²,   s = +1 (Willis), −1 (as printed)
/// ```
/// so the as-printed sign underestimates it by `((1 + ρ)/(1 − ρ))² = 2.58` (ρ = 17/73),
/// the 2.6× of issue 13 item 1, and the spring deflection by `(1 + ρ)/(1 − ρ) = 1.61`.
#[test]
fn torque_input_stiffness_closed_form_and_the_sign_error() {
    let h = 0.11;
    let mut k = [0.0; 2];
    for (j, sign) in [RingMeshSign::Willis, RingMeshSign::AsPrinted]
        .into_iter()
        .enumerate()
    {
        let mut p = ApvsaParams::table2();
        p.ring_mesh_sign = sign;
        p.sun_mesh_stiffness = 1e10;
        p.ring_mesh_stiffness = 1e10;
        p.slider_contact_stiffness = 1e10;
        let model = Apvsa::at_slider_distance(p.clone(), h).unwrap();
        let g = model.kinematic_ratio(h);
        let rho = p.sun_radius / p.ring_radius;
        let s = sign.planet_coefficient();
        let closed = p.spring_torsional_stiffness() * (1.0 + s * rho).powi(2) / (g * g);
        let (_, free) = static_stiffness(&p, h).unwrap();
        assert!(
            (free - closed).abs() < 1e-5 * closed,
            "{sign:?}: {free} vs {closed}"
        );
        k[j] = free;
    }
    let rho: f64 = 17.0 / 73.0;
    let expected = ((1.0 + rho) / (1.0 - rho)).powi(2);
    assert!((k[0] / k[1] - expected).abs() < 2e-5 * expected);
}

/// Issue 13 item 2: the mesh damping ratios of Table 2's C at its K, by hand
/// from `ζ = c/(2√(k m_e))`, `1/m_e = r_g²/J_g + r_xx²/J_xx` (Table 2):
/// sun `1/m_e = 0.0255²/8.858e-4 + 0.0388²/9.724e-4 = 2.28226 kg⁻¹`, ring
/// `0.1095²/1.669e-3 + 1.54817 = 8.73227 kg⁻¹`; read in N/m,
/// `ζ_t = 45/(2√(1613 · 0.438162)) = 0.8463`, `ζ_n = 35/(2√(1774 · 0.114518)) = 1.2278`
/// (the issue's 0.85 and 1.23); in N/mm both are `√1000` smaller (0.0268, 0.0388).
#[test]
fn mesh_damping_ratios_of_both_readings() {
    let printed = ApvsaParams::table2_in(MeshStiffnessUnit::NewtonPerMetre);
    let (zt, zn) = printed.mesh_damping_ratios();
    assert!(
        (zt - 0.8463).abs() < 2e-4 && (zn - 1.2278).abs() < 2e-4,
        "{zt} {zn}"
    );
    let (ct, cn) =
        ApvsaParams::table2_in(MeshStiffnessUnit::NewtonPerMillimetre).mesh_damping_ratios();
    let r = 1000f64.sqrt();
    assert!((ct * r - zt).abs() < 1e-12 && (cn * r - zn).abs() < 1e-12);
    assert!((0.02..0.1).contains(&ct) && (0.02..0.1).contains(&cn));
}

/// Rigid-gear inertia at the output with the input free (the sun, planets and
/// ring turn with the housing, `θ_m = θ_wk/G`, `θ_x = (r_ty/r_xx) θ_m`,
/// `θ_nn = −s (r_ty/r_nn) θ_m`) [kg·m²].
fn reflected_inertia(p: &ApvsaParams, g: f64) -> f64 {
    let (kx, kn) = (p.sun_radius / p.planet_radius, p.sun_radius / p.ring_radius);
    p.housing_inertia
        + (p.sun_inertia + p.planets as f64 * p.planet_inertia * kx * kx + p.ring_inertia * kn * kn)
            / (g * g)
}

/// Issue 13 item 3, the torque-controlled impact: after the pulse the housing
/// rings at the rigid-gear output mode `ω = √(K_free/J_eff)` (Rayleigh, with
/// [`reflected_inertia`]; the meshes' compliance and the damping shift it by
/// well under 1 %), and the residual torque leaves `θ_wk = T_res/K_free`.
#[test]
fn torque_controlled_impact_rings_at_the_spring_mode() {
    let p = ApvsaParams::table2_in(MeshStiffnessUnit::NewtonPerMillimetre);
    let h = 0.110;
    let test = ImpactTest {
        residual_torque: -1.0,
        duration: 6.0,
        ..Default::default()
    };
    let r = impact(&p, &test).unwrap();
    let model = Apvsa::at_slider_distance(p.clone(), h).unwrap();
    let g = model.kinematic_ratio(h);
    let (_, free) = static_stiffness(&p, h).unwrap();
    assert_eq!(r.static_stiffness, free);
    let omega = (free / reflected_inertia(&p, g)).sqrt();
    // Period from the crossings of the steady state between 0.3 s and 2 s.
    let ss = r.output.steady_state;
    let up: Vec<f64> = (1..r.times.len())
        .filter(|&k| r.times[k] > 0.3 && r.times[k] < 2.0)
        .filter(|&k| r.output_angle[k - 1] < ss && r.output_angle[k] >= ss)
        .map(|k| {
            let (a, b) = (r.output_angle[k - 1] - ss, r.output_angle[k] - ss);
            r.times[k - 1] + (r.times[k] - r.times[k - 1]) * (-a / (b - a))
        })
        .collect();
    assert!(up.len() >= 4, "{up:?}");
    let period = (up[up.len() - 1] - up[0]) / (up.len() - 1) as f64;
    let closed = std::f64::consts::TAU / omega;
    assert!(
        (period - closed).abs() < 1e-2 * closed,
        "period {period} vs {closed}"
    );
    assert!(
        // The last-10 % mean still carries the decaying ring (0.13 % measured).
        (ss - test.residual_torque / free).abs() < 3e-3 * (test.residual_torque / free).abs(),
        "steady {ss} vs {}",
        test.residual_torque / free
    );
    // With the input free the gear train turns rigidly: ρ stays far below θ_wk.
    assert!(r.max_flexible_angle.abs() < 0.05 * r.output.peak.abs());
}

/// Issue 13 item 4: Eq. 17 on the motion of a forward run, with that run's
/// own mesh law, gives back the run's output torque `Σ a_o F_h,i` (finely
/// sampled so the central-difference accelerations are accurate).
#[test]
fn eq17_on_the_forward_motion_is_the_forward_torque() {
    for sign in [RingMeshSign::Willis, RingMeshSign::AsPrinted] {
        let mut p = ApvsaParams::table2();
        p.ring_mesh_sign = sign;
        p.housing_stiffness = 20.0;
        p.backlash_dead_zone = false;
        p.switching_damping = false;
        let drive = InputDrive {
            reference: Sine {
                amplitude: 0.5,
                frequency_hz: 1.0,
                ..Default::default()
            },
            ..Default::default()
        };
        let model = Apvsa::new(p, SliderSchedule::Constant(0.08), drive, Load::default()).unwrap();
        let rec = run(model.clone(), 0.3, &RK4, 5e-5).unwrap();
        let mut motion = PrescribedMotion::from_recorder(&rec, model.dofs());
        let fwd = col(&rec, "output_torque");
        let scale = fwd.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        let worst = |eq17: &[f64]| {
            (1..fwd.len() - 1)
                .map(|k| (eq17[k] - fwd[k]).abs())
                .fold(0.0f64, f64::max)
        };
        // Central-difference accelerations: the mesh and slider modes
        // (0.2–1 kHz) at 20 kHz sampling leave an error of order (ω h)²/6.
        let fd = worst(&eq17_output_torque(&model, &motion));
        assert!(fd < 1e-2 * scale, "{sign:?}: {fd} of {scale}");
        // Exact accelerations M⁻¹ F(t, q, q̇): Eq. 17 is then an identity.
        let m = model.mass_matrix();
        let mut f = vec![0.0; model.dofs()];
        for k in 0..motion.times.len() {
            model.force(motion.times[k], &motion.q[k], &motion.v[k], &mut f);
            for (i, a) in motion.a[k].iter_mut().enumerate() {
                *a = f[i] / m[(i, i)];
            }
        }
        let exact = worst(&eq17_output_torque(&model, &motion));
        assert!(exact < 1e-10 * scale, "{sign:?}: {exact} of {scale}");
    }
}

/// Issue 13 item 4: on prescribed motion the dead zone removes exactly `K b`
/// from every loaded sun-mesh force, so the backlash effect of Eq. 17 is the
/// closed form `(a_o/a_p) n_p r_xx K_ty b_xt` once the flanks are loaded
/// beyond the gap (κ = 0).
#[test]
fn prescribed_backlash_effect_is_the_closed_form() {
    let study = NonlinearEffects {
        duration: 0.5,
        ..Default::default()
    };
    let p = ApvsaParams::table2_in(MeshStiffnessUnit::NewtonPerMillimetre);
    let r = nonlinear_effects(&p, &study).unwrap();
    let bound = r.prescribed_backlash_bound;
    // (a_o/a_p) n_p r_xx K b at H = 80 mm: (60/40) · 2 · 0.0388 · 1.613e6 · 1e-6.
    let closed = 1.5 * 2.0 * 0.0388 * 1.613e6 * 1e-6;
    assert!((bound - closed).abs() < 1e-12 * closed);
    assert!(
        (r.prescribed_max_difference[0] - bound).abs() < 1e-9 * bound,
        "{} vs {bound}",
        r.prescribed_max_difference[0]
    );
}
