//! The APVSA (seed 000) built on the assembly, coordinate for coordinate the
//! hand-written [`Apvsa`]:
//! ```text
//! bodies   sun θ_m (J_ty), ring θ_nn (J_nn), planets θ_xi (J_xx), housing θ_wk (J_wk) — torsional
//! phases   ψ_t = z_ty θ_m (every sun mesh),  ψ_n = z_nn θ_nn (every ring mesh)   state-dependent
//! drive    SpeedDrive: k_d (θ_ref(t) − θ_m) + c_d (θ̇_ref − θ̇_m) + T_ff(t)          (Eq. 8 input)
//! spring   TorsionalShaft sun–ring, 2 k r_m l_s and B_k r_m l_s                     (Eq. 1)
//! meshes   GearMesh δ = r θ_gear ∓ r_xx θ_xi − A sin ψ,  K (1 + κ cos ψ), dead zone, switch (Eqs. 3–12)
//!          (sun: −; ring: + with the Willis sign, − as first printed: RingMeshSign)
//! levers   Lever planet–housing, arms H/2 and ℓ − H/2 of the slider H(t)           (Eqs. 15–20)
//! housing  TorsionalShaft to ground (K_wk, C_wk); loads T_ext(t), the half-sine or triangle pulse, −m g a cos θ_wk
//! ```
use super::{Apvsa, PulseShape, SliderSchedule};
use crate::element::{
    AppliedLoad, Backlash, DriveFrame, GearMesh, GravityTorque, Lever, LeverArm, MeshError,
    MeshLaw, MeshStiffness, SpeedDrive, SwitchingDamping, TorsionalShaft,
};
use crate::system::assembly::{
    Assembly, AssemblyBuilder, Axis, Body, Coupling, PhaseSource, TimeLaw,
};
use crate::Result;

fn sine(s: &super::Sine) -> TimeLaw {
    TimeLaw::Harmonic {
        offset: s.offset,
        amplitude: s.amplitude,
        frequency_hz: s.frequency_hz,
        phase: s.phase,
    }
}

/// The impact pulse as a time law: the half sine exactly, the triangle as a
/// three-point table; a rectangle or a residual torque has a jump no table
/// of strictly increasing times represents, and is refused.
fn pulse_law(load: &super::Load) -> Result<TimeLaw> {
    let (p, t0, tau) = (load.pulse_peak, load.pulse_start, load.pulse_duration);
    let unsupported = |field: &str, v: f64, range: &str| {
        Err(crate::Error::out_of_range(
            &format!("load.{field}"),
            v,
            "",
            &format!("{range} (the assembly form of the APVSA)"),
        ))
    };
    if tau > 0.0 && load.residual_torque != 0.0 {
        return unsupported("residual_torque", load.residual_torque, "0");
    }
    Ok(match load.pulse_shape {
        PulseShape::HalfSine => TimeLaw::HalfSinePulse {
            peak: p,
            start: t0,
            duration: tau,
        },
        PulseShape::Triangle if tau > 0.0 => TimeLaw::Tabulated {
            times: vec![t0, t0 + 0.5 * tau, t0 + tau],
            values: vec![0.0, p, 0.0],
            periodic: false,
        },
        PulseShape::Rectangle if tau > 0.0 && p != 0.0 => {
            return unsupported("pulse_shape", 1.0, "half-sine or triangle");
        }
        _ => TimeLaw::ZERO,
    })
}

/// Builds the assembly of `model` (see the module docs).
pub fn assemble(model: &Apvsa) -> Result<Assembly> {
    let p = &model.params;
    let mut b = AssemblyBuilder::new();
    let sun = b.add_body(Body::torsional("sun", p.sun_inertia))?;
    let ring = b.add_body(Body::torsional("ring", p.ring_inertia))?;
    let planets = (0..p.planets)
        .map(|i| {
            b.add_body(Body::torsional(
                &format!("planet{}", i + 1),
                p.planet_inertia,
            ))
        })
        .collect::<Result<Vec<_>>>()?;
    let housing = b.add_body(Body::torsional("housing", p.housing_inertia))?;
    let (ts, tr, th) = (
        b.dof(sun, Axis::RotZ)?,
        b.dof(ring, Axis::RotZ)?,
        b.dof(housing, Axis::RotZ)?,
    );
    b.add_element(
        "input_drive",
        SpeedDrive::new(
            ts,
            sine(&model.drive.reference),
            p.drive_stiffness,
            p.drive_damping,
            sine(&model.drive.torque),
            DriveFrame::Absolute,
        )?,
    )?;
    b.add_element(
        "spring",
        TorsionalShaft::new(
            ts,
            Some(tr),
            p.spring_torsional_stiffness(),
            p.spring_torsional_damping(),
            0.0,
        )?,
    )?;
    b.add_element(
        "housing_support",
        TorsionalShaft::new(th, None, p.housing_stiffness, p.housing_damping, 0.0)?,
    )?;
    b.add_element(
        "load_torque",
        AppliedLoad::new(th, sine(&model.load.torque))?,
    )?;
    b.add_element("load_pulse", AppliedLoad::new(th, pulse_law(&model.load)?)?)?;
    b.add_element(
        "load_gravity",
        GravityTorque::new(th, model.load.mass, model.load.arm)?,
    )?;
    let psi_t = b.add_phase(PhaseSource::of_coordinates(
        p.sun_teeth as f64,
        Coupling::new(&[(ts, 1.0)])?,
        0.0,
    ))?;
    let psi_n = b.add_phase(PhaseSource::of_coordinates(
        p.ring_teeth as f64,
        Coupling::new(&[(tr, 1.0)])?,
        0.0,
    ))?;
    let slider = match model.slider {
        SliderSchedule::Constant(h) => TimeLaw::Constant(h),
        SliderSchedule::Ramp {
            start,
            rate,
            min,
            max,
        } => TimeLaw::ClampedRamp {
            start,
            rate,
            min,
            max,
        },
    };
    let law = |gear_mesh_stiffness: f64, damping: f64, gap: f64, amplitude: f64, phase| {
        let gap_b = Backlash::new(gap)?;
        let mut law = MeshLaw::new(
            MeshStiffness::Harmonic {
                mean: gear_mesh_stiffness,
                amplitude: p.mesh_stiffness_variation * gear_mesh_stiffness,
            },
            damping,
            0.0,
            false,
        )?
        .with_phase(phase, 0.0)?
        .with_error(MeshError::Phase {
            amplitude,
            phase: 0.0,
        })?;
        law.backlash = if p.backlash_dead_zone {
            gap_b
        } else {
            Backlash {
                half_clearance: 0.0,
            }
        };
        law.switching = SwitchingDamping {
            backlash: gap_b,
            enabled: p.switching_damping,
        };
        Ok::<MeshLaw, crate::Error>(law)
    };
    for (i, &planet) in planets.iter().enumerate() {
        let tx = b.dof(planet, Axis::RotZ)?;
        let tag = i + 1;
        b.add_element(
            &format!("sun_mesh_{tag}"),
            GearMesh::from_coupling(
                Coupling::new(&[(ts, p.sun_radius), (tx, -p.planet_radius)])?,
                law(
                    p.sun_mesh_stiffness,
                    p.sun_mesh_damping,
                    p.sun_backlash,
                    p.sun_error_amplitude,
                    psi_t,
                )?,
            )?,
        )?;
        b.add_element(
            &format!("ring_mesh_{tag}"),
            GearMesh::from_coupling(
                Coupling::new(&[
                    (tr, p.ring_radius),
                    (tx, p.ring_mesh_sign.planet_coefficient() * p.planet_radius),
                ])?,
                law(
                    p.ring_mesh_stiffness,
                    p.ring_mesh_damping,
                    p.ring_backlash,
                    p.ring_error_amplitude,
                    psi_n,
                )?,
            )?,
        )?;
        b.add_element(
            &format!("lever_{tag}"),
            Lever::new(
                tx,
                th,
                LeverArm {
                    offset: 0.0,
                    scale: 0.5,
                    slider: slider.clone(),
                },
                LeverArm {
                    offset: p.lever_half_length,
                    scale: -0.5,
                    slider: slider.clone(),
                },
                p.slider_contact_stiffness,
                p.slider_contact_damping,
            )?,
        )?;
    }
    b.build()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::apvsa::{ApvsaParams, InputDrive, Load, Sine};
    use crate::system::assembly::{EvalMode, TangentRule};
    use crate::system::jacobian::{force_jacobian, DifferenceWorkspace};
    use crate::system::{DenseMatrix, StructuralSystem};
    use rand_chacha::ChaCha8Rng;
    use rand_core::{Rng, SeedableRng};

    fn uniform(rng: &mut ChaCha8Rng, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    fn sine(rng: &mut ChaCha8Rng, scale: f64) -> Sine {
        Sine {
            offset: uniform(rng, -scale, scale),
            amplitude: uniform(rng, 0.0, scale),
            frequency_hz: uniform(rng, 0.0, 20.0),
            phase: uniform(rng, -3.0, 3.0),
        }
    }

    fn random_model(rng: &mut ChaCha8Rng) -> Apvsa {
        let mut p = if rng.next_u64().is_multiple_of(2) {
            ApvsaParams::table2()
        } else {
            ApvsaParams::table2_as_printed()
        };
        p.planets = 1 + (rng.next_u64() % 4) as usize;
        p.mesh_stiffness_variation = uniform(rng, 0.0, 0.3);
        p.sun_backlash = uniform(rng, 0.0, 5e-6);
        p.ring_backlash = uniform(rng, 0.0, 5e-6);
        p.switching_damping = rng.next_u64().is_multiple_of(2);
        p.backlash_dead_zone = rng.next_u64().is_multiple_of(2);
        p.housing_stiffness = uniform(rng, 0.0, 50.0);
        p.spring_stiffness *= uniform(rng, 0.5, 2.0);
        let slider = if rng.next_u64().is_multiple_of(2) {
            SliderSchedule::Constant(uniform(rng, 0.02, 0.18))
        } else {
            SliderSchedule::Ramp {
                start: 0.11,
                rate: -4.29e-3,
                min: 0.03,
                max: 0.15,
            }
        };
        let drive = InputDrive {
            reference: sine(rng, 0.5),
            torque: sine(rng, 0.2),
        };
        let load = Load {
            torque: sine(rng, 1.0),
            pulse_peak: uniform(rng, 0.0, 3.0),
            pulse_start: uniform(rng, 0.0, 0.2),
            pulse_duration: uniform(rng, 0.0, 0.1),
            pulse_shape: if rng.next_u64().is_multiple_of(2) {
                PulseShape::HalfSine
            } else {
                PulseShape::Triangle
            },
            residual_torque: 0.0,
            mass: uniform(rng, 0.0, 2.0),
            arm: uniform(rng, 0.0, 0.2),
        };
        Apvsa::new(p, slider, drive, load).unwrap()
    }

    #[test]
    fn rhs_equals_the_hand_written_apvsa() {
        // Generalised torques [N·m] within 1e-12 of ‖F‖∞ on random states and
        // random inputs, drive, load and parameter sets around Table 2.
        let mut rng = ChaCha8Rng::seed_from_u64(169);
        let mut worst = 0.0_f64;
        for _ in 0..60 {
            let model = random_model(&mut rng);
            let asm = assemble(&model).unwrap();
            let n = model.dofs();
            assert_eq!(asm.mass_matrix(), model.mass_matrix());
            let (mut fa, mut fh) = (vec![0.0; n], vec![0.0; n]);
            for _ in 0..10 {
                let t = uniform(&mut rng, 0.0, 0.4);
                let q: Vec<f64> = (0..n).map(|_| uniform(&mut rng, -0.05, 0.05)).collect();
                let v: Vec<f64> = (0..n).map(|_| uniform(&mut rng, -2.0, 2.0)).collect();
                asm.force(t, &q, &v, &mut fa);
                model.force(t, &q, &v, &mut fh);
                let scale = fh.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
                for i in 0..n {
                    let rel = (fa[i] - fh[i]).abs() / scale;
                    worst = worst.max(rel);
                    assert!(
                        rel < 1e-12,
                        "{}: {} vs {} ({rel:e})",
                        model.dof_name(i),
                        fa[i],
                        fh[i]
                    );
                }
                let mut ga = vec![0.0; asm.switching_count()];
                let mut gh = vec![0.0; model.switching_count()];
                asm.switching_functions(t, &q, &v, &mut ga);
                model.switching_functions(t, &q, &v, &mut gh);
                // The hand-written model lists only the dead zones it keeps; the
                // assembly one pair per mesh with an elastic gap: compare when equal.
                if ga.len() == gh.len() {
                    for (a, h) in ga.iter().zip(&gh) {
                        assert!((a - h).abs() <= 1e-12 * h.abs().max(1e-9), "{a} vs {h}");
                    }
                }
            }
        }
        eprintln!("apvsa: worst relative RHS difference {worst:.2e}");
    }

    #[test]
    fn state_dependent_mesh_phase_enters_the_analytic_tangent() {
        // ψ = z θ_gear: k(ψ) and e(ψ) depend on the gear angle; the analytic
        // tangent (chain rule through the phase) against central differences,
        // with the meshes loaded (no gap, dead zone off) so no kink is crossed.
        let mut rng = ChaCha8Rng::seed_from_u64(12);
        // Table 2 in N/m: with N/mm meshes the difference quotients' round-off
        // (|F|/h ≈ 1e5 N·m per unit q) exceeds the 1e-7 tolerance.
        let mut p = ApvsaParams::table2_in(crate::model::apvsa::MeshStiffnessUnit::NewtonPerMetre);
        p.mesh_stiffness_variation = 0.25;
        p.backlash_dead_zone = false;
        p.switching_damping = false;
        let model = Apvsa::new(
            p,
            SliderSchedule::Constant(0.08),
            InputDrive::default(),
            Load::default(),
        )
        .unwrap();
        let asm = assemble(&model).unwrap();
        let n = asm.dofs();
        let (mut dq, mut dv) = (DenseMatrix::zeros(n, n), DenseMatrix::zeros(n, n));
        let (mut fq, mut fv) = (DenseMatrix::zeros(n, n), DenseMatrix::zeros(n, n));
        let mut work = DifferenceWorkspace::new(n);
        let q: Vec<f64> = (0..n).map(|_| uniform(&mut rng, -0.3, 0.3)).collect();
        let v: Vec<f64> = (0..n).map(|_| uniform(&mut rng, -1.0, 1.0)).collect();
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
                    (a.data[k] - f.data[k]).abs() <= 1e-7 * s,
                    "{what}[{k}]: {} vs {}",
                    a.data[k],
                    f.data[k]
                );
            }
        }
    }
}
