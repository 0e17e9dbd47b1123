//! The model language end to end: the benchmark of assembled against
//! hand-written models (ignored; run with `--ignored --nocapture`).
use geardyn::integrate::{integrate, Discard, Method, Span};
use geardyn::model::planetary::{assemble::assemble, PlanetaryTrain};
use geardyn::model::spur_pair::assemble::{assemble as assemble_pair, AssembledSpurPair};
use geardyn::model::spur_pair::{SpurPair, SpurPairParams};
use geardyn::scenario::planetary::PlanetaryFile;
use geardyn::system::{FirstOrder, OdeSystem, StructuralSystem};
use std::time::Instant;

/// RK4 steps per second of one run of `sys` over `steps` steps of `h`.
fn rk4_rate<S: OdeSystem>(sys: &S, x0: &[f64], h: f64, steps: usize) -> f64 {
    let t_end = h * steps as f64;
    let start = Instant::now();
    let out = integrate(
        sys,
        &Method::Rk4 { step: h },
        x0,
        &Span::new(0.0, t_end, t_end),
        &mut Discard,
    )
    .unwrap();
    assert!(out.status.is_completed());
    steps as f64 / start.elapsed().as_secs_f64()
}

/// Best rates of two systems over five interleaved rounds (the machine is
/// shared: interleaving keeps load changes from favouring one of them).
fn interleaved<A: OdeSystem, B: OdeSystem>(
    a: (&A, &[f64]),
    b: (&B, &[f64]),
    h: f64,
    steps: usize,
) -> (f64, f64) {
    let (mut ra, mut rb) = (0.0_f64, 0.0_f64);
    for _ in 0..5 {
        ra = ra.max(rk4_rate(a.0, a.1, h, steps));
        rb = rb.max(rk4_rate(b.0, b.1, h, steps));
    }
    (ra, rb)
}

#[test]
#[ignore = "benchmark: cargo test --release -p geardyn --test it bench_assembled -- --ignored --nocapture"]
fn bench_assembled_against_hand_written() {
    let model = SpurPair::new(SpurPairParams::example()).unwrap();
    let pair = assemble_pair(&model).unwrap();
    let q0 = model.static_deflection();
    let hand = FirstOrder::new(model.clone()).unwrap();
    let (th, w) = AssembledSpurPair::state_from_dte(&model, 0.0, (q0, 0.0), (0.0, 0.0));
    let asm = FirstOrder::new(pair.assembly.clone()).unwrap();
    let x_asm = asm.state(&th, &w);
    let (r_hand, r_asm) = interleaved((&hand, &[q0, 0.0]), (&asm, &x_asm), 1e-7, 1_000_000);
    println!(
        "spur pair RK4: hand-written {r_hand:.3e} steps/s, assembled {r_asm:.3e} steps/s, ratio {:.3}",
        r_asm / r_hand
    );
    let train = PlanetaryTrain::new(PlanetaryFile::reducer().to_params().unwrap()).unwrap();
    let asm = assemble(&train).unwrap();
    let q0 = train.static_deflection();
    let v0 = vec![0.0; train.dofs()];
    let hand = FirstOrder::new(train.clone()).unwrap();
    let asm = FirstOrder::new(asm).unwrap();
    let x0 = hand.state(&q0, &v0);
    let (r_hand, r_asm) = interleaved((&hand, &x0), (&asm, &x0), 2e-6, 40_000);
    println!(
        "planetary reducer RK4: hand-written {r_hand:.3e} steps/s, assembled {r_asm:.3e} steps/s, ratio {:.3}",
        r_asm / r_hand
    );
}

#[test]
#[ignore = "micro-benchmark of one force evaluation"]
fn bench_force_evaluation() {
    let model = SpurPair::new(SpurPairParams::example()).unwrap();
    let pair = assemble_pair(&model).unwrap();
    let n = 10_000_000;
    let mut f1 = [0.0];
    let start = Instant::now();
    let mut acc = 0.0;
    for k in 0..n {
        let t = k as f64 * 1e-8;
        model.force(t, &[1e-5], &[0.0], &mut f1);
        acc += f1[0];
    }
    let hand = start.elapsed().as_secs_f64() / n as f64;
    let mut f2 = [0.0; 2];
    let start = Instant::now();
    for k in 0..n {
        let t = k as f64 * 1e-8;
        pair.assembly.force(t, &[1e-3, 0.0], &[0.0, 0.0], &mut f2);
        acc += f2[0];
    }
    let asm = start.elapsed().as_secs_f64() / n as f64;
    println!(
        "force: hand-written {:.1} ns, assembled {:.1} ns ({acc:e})",
        hand * 1e9,
        asm * 1e9
    );
}

/// Mechanisms from the example files alone, each against an independent result.
mod files {
    use geardyn::model::mechanism::{modes, sweep, time, MechanismFile};
    use geardyn::model::planetary::{
        modal_analysis, CentralBody, Factors, Formulation, Member, MeshParams, PlanetBody,
        PlanetaryParams, PlanetaryTrain, RingErrorRate, SpeedProfile, StageParams,
    };
    use geardyn::scenario::mechanism::{ElementFile, GEARBOX_TOML};
    use std::f64::consts::PI;

    fn deg(x: f64) -> f64 {
        x * PI / 180.0
    }

    /// Eigenvalues of a symmetric 3×3 matrix in closed form (Smith, "Eigenvalues
    /// of a symmetric 3 × 3 matrix", Commun. ACM 4 (1961) 168), ascending.
    fn symmetric_3x3(a: [[f64; 3]; 3]) -> [f64; 3] {
        let p1 = a[0][1].powi(2) + a[0][2].powi(2) + a[1][2].powi(2);
        let q = (a[0][0] + a[1][1] + a[2][2]) / 3.0;
        let p2 = (a[0][0] - q).powi(2) + (a[1][1] - q).powi(2) + (a[2][2] - q).powi(2) + 2.0 * p1;
        let p = (p2 / 6.0).sqrt();
        let b = |i: usize, j: usize| (a[i][j] - if i == j { q } else { 0.0 }) / p;
        let det = b(0, 0) * (b(1, 1) * b(2, 2) - b(1, 2) * b(2, 1))
            - b(0, 1) * (b(1, 0) * b(2, 2) - b(1, 2) * b(2, 0))
            + b(0, 2) * (b(1, 0) * b(2, 1) - b(1, 1) * b(2, 0));
        let phi = (det / 2.0).clamp(-1.0, 1.0).acos() / 3.0;
        let l1 = q + 2.0 * p * phi.cos();
        let l3 = q + 2.0 * p * (phi + 2.0 * PI / 3.0).cos();
        [l3, 3.0 * q - l1 - l3, l1]
    }

    /// (teeth 1, teeth 2, module [m], α_n, β, stiffness) of a gear mesh element.
    fn mesh(f: &MechanismFile, name: &str) -> (f64, f64, f64, f64, f64, f64) {
        f.element
            .iter()
            .find_map(|e| match e {
                ElementFile::GearMesh {
                    name: n,
                    gear_1,
                    gear_2,
                    module_mm,
                    pressure_angle_deg,
                    helix_angle_deg,
                    contact,
                    ..
                } if n == name => Some((
                    gear_1.teeth as f64,
                    gear_2.teeth as f64,
                    module_mm * 1e-3,
                    deg(*pressure_angle_deg),
                    deg(*helix_angle_deg),
                    contact.stiffness_n_per_m,
                )),
                _ => None,
            })
            .unwrap()
    }

    /// (base radius of gear 1, of gear 2, pitch radius of gear 1, cos²β_b, tan β).
    fn radii(z1: f64, z2: f64, m: f64, an: f64, beta: f64) -> (f64, f64, f64, f64) {
        let at = (an.tan() / beta.cos()).atan();
        let rp = |z: f64| m * z / (2.0 * beta.cos());
        let bb = (beta.abs().tan() * at.cos()).atan();
        (
            rp(z1) * at.cos(),
            rp(z2) * at.cos(),
            rp(z1),
            bb.cos().powi(2),
        )
    }

    #[test]
    fn gearbox_torsional_modes_tend_to_the_closed_form_chain_with_stiff_bearings() {
        // Stiff-bearing limit: translations and tilts vanish; three rotations
        // coupled by k cos²β_b r_b,i r_b,j per mesh and the motor coupling k_d.
        let base = MechanismFile::parse(GEARBOX_TOML, "mechanism-gearbox.toml").unwrap();
        let j: Vec<f64> = base.body.iter().map(|b| b.polar_inertia_kgm2).collect();
        let (z1, z2, m1, a1, b1, k1) = mesh(&base, "mesh1");
        let (z3, z4, m2, a2, b2, k2) = mesh(&base, "mesh2");
        let (r1, r2, _, c1) = radii(z1, z2, m1, a1, b1);
        let (r3, r4, _, c2) = radii(z3, z4, m2, a2, b2);
        let kd = 5.0e3; // [[element]] motor
        let (e1, e2) = (k1 * c1, k2 * c2);
        let k = [
            [kd + e1 * r1 * r1, e1 * r1 * r2, 0.0],
            [e1 * r1 * r2, e1 * r2 * r2 + e2 * r3 * r3, e2 * r3 * r4],
            [0.0, e2 * r3 * r4, e2 * r4 * r4],
        ];
        let mut a = [[0.0; 3]; 3];
        for r in 0..3 {
            for c in 0..3 {
                a[r][c] = k[r][c] / (j[r] * j[c]).sqrt();
            }
        }
        let exact: Vec<f64> = symmetric_3x3(a)
            .iter()
            .map(|l| l.sqrt() / (2.0 * PI))
            .collect();
        let mut errors = Vec::new();
        for scale in [1e3, 1e4] {
            let mut f = base.clone();
            for e in &mut f.element {
                if let ElementFile::Bearing {
                    radial_stiffness_n_per_m,
                    axial_stiffness_n_per_m,
                    tilt_stiffness_nm_per_rad,
                    ..
                } = e
                {
                    *radial_stiffness_n_per_m *= scale;
                    *axial_stiffness_n_per_m *= scale;
                    *tilt_stiffness_nm_per_rad *= scale;
                }
            }
            let m = modes(&f).unwrap();
            let worst = (0..3)
                .map(|i| (m.modes[i].frequency_hz - exact[i]).abs() / exact[i])
                .fold(0.0_f64, f64::max);
            errors.push(worst);
        }
        eprintln!("gearbox torsional chain {exact:?} Hz: relative error {:.2e} (bearings ×1e3), {:.2e} (×1e4)", errors[0], errors[1]);
        assert!(errors[1] < 1e-3, "{errors:?}");
        // The error falls with the bearing compliance (first order: ×10 stiffer, ≈ ÷10).
        assert!(errors[1] < errors[0] / 5.0, "{errors:?}");
    }

    #[test]
    fn gearbox_axial_mesh_force_is_the_tangential_force_times_tan_beta() {
        // Torque balance on the three shafts: T_1 = |T_out| (z_3/z_4)(z_1/z_2),
        // F_t = T_1 / r_p1 at the pitch circle, F_a = F_t tan β (exact at the
        // static equilibrium whatever the bearings).
        let f = MechanismFile::parse(GEARBOX_TOML, "mechanism-gearbox.toml").unwrap();
        let (z1, z2, m1, a1, b1, _) = mesh(&f, "mesh1");
        let (z3, z4, ..) = mesh(&f, "mesh2");
        let (_, _, rp1, _) = radii(z1, z2, m1, a1, b1);
        let t1 = 600.0 * (z3 / z4) * (z1 / z2);
        let fa = t1 / rp1 * b1.tan();
        let m = modes(&f).unwrap();
        assert_eq!(m.operating_point, "static");
        let axial = m
            .static_outputs
            .iter()
            .find(|o| o.name == "mesh1_axial_force")
            .unwrap()
            .value;
        assert!((axial - fa).abs() < 1e-9 * fa, "{axial} vs {fa} N");
        // The time response's mean over the steady window carries the same force.
        let t = time(&f, &geardyn::integrate::Silent).unwrap();
        let mean = t
            .steady
            .iter()
            .find(|s| s.name == "mesh1_axial_force")
            .unwrap()
            .stats
            .mean;
        eprintln!("gearbox: F_a static {axial:.4} N, time mean {mean:.4} N, F_t tan β = {fa:.4} N");
        assert!((mean - fa).abs() < 1e-2 * fa, "{mean} vs {fa}");
    }

    #[test]
    fn rack_and_pinion_frequency_response_jumps() {
        let f = MechanismFile::example("rack-pinion").unwrap();
        // Linear 2-DOF closed form: K = [[k_d + k r_b², −k r_b cos α], [−k r_b cos α, k cos²α]].
        let (i_p, m_r, kd, k) = (2.0e-4, 1.2, 2.0e3, 2.0e8);
        let alpha = deg(20.0);
        let rb = 2e-3 * 20.0 / 2.0 * alpha.cos();
        let (k11, k12, k22) = (
            kd + k * rb * rb,
            -k * rb * alpha.cos(),
            k * alpha.cos().powi(2),
        );
        let (tr, det) = (k11 / i_p + k22 / m_r, (k11 * k22 - k12 * k12) / (i_p * m_r));
        let disc = (tr * tr - 4.0 * det).sqrt();
        let exact = [
            ((tr - disc) / 2.0).sqrt() / (2.0 * PI),
            ((tr + disc) / 2.0).sqrt() / (2.0 * PI),
        ];
        let m = modes(&f).unwrap();
        for (mode, e) in m.modes.iter().zip(exact) {
            assert!(
                (mode.frequency_hz - e).abs() < 1e-9 * e,
                "{} vs {e} Hz",
                mode.frequency_hz
            );
        }
        let s = sweep(&f).unwrap();
        let n = s.points.len() / 2;
        let (up, down) = s.points.split_at(n);
        let down: Vec<_> = down.iter().rev().collect();
        // Far below resonance the response is single-valued...
        assert!(
            (up[0].rms - down[0].rms).abs() < 1e-3 * up[0].rms.max(1e-12),
            "{} vs {}",
            up[0].rms,
            down[0].rms
        );
        // ...near it the branches differ (the jump), the teeth separate, and
        // the largest response lies below the linear mesh frequency (softening).
        assert!(
            s.branch_difference > 0.2,
            "branch difference {}",
            s.branch_difference
        );
        assert!(up.iter().any(|p| p.contact_loss_fraction > 0.0));
        let peak = up
            .iter()
            .chain(down.iter().copied())
            .max_by(|a, b| a.rms.total_cmp(&b.rms))
            .unwrap();
        assert!(
            peak.excitation_hz < exact[1],
            "peak at {} Hz, linear {} Hz",
            peak.excitation_hz,
            exact[1]
        );
        let jump = up
            .iter()
            .zip(&down)
            .max_by(|a, b| {
                (a.0.rms - a.1.rms)
                    .abs()
                    .total_cmp(&(b.0.rms - b.1.rms).abs())
            })
            .unwrap();
        eprintln!(
            "rack-pinion: linear {:.1} Hz; largest branch gap at {:.0} rpm ({:.1} Hz): up {:.3e} m, down {:.3e} m; branch difference {:.2}",
            exact[1], jump.0.value, jump.0.excitation_hz, jump.0.rms, jump.1.rms, s.branch_difference
        );
    }

    /// The planetary model's parameters for the example's data.
    fn planetary_params(f: &MechanismFile) -> PlanetaryParams {
        let body = |n: &str| f.body.iter().find(|b| b.name == n).unwrap();
        let alpha = deg(20.0);
        let m = 5e-3;
        let rb = |z: f64| m * z / 2.0 * alpha.cos();
        let central = |n: &str, radius: f64, k: f64, c: f64, kt: f64, ct: f64| CentralBody {
            mass: body(n).mass_kg,
            inertia: body(n).polar_inertia_kgm2,
            radius,
            bearing_stiffness: k,
            bearing_damping: c,
            torsional_stiffness: kt,
            torsional_damping: ct,
        };
        let mesh = |k: f64| MeshParams {
            stiffness_mean: k,
            stiffness_amplitude: 0.2 * k,
            pressure_angle: alpha,
            half_backlash: 10e-6,
            damping_ratio: 0.07,
            ste_amplitude: 10e-6,
        };
        let stage = StageParams {
            sun_teeth: 19,
            planet_teeth: 36,
            ring_teeth: 92,
            planet_angles: StageParams::equally_spaced(4),
            sun: central("sun", rb(19.0), 1e8, 1500.0, 2e5, 10.0),
            ring: central("ring", rb(92.0), 1e9, 5000.0, 1e9, 1000.0),
            carrier: central("carrier", m * (19.0 + 92.0) / 4.0, 5e8, 3000.0, 0.0, 0.0),
            planet: PlanetBody {
                mass: body("planet1").mass_kg,
                inertia: body("planet1").polar_inertia_kgm2,
                radius: rb(36.0),
                bearing_stiffness: 5e8,
                bearing_damping: 2000.0,
            },
            sun_mesh: mesh(0.823e9),
            ring_mesh: mesh(1.0e9),
            sun_eccentricity: 0.0,
            ring_eccentricity: 0.0,
            sun_eccentricity_phase: 0.0,
            ring_eccentricity_phase: 0.0,
            ring_sun_phase: 0.0,
            held: Member::Ring,
            sensor_radius: 0.28,
            sensor_angle: 0.0,
        };
        PlanetaryParams {
            formulation: Formulation::TranslationalTorsional,
            stages: vec![stage],
            shaft_stiffness: vec![],
            shaft_damping: vec![],
            input: Member::Sun,
            output_torque: 500.0,
            speed: SpeedProfile {
                initial: 1470.0 * PI / 30.0,
                ramp: 0.0,
            },
            ring_error_rate: RingErrorRate::Relative,
            factors: Factors::all(),
        }
    }

    #[test]
    fn planetary_stage_from_the_file_has_the_planetary_models_modes() {
        let with_frame = MechanismFile::example("planetary").unwrap();
        let reference =
            modal_analysis(&PlanetaryTrain::new(planetary_params(&with_frame)).unwrap()).unwrap();
        let hz = &reference.modes.frequencies_hz;
        // Fixed frame (no gyroscopic terms, as the planetary model): equal.
        let mut f = with_frame.clone();
        f.mechanism.frame = None;
        f.modes.frame_speeds_rpm.clear();
        f.modes.instability_scan_rpm = 0.0;
        let m = modes(&f).unwrap();
        assert_eq!(m.modes.len(), hz.len());
        for (a, h) in m.modes.iter().zip(hz) {
            assert!(
                (a.frequency_hz - h).abs() < 1e-8 * h,
                "{} vs {h} Hz",
                a.frequency_hz
            );
        }
        // Carrier frame: undamped, at Ω = 0 the gyroscopic modes are the same
        // (balanced state-space solver), and the translational pairs
        // split with speed. (The file's [modes] report the damped Im s / 2π.)
        use geardyn::system::assembly::OperatingPoint;
        let asm = with_frame.build().unwrap();
        let mut gl = asm
            .assembly
            .linearise_gyroscopic(&OperatingPoint::Reference { t: 0.0 })
            .unwrap();
        gl.damping.data.iter_mut().for_each(|x| *x = 0.0);
        let sys = gl.system();
        let at_rest = sys.modes(0.0).unwrap();
        for (a, h) in at_rest.iter().zip(hz) {
            assert!(
                (a.frequency_hz - h).abs() < 1e-9 * h,
                "{} vs {h} Hz",
                a.frequency_hz
            );
        }
        let spinning = sys.modes(1000.0 * PI / 30.0).unwrap();
        let pair = |s: &[geardyn::modal::GyroscopicMode]| s[2].frequency_hz - s[1].frequency_hz;
        assert!(pair(&spinning) > 1e3 * pair(&at_rest).abs().max(1e-9));
        let g = modes(&with_frame).unwrap();
        assert_eq!(g.gyroscopic.len(), 4);
        eprintln!(
            "planetary file: {} modes equal to modal_analysis; lowest translational pair {:.2}/{:.2} Hz at rest, {:.2}/{:.2} Hz at 1000 rpm carrier; first instability {:?}",
            hz.len(), at_rest[1].frequency_hz, at_rest[2].frequency_hz, spinning[1].frequency_hz, spinning[2].frequency_hz, g.instability
        );
    }

    #[test]
    fn damping_destabilises_the_stage_where_its_stiffness_loses_definiteness() {
        // Kelvin–Tait–Chetaev with complete damping: unstable as soon as
        // K − Ω²K_Ω is indefinite, so the damped onset is Ω_d = 1/sqrt(μ_max),
        // K_Ω φ = μ K φ (Meirovitch, Methods of Analytical Dynamics, 1970, §7).
        use geardyn::system::assembly::OperatingPoint;
        let f = MechanismFile::example("planetary").unwrap();
        let m = modes(&f).unwrap();
        let asm = f.build().unwrap();
        let gl = asm
            .assembly
            .linearise_gyroscopic(&OperatingPoint::Reference { t: 0.0 })
            .unwrap();
        let n = gl.mass_diagonal.len();
        let mu =
            geardyn::modal::generalized_eigen(&gl.stiffness.data, &gl.centripetal.data, n).unwrap();
        let bound = 1.0 / mu.eigenvalues[n - 1].sqrt() * 30.0 / PI;
        let first = m.instability.unwrap();
        assert_eq!(first.kind, geardyn::modal::InstabilityKind::Divergence);
        let onset = first.speed_rpm;
        eprintln!("planetary file: damped onset {onset:.1} rpm, indefiniteness at {bound:.1} rpm (carrier)");
        // The scan flags Re s > 1e-9 max|s|; near a damped divergence the growth
        // rate rises from zero, so the flagged onset lies just above Ω_d.
        assert!(
            onset >= bound * (1.0 - 1e-9) && onset < bound * (1.0 + 1e-5),
            "{onset} vs {bound}"
        );
    }

    #[test]
    fn file_errors_name_the_file_the_field_the_unit_and_the_range() {
        let text = geardyn::scenario::mechanism::RACK_PINION_TOML;
        let unknown = text.replace("backlash_um = 15.0", "backlash_mu = 15.0");
        let e = MechanismFile::parse(&unknown, "rp.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("rp.toml: line 20: element[0]:") && e.contains("backlash_mu"),
            "{e}"
        );
        let negative = text.replace("backlash_um = 15.0", "backlash_um = -1.0");
        let f = MechanismFile::parse(&negative, "rp.toml").unwrap();
        let e = f.build().unwrap_err().to_string();
        assert!(
            e.contains("element[0].backlash_um = -1 µm") && e.contains("in [0, 1000000]"),
            "{e}"
        );
        let body = text.replace("rack = \"rack\"", "rack = \"rak\"");
        let e = MechanismFile::parse(&body, "rp.toml")
            .unwrap()
            .build()
            .unwrap_err()
            .to_string();
        assert!(e.contains("element[0].rack") && e.contains("rak"), "{e}");
        let wrong_unit = text.replace("force_n = -600.0", "torque_nm = -600.0");
        let e = MechanismFile::parse(&wrong_unit, "rp.toml")
            .unwrap()
            .build()
            .unwrap_err()
            .to_string();
        assert!(e.contains("load[0].force_n"), "{e}");
    }

    #[test]
    fn the_tutorial_file_runs_modes_and_time() {
        // docs/mechanisms.md §3, between its markers: the tutorial cannot rot.
        let doc = include_str!("../../../../docs/mechanisms.md");
        let start = doc.find("<!-- tutorial-start -->").unwrap();
        let end = doc.find("<!-- tutorial-end -->").unwrap();
        let block = &doc[start..end];
        let text = &block[block.find("```toml").unwrap() + 7..block.rfind("```").unwrap()];
        let f = MechanismFile::parse(text, "docs/mechanisms.md").unwrap();
        let m = modes(&f).unwrap();
        assert_eq!((m.operating_point.as_str(), m.modes.len()), ("static", 12));
        let ratio = m
            .speed_ratios
            .iter()
            .find(|r| r.name == "wheel")
            .unwrap()
            .value;
        assert!((ratio + 23.0 / 61.0).abs() < 1e-12, "{ratio}");
        // F_a = F_t tan β with F_t = T_pinion / r_p1, T_pinion = 150 · 23/61 N·m.
        let rp1 = 2.5e-3 * 23.0 / (2.0 * deg(17.0).cos());
        let fa = 150.0 * 23.0 / 61.0 / rp1 * deg(17.0).tan();
        let axial = m
            .static_outputs
            .iter()
            .find(|o| o.name == "axial_force")
            .unwrap()
            .value;
        assert!((axial - fa).abs() < 1e-9 * fa, "{axial} vs {fa}");
        let t = time(&f, &geardyn::integrate::Silent).unwrap();
        // `t` and the tutorial file's four [[output]]s.
        assert_eq!(t.series.width(), 5);
    }

    #[test]
    fn load_frequency_sweep_follows_the_linear_frequency_response() {
        // The rack–pinion without transmission error or stiffness variation,
        // loaded F_0 + F_1 sin(2π f t) on the rack with F_1 small enough that the
        // teeth stay in contact: the response is linear, RMS δ = |H(ω)| F_1/√2,
        // H = aᵀ (K − ω²M + iωC)⁻¹ e_rack with the 2-DOF matrices in closed form
        // (a = (r_b, −cos α) the contact direction, c = 2ζ sqrt(k m_e) of §5).
        let mut f = MechanismFile::example("rack-pinion").unwrap();
        for e in &mut f.element {
            if let ElementFile::RackPinion { contact, .. } = e {
                contact.error_um = 0.0;
                contact.stiffness_variation = 0.0;
            }
        }
        let f1 = 20.0;
        f.load[0].amplitude = f1;
        f.load[0].frequency_hz = 3000.0;
        let sw = f.sweep.as_mut().unwrap();
        sw.parameter = geardyn::scenario::mechanism::SweepParameter::LoadFrequency;
        sw.load = Some("rack_load".into());
        sw.from = 3000.0;
        sw.to = 4200.0;
        sw.points = 5;
        let s = sweep(&f).unwrap();
        let (ip, mr, kd, cd, k, zeta) = (2.0e-4, 1.2, 2.0e3, 0.5, 2.0e8, 0.04);
        let alpha = deg(20.0);
        let (rb, ca) = (2e-3 * 20.0 / 2.0 * alpha.cos(), alpha.cos());
        let me = 1.0 / (rb * rb / ip + ca * ca / mr);
        let c = 2.0 * zeta * (k * me).sqrt();
        for p in &s.points {
            assert!(p.contact_loss_fraction == 0.0);
            let w = 2.0 * PI * p.excitation_hz;
            // Dynamic stiffness D = K − ω²M + iωC, complex 2×2, solved by Cramer.
            let d = [
                [
                    (kd + k * rb * rb - w * w * ip, w * (cd + c * rb * rb)),
                    (-k * rb * ca, -w * c * rb * ca),
                ],
                [
                    (-k * rb * ca, -w * c * rb * ca),
                    (k * ca * ca - w * w * mr, w * c * ca * ca),
                ],
            ];
            let mul = |a: (f64, f64), b: (f64, f64)| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
            let sub = |a: (f64, f64), b: (f64, f64)| (a.0 - b.0, a.1 - b.1);
            let det = sub(mul(d[0][0], d[1][1]), mul(d[0][1], d[1][0]));
            let inv = |z: (f64, f64)| {
                let n = z.0 * z.0 + z.1 * z.1;
                (z.0 / n, -z.1 / n)
            };
            // x = D⁻¹ e_rack: x_θ = −d01/det, x_s = d00/det.
            let xt = mul((-d[0][1].0, -d[0][1].1), inv(det));
            let xs = mul(d[0][0], inv(det));
            let h = (rb * xt.0 - ca * xs.0, rb * xt.1 - ca * xs.1);
            let rms = (h.0 * h.0 + h.1 * h.1).sqrt() * f1 / 2f64.sqrt();
            // RK4 at 64 steps per cycle: 3e-4 observed at the resonant point.
            assert!(
                (p.rms - rms).abs() < 1e-3 * rms,
                "{} Hz: {} vs {rms} m",
                p.excitation_hz,
                p.rms
            );
        }
        assert!(s.branch_difference < 1e-6, "{}", s.branch_difference);
        // Bit for bit the same on one thread (the branches run in parallel otherwise).
        let one = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        assert_eq!(one.install(|| sweep(&f)).unwrap(), s);
    }

    #[test]
    fn results_do_not_depend_on_the_order_of_bodies_and_elements() {
        // The gearbox with its bodies and elements listed in reverse: the same
        // frequencies and static mesh forces (the coordinates are permuted).
        let f = MechanismFile::example("gearbox").unwrap();
        let mut r = f.clone();
        r.body.reverse();
        r.element.reverse();
        let (a, b) = (modes(&f).unwrap(), modes(&r).unwrap());
        for (x, y) in a.modes.iter().zip(&b.modes) {
            assert!((x.frequency_hz - y.frequency_hz).abs() < 1e-9 * x.frequency_hz);
        }
        for (x, y) in a.static_outputs.iter().zip(&b.static_outputs) {
            assert!(
                (x.value - y.value).abs() <= 1e-9 * x.value.abs().max(1e-12),
                "{x:?} vs {y:?}"
            );
        }
    }
}
