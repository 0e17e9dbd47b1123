//! The planetary roller screw built on the assembly, coordinate for
//! coordinate the hand-written [`RollerScrew`] (seed 002):
//! ```text
//! bodies    screw (x, y, z, θ), carrier (x, y, θ), nut (x, y, z, θ), rollers (x, y, z, θ)
//! phases    per roller: orbit φ_i = 2π(i−1)/n_r + θ_p,  mesh ψ_i = Z_N (θ_p − θ_N) + γ_i
//! screw     Bearing to ground (K_s radial, K_sa axial), SpeedDrive k_d(ω_s t − θ_s) + c_d(ω_s − θ̇_s),
//!           torsional bearing damping C_sd (TorsionalShaft to ground)
//! nut       Bearing to ground (K_N, C_N radial; C_Na axial), Bearing to the carrier (K_pN, C_pN),
//!           anti-rotation K_Nd, C_Nd, carrier–nut torsional damping C_pNd, axial load −F_a(t)
//! rollers   ThreadContact screw side (friction, pitted flank), ThreadContact nut side,
//!           PlanetPin (K_cp, C_cp), OrbitingMesh with the ring gear (K̃_m(ψ), chipped tooth)
//! ```
use super::params::MeshPhasing;
use super::RollerScrew;
use crate::element::{
    AppliedLoad, Bearing, BearingLaw, CoulombFriction, DriveFrame, FlankDefect, MeshLaw,
    OrbitingMesh, PlanetPin, Regularisation, SpeedDrive, ThreadContact, ThreadSide, ToothDefect,
    TorsionalShaft,
};
use crate::system::assembly::{
    Assembly, AssemblyBuilder, Axis, Body, Coupling, DofSet, PhaseSource, TimeLaw,
};
use crate::Result;
use std::f64::consts::TAU;

/// Builds the assembly of `model` (see the module docs).
pub fn assemble(model: &RollerScrew) -> Result<Assembly> {
    let p = &model.params;
    let mut b = AssemblyBuilder::new();
    let four = DofSet::of(&[Axis::X, Axis::Y, Axis::Z, Axis::RotZ]);
    let screw = b.add_body(
        Body::new("screw", four)
            .with_mass(p.screw_mass)
            .with_inertia(p.screw_inertia, 0.0),
    )?;
    let carrier = b.add_body(
        Body::new("carrier", DofSet::PLANAR)
            .with_mass(p.carrier_mass)
            .with_inertia(p.carrier_inertia, 0.0),
    )?;
    let nut = b.add_body(
        Body::new("nut", four)
            .with_mass(p.nut_mass)
            .with_dof_mass(Axis::Z, p.nut_mass + p.payload_mass)
            .with_inertia(p.nut_inertia, 0.0),
    )?;
    let rollers = (0..p.rollers)
        .map(|i| {
            b.add_body(
                Body::new(&format!("roller{}", i + 1), four)
                    .with_mass(p.roller_mass)
                    .with_inertia(p.roller_inertia, 0.0),
            )
        })
        .collect::<Result<Vec<_>>>()?;
    let four_of = |b: &AssemblyBuilder, id| -> Result<[crate::system::assembly::DofId; 4]> {
        Ok([
            b.dof(id, Axis::X)?,
            b.dof(id, Axis::Y)?,
            b.dof(id, Axis::Z)?,
            b.dof(id, Axis::RotZ)?,
        ])
    };
    let s = four_of(&b, screw)?;
    let n = four_of(&b, nut)?;
    let c = [
        b.dof(carrier, Axis::X)?,
        b.dof(carrier, Axis::Y)?,
        b.dof(carrier, Axis::RotZ)?,
    ];
    // Screw supports and drive.
    b.add_element(
        "screw_support",
        Bearing::new(
            b.body_dofs(screw)?,
            None,
            [0.0, 0.0],
            BearingLaw::Linear {
                stiffness: [
                    p.screw_radial_stiffness,
                    p.screw_radial_stiffness,
                    p.screw_axial_stiffness,
                    0.0,
                    0.0,
                ],
                damping: [
                    p.screw_radial_damping,
                    p.screw_radial_damping,
                    p.screw_axial_damping,
                    0.0,
                    0.0,
                ],
            },
        )?,
    )?;
    b.add_element(
        "drive",
        SpeedDrive::new(
            s[3],
            TimeLaw::constant_speed(p.screw_speed),
            p.drive_stiffness,
            p.drive_damping,
            TimeLaw::ZERO,
            DriveFrame::Absolute,
        )?,
    )?;
    b.add_element(
        "screw_torsional_damping",
        TorsionalShaft::new(s[3], None, 0.0, p.screw_torsional_damping, 0.0)?,
    )?;
    // Nut supports, carrier–nut bearing, load.
    b.add_element(
        "nut_support",
        Bearing::new(
            b.body_dofs(nut)?,
            None,
            [0.0, 0.0],
            BearingLaw::Linear {
                stiffness: [
                    p.nut_radial_stiffness,
                    p.nut_radial_stiffness,
                    0.0,
                    0.0,
                    0.0,
                ],
                damping: [
                    p.nut_radial_damping,
                    p.nut_radial_damping,
                    p.nut_axial_damping,
                    0.0,
                    0.0,
                ],
            },
        )?,
    )?;
    b.add_element(
        "carrier_nut_bearing",
        Bearing::new(
            b.body_dofs(nut)?,
            Some(b.body_dofs(carrier)?),
            [0.0, 0.0],
            BearingLaw::radial(p.carrier_nut_stiffness, p.carrier_nut_damping),
        )?,
    )?;
    b.add_element(
        "nut_anti_rotation",
        TorsionalShaft::new(
            n[3],
            None,
            p.nut_torsional_stiffness,
            p.nut_torsional_damping,
            0.0,
        )?,
    )?;
    b.add_element(
        "carrier_nut_torsional_damping",
        TorsionalShaft::new(n[3], Some(c[2]), 0.0, p.carrier_nut_torsional_damping, 0.0)?,
    )?;
    let load = if p.axial_load_amplitude == 0.0 {
        TimeLaw::Constant(-p.axial_load)
    } else {
        TimeLaw::Harmonic {
            offset: -p.axial_load,
            amplitude: -p.axial_load_amplitude,
            frequency_hz: p.axial_load_frequency,
            phase: 0.0,
        }
    };
    b.add_element("axial_load", AppliedLoad::new(n[2], load)?)?;
    // Per roller.
    let friction = CoulombFriction::new(
        p.friction_coefficient,
        p.friction_velocity_width,
        Regularisation::Tanh,
    )?;
    for (i, &roller) in rollers.iter().enumerate() {
        let r = four_of(&b, roller)?;
        let offset = TAU * i as f64 / p.rollers as f64;
        let orbit = b.add_phase(PhaseSource::of_coordinates(
            1.0,
            Coupling::new(&[(c[2], 1.0)])?,
            offset,
        ))?;
        let gamma = match p.phasing {
            MeshPhasing::Physical => (p.ring_teeth as f64 * offset).rem_euclid(TAU),
            MeshPhasing::Sequential => offset,
        };
        let mesh_phase = b.add_phase(PhaseSource::of_coordinates(
            p.ring_teeth as f64,
            Coupling::new(&[(c[2], 1.0), (n[3], -1.0)])?,
            gamma,
        ))?;
        let tag = i + 1;
        b.add_element(
            &format!("screw_thread_{tag}"),
            ThreadContact::new(
                ThreadSide::ScrewRoller {
                    screw: s,
                    nut_rotation: n[3],
                    lead_per_rad: p.lead / TAU,
                    screw_radius: p.screw_radius,
                    lead_angle: p.screw_lead_angle,
                    friction,
                    viscous_friction: p.viscous_friction,
                    defect: p.pitted_flank.map(|f| FlankDefect {
                        angle: f.angle,
                        width: f.width,
                        loss: f.stiffness_loss,
                    }),
                },
                r,
                orbit,
                p.screw_thread_stiffness,
                p.screw_thread_damping,
                p.screw_half_clearance,
                p.profile_angle,
                p.roller_radius,
            )?,
        )?;
        b.add_element(
            &format!("nut_thread_{tag}"),
            ThreadContact::new(
                ThreadSide::RollerNut {
                    nut: n,
                    nut_radius: p.nut_radius,
                    lead_angle: p.nut_lead_angle,
                },
                r,
                orbit,
                p.nut_thread_stiffness,
                p.nut_thread_damping,
                p.nut_half_clearance,
                p.profile_angle,
                p.roller_radius,
            )?,
        )?;
        b.add_element(
            &format!("pin_{tag}"),
            PlanetPin::new(
                c,
                [r[0], r[1]],
                orbit,
                p.pin_stiffness,
                p.pin_damping,
                p.carrier_radius,
            )?,
        )?;
        let mut law = MeshLaw::new(
            p.mesh_stiffness.clone(),
            p.mesh_damping,
            p.half_backlash,
            false,
        )?
        .with_phase(mesh_phase, 0.0)?;
        if let Some(f) = p.chipped_tooth.filter(|f| f.roller == i) {
            law = law.with_defect(ToothDefect {
                teeth: p.roller_teeth,
                tooth: f.tooth,
                loss: f.stiffness_loss,
            })?;
        }
        b.add_element(
            &format!("ring_mesh_{tag}"),
            OrbitingMesh::new(
                [n[0], n[1], n[3]],
                [r[0], r[1], r[3]],
                c[2],
                orbit,
                law,
                p.carrier_radius,
                p.pressure_angle,
                p.ring_base_radius,
                p.roller_base_radius,
            )?,
        )?;
    }
    b.build()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::roller_screw::{ChippedTooth, PittedFlank};
    use crate::scenario::roller_screw::RollerScrewScenario;
    use crate::system::StructuralSystem;
    use rand_chacha::ChaCha8Rng;
    use rand_core::{Rng, SeedableRng};

    fn uniform(rng: &mut ChaCha8Rng, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    #[test]
    fn rhs_equals_the_hand_written_roller_screw() {
        // Forces [N] and torques [N·m] compared per coordinate within 1e-12 of
        // the largest |F| of their kind (translations, rotations), on random
        // states about the loaded initial state, over random parameter sets
        // around scenarios/roller-screw.toml.
        let base = RollerScrewScenario::example().params().unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(2002);
        let mut worst = 0.0_f64;
        for case in 0..30 {
            let mut p = base.clone();
            p.rollers = 3 + (rng.next_u64() % 5) as usize;
            p.screw_thread_stiffness *= uniform(&mut rng, 0.5, 2.0);
            p.nut_thread_stiffness *= uniform(&mut rng, 0.5, 2.0);
            p.pin_stiffness *= uniform(&mut rng, 0.5, 2.0);
            p.screw_half_clearance = uniform(&mut rng, 0.0, 10e-6);
            p.nut_half_clearance = uniform(&mut rng, 0.0, 10e-6);
            p.half_backlash = uniform(&mut rng, 0.0, 10e-6);
            p.friction_coefficient = uniform(&mut rng, 0.0, 0.2);
            p.axial_load *= uniform(&mut rng, -2.0, 2.0);
            p.axial_load_amplitude = uniform(&mut rng, 0.0, 500.0);
            p.axial_load_frequency = uniform(&mut rng, 1.0, 50.0);
            p.phasing = if case % 2 == 0 {
                MeshPhasing::Physical
            } else {
                MeshPhasing::Sequential
            };
            p.chipped_tooth = (case % 3 == 0).then_some(ChippedTooth {
                roller: 0,
                tooth: 2,
                stiffness_loss: 0.3,
            });
            p.pitted_flank = (case % 4 == 1).then_some(PittedFlank {
                angle: 0.5,
                width: 1.0,
                stiffness_loss: 0.4,
            });
            let model = RollerScrew::new(p).unwrap();
            let asm = assemble(&model).unwrap();
            let n = model.dofs();
            assert_eq!(asm.dofs(), n);
            assert_eq!(asm.mass_matrix(), model.mass_matrix());
            let (q0, v0) = model.initial_state(uniform(&mut rng, 0.0, 6.0), true);
            let (mut fa, mut fh) = (vec![0.0; n], vec![0.0; n]);
            for _ in 0..10 {
                let t = uniform(&mut rng, 0.0, 0.3);
                let q: Vec<f64> = q0
                    .iter()
                    .enumerate()
                    .map(|(i, x)| {
                        let rotation =
                            i == 3 || i == 6 || i == 10 || (i >= 11 && (i - 11) % 4 == 3);
                        x + if rotation {
                            uniform(&mut rng, -0.5, 0.5)
                        } else {
                            uniform(&mut rng, -2e-5, 2e-5)
                        }
                    })
                    .collect();
                let v: Vec<f64> = v0
                    .iter()
                    .map(|x| x + uniform(&mut rng, -0.05, 0.05))
                    .collect();
                asm.force(t, &q, &v, &mut fa);
                model.force(t, &q, &v, &mut fh);
                let rotation = |i: usize| model.dof_name(i).starts_with("theta");
                let scale_t = (0..n)
                    .filter(|i| !rotation(*i))
                    .map(|i| fh[i].abs())
                    .fold(0.0, f64::max);
                let scale_r = (0..n)
                    .filter(|i| rotation(*i))
                    .map(|i| fh[i].abs())
                    .fold(0.0, f64::max);
                for i in 0..n {
                    let s = if rotation(i) { scale_r } else { scale_t };
                    let rel = (fa[i] - fh[i]).abs() / s;
                    worst = worst.max(rel);
                    assert!(
                        rel < 1e-12,
                        "case {case} {}: {} vs {} ({rel:e})",
                        model.dof_name(i),
                        fa[i],
                        fh[i]
                    );
                }
                let mut ga = vec![0.0; asm.switching_count()];
                let mut gh = vec![0.0; model.switching_count()];
                asm.switching_functions(t, &q, &v, &mut ga);
                model.switching_functions(t, &q, &v, &mut gh);
                assert_eq!(ga.len(), gh.len());
                for (a, h) in ga.iter().zip(&gh) {
                    assert!(
                        (a - h).abs() <= 1e-16 + 1e-12 * h.abs().max(1e-6),
                        "{a} vs {h}"
                    );
                }
            }
        }
        eprintln!("roller screw: worst relative RHS difference {worst:.2e}");
    }

    #[test]
    fn element_differences_with_moving_phases_match_whole_system_differences() {
        // Thread contacts, pins and orbiting meshes have no analytic tangent:
        // the assembly differences each over its own coordinates, re-evaluating
        // the orbit and mesh phases (they follow θ_p, θ_N) at every perturbed
        // state. Against the whole-system central differences of
        // system::jacobian, with every clearance closed (no kink crossed).
        use crate::system::assembly::{EvalMode, TangentRule};
        use crate::system::jacobian::{force_jacobian, DifferenceWorkspace};
        use crate::system::DenseMatrix;
        let mut p = RollerScrewScenario::example().params().unwrap();
        p.screw_half_clearance = 0.0;
        p.nut_half_clearance = 0.0;
        p.half_backlash = 0.0;
        let model = RollerScrew::new(p).unwrap();
        let asm = assemble(&model).unwrap();
        let n = asm.dofs();
        let (q, v) = model.initial_state(0.4, true);
        let (mut dq, mut dv) = (DenseMatrix::zeros(n, n), DenseMatrix::zeros(n, n));
        let (mut fq, mut fv) = (DenseMatrix::zeros(n, n), DenseMatrix::zeros(n, n));
        let mut work = DifferenceWorkspace::new(n);
        asm.tangent_with(
            0.01,
            EvalMode::Actual,
            TangentRule::Exact,
            &q,
            &v,
            &mut dq,
            &mut dv,
        );
        force_jacobian(&asm, 0.01, &q, &v, &mut fq, &mut fv, &mut work);
        for (a, f, what) in [(&dq, &fq, "dq"), (&dv, &fv, "dv")] {
            let s = f.data.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
            for k in 0..n * n {
                assert!(
                    (a.data[k] - f.data[k]).abs() <= 1e-6 * s,
                    "{what}[{}, {}]: {} vs {}",
                    k % n,
                    k / n,
                    a.data[k],
                    f.data[k]
                );
            }
        }
    }
}
