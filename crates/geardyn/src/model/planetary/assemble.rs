//! A planetary train built on the assembly, coordinate for coordinate the
//! hand-written [`PlanetaryTrain`]:
//! ```text
//! bodies   per stage: sun, ring, carrier, planets — planar (x, y, u) or torsional (u), u = r θ [m],
//!          generalised masses m, m, I/r² (the train's own masses, torsional carrier with N m_p)
//! springs  every bearing, support and shaft of the train: LinearSpring along its coupling
//! meshes   GearMesh along the train's line-of-action coupling a_i, k = k_m + k_a cos(ψ_j + φ_i),
//!          ψ_j = (ω_m/Ω_in) θ_in(t) one shared phase per stage, composite error of seed 001
//! load     −T_L sign(ω_out)/r_out on the output member's u
//! reference θ_ref(t) = θ_in(t) of the speed profile
//! ```
//! No frame terms (the hand-written model neglects them); a gyroscopic
//! variant is [`assemble_in_carrier_frame`].
use super::params::Formulation;
use super::train::{MeshKind, PlanetaryTrain};
use crate::element::{AppliedLoad, GearMesh, LinearSpring, MeshError, MeshLaw, MeshStiffness};
use crate::system::assembly::{
    Assembly, AssemblyBuilder, Axis, Body, BodyId, Coupling, DofId, DofSet, PhaseSource,
    RotatingFrame, TimeLaw,
};
use crate::Result;

/// Builds the assembly of `train` (see the module docs).
pub fn assemble(train: &PlanetaryTrain) -> Result<Assembly> {
    Ok(build(train, false)?.0)
}

/// The same assembly with the central members' and planets' translations in
/// the frame of stage 1's carrier, rotating at `Ω_c = (ω_c/Ω_in) θ̇_in`
/// (gyroscopic and centripetal terms of Lin & Parker 1999 / Cooley & Parker
/// 2012; one carrier speed, so a single stage or a train whose stages share
/// it). Returns the assembly and the bodies in the frame.
pub fn assemble_in_carrier_frame(train: &PlanetaryTrain) -> Result<(Assembly, Vec<BodyId>)> {
    build(train, true)
}

fn build(train: &PlanetaryTrain, frame: bool) -> Result<(Assembly, Vec<BodyId>)> {
    let p = &train.params;
    let masses = train.masses();
    let mut b = AssemblyBuilder::new();
    b.set_reference(TimeLaw::Polynomial {
        coefficients: [0.0, p.speed.initial, 0.5 * p.speed.ramp],
    })?;
    // Coordinates in the train's order: body by body, (x, y, u) or (u).
    let mut dofs: Vec<DofId> = Vec::with_capacity(masses.len());
    let mut bodies = Vec::new();
    for (j, layout) in train.layout.iter().enumerate() {
        let planar = layout.per_body == 3;
        let mut starts: Vec<(String, usize)> = ["sun", "ring", "carrier"]
            .iter()
            .zip(layout.central)
            .map(|(n, s)| (format!("s{}_{n}", j + 1), s))
            .collect();
        starts.extend(
            layout
                .planets
                .iter()
                .enumerate()
                .map(|(n, &s)| (format!("s{}_p{}", j + 1, n + 1), s)),
        );
        for (name, start) in starts {
            let body = if planar {
                Body::new(&name, DofSet::PLANAR)
                    .with_dof_mass(Axis::X, masses[start])
                    .with_dof_mass(Axis::Y, masses[start + 1])
                    .with_dof_mass(Axis::RotZ, masses[start + 2])
                    .with_dof_name(Axis::RotZ, "u")
            } else {
                Body::new(&name, DofSet::TORSIONAL)
                    .with_dof_mass(Axis::RotZ, masses[start])
                    .with_dof_name(Axis::RotZ, "u")
            };
            let id = b.add_body(body)?;
            bodies.push(id);
            let axes: &[Axis] = if planar {
                &[Axis::X, Axis::Y, Axis::RotZ]
            } else {
                &[Axis::RotZ]
            };
            for a in axes {
                dofs.push(b.dof(id, *a)?);
            }
        }
    }
    let map = |c: &super::train::Coupling| -> Result<Coupling> {
        let entries: Vec<(DofId, f64)> = (0..c.len)
            .map(|i| (dofs[c.dofs[i]], c.coefficients[i]))
            .collect();
        Coupling::new(&entries)
    };
    for (name, c, k, d) in &train.springs {
        b.add_element(name, LinearSpring::new(map(c)?, *k, *d)?)?;
    }
    let phases = train
        .kinematics
        .iter()
        .map(|k| b.add_phase(PhaseSource::nominal(k.mesh, 0.0)))
        .collect::<Result<Vec<_>>>()?;
    for m in &train.meshes {
        let stiffness = MeshStiffness::Harmonic {
            mean: m.stiffness_mean,
            amplitude: m.stiffness_amplitude,
        };
        let mut law = MeshLaw::new(stiffness, m.damping, 0.0, false)?
            .with_phase(phases[m.stage], m.phase)?
            .with_error(if m.error_on {
                MeshError::Composite {
                    error: m.error,
                    sun_side: m.kind == MeshKind::SunPlanet,
                    beta: m.phase,
                }
            } else {
                MeshError::None
            })?;
        law.backlash = m.backlash;
        law.switching = m.switching;
        let tag = match m.kind {
            MeshKind::SunPlanet => "sun",
            MeshKind::RingPlanet => "ring",
        };
        let name = format!("s{}_p{}_{tag}_mesh", m.stage + 1, m.planet);
        b.add_element(&name, GearMesh::from_coupling(map(&m.coupling)?, law)?)?;
    }
    let last = p.stages.len() - 1;
    let out = p.stage_output(last);
    let w_out = train.kinematics[last].of(out);
    let torque = -p.output_torque * w_out.signum() / p.stages[last].body(out).radius;
    b.add_element(
        "output_load",
        AppliedLoad::new(dofs[train.output_dof()], TimeLaw::Constant(torque))?,
    )?;
    let mut in_frame = Vec::new();
    if frame && p.formulation == Formulation::TranslationalTorsional {
        in_frame = bodies.clone();
        b.set_rotating_frame(RotatingFrame {
            reference_rate: train.kinematics[0].carrier,
            bodies: bodies.clone(),
        })?;
    }
    Ok((b.build()?, in_frame))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::modal::generalized_eigen;
    use crate::model::planetary::{
        modal_analysis, Factors, PlanetaryParams, RingErrorRate, StageParams,
    };
    use crate::scenario::planetary::PlanetaryFile;
    use crate::system::{DenseMatrix, StructuralSystem};
    use rand_chacha::ChaCha8Rng;
    use rand_core::{Rng, SeedableRng};

    fn uniform(rng: &mut ChaCha8Rng, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    fn coin(rng: &mut ChaCha8Rng) -> bool {
        rng.next_u64().is_multiple_of(2)
    }

    /// A random valid train around the seed 001 reducer (scenarios/reducer.toml).
    pub(crate) fn random_params(rng: &mut ChaCha8Rng) -> PlanetaryParams {
        let mut p = PlanetaryFile::reducer().to_params().unwrap();
        if coin(rng) {
            p.formulation = Formulation::Torsional;
        }
        if coin(rng) {
            p.stages.truncate(1);
            p.shaft_stiffness.clear();
            p.shaft_damping.clear();
        }
        for s in &mut p.stages {
            let n = 3 + (rng.next_u64() % 3) as usize;
            s.planet_angles = StageParams::equally_spaced(n)
                .into_iter()
                .map(|a| a + uniform(rng, -0.1, 0.1))
                .collect();
            for body in [&mut s.sun, &mut s.ring, &mut s.carrier] {
                body.mass *= uniform(rng, 0.5, 2.0);
                body.inertia *= uniform(rng, 0.5, 2.0);
                body.bearing_stiffness *= uniform(rng, 0.5, 2.0);
            }
            s.planet.mass *= uniform(rng, 0.5, 2.0);
            s.planet.bearing_stiffness *= uniform(rng, 0.5, 2.0);
            for m in [&mut s.sun_mesh, &mut s.ring_mesh] {
                m.stiffness_mean *= uniform(rng, 0.5, 2.0);
                m.stiffness_amplitude = uniform(rng, 0.0, 0.3) * m.stiffness_mean;
                m.half_backlash = uniform(rng, 0.0, 20e-6);
                m.damping_ratio = uniform(rng, 0.0, 0.1);
            }
            s.sun_eccentricity_phase = uniform(rng, -3.0, 3.0);
            s.ring_sun_phase = uniform(rng, -3.0, 3.0);
        }
        p.factors = Factors {
            mesh_stiffness_variation: coin(rng),
            composite_error: coin(rng),
            backlash: coin(rng),
            mesh_damping: coin(rng),
            switching_damping: coin(rng),
        };
        p.output_torque = uniform(rng, -800.0, 800.0);
        p.speed.initial = uniform(rng, 10.0, 300.0);
        p.speed.ramp = if coin(rng) {
            uniform(rng, 0.0, 500.0)
        } else {
            0.0
        };
        p.ring_error_rate = if coin(rng) {
            RingErrorRate::Relative
        } else {
            RingErrorRate::AsPrinted
        };
        p
    }

    fn max_abs(x: &[f64]) -> f64 {
        x.iter().fold(0.0_f64, |m, v| m.max(v.abs()))
    }

    #[test]
    fn rhs_and_tangent_equal_the_hand_written_train() {
        // Generalised forces (all in N: every coordinate is in m) within
        // 1e-12 of ‖F‖∞, on random states around the static deflection.
        let mut rng = ChaCha8Rng::seed_from_u64(1999);
        let mut worst = 0.0_f64;
        for case in 0..40 {
            // Case 0: the seed 001 reducer of scenarios/reducer.toml as it is.
            let params = if case == 0 {
                PlanetaryFile::reducer().to_params().unwrap()
            } else {
                random_params(&mut rng)
            };
            let train = PlanetaryTrain::new(params).unwrap();
            let asm = assemble(&train).unwrap();
            let n = train.dofs();
            assert_eq!(asm.dofs(), n);
            assert_eq!(asm.mass_matrix(), train.mass_matrix());
            let q0 = train.static_deflection();
            let (mut fa, mut fh) = (vec![0.0; n], vec![0.0; n]);
            let mut dq = [DenseMatrix::zeros(n, n), DenseMatrix::zeros(n, n)];
            let mut dv = [DenseMatrix::zeros(n, n), DenseMatrix::zeros(n, n)];
            for _ in 0..10 {
                let t = uniform(&mut rng, 0.0, 0.5);
                let q: Vec<f64> = q0
                    .iter()
                    .map(|x| x + uniform(&mut rng, -2e-5, 2e-5))
                    .collect();
                let v: Vec<f64> = (0..n).map(|_| uniform(&mut rng, -0.05, 0.05)).collect();
                asm.force(t, &q, &v, &mut fa);
                train.force(t, &q, &v, &mut fh);
                let scale = max_abs(&fh);
                for i in 0..n {
                    let rel = (fa[i] - fh[i]).abs() / scale;
                    worst = worst.max(rel);
                    assert!(
                        rel < 1e-12,
                        "{}: {} vs {} ({rel:e})",
                        train.dof_name(i),
                        fa[i],
                        fh[i]
                    );
                }
                // Newmark iteration matrices (every mesh in contact).
                let [dq_a, dq_h] = &mut dq;
                let [dv_a, dv_h] = &mut dv;
                assert!(asm.tangent(t, &q, &v, dq_a, dv_a));
                assert!(train.tangent(t, &q, &v, dq_h, dv_h));
                for (a, h) in [(&*dq_a, &*dq_h), (&*dv_a, &*dv_h)] {
                    let s = max_abs(&h.data).max(1e-300);
                    for k in 0..n * n {
                        assert!(
                            (a.data[k] - h.data[k]).abs() <= 1e-12 * s,
                            "tangent entry {k}"
                        );
                    }
                }
                // Switching functions (the same meshes in the same order).
                let mut ga = vec![0.0; asm.switching_count()];
                let mut gh = vec![0.0; train.switching_count()];
                asm.switching_functions(t, &q, &v, &mut ga);
                train.switching_functions(t, &q, &v, &mut gh);
                assert_eq!(ga.len(), gh.len());
                for (a, h) in ga.iter().zip(&gh) {
                    assert!((a - h).abs() <= 1e-12 * 1e-4, "{a} vs {h}");
                }
            }
        }
        eprintln!("planetary: worst relative RHS difference {worst:.2e}");
    }

    #[test]
    fn linearisation_and_modes_equal_the_hand_written_train() {
        // linearise(): the hand-written M, C, K (mean stiffness, meshes in
        // contact) against the assembly's static-equilibrium linearisation.
        let mut rng = ChaCha8Rng::seed_from_u64(316);
        for case in 0..12 {
            let params = if case == 0 {
                PlanetaryFile::reducer().to_params().unwrap()
            } else {
                random_params(&mut rng)
            };
            let train = PlanetaryTrain::new(params).unwrap();
            let asm = assemble(&train).unwrap();
            let (la, lh) = (asm.linearise(), train.linearise());
            assert_eq!(la.mass, lh.mass);
            for (a, h, what) in [
                (&la.stiffness, &lh.stiffness, "K"),
                (&la.damping, &lh.damping, "C"),
            ] {
                let s = max_abs(&h.data).max(1e-300);
                for k in 0..a.data.len() {
                    assert!(
                        (a.data[k] - h.data[k]).abs() <= 1e-12 * s,
                        "{what}[{k}]: {} vs {}",
                        a.data[k],
                        h.data[k]
                    );
                }
            }
            let n = train.dofs();
            let reference = modal_analysis(&train).unwrap();
            let modes = generalized_eigen(&la.mass.data, &la.stiffness.data, n).unwrap();
            for (a, h) in modes
                .frequencies_hz
                .iter()
                .zip(&reference.modes.frequencies_hz)
            {
                assert!(
                    (a - h).abs() <= 1e-9 * h.max(1.0),
                    "case {case}: {a} Hz vs {h} Hz"
                );
            }
        }
    }

    #[test]
    fn carrier_frame_modes_split_the_translational_pairs() {
        // Seed 001 reducer, stage 1 alone, in the carrier frame (Lin & Parker
        // 1999 Eq. 1; Cooley & Parker 2012: degenerate translational pairs
        // split with carrier speed, rotational modes do not at first order).
        use crate::model::planetary::ModeKind;
        use crate::system::assembly::OperatingPoint;
        let mut p = PlanetaryFile::reducer().to_params().unwrap();
        p.stages.truncate(1);
        p.shaft_stiffness.clear();
        p.shaft_damping.clear();
        let train = PlanetaryTrain::new(p).unwrap();
        let (asm, frame) = assemble_in_carrier_frame(&train).unwrap();
        assert_eq!(frame.len(), 6);
        let mut gl = asm
            .linearise_gyroscopic(&OperatingPoint::Reference { t: 0.0 })
            .unwrap();
        gl.damping.data.iter_mut().for_each(|x| *x = 0.0);
        let sys = gl.system();
        let stationary = modal_analysis(&train).unwrap();
        // Ω = 0: the stationary frequencies (balanced state-space solver).
        let at_rest = sys.modes(0.0).unwrap();
        assert_eq!(at_rest.len(), train.dofs());
        // Conservative at rest: every |Re s| at round-off.
        let noise = at_rest.iter().map(|m| m.re.abs()).fold(0.0, f64::max)
            / at_rest.iter().map(|m| m.im).fold(0.0, f64::max);
        assert!(noise < 1e-12, "{noise:e}");
        for (g, h) in at_rest.iter().zip(&stationary.modes.frequencies_hz) {
            assert!(
                (g.frequency_hz - h).abs() < 1e-7 * h,
                "{} vs {h}",
                g.frequency_hz
            );
        }
        // First-order degenerate perturbation: ω = ω_0 ± Ω φ_1ᵀGφ_2 / 2 for a
        // mass-normalised pair (G skew), so the split is Ω |φ_1ᵀ G φ_2|.
        let n = train.dofs();
        let w0_min = stationary.modes.frequencies_hz[0] * std::f64::consts::TAU;
        let h = 1e-4 * w0_min;
        let (small, three) = (sys.modes(h).unwrap(), sys.modes(3.0 * h).unwrap());
        let mut pairs = 0;
        let mut k = 0;
        while k < n {
            let c = &stationary.classified[k];
            if c.kind == ModeKind::Translational && c.multiplicity == 2 {
                let (p1, p2) = (
                    stationary.modes.shape(k).unwrap(),
                    stationary.modes.shape(k + 1).unwrap(),
                );
                let mut g12 = 0.0;
                for i in 0..n {
                    for j in 0..n {
                        g12 += p1[i] * gl.gyroscopic[(i, j)] * p2[j];
                    }
                }
                let predicted = h * g12.abs();
                let split = small[k + 1].im - small[k].im;
                assert!(
                    (split - predicted).abs() < 1e-3 * predicted,
                    "pair at {} Hz: split {split} vs {predicted} rad/s",
                    c.hz
                );
                // Finite difference of each branch between Ω = h and 3h: ∓|g12|/2.
                for (branch, sign) in [(k, -1.0), (k + 1, 1.0)] {
                    let slope = (three[branch].im - small[branch].im) / (2.0 * h);
                    assert!(
                        (slope - sign * 0.5 * g12.abs()).abs() < 2e-3 * g12.abs(),
                        "branch slope {slope} vs {}",
                        sign * 0.5 * g12.abs()
                    );
                }
                pairs += 1;
                k += 2;
            } else {
                if c.kind == ModeKind::Rotational {
                    // No first-order shift: |Δω| ≪ Ω.
                    let shift = (small[k].im - at_rest[k].im).abs();
                    assert!(
                        shift < 1e-3 * h,
                        "rotational mode at {} Hz moved {shift}",
                        c.hz
                    );
                }
                k += 1;
            }
        }
        assert!(pairs >= 4, "{pairs} translational pairs");
        // Undamped with K − Ω² K_Ω ≻ 0 the energy ½q'ᵀMq' + ½qᵀ(K − Ω²K_Ω)q is a
        // positive-definite invariant (G does no work), so no instability below
        // Ω_d = 1/sqrt(μ_max), K_Ω φ = μ K φ. With equally spaced planets μ_max
        // is a double eigenvalue (an isotropic translational pair): two
        // stiffness eigenvalues cross zero together, an even Poincaré index
        // that gyroscopic coupling can stabilise (Kelvin–Tait–Chetaev), as in
        // the isotropic rotor, so the onset may lie above Ω_d.
        let mu = generalized_eigen(&gl.stiffness.data, &gl.centripetal.data, n).unwrap();
        let mu_max = mu.eigenvalues[n - 1];
        assert!(
            (mu.eigenvalues[n - 2] - mu_max).abs() < 1e-9 * mu_max,
            "{:?}",
            &mu.eigenvalues[n - 2..]
        );
        let divergence = 1.0 / mu_max.sqrt();
        let first = sys
            .first_instability(3.0 * divergence, 61)
            .unwrap()
            .unwrap();
        assert!(
            first.speed >= divergence * (1.0 - 1e-6),
            "{} rad/s below the Lagrange bound {divergence}",
            first.speed
        );
        eprintln!(
            "reducer stage 1 in the carrier frame: {pairs} pairs split; K − Ω²K_Ω singular at {divergence:.1} rad/s; first instability ({:?}) at {:.1} rad/s = {:.0} rpm of the carrier",
            first.kind,
            first.speed,
            first.speed * 30.0 / std::f64::consts::PI
        );
    }
}
