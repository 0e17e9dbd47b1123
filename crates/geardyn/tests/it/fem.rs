//! Finite-element housings (issue 17): closed forms (cantilever, free thin ring),
//! patch tests, Lanczos against the dense solver, Craig–Bampton convergence, the Gmsh
//! reader, UFF round trips and the housing scenario. Meshes come from
//! `tools/mesh/housing.py test-data` (Gmsh 4.15).
// Tests index parallel arrays (computed vs reference) by mode number.
#![allow(clippy::needless_range_loop)]
use geardyn::fem::craig_bampton::{coupling_rows, craig_bampton, CraigBamptonOptions};
use geardyn::fem::gmsh::Mesh;
use geardyn::fem::lanczos::{lanczos, DenseShiftInvert, LanczosOptions, SparseShiftInvert};
use geardyn::fem::measured::MeasuredModes;
use geardyn::fem::model::{FeModel, ModelSpec, Support, SupportKind};
use geardyn::fem::solid::Material;
use geardyn::fem::uff::{self, UffFunction};
use geardyn::fem::{self, vtu};
use geardyn::modal::{generalized_eigen, mac_matrix};
use geardyn::scenario::housing::HousingFile;
use std::f64::consts::PI;
use std::path::PathBuf;

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

fn mesh(name: &str) -> Mesh {
    Mesh::read(&data(name)).unwrap()
}

fn steel() -> Material {
    Material::steel()
}

fn assemble(m: &Mesh, group: &str, supports: Vec<Support>) -> FeModel {
    FeModel::assemble(
        m,
        &ModelSpec {
            length_unit: 1.0,
            materials: vec![(group.to_string(), steel())],
            supports,
            masses: vec![],
        },
    )
    .unwrap()
}

fn clamp(group: &str) -> Vec<Support> {
    vec![Support {
        group: group.to_string(),
        kind: SupportKind::Fixed,
    }]
}

/// Lowest `count` modes by sparse shift-invert Lanczos.
fn sparse_modes(model: &FeModel, count: usize, shift: f64) -> (Vec<f64>, Vec<f64>) {
    let options = LanczosOptions {
        modes: count,
        shift,
        ..Default::default()
    };
    let mut op =
        SparseShiftInvert::new(&model.pattern, &model.stiffness, &model.mass, shift, 1, 6).unwrap();
    let m = lanczos(&mut op, &options).unwrap();
    (m.eigenvalues, m.shapes)
}

fn hz(lambda: f64) -> f64 {
    lambda.max(0.0).sqrt() / (2.0 * PI)
}

/// Share of a shape's squared displacement in each global direction.
fn direction_shares(model: &FeModel, shape: &[f64]) -> [f64; 3] {
    let mut s = [0.0; 3];
    for d in model.dof_of.iter().flatten() {
        for c in 0..3 {
            s[c] += shape[d + c] * shape[d + c];
        }
    }
    let t = s[0] + s[1] + s[2];
    [s[0] / t, s[1] / t, s[2] / t]
}

#[test]
fn gmsh_ascii_and_binary_files_of_one_mesh_read_identical() {
    let a = mesh("beam_tet4_ascii.msh");
    let b = mesh("beam_tet4_binary.msh");
    assert!(!a.binary && b.binary);
    // Gmsh prints 16 significant digits in ASCII: coordinates agree to the last bit or two.
    assert_eq!(a.nodes.len(), b.nodes.len());
    let worst = a
        .nodes
        .iter()
        .zip(&b.nodes)
        .flat_map(|(p, q)| (0..3).map(move |k| (p[k] - q[k]).abs()))
        .fold(0.0f64, f64::max);
    assert!(
        worst <= 1e-15,
        "ASCII and binary coordinates differ by {worst:e} m"
    );
    assert_eq!(a.node_tags, b.node_tags);
    assert_eq!(a.blocks, b.blocks);
    assert_eq!(a.physical_names, b.physical_names);
    assert_eq!(a.entities, b.entities);
    // Physical groups: the clamp face is the x = 0 plane, the tip face x = L.
    let clamp = a.group_nodes("clamp").unwrap();
    let tip = a.group_nodes("tip").unwrap();
    assert!(clamp.len() >= 4 && tip.len() >= 4);
    assert!(clamp.iter().all(|&v| a.nodes[v][0].abs() < 1e-12));
    assert!(tip.iter().all(|&v| (a.nodes[v][0] - 0.5).abs() < 1e-12));
    // Big-endian binary (Gmsh writes its native order; the format allows both, told by the
    // int 1 after the header): the same mesh re-encoded by Mesh::to_msh41 in both byte
    // orders and in ASCII reads back bit-identical to the ASCII file Gmsh wrote.
    for (binary, be) in [(true, true), (true, false), (false, false)] {
        let c = Mesh::parse(&a.to_msh41(binary, be), "re-encoded").unwrap();
        assert_eq!(c.binary, binary);
        assert_eq!(c.nodes, a.nodes, "binary {binary} big-endian {be}");
        assert_eq!(c.blocks, a.blocks);
        assert_eq!(c.physical_names, a.physical_names);
        assert_eq!(c.entities, a.entities);
    }
    // A truncated binary file is an error naming the section and the byte offset.
    let bytes = std::fs::read(data("beam_tet4_binary.msh")).unwrap();
    let e = Mesh::parse(&bytes[..bytes.len() / 2], "cut.msh")
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("cut.msh: section $") && e.contains("byte offset"),
        "{e}"
    );
}

#[test]
fn patch_tests_constant_strain_rigid_motion_and_mass_on_every_element_type() {
    // Linear field u = E x on an irregular patch (unstructured tets; Gmsh's all-hex
    // subdivision of tets): interior nodal forces K u vanish (patch test form A,
    // Zienkiewicz & Taylor vol. 1 §10), the strain energy is ½ σ:ε V with
    // σ:ε = λ tr(ε)² + 2μ ε:ε, rigid motions give K u = 0, and Σ M = ρ V with V = 1 m³.
    let e = [
        [1e-3, 2e-4, -3e-4],
        [2e-4, -5e-4, 1e-4],
        [-3e-4, 1e-4, 7e-4],
    ];
    let (lambda, mu) = steel().lame();
    let tr = e[0][0] + e[1][1] + e[2][2];
    let ee: f64 = e.iter().flatten().map(|v| v * v).sum();
    for name in [
        "cube_tet4.msh",
        "cube_tet10.msh",
        "cube_hex8.msh",
        "cube_hex20.msh",
        "cube_hex27.msh",
    ] {
        let m = mesh(name);
        let model = assemble(&m, "cube", vec![]);
        let boundary = m.group_nodes("boundary").unwrap();
        let n = model.n_dof;
        let mut u = vec![0.0; n];
        for (v, d) in model.dof_of.iter().enumerate() {
            if let Some(d) = d {
                for i in 0..3 {
                    u[d + i] = (0..3).map(|k| e[i][k] * model.positions[v][k]).sum();
                }
            }
        }
        let mut f = vec![0.0; n];
        model.stiffness_times(&u, &mut f);
        let fmax = f.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        let mut interior_max: f64 = 0.0;
        let mut interior = 0;
        for (v, d) in model.dof_of.iter().enumerate() {
            if let (Some(d), false) = (d, boundary.binary_search(&v).is_ok()) {
                interior += 1;
                for i in 0..3 {
                    interior_max = interior_max.max(f[d + i].abs());
                }
            }
        }
        assert!(interior > 0, "{name}: the patch needs interior nodes");
        assert!(
            interior_max <= 1e-10 * fmax,
            "{name}: interior force {interior_max:e} vs boundary {fmax:e}"
        );
        let energy = 0.5 * u.iter().zip(&f).map(|(a, b)| a * b).sum::<f64>();
        let exact = 0.5 * (lambda * tr * tr + 2.0 * mu * ee) * model.volume;
        assert!(
            (energy / exact - 1.0).abs() < 1e-11,
            "{name}: energy {energy} vs {exact}"
        );
        assert!(
            (model.volume - 1.0).abs() < 1e-12,
            "{name}: volume {}",
            model.volume
        );
        let rigid = model.rigid_body_modes([0.3, 0.2, 0.1]);
        let mut mr = vec![0.0; n];
        for j in 0..6 {
            let r = &rigid[j * n..(j + 1) * n];
            model.stiffness_times(r, &mut f);
            let fr = f.iter().fold(0.0f64, |a, b| a.max(b.abs()));
            assert!(
                fr <= 1e-9 * fmax / 1e-3,
                "{name}: rigid motion {j} force {fr:e}"
            );
            if j < 3 {
                // rᵀ M r = ρ V for a unit translation.
                model.mass_times(r, &mut mr);
                let mass: f64 = r.iter().zip(&mr).map(|(a, b)| a * b).sum();
                assert!(
                    (mass / (7850.0 * model.volume) - 1.0).abs() < 1e-12,
                    "{name}: mass {mass}"
                );
            }
        }
        println!(
            "patch {name:16} {n:6} DOF: interior |f| / max |f| = {:.1e}, energy error {:.1e}",
            interior_max / fmax,
            energy / exact - 1.0
        );
    }
}

#[test]
fn cantilever_bending_frequencies_converge_to_euler_bernoulli() {
    // f_n = (β_n L)² / (2π L²) · sqrt(E I / (ρ A)), β_1 L = 1.875104, β_2 L = 4.694091
    // (Euler–Bernoulli clamped–free beam; Blevins, Formulas for Natural Frequency and
    // Mode Shape, Table 8-1). L = 0.5 m, b = 0.02 m (y), h = 0.01 m (z); steel.
    let (l, b, h) = (0.5, 0.02, 0.01);
    let c = (210e9f64 / 7850.0).sqrt();
    let f = |beta_l: f64, thickness: f64| {
        beta_l * beta_l / (2.0 * PI * l * l) * c * thickness / 12f64.sqrt()
    };
    let betas = [1.875104, 4.694091];
    // expected (direction z: thickness h; direction y: thickness b)
    let expected = [
        (2, f(betas[0], h)),
        (1, f(betas[0], b)),
        (2, f(betas[1], h)),
        (1, f(betas[1], b)),
    ];
    let mut finest = Vec::new();
    for (k, name) in [
        "beam_tet10_1.msh",
        "beam_tet10_2.msh",
        "beam_tet10_3.msh",
        "beam_hex20.msh",
    ]
    .iter()
    .enumerate()
    {
        let m = mesh(name);
        let model = assemble(&m, "beam", clamp("clamp"));
        let (lam, shapes) = sparse_modes(&model, 6, -(2.0 * PI).powi(2));
        let n = model.n_dof;
        // The first two z-bending and the first two y-bending modes, by their direction.
        let mut found = Vec::new();
        for dir in [2usize, 1] {
            let mut got: Vec<f64> = (0..6)
                .filter(|&j| direction_shares(&model, &shapes[j * n..(j + 1) * n])[dir] > 0.9)
                .map(|j| hz(lam[j]))
                .collect();
            got.truncate(2);
            found.push(got);
        }
        let got = [found[0][0], found[1][0], found[0][1], found[1][1]];
        let errors: Vec<f64> = got
            .iter()
            .zip(&expected)
            .map(|(g, e)| 100.0 * (g / e.1 - 1.0))
            .collect();
        println!(
            "cantilever {name:18} {:6} DOF: z1 {:.3} Hz ({:+.3} %), y1 {:.3} ({:+.3} %), z2 {:.3} ({:+.3} %), y2 {:.3} ({:+.3} %)",
            n, got[0], errors[0], got[1], errors[1], got[2], errors[2], got[3], errors[3]
        );
        if k == 2 {
            finest = errors.clone();
        }
        if k < 3 {
            // refinement lowers every frequency toward the closed form (stiff from above)
            assert!(errors.iter().all(|e| *e > -1.0));
        }
        if k == 3 {
            assert!(errors.iter().all(|e| e.abs() < 1.0), "hex20: {errors:?}");
        }
    }
    assert!(
        finest.iter().all(|e| e.abs() < 1.0),
        "finest tet10 mesh: {finest:?} %"
    );
}

#[test]
fn free_thin_ring_in_plane_flexural_modes_match_hoppe() {
    // ω_n² = E I n² (n² − 1)² / (ρ A R⁴ (n² + 1)), I = w t³ / 12, A = w t (Hoppe 1871;
    // Love, Mathematical Theory of Elasticity §293; Blevins Table 9-1). R = 0.1 m,
    // t = 4 mm radial, w = 12 mm axial, steel, free–free.
    let (r, t) = (0.1f64, 0.004f64);
    let m = mesh("ring_hex20.msh");
    let model = assemble(&m, "ring", vec![]);
    let n = model.n_dof;
    let (lam, shapes) = sparse_modes(&model, 20, -(2.0 * PI * 10.0).powi(2));
    let rigid = lam.iter().filter(|&&l| l < 1.0).count();
    assert_eq!(
        rigid,
        6,
        "free–free ring: six rigid-body modes, got {:?}",
        &lam[..8]
    );
    let wave = |shape: &[f64]| -> (usize, f64) {
        // in-plane share and dominant circumferential wave number of u_r
        let mut best = (0usize, 0.0f64);
        for k in 0..8 {
            let (mut a, mut b) = (0.0, 0.0);
            for (v, d) in model.dof_of.iter().enumerate() {
                let Some(d) = *d else { continue };
                let p = model.positions[v];
                let th = p[1].atan2(p[0]);
                let ur = shape[d] * th.cos() + shape[d + 1] * th.sin();
                a += ur * (k as f64 * th).cos();
                b += ur * (k as f64 * th).sin();
            }
            if a * a + b * b > best.1 {
                best = (k, a * a + b * b);
            }
        }
        best
    };
    let mut checked = Vec::new();
    for j in rigid..20 {
        let shape = &shapes[j * n..(j + 1) * n];
        if direction_shares(&model, shape)[2] > 0.05 {
            continue; // out-of-plane mode
        }
        let (k, _) = wave(shape);
        if !(2..=4).contains(&k) {
            continue;
        }
        let kf = k as f64;
        let exact = (210e9 * t * t / 12.0 * kf * kf * (kf * kf - 1.0).powi(2)
            / (7850.0 * r.powi(4) * (kf * kf + 1.0)))
            .sqrt()
            / (2.0 * PI);
        let err = 100.0 * (hz(lam[j]) / exact - 1.0);
        println!(
            "ring n = {k}: FE {:.2} Hz, Hoppe {exact:.2} Hz, error {err:+.3} %",
            hz(lam[j])
        );
        assert!(err.abs() < 1.0, "n = {k}: {err} %");
        checked.push(k);
    }
    // Each in-plane mode is a degenerate pair (cos nθ, sin nθ): both copies found.
    for k in 2..=4 {
        assert_eq!(
            checked.iter().filter(|&&x| x == k).count(),
            2,
            "n = {k}: {checked:?}"
        );
    }
}

#[test]
fn lanczos_equals_the_dense_solver_on_small_models() {
    // Frequencies to 1e-8 (relative) and shapes by MAC ≥ 1 − 1e-8, against
    // modal::generalized_eigen on the same K and M: clamped and free–free beams.
    // Small models with a modest spectral range, because the dense solver's own accuracy
    // degrades with λ_max/λ_1: measured against this Lanczos, 1e-11 on the tet4 cube
    // (range 5e2) but 5e-8 on the tet10 cube (range 3e3) and 1.5e-3 on a 606-DOF tet4 beam
    // (range 8e7), where the dense eigenvalues disagree with their own Rayleigh quotients
    // while the Lanczos ones agree to 1e-11. The LU-based dense shift-invert operator is
    // the oracle on the larger models below.
    for (label, file, group, supports, shift) in [
        (
            "clamped cube",
            "cube_tet4.msh",
            "cube",
            clamp("bottom"),
            0.0,
        ),
        (
            "free–free cube",
            "cube_tet4.msh",
            "cube",
            vec![],
            -(2.0 * PI * 5.0).powi(2),
        ),
    ] {
        let m = mesh(file);
        let model = assemble(&m, group, supports);
        let n = model.n_dof;
        let (k, mm) = model.dense();
        let dense = generalized_eigen(&mm, &k, n).unwrap();
        let count = 12;
        let (lam, shapes) = sparse_modes(&model, count, shift);
        let rigid = if shift < 0.0 { 6 } else { 0 };
        let mut worst = (0.0f64, 1.0f64);
        for j in rigid..count {
            let e = dense.eigenvalues[j];
            let rel = (lam[j] - e).abs() / e;
            let mac = mac_matrix(
                &shapes[j * n..(j + 1) * n],
                1,
                dense.shape(j).unwrap(),
                1,
                n,
            )
            .unwrap()[0];
            worst = (worst.0.max(rel), worst.1.min(mac));
            assert!(rel <= 1e-8, "{label} mode {j}: {} vs {e}", lam[j]);
            assert!(mac >= 1.0 - 1e-8, "{label} mode {j}: MAC {mac}");
        }
        for j in 0..rigid {
            assert!(
                lam[j].abs() < 1e-6 * dense.eigenvalues[rigid],
                "{label}: rigid mode {j} λ = {}",
                lam[j]
            );
        }
        println!(
            "Lanczos vs dense, {label} ({n} DOF): worst relative λ error {:.1e}, worst MAC {:.12}",
            worst.0, worst.1
        );
    }
    // Larger models: sparse-Cholesky Lanczos against Lanczos on the dense LU-factorised
    // operator (another factorisation, another shift), and every Rayleigh quotient
    // φᵀKφ / φᵀMφ equal to its eigenvalue.
    for (file, group, face) in [
        ("beam_tet4_ascii.msh", "beam", "clamp"),
        ("cube_tet10.msh", "cube", "bottom"),
    ] {
        let m = mesh(file);
        let model = assemble(&m, group, clamp(face));
        let n = model.n_dof;
        let (k, mm) = model.dense();
        let (lam, shapes) = sparse_modes(&model, 12, 0.0);
        let mut op = DenseShiftInvert::new(&k, &mm, n, -1e3);
        let d2 = lanczos(
            &mut op,
            &LanczosOptions {
                modes: 12,
                shift: -1e3,
                ..Default::default()
            },
        )
        .unwrap();
        let (mut kp, mut mp) = (vec![0.0; n], vec![0.0; n]);
        for j in 0..12 {
            assert!(
                (d2.eigenvalues[j] / lam[j] - 1.0).abs() < 1e-8,
                "{file} mode {j}: {} vs {}",
                d2.eigenvalues[j],
                lam[j]
            );
            let phi = &shapes[j * n..(j + 1) * n];
            model.stiffness_times(phi, &mut kp);
            model.mass_times(phi, &mut mp);
            let rq = phi.iter().zip(&kp).map(|(a, b)| a * b).sum::<f64>()
                / phi.iter().zip(&mp).map(|(a, b)| a * b).sum::<f64>();
            // (the quotient itself is evaluated with an error of order ε λ_max, 2e-8 λ_1 here)
            assert!(
                (rq / lam[j] - 1.0).abs() < 1e-7,
                "{file} mode {j}: Rayleigh quotient {rq} vs {}",
                lam[j]
            );
        }
    }
}

#[test]
fn modes_are_identical_for_any_thread_count() {
    let m = mesh("beam_tet10_1.msh");
    let model = assemble(&m, "beam", clamp("clamp"));
    let run = |threads: usize| {
        let options = LanczosOptions {
            modes: 8,
            shift: 0.0,
            ..Default::default()
        };
        let mut op = SparseShiftInvert::new(
            &model.pattern,
            &model.stiffness,
            &model.mass,
            0.0,
            threads,
            6,
        )
        .unwrap();
        lanczos(&mut op, &options).unwrap()
    };
    let (a, b) = (run(1), run(2));
    assert_eq!(a.eigenvalues, b.eigenvalues);
    assert_eq!(a.shapes, b.shapes);
}

fn housing_example() -> (HousingFile, fem::Housing) {
    let file = HousingFile::example();
    let h = fem::load(&file).unwrap();
    (file, h)
}

#[test]
fn craig_bampton_converges_from_above_to_the_full_housing() {
    // Free–free coarse housing reduced to its four bearing seats (24 master DOFs).
    // The reduced model is a Ritz projection of the full one on nested subspaces, so each
    // elastic frequency decreases monotonically with the number of fixed-interface modes
    // and stays above the full model's (Rayleigh–Ritz; Craig & Bampton, AIAA J. 6 (1968)).
    let (file, h) = housing_example();
    let full = fem::modes_of(&h, &file).unwrap();
    assert_eq!(full.rigid_body_modes, 6);
    let elastic: Vec<f64> = full.frequencies_hz[6..12].to_vec();
    let cps = fem::couplings(&h, &file).unwrap();
    let mut options: CraigBamptonOptions = file.craig_bampton();
    options.interface_modes = 48;
    options.lanczos.modes = 48;
    let body = craig_bampton(&h.model, &cps, &options).unwrap();
    let mut previous = vec![f64::INFINITY; 6];
    let mut table = String::new();
    for k in [0usize, 6, 12, 24, 48] {
        let (mr, kr, s) = body.truncated(k);
        let e = geardyn::modal::generalized_eigen_with(
            &mr,
            &kr,
            s,
            &geardyn::modal::EigenOptions {
                symmetry_rel_tol: 1e-8,
                ..Default::default()
            },
        )
        .unwrap();
        assert_eq!(
            e.rigid_body_count(0.0),
            6,
            "k = {k}: six rigid-body modes of the reduced body"
        );
        let f: Vec<f64> = e.frequencies_hz[6..12].to_vec();
        for j in 0..6 {
            assert!(
                f[j] >= elastic[j] * (1.0 - 1e-9),
                "k = {k} mode {j}: {} below the full {}",
                f[j],
                elastic[j]
            );
            assert!(
                f[j] <= previous[j] * (1.0 + 1e-9),
                "k = {k} mode {j}: {} rose from {}",
                f[j],
                previous[j]
            );
        }
        table.push_str(&format!(
            "k = {k:2}: {}\n",
            f.iter()
                .zip(&elastic)
                .map(|(a, b)| format!("{a:8.1} ({:+.2} %)", 100.0 * (a / b - 1.0)))
                .collect::<Vec<_>>()
                .join(" ")
        ));
        previous = f;
    }
    println!("full housing elastic modes [Hz]: {elastic:.1?}\nCraig–Bampton (masters + k fixed-interface modes):\n{table}");
    for j in 0..6 {
        assert!(
            previous[j] / elastic[j] - 1.0 < 0.01,
            "48 modes: mode {j} within 1 %: {} vs {}",
            previous[j],
            elastic[j]
        );
    }
}

#[test]
fn distributing_coupling_passes_rigid_motion_and_stores_no_energy() {
    // A rigid motion of the housing, u = a + ω × x, is reproduced exactly by the
    // coupling (master = a + ω × x_m, rotation ω), and the reduced stiffness holds no
    // energy for the corresponding master motion: K_r p_rigid = 0.
    let (file, h) = housing_example();
    let cps = fem::couplings(&h, &file).unwrap();
    let n = h.model.n_dof;
    let rigid = h.model.rigid_body_modes([0.0; 3]);
    for c in &cps {
        let rows = coupling_rows(&h.model, c).unwrap();
        for j in 0..6 {
            let u = &rigid[j * n..(j + 1) * n];
            let gu: Vec<f64> = rows
                .iter()
                .map(|r| r.iter().map(|&(d, v)| v * u[d]).sum())
                .collect();
            // expected master motion of rigid mode j
            let mut exp = [0.0; 6];
            if j < 3 {
                exp[j] = 1.0;
            } else {
                let mut w = [0.0; 3];
                w[j - 3] = 1.0;
                let x = c.master;
                let t = [
                    w[1] * x[2] - w[2] * x[1],
                    w[2] * x[0] - w[0] * x[2],
                    w[0] * x[1] - w[1] * x[0],
                ];
                exp[..3].copy_from_slice(&t);
                exp[3 + j - 3] = 1.0;
            }
            for i in 0..6 {
                assert!(
                    (gu[i] - exp[i]).abs() < 1e-12,
                    "{} rigid {j} row {i}: {} vs {}",
                    c.name,
                    gu[i],
                    exp[i]
                );
            }
        }
    }
    let mut options = file.craig_bampton();
    options.interface_modes = 4;
    options.lanczos.modes = 4;
    let body = craig_bampton(&h.model, &cps, &options).unwrap();
    let r = body.size;
    let kmax = body.stiffness.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    for j in 0..6 {
        let mut p = vec![0.0; r];
        for (m, c) in cps.iter().enumerate() {
            let x = c.master;
            if j < 3 {
                p[6 * m + j] = 1.0;
            } else {
                let mut w = [0.0; 3];
                w[j - 3] = 1.0;
                let t = [
                    w[1] * x[2] - w[2] * x[1],
                    w[2] * x[0] - w[0] * x[2],
                    w[0] * x[1] - w[1] * x[0],
                ];
                p[6 * m..6 * m + 3].copy_from_slice(&t);
                p[6 * m + 3 + j - 3] = 1.0;
            }
        }
        for i in 0..r {
            let f: f64 = (0..r).map(|c| body.stiffness[c * r + i] * p[c]).sum();
            assert!(f.abs() < 1e-8 * kmax, "rigid {j}: K_r p = {f:e} at {i}");
        }
    }
}

#[test]
fn housing_scenario_modes_reduction_vtu_and_test_comparison() {
    let (file, h) = housing_example();
    let modes = fem::modes_of(&h, &file).unwrap();
    assert_eq!(modes.frequencies_hz.len(), 20);
    assert!(
        modes.residuals.iter().all(|r| *r < 1e-8),
        "{:?}",
        modes.residuals
    );
    println!(
        "coarse housing: {} nodes, {} DOF, {:.1} kg; modes [Hz]: {}",
        modes.nodes,
        modes.dofs,
        modes.mass_kg,
        modes.frequencies_hz[6..]
            .iter()
            .zip(&modes.kinds[6..])
            .map(|(f, k)| format!("{f:.0} {}", k.kind))
            .collect::<Vec<_>>()
            .join(", ")
    );
    assert_eq!(modes.sensors.len(), 2);
    // VTU: one vector per mode, every point and cell written.
    let dir = std::env::temp_dir().join(format!("geardyn-fem-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("modes.vtu");
    modes.write_vtu(&path).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert_eq!(
        text.matches("NumberOfComponents=\"3\" format=\"ascii\">")
            .count(),
        21
    );
    assert!(text.contains(&format!(
        "NumberOfPoints=\"{}\" NumberOfCells=\"{}\"",
        modes.nodes,
        h.model.cells.len()
    )));
    assert!(text.contains(&vtu::mode_name(6, modes.frequencies_hz[6])));
    // Test comparison: the FE's own modes 7–10 at the two sensors, written to UFF 55 and read
    // back, must pair with themselves (MAC 1, 0 % error) — Tables 1–2 plumbing end to end.
    let sel = 6..10;
    let umodes: Vec<uff::UffMode> = sel
        .clone()
        .map(|j| uff::UffMode {
            mode: (j - 5) as i64,
            frequency_hz: modes.frequencies_hz[j],
            damping_ratio: 0.0,
            nodes: vec![4, 5],
            values: vec![modes.sensors[0].shapes[j], modes.sensors[1].shapes[j]],
        })
        .collect();
    let upath = dir.join("test.uff");
    std::fs::write(&upath, uff::write55(&umodes, "FE modes as test data")).unwrap();
    let test = fem::read_measured(&upath, &file, 0).unwrap();
    assert_eq!(test.points[0], "point_4");
    let cmp = fem::compare_with_test(&modes, &test).unwrap();
    for (k, p) in cmp.pairs.iter().enumerate() {
        assert_eq!(p.fe_mode, k + 1, "{p:?}");
        assert!(p.mac > 0.999 && p.error_percent.abs() < 1e-3, "{p:?}");
    }
    // Reduction of the scenario and the sensor recovery rows.
    let red = fem::reduce_of(&h, &file).unwrap();
    assert_eq!(red.body.size, 24 + 20);
    assert_eq!(red.body.dof_names[0], "seat_in.ux");
    assert_eq!(red.sensors.len(), 2);
    assert_eq!(red.sensors[0].rows.len(), 3 * red.body.size);
    // Matrix Market export reads back with the stated sizes.
    let stem = dir.join("housing");
    fem::export_matrices(&h.model, &stem).unwrap();
    let k_text = std::fs::read_to_string(dir.join("housing_K.mtx")).unwrap();
    let header = k_text.lines().find(|l| !l.starts_with('%')).unwrap();
    assert!(
        header.starts_with(&format!("{} {} ", modes.dofs, modes.dofs)),
        "{header}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn uff58_frfs_round_trip_and_peak_picking_recovers_known_modes() {
    // Receptance of a 3-DOF system from its modes (closed form, modal superposition):
    // H_jk(ω) = Σ_r φ_jr φ_kr / (ω_r² − ω² + 2i ζ_r ω_r ω), ζ = 1 %, driving point 1 (+Y).
    let f = [120.0, 310.0, 505.0];
    let phi = [[1.0, 0.8, 0.4], [0.6, -0.5, -0.9], [0.3, -0.9, 0.7]]; // phi[r][j]
    let zeta = 0.01;
    let df = 0.25;
    let lines = 2400;
    let functions: Vec<UffFunction> = (0..3)
        .map(|j| {
            let abscissa: Vec<f64> = (0..lines).map(|k| k as f64 * df).collect();
            let data = abscissa
                .iter()
                .map(|&fr| {
                    let w = 2.0 * PI * fr;
                    let (mut re, mut im) = (0.0, 0.0);
                    for r in 0..3 {
                        let wr = 2.0 * PI * f[r];
                        let num = phi[r][j] * phi[r][0];
                        let (a, b) = (wr * wr - w * w, 2.0 * zeta * wr * w);
                        let d = a * a + b * b;
                        re += num * a / d;
                        im -= num * b / d;
                    }
                    (re, im)
                })
                .collect();
            UffFunction {
                function_type: 4,
                name: format!("H{}1", j + 1),
                response: (j as i64 + 1, 2),
                reference: (1, 2),
                abscissa,
                data,
            }
        })
        .collect();
    let text = uff::write58(&functions);
    let back = uff::read(&text, "frf.uff").unwrap();
    assert_eq!(back.functions.len(), 3);
    for (a, b) in functions.iter().zip(&back.functions) {
        assert_eq!(a.response, b.response);
        assert_eq!(a.reference, b.reference);
        for (x, y) in a.data.iter().zip(&b.data) {
            // E20.12 keeps 12 significant digits
            assert!(
                (x.0 - y.0).abs() <= 1e-11 * x.0.abs().max(1e-30)
                    && (x.1 - y.1).abs() <= 1e-11 * x.1.abs().max(1e-30)
            );
        }
    }
    let test = MeasuredModes::from_uff58(&back, 3, &|n| format!("p{n}")).unwrap();
    for r in 0..3 {
        assert!(
            (test.frequencies_hz[r] - f[r]).abs() < df,
            "mode {r}: {} vs {}",
            test.frequencies_hz[r],
            f[r]
        );
        let truth: Vec<f64> = phi[r].to_vec();
        let mac = mac_matrix(&test.shapes[3 * r..3 * r + 3], 1, &truth, 1, 3).unwrap()[0];
        assert!(mac > 0.995, "mode {r}: MAC {mac}");
    }
    assert_eq!(test.directions, vec![1, 1, 1]);
}

/// Benchmark (closing-note number, never asserted on time): the lowest modes of a
/// housing mesh made by `tools/mesh/housing.py housing` with the settings of
/// `scenarios/housing.toml`. Run with
/// `GEARDYN_HOUSING_MESH=/tmp/bench/housing_bench.msh GEARDYN_EXPORT=/tmp/bench/housing
///  cargo test --release -p geardyn --test it bench_housing -- --ignored --nocapture`;
/// `GEARDYN_EXPORT` also writes `K`, `M` (Matrix Market) and our frequencies for
/// `tools/fem/eigsh_compare.py`.
#[test]
#[ignore = "benchmark: run on demand with --ignored"]
fn bench_housing_modes() {
    use std::time::Instant;
    let mut file = HousingFile::example();
    if let Ok(m) = std::env::var("GEARDYN_HOUSING_MESH") {
        file.mesh = m;
    }
    file.threads = std::env::var("GEARDYN_THREADS")
        .ok()
        .and_then(|t| t.parse().ok())
        .unwrap_or(2);
    let t0 = Instant::now();
    let h = fem::load(&file).unwrap();
    let t_load = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let modes = fem::modes_of(&h, &file).unwrap();
    let t_modes = t1.elapsed().as_secs_f64();
    println!(
        "housing {}: {} nodes, {} DOF, {:?}, {:.1} kg, K nnz {}, L nnz {}",
        file.mesh,
        modes.nodes,
        modes.dofs,
        modes.elements,
        modes.mass_kg,
        h.model.pattern.nnz(),
        modes.factor_entries
    );
    println!("read + assemble {t_load:.2} s; factorise + Lanczos ({} modes, {} threads) {t_modes:.2} s; {:?}", file.modes, file.threads, modes.lanczos);
    for (j, (f, k)) in modes.frequencies_hz.iter().zip(&modes.kinds).enumerate() {
        let p = k.peak_position_m;
        println!(
            "mode {:2}: {f:9.2} Hz  {:18} share {:.2}  peak at ({:.3}, {:.3}, {:.3}) m  residual {:.1e}",
            j + 1,
            k.kind,
            k.share,
            p[0],
            p[1],
            p[2],
            modes.residuals[j]
        );
    }
    if let Ok(stem) = std::env::var("GEARDYN_EXPORT") {
        fem::export_matrices(&h.model, std::path::Path::new(&stem)).unwrap();
        let text: String = modes
            .frequencies_hz
            .iter()
            .map(|f| format!("{f:.12e}\n"))
            .collect();
        std::fs::write(format!("{stem}_geardyn_hz.txt"), text).unwrap();
        std::fs::write(
            format!("{stem}_shift.txt"),
            format!("{:.12e}\n", modes.shift),
        )
        .unwrap();
        modes
            .write_vtu(std::path::Path::new(&format!("{stem}_modes.vtu")))
            .unwrap();
    }
}

#[test]
fn spring_support_spreads_its_stiffness_by_area_and_gives_the_bounce_frequency() {
    // Springs k = (k_x, k_y, k_z) [N/m] on the bottom face of the 1 m steel cube:
    // a rigid translation t e_c stores ½ k_c t² exactly (the consistent area spread sums
    // to k_c), and the vertical bounce of the (nearly rigid) cube on springs centred under
    // its mass is f = √(k_z / m) / 2π (one-DOF closed form; the cube's first elastic mode is
    // three decades higher, so the flexibility correction is below 1e-6).
    let m = mesh("cube_hex8.msh");
    let k = [2e5, 3e5, 1e6];
    let model = assemble(
        &m,
        "cube",
        vec![Support {
            group: "bottom".into(),
            kind: SupportKind::Spring { stiffness: k },
        }],
    );
    let n = model.n_dof;
    let rigid = model.rigid_body_modes([0.5, 0.5, 0.5]);
    let mut f = vec![0.0; n];
    for c in 0..3 {
        let u = &rigid[c * n..(c + 1) * n];
        model.stiffness_times(u, &mut f);
        let energy2: f64 = u.iter().zip(&f).map(|(a, b)| a * b).sum();
        // (the solid's own K, ~1e11 N/m, cancels on a translation to its rounding: 1e-10 of k)
        assert!(
            (energy2 / k[c] - 1.0).abs() < 1e-8,
            "direction {c}: uᵀKu = {energy2} vs {}",
            k[c]
        );
    }
    let (lam, shapes) = sparse_modes(&model, 6, -1.0);
    let mass = 7850.0 * model.volume;
    let bounce = (k[2] / mass).sqrt() / (2.0 * PI);
    let j = (0..6)
        .find(|&j| direction_shares(&model, &shapes[j * n..(j + 1) * n])[2] > 0.99)
        .expect("a vertical mode");
    let got = hz(lam[j]);
    println!("cube on springs: bounce {got:.6} Hz, √(k/m)/2π = {bounce:.6} Hz");
    assert!((got / bounce - 1.0).abs() < 1e-5, "{got} vs {bounce}");
}

#[test]
fn guyan_part_of_the_reduction_gives_the_cantilever_tip_compliance() {
    // The cantilever (hex20, clamped at x = 0) reduced to a master at the tip-face centre by
    // the distributing coupling, no fixed-interface modes: K_r is the static condensation,
    // so K_r⁻¹ is the tip compliance. Closed forms (Euler–Bernoulli, Hooke):
    //   axial L/(E A),  bending in z  L³/(3 E I_y), I_y = b h³/12,  in y  L³/(3 E I_z), I_z = h b³/12
    // (shear deflection adds 3 E I/(κ G A L²) ≈ 3e-4 and 1.2e-3 of these). σ = 0 solves the
    // constraint modes in one step; σ < 0 by the fixed-point iteration: both must agree.
    let (l, b, h, e) = (0.5f64, 0.02f64, 0.01f64, 210e9f64);
    let m = mesh("beam_hex20.msh");
    let model = assemble(&m, "beam", clamp("clamp"));
    let nodes = model.weighted_nodes(&m, "tip").unwrap();
    let coupling = geardyn::fem::craig_bampton::Coupling {
        name: "tip".into(),
        master: [l, b / 2.0, h / 2.0],
        nodes,
    };
    let mut compliance = Vec::new();
    for shift in [0.0, -(2.0 * PI * 5.0).powi(2)] {
        let options = CraigBamptonOptions {
            interface_modes: 0,
            shift,
            lanczos: LanczosOptions::default(),
            threads: 1,
        };
        let body = craig_bampton(&model, std::slice::from_ref(&coupling), &options).unwrap();
        assert_eq!(body.size, 6);
        // Diagonal of K_r⁻¹ by Gauss–Jordan elimination with partial pivoting.
        let mut a: Vec<[f64; 12]> = (0..6)
            .map(|i| {
                let mut row = [0.0; 12];
                for j in 0..6 {
                    row[j] = body.stiffness[j * 6 + i];
                }
                row[6 + i] = 1.0;
                row
            })
            .collect();
        for col in 0..6 {
            let p = (col..6)
                .max_by(|&x, &y| a[x][col].abs().total_cmp(&a[y][col].abs()))
                .unwrap();
            a.swap(col, p);
            let pivot = a[col][col];
            for v in a[col].iter_mut() {
                *v /= pivot;
            }
            for r in 0..6 {
                if r != col {
                    let f = a[r][col];
                    let pivot_row = a[col];
                    for (v, w) in a[r].iter_mut().zip(pivot_row) {
                        *v -= f * w;
                    }
                }
            }
        }
        compliance.push([a[0][6], a[1][7], a[2][8]]);
    }
    let exact: [f64; 3] = [
        l / (e * b * h),
        l.powi(3) / (3.0 * e * h * b.powi(3) / 12.0),
        l.powi(3) / (3.0 * e * b * h.powi(3) / 12.0),
    ];
    for (d, name) in ["axial x", "bending y", "bending z"].iter().enumerate() {
        let err = 100.0 * (compliance[0][d] / exact[d] - 1.0);
        println!(
            "tip compliance {name}: {:.4e} m/N, closed form {:.4e} ({err:+.3} %)",
            compliance[0][d], exact[d]
        );
        assert!(err.abs() < 1.0, "{name}: {err} %");
        assert!(
            (compliance[1][d] / compliance[0][d] - 1.0).abs() < 1e-8,
            "{name}: σ = 0 vs σ < 0"
        );
    }
}

#[test]
fn a_shift_above_the_lowest_mode_or_too_many_modes_is_an_error_not_a_panic() {
    let m = mesh("cube_tet4.msh");
    let model = assemble(&m, "cube", clamp("bottom"));
    let (lam, _) = sparse_modes(&model, 1, 0.0);
    // K − σM is indefinite for σ above λ_1: the Cholesky refuses it and the message says why.
    let e = SparseShiftInvert::new(
        &model.pattern,
        &model.stiffness,
        &model.mass,
        2.0 * lam[0],
        1,
        6,
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("not positive definite") && e.contains("shift"),
        "{e}"
    );
    // A free–free model with σ = 0 is singular: the same error.
    let free = assemble(&m, "cube", vec![]);
    let e = SparseShiftInvert::new(&free.pattern, &free.stiffness, &free.mass, 0.0, 1, 6)
        .unwrap_err()
        .to_string();
    assert!(e.contains("negative shift"), "{e}");
    let mut op =
        SparseShiftInvert::new(&model.pattern, &model.stiffness, &model.mass, 0.0, 1, 6).unwrap();
    let e = lanczos(
        &mut op,
        &LanczosOptions {
            modes: model.n_dof + 1,
            shift: 0.0,
            ..Default::default()
        },
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("modes") && e.contains("DOF count"), "{e}");
}

#[test]
fn section_decomposition_recovers_the_global_field_it_is_given() {
    // Reference fields (closed forms on the coarse housing, axis x, centre x0 = L/2 = 0.21 m):
    // compression u = (ξ, 0, 0); torsion u = ξ (0, −z, y); Euler–Bernoulli bending
    // v = ξ², u_x = −y v' = −2 ξ y; ovalling (shell n = 2) u = (0, y, −z), which no rigid
    // section motion represents. ξ = x − x0. Within a slab of length h = L/12 the linear
    // part of each field along x is not a rigid-section motion: about 1/12² ≈ 0.7 % of the
    // energy is missed, hence the 0.98 thresholds.
    let (_, h) = housing_example();
    let model = &h.model;
    let basis = fem::sections::SectionBasis::new(model, fem::SECTION_SLABS).unwrap();
    let x0 = 0.21;
    let field = |f: &dyn Fn([f64; 3]) -> [f64; 3]| {
        let mut u = vec![0.0; model.n_dof];
        for (v, d) in model.dof_of.iter().enumerate() {
            if let Some(d) = *d {
                let p = model.positions[v];
                let w = f([p[0] - x0, p[1], p[2]]);
                u[d..d + 3].copy_from_slice(&w);
            }
        }
        u
    };
    let compression = basis.shares(model, &field(&|p| [p[0], 0.0, 0.0]), false);
    assert!(compression.section > 0.98, "{compression:?}");
    assert!(compression.compression > 0.98, "{compression:?}");
    assert_eq!(compression.kind, "global axial compression");
    let torsion = basis.shares(model, &field(&|p| [0.0, -p[0] * p[2], p[0] * p[1]]), false);
    assert!(
        torsion.section > 0.98 && torsion.torsion > 0.98,
        "{torsion:?}"
    );
    assert_eq!(torsion.kind, "global torsion");
    let bending = basis.shares(
        model,
        &field(&|p| [-2.0 * p[0] * p[1], p[0] * p[0], 0.0]),
        false,
    );
    assert!(
        bending.section > 0.98 && bending.bending > 0.95,
        "{bending:?}"
    );
    assert!(
        bending.compression < 0.02 && bending.torsion < 0.02,
        "{bending:?}"
    );
    assert_eq!(bending.kind, "global bending");
    let ovalling = basis.shares(model, &field(&|p| [0.0, p[1], -p[2]]), false);
    assert!(ovalling.section < 0.1, "{ovalling:?}");
    assert_eq!(ovalling.kind, "sectional");
    // The slab profiles: compression's ux_s is the slab's mass centre x̄_s − x0 (the mass-
    // weighted mean of ξ over the slab) to 5 % of the half-length (the coarse elements,
    // 50 mm, are longer than the 38 mm slabs, so the consistent mass couples neighbouring
    // slabs), torsion's rx_s too; both increase monotonically along the axis.
    for (s, &xs) in compression.slab_centroid_x_m.iter().enumerate() {
        assert!(
            (compression.ux[s] - (xs - x0)).abs() < 0.05 * 0.21,
            "{s}: {:?} {:?}",
            compression.ux,
            compression.slab_centroid_x_m
        );
        assert!(
            (torsion.rx[s] - (xs - x0)).abs() < 0.05 * 0.21,
            "{s}: {:?}",
            torsion.rx
        );
        if s > 0 {
            assert!(compression.ux[s] > compression.ux[s - 1] && torsion.rx[s] > torsion.rx[s - 1]);
        }
    }
}

#[test]
fn section_decomposition_calls_the_cantilevers_first_mode_bending() {
    // A slender cantilever (L/h = 50): the first modes are Euler–Bernoulli bending
    // (rigid sections translating and tilting), so the section share is near 1.
    let m = mesh("beam_tet10_1.msh");
    let model = assemble(&m, "beam", clamp("clamp"));
    let (_, shapes) = sparse_modes(&model, 2, -1.0);
    let basis = fem::sections::SectionBasis::new(&model, fem::SECTION_SLABS).unwrap();
    for j in 0..2 {
        let s = basis.shares(
            &model,
            &shapes[j * model.n_dof..(j + 1) * model.n_dof],
            false,
        );
        assert!(s.section > 0.95 && s.bending > 0.9, "mode {}: {s:?}", j + 1);
        assert_eq!(s.kind, "global bending");
    }
}

#[test]
fn a_surface_mass_is_carried_by_every_rigid_translation() {
    // M_s = (m/A) ∫ N_a N_b dA per direction: a rigid translation e_c carries
    // e_cᵀ M e_c = ρ V + m (ρ V = 7850 kg for the unit cube), and nothing couples directions.
    let m = mesh("cube_tet10.msh");
    let model = FeModel::assemble(
        &m,
        &ModelSpec {
            length_unit: 1.0,
            materials: vec![("cube".to_string(), steel())],
            supports: vec![],
            masses: vec![("bottom".to_string(), 1234.5)],
        },
    )
    .unwrap();
    assert!((model.total_mass - (7850.0 + 1234.5)).abs() < 1e-9);
    let r = model.rigid_body_modes([0.5, 0.5, 0.0]);
    let n = model.n_dof;
    let mut y = vec![0.0; n];
    for c in 0..3 {
        model.mass_times(&r[c * n..(c + 1) * n], &mut y);
        for d in 0..3 {
            let e: f64 = r[d * n..(d + 1) * n]
                .iter()
                .zip(&y)
                .map(|(a, b)| a * b)
                .sum();
            let want = if c == d { 7850.0 + 1234.5 } else { 0.0 };
            assert!((e - want).abs() < 1e-9 * 9084.5, "{c} {d}: {e}");
        }
    }
    // A rotation about the bottom face's own centre normal (z through (0.5, 0.5, 0)):
    // the smeared mass adds m (a² + b²)/12 = 1234.5/6 for the unit square face.
    let plain = assemble(&m, "cube", vec![]);
    let mut y0 = vec![0.0; n];
    let rz = &r[5 * n..6 * n];
    model.mass_times(rz, &mut y);
    plain.mass_times(rz, &mut y0);
    let added: f64 = rz
        .iter()
        .zip(y.iter().zip(&y0))
        .map(|(a, (b, c))| a * (b - c))
        .sum();
    assert!((added - 1234.5 / 6.0).abs() < 1e-9 * 1234.5, "{added}");
}
