//! The flexible housing coupled to the planetary model (issue 17, item 4):
//! series static deflection, the rigid-housing and soft-coupling limits of the
//! coupled modes, and the housing sensor against the ring body in the
//! rigid-housing limit. Coarse tet4 housing of the test data, reduced to its
//! four bearing seats and two ring seats (scenarios/housing-coupled.toml).
use geardyn::fem::couple::{couple, coupled_modes, Connection, Coupled, CoupledModel};
use geardyn::fem::HousingReduction;
use geardyn::model::planetary::{assemble::assemble, PlanetaryTrain};
use geardyn::scenario::housing_coupling::CouplingFile;
use geardyn::system::{DenseMatrix, StructuralSystem};

fn example() -> Coupled {
    couple(&CouplingFile::example()).unwrap()
}

/// The reduction with `K_r` scaled by `s`: exactly the Craig–Bampton body of the
/// housing with Young's modulus (and feet springs) times `s` — the constraint modes
/// solve a static problem and the fixed-interface modes an eigenproblem, both
/// unchanged in shape when `K` is scaled (`ω²` scales by `s`).
fn scaled(r: &HousingReduction, s: f64) -> HousingReduction {
    let mut r = r.clone();
    r.body.stiffness.iter_mut().for_each(|k| *k *= s);
    r.reduced_hz.iter_mut().for_each(|f| *f *= s.sqrt());
    r
}

fn connection(
    member: &str,
    seat: &str,
    radial: Option<(f64, f64)>,
    torsion: Option<f64>,
) -> Connection {
    Connection {
        member: member.into(),
        seat: seat.into(),
        radial: radial.is_some(),
        radial_stiffness: radial.map_or(0.0, |r| r.0),
        radial_damping: radial.map_or(0.0, |r| r.1),
        torsion: torsion.is_some(),
        torsional_stiffness: torsion.unwrap_or(0.0),
        torsional_damping: 0.0,
    }
}

/// Compliance of the reduced housing at two of its coordinates: `[K_r⁻¹]_{ab}`
/// (statics of a Craig–Bampton body are those of the full FE model at its masters).
fn compliance(r: &HousingReduction, dofs: &[usize]) -> Vec<Vec<f64>> {
    let n = r.body.size;
    let k = DenseMatrix {
        rows: n,
        cols: n,
        data: r.body.stiffness.clone(),
    };
    let mut lu = geardyn::linalg::LuWorkspace::new(n);
    assert!(lu.factor(&k.data), "K_r of a supported housing is regular");
    dofs.iter()
        .map(|&a| {
            let mut e = vec![0.0; n];
            e[a] = 1.0;
            lu.solve_in_place(&mut e);
            dofs.iter().map(|&b| e[b]).collect()
        })
        .collect()
}

#[test]
fn static_deflection_is_the_sum_of_the_parts_springs_in_series() {
    // Rings held by the housing in torsion only (radial bearings to ground): the load
    // path of the output torque is statically determinate, so the coupled static
    // deflection is the planetary model's plus a zero-strain (Willis) motion of the train
    // driven by the housing's seat rotations, springs in series in closed form:
    //   θ_r,j = T_r,j / k_θ,j + θ_h,j,    θ_h = C_h T_r  (C_h: housing compliance at the seats' rx)
    //   stage j (sun 1 held by the motor coupling, shaft undeformed):
    //   θ_c1 − θ_c1,p = z_r1 θ_h1 / (z_s1 + z_r1),   θ_c2 − θ_c2,p = (z_s2 θ_c1' + z_r2 θ_h2)/(z_s2 + z_r2)
    let c = example();
    let train = &c.train;
    let p = &train.params;
    let planetary = assemble(train).unwrap();
    let (qp, _, _) = planetary
        .static_equilibrium(0.0, Some(&train.static_deflection()))
        .unwrap();
    let seats = ["ring_seat_1", "ring_seat_2"];
    let rx: Vec<usize> = seats
        .iter()
        .map(|s| {
            c.reduction
                .body
                .dof_names
                .iter()
                .position(|d| *d == format!("{s}.rx"))
                .unwrap()
        })
        .collect();
    for (case, (mount, housing)) in [(1.0, 1.0), (1e3, 1e-3), (1e-3, 1e3)].iter().enumerate() {
        // case 1: stiff gear side, soft housing; case 2: soft mount, stiff housing.
        let red = scaled(&c.reduction, *housing);
        let k_theta: Vec<f64> = p
            .stages
            .iter()
            .map(|s| s.ring.torsional_stiffness * mount)
            .collect();
        let conns: Vec<Connection> = (0..2)
            .map(|j| {
                connection(
                    &format!("s{}_ring", j + 1),
                    seats[j],
                    None,
                    Some(k_theta[j]),
                )
            })
            .collect();
        let m = CoupledModel::new(train, &red, &conns, 0.0).unwrap();
        let qc = m.static_equilibrium().unwrap();
        // The planetary model with the same mounts to ground.
        let mut params = p.clone();
        for (s, k) in params.stages.iter_mut().zip(&k_theta) {
            s.ring.torsional_stiffness = *k;
        }
        let tp = PlanetaryTrain::new(params).unwrap();
        let (qp, _, _) = if case == 0 {
            (qp.clone(), 0, 0.0)
        } else {
            assemble(&tp)
                .unwrap()
                .static_equilibrium(0.0, Some(&tp.static_deflection()))
                .unwrap()
        };
        let theta = |q: &[f64], j: usize, member: geardyn::model::planetary::Member| {
            q[tp.layout[j].u(member)] / p.stages[j].body(member).radius
        };
        use geardyn::model::planetary::Member::{Carrier, Ring};
        let torque: Vec<f64> = (0..2).map(|j| k_theta[j] * theta(&qp, j, Ring)).collect();
        let ch = compliance(&red, &rx);
        let th: Vec<f64> = (0..2)
            .map(|j| ch[j][0] * torque[0] + ch[j][1] * torque[1])
            .collect();
        let z = |j: usize| (p.stages[j].sun_teeth as f64, p.stages[j].ring_teeth as f64);
        let (zs1, zr1) = z(0);
        let (zs2, zr2) = z(1);
        let dc1 = zr1 * th[0] / (zs1 + zr1);
        let dc2 = (zs2 * dc1 + zr2 * th[1]) / (zs2 + zr2);
        let checks = [
            ("ring 1", theta(&qc, 0, Ring), theta(&qp, 0, Ring) + th[0]),
            ("ring 2", theta(&qc, 1, Ring), theta(&qp, 1, Ring) + th[1]),
            (
                "carrier 1",
                theta(&qc, 0, Carrier),
                theta(&qp, 0, Carrier) + dc1,
            ),
            (
                "carrier 2 (output)",
                theta(&qc, 1, Carrier),
                theta(&qp, 1, Carrier) + dc2,
            ),
        ];
        for (what, got, closed) in checks {
            assert!(
                (got - closed).abs() <= 1e-9 * closed.abs(),
                "case {case}, {what}: coupled {got:e} rad vs series {closed:e} rad"
            );
        }
        let share = th[0] / (th[0] + torque[0] / k_theta[0]);
        eprintln!(
            "series case {case}: ring 1 {:.4e} rad = mount {:.4e} + housing {:.4e} (housing share {:.4}); output {:.4e} rad",
            theta(&qc, 0, Ring),
            torque[0] / k_theta[0],
            th[0],
            share,
            theta(&qc, 1, Carrier)
        );
        match case {
            1 => assert!(share > 0.999, "soft housing dominates: {share}"),
            2 => assert!(share < 1e-3, "soft mount dominates: {share}"),
            _ => assert!(share > 1e-3 && share < 0.999, "{share}"),
        }
    }
}

/// Lowest `count` frequencies of the coupled model built from `c` with `reduction` and `connections`.
fn frequencies(c: &Coupled, reduction: &HousingReduction, connections: &[Connection]) -> Vec<f64> {
    let m = CoupledModel::new(&c.train, reduction, connections, 0.0).unwrap();
    coupled_modes(&m, &c.train, reduction, m.dofs())
        .unwrap()
        .modes
        .iter()
        .map(|m| m.hz)
        .collect()
}

#[test]
fn coupled_modes_approach_the_planetary_model_as_the_housing_stiffens() {
    // Rigid-housing limit: with the feet fixed and K_r → ∞ the seats stand still and
    // the coupled model is the planetary model with its supports to ground (the same
    // stiffnesses). The error of each gear mode falls like 1/s (first order in the
    // housing compliance).
    let c = example();
    let planetary = geardyn::model::planetary::modal_analysis(&c.train).unwrap();
    let reference = &planetary.modes.frequencies_hz;
    let n = reference.len();
    let mut errors = Vec::new();
    for s in [1.0, 1e2, 1e4] {
        let f = frequencies(&c, &scaled(&c.reduction, s), &c.model.connections);
        let worst = (0..n)
            .map(|j| (f[j] - reference[j]).abs() / reference[j])
            .fold(0.0_f64, f64::max);
        eprintln!(
            "housing stiffness ×{s:e}: lowest {:.1} / {:.1} / {:.1} Hz (planetary {:.1} / {:.1} / {:.1}), worst gear-mode error {worst:.2e}",
            f[0], f[1], f[2], reference[0], reference[1], reference[2]
        );
        errors.push(worst);
    }
    assert!(
        errors[0] > 1e-3,
        "the housing matters at s = 1: {:.2e}",
        errors[0]
    );
    assert!(errors[2] < 1e-4, "s = 1e4: {:.2e}", errors[2]);
    let rate = errors[1] / errors[2];
    assert!(
        rate > 50.0 && rate < 200.0,
        "error ∝ 1/s: ratio over two decades {rate:.1}"
    );
}

#[test]
fn coupled_modes_approach_the_housings_own_modes_as_the_coupling_softens() {
    // Soft-coupling limit: every connection stiffness × ε → 0. The housing's modes on its
    // own supports (the reduced body alone) reappear in the coupled model, the shift
    // falling like ε (first order in the coupling stiffness).
    let c = example();
    let own = &c.reduction.reduced_hz;
    let r = own.len();
    let mut errors = Vec::new();
    for eps in [1e-3, 1e-5] {
        let soft: Vec<Connection> = c
            .model
            .connections
            .iter()
            .map(|k| Connection {
                radial_stiffness: k.radial_stiffness * eps,
                torsional_stiffness: k.torsional_stiffness * eps,
                ..k.clone()
            })
            .collect();
        let m = CoupledModel::new(&c.train, &c.reduction, &soft, 0.0).unwrap();
        let modes = coupled_modes(&m, &c.train, &c.reduction, m.dofs()).unwrap();
        let housing: Vec<f64> = modes
            .modes
            .iter()
            .filter(|m| m.housing_kinetic > 0.5)
            .map(|m| m.hz)
            .collect();
        assert_eq!(
            housing.len(),
            r,
            "ε = {eps:e}: one coupled mode per housing mode"
        );
        let worst = housing
            .iter()
            .zip(own)
            .map(|(a, b)| (a - b).abs() / b)
            .fold(0.0_f64, f64::max);
        eprintln!(
            "coupling ×{eps:e}: housing modes {:.1} … {:.1} Hz (own {:.1} … {:.1}), worst shift {worst:.2e}",
            housing[0],
            housing[r - 1],
            own[0],
            own[r - 1]
        );
        errors.push(worst);
    }
    assert!(errors[1] < 1e-5, "{:.2e}", errors[1]);
    let rate = errors[0] / errors[1];
    assert!(rate > 50.0 && rate < 200.0, "shift ∝ ε: {rate:.1}");
}

/// The example with spring feet, a `stiffen`-times stiffer housing material and ring
/// mounts `mount` times stiffer (a new reduction: spring feet are not a scaling of K_r).
fn rigid_on_springs(stiffen: f64, mount: f64) -> (Coupled, CoupledModel) {
    let text = geardyn::scenario::housing_coupling::COUPLED_TOML.replace(
        "kind = \"fixed\"",
        "kind = \"spring\"\nstiffness = [2.0e8, 2.0e8, 5.0e8]",
    );
    let file = CouplingFile::parse(
        &text,
        "housing-coupled.toml (spring feet)",
        &geardyn::scenario::housing::repository_root(),
    )
    .unwrap();
    let mut c = couple(&file).unwrap();
    let mut h = c.housing_file.clone();
    h.material[0].youngs_modulus_gpa *= stiffen;
    let fe = geardyn::fem::load(&h).unwrap();
    c.reduction = geardyn::fem::reduce_of(&fe, &h).unwrap();
    let conns: Vec<Connection> = c
        .model
        .connections
        .iter()
        .map(|k| {
            if k.member.ends_with("_ring") {
                Connection {
                    radial_stiffness: k.radial_stiffness * mount,
                    torsional_stiffness: k.torsional_stiffness * mount,
                    ..k.clone()
                }
            } else {
                k.clone()
            }
        })
        .collect();
    let m = CoupledModel::new(&c.train, &c.reduction, &conns, 0.02).unwrap();
    (c, m)
}

#[test]
fn rigid_housing_sensor_reads_the_ring_body_mode_by_mode() {
    // A rigid housing on spring feet carrying stiffly mounted rings: the housing
    // surface at each sensor moves with its ring, so the recovered sensor shape
    // (T_s p, tangential) equals the planetary model's ring-sensor formula applied to the
    // ring's coordinates, a_t = (R_s/r_r) ü_r − ẍ_r sin φ' + ÿ_r cos φ' (frozen frame,
    // φ' = φ_s at t = 0), mode by mode. The ring seats' masters sit at the sensors'
    // axial stations, so housing tilts add nothing at the sensor.
    let mut worst = Vec::new();
    for (stiffen, mount) in [(1e2, 1e2), (1e4, 1e4)] {
        let (c, m) = rigid_on_springs(stiffen, mount);
        let modes = coupled_modes(&m, &c.train, &c.reduction, 30).unwrap();
        let mut w = 0.0_f64;
        let mut scale = 0.0_f64;
        for (mode, shape) in modes.modes.iter().zip(&modes.shapes) {
            for j in 0..2 {
                let ring = m.ring_sensor(j, 0.0, shape);
                let housing = m.sensor_value(j, 0, shape);
                w = w.max((ring - housing).abs());
                scale = scale.max(ring.abs());
                let _ = mode;
            }
        }
        eprintln!(
            "rigid-housing limit (E ×{stiffen:e}, ring mounts ×{mount:e}): worst |housing − ring| sensor shape {:.2e} of {:.2e}",
            w, scale
        );
        assert!(scale > 1e-3, "the rings move in these modes: {scale:e}");
        worst.push(w / scale);
    }
    // First order in the compliances of housing and mounts (both scaled by s): the
    // error falls like 1/s (measured 5.2e-3 → 4.1e-5 of the ring's largest value, ×128).
    assert!(worst[1] < 2e-3, "{:.2e}", worst[1]);
    let rate = worst[0] / worst[1];
    assert!(rate > 50.0 && rate < 200.0, "error ∝ 1/s: {worst:?}");
}

/// Outputs the housing sensors' tangential displacements and accelerations and the
/// rings' positions, velocities and accelerations of a coupled model.
struct Probe<'a>(&'a CoupledModel, Vec<[usize; 3]>);

impl StructuralSystem for Probe<'_> {
    fn dofs(&self) -> usize {
        self.0.dofs()
    }
    fn mass_matrix(&self) -> DenseMatrix {
        self.0.mass_matrix()
    }
    fn force(&self, t: f64, q: &[f64], v: &[f64], f: &mut [f64]) {
        self.0.force(t, q, v, f)
    }
    fn tangent(
        &self,
        t: f64,
        q: &[f64],
        v: &[f64],
        dq: &mut DenseMatrix,
        dv: &mut DenseMatrix,
    ) -> bool {
        self.0.tangent(t, q, v, dq, dv)
    }
    fn output_names(&self) -> Vec<String> {
        let mut n: Vec<String> = ["s1_q", "s2_q", "s1_a", "s2_a"].map(String::from).to_vec();
        for j in 1..=2 {
            for c in ["x", "y", "u"] {
                for d in ["q", "v", "a"] {
                    n.push(format!("r{j}_{c}_{d}"));
                }
            }
        }
        n
    }
    fn outputs(&self, _t: f64, q: &[f64], v: &[f64], a: &[f64], out: &mut [f64]) {
        out[0] = self.0.sensor_value(0, 0, q);
        out[1] = self.0.sensor_value(1, 0, q);
        out[2] = self.0.sensor_value(0, 0, a);
        out[3] = self.0.sensor_value(1, 0, a);
        let mut k = 4;
        for idx in &self.1 {
            for &i in idx {
                for x in [q, v, a] {
                    out[k] = x[i];
                    k += 1;
                }
            }
        }
    }
}

#[test]
fn rigid_housing_sensor_follows_the_ring_through_the_carrier_frame() {
    // The same limit in a transient at the reducer's speed, where each ring is measured
    // in its stage's carrier frame turning at ψ = Ω_c t: the housing point must move with
    // the ring's fixed-frame motion R(ψ) x_r (the FrameBearing's rotation), so its
    // tangential displacement is exactly
    //   u_t = (−sin φ_s, cos φ_s) · R(ψ) x_r + (R_s/r_r) u_r.
    // Displacements, because the stiff ring mounts (~50 kHz) are not resolved by the
    // 2e-5 s step: their tiny relative motion carries large accelerations (the
    // modal test above covers accelerations). Printed: the frame terms 2ΩJẋ − Ω²x of
    // the ring's fixed-frame acceleration R(ẍ + 2ΩJẋ − Ω²x), which the planetary
    // model's ring-sensor formula neglects.
    use geardyn::integrate::{Recorder, Span};
    use geardyn::model::planetary::Member::Ring;
    let (c, m) = rigid_on_springs(1e4, 1e4);
    let p = &c.train.params;
    let idx: Vec<[usize; 3]> = (0..2)
        .map(|j| {
            let r = c.train.layout[j].central[Ring.index()];
            [r, r + 1, c.train.layout[j].u(Ring)]
        })
        .collect();
    let probe = Probe(&m, idx);
    let method = c.planetary.method().unwrap();
    let q0 = m.static_equilibrium().unwrap();
    let span = Span::new(0.0, 0.03, 1.0 / 32768.0);
    let mut rec = Recorder::new(probe.output_names(), span.sample_count());
    let v0 = vec![0.0; q0.len()];
    let out = geardyn::integrate::solve(&probe, &method, &q0, &v0, &span, &mut rec).unwrap();
    assert!(out.status.is_completed(), "{:?}", out.status);
    let width = probe.output_names().len();
    let (mut worst, mut scale, mut frame, mut turned) = (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64);
    for (k, &t) in rec.times.iter().enumerate() {
        let row = &rec.values[k * width..(k + 1) * width];
        for j in 0..2 {
            let s = &p.stages[j];
            let omega = c.train.kinematics[j].carrier * p.speed.speed(t);
            let psi = c.train.kinematics[j].carrier * p.speed.angle(t);
            turned = turned.max(psi.abs());
            let b = 4 + 9 * j;
            let (x, vx) = (row[b], row[b + 1]);
            let (y, vy) = (row[b + 3], row[b + 4]);
            let u = row[b + 6];
            let (sp, cp) = psi.sin_cos();
            let (gx, gy) = (cp * x - sp * y, sp * x + cp * y);
            let (st, ct) = s.sensor_angle.sin_cos();
            let exact = -st * gx + ct * gy + s.sensor_radius / s.ring.radius * u;
            worst = worst.max((row[j] - exact).abs());
            scale = scale.max(exact.abs());
            let (fx, fy) = (
                -2.0 * omega * vy - omega * omega * x,
                2.0 * omega * vx - omega * omega * y,
            );
            frame = frame.max(fx.hypot(fy));
        }
    }
    eprintln!(
        "transient, rigid-housing limit: carrier frames turned up to {turned:.2} rad; worst |housing − ring| \
         tangential displacement {worst:.2e} of {scale:.2e} m; frame terms of the ring acceleration up to {frame:.2e} m/s²"
    );
    assert!(turned > 0.5, "the frames turn in the run: {turned}");
    assert!(scale > 1e-8, "{scale:e}");
    assert!(worst < 1e-3 * scale, "{worst:e} vs {scale:e}");
}

#[test]
fn coupling_errors_name_the_file_and_field() {
    let base = geardyn::scenario::housing::repository_root();
    let text = geardyn::scenario::housing_coupling::COUPLED_TOML.replacen(
        "seat = \"seat_in\"",
        "seat = \"seat_nowhere\"",
        1,
    );
    let f = CouplingFile::parse(&text, "c.toml", &base).unwrap();
    let e = couple(&f).unwrap_err().to_string();
    assert!(
        e.contains("c.toml") && e.contains("connection[2].seat = \"seat_nowhere\""),
        "{e}"
    );
    let text = geardyn::scenario::housing_coupling::COUPLED_TOML.replacen(
        "member = \"s1_sun\"",
        "member = \"s3_sun\"",
        1,
    );
    let f = CouplingFile::parse(&text, "c.toml", &base).unwrap();
    let e = couple(&f).unwrap_err().to_string();
    assert!(
        e.contains("connection[2].member") && e.contains("2 stage"),
        "{e}"
    );
    let text = geardyn::scenario::housing_coupling::COUPLED_TOML.replacen(
        "master_mm = [95.0, 0.0, 0.0]",
        "master_mm = [95.0, 0.0, 30.0]",
        1,
    );
    let f = CouplingFile::parse(&text, "c.toml", &base).unwrap();
    let e = couple(&f).unwrap_err().to_string();
    assert!(
        e.contains("c.toml") && e.contains("off the housing axis"),
        "{e}"
    );
}
