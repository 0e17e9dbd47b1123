//! The spur pair built on the assembly: two torsional gears and one mesh.
//!
//! ```text
//! bodies   pinion θ_1 (I_1), gear θ_2 (I_2)            θ_2 positive in the gear's driven sense
//! mesh     δ = r_b1 θ_1 − r_b2 θ_2 − e(t),  F = k(ψ) g(δ) + f(δ) c δ̇,   ψ = ω_m t
//! loads    T_1(t) = T_m + T_a cos(Ω_T t) on the pinion,  −T_1(t) r_b2/r_b1 on the gear
//! ```
//! The hand-written model's coordinate is the DTE `q = r_b1 θ_1 − r_b2 θ_2 − e(t)`;
//! with the gear loaded in proportion (`T_2 = T_1 r_b2 / r_b1`, the reduction the
//! single-DOF model makes) its equation is exactly
//! `m_e q'' = F_m + F_a cos(Ω_T t) − m_e ë − F` of the two-DOF assembly, because
//! `1/m_e = r_b1²/I_1 + r_b2²/I_2`. The reference angle is the mesh phase
//! `θ_ref = ω_m t` (rate 1), so `k(ψ)` is evaluated at the same phase as
//! [`SpurPair::mesh_stiffness_at`], and the transmission error
//! `e sin(ψ + φ_e)` is a rotation of the phase's sine and cosine (no second
//! `sin_cos`); it differs from the model's `e sin(ω_m t + φ_e)` by the
//! round-off of the summed phase argument, `≈ 1e-16 |ω_m t|` relative.
use super::SpurPair;
use crate::element::{AppliedLoad, GearMesh, MeshError, MeshLaw};
use crate::system::assembly::{
    Assembly, AssemblyBuilder, Axis, Body, Coupling, DofId, ElementId, PhaseSource, TimeLaw,
};
use crate::Result;
use std::f64::consts::{FRAC_PI_2, TAU};

/// The assembled spur pair and its handles.
#[derive(Debug, Clone)]
pub struct AssembledSpurPair {
    /// The assembly (coordinates `pinion.rz`, `gear.rz` [rad]).
    pub assembly: Assembly,
    /// `θ_1`.
    pub pinion: DofId,
    /// `θ_2`.
    pub gear: DofId,
    /// The mesh element (outputs `force`, `deflection`, …).
    pub mesh: ElementId,
}

/// Builds the two-DOF assembly of `model`.
pub fn assemble(model: &SpurPair) -> Result<AssembledSpurPair> {
    let p = &model.params;
    let mut b = AssemblyBuilder::new();
    b.set_reference(TimeLaw::constant_speed(model.mesh_frequency))?;
    let pinion = b.add_body(Body::torsional("pinion", p.pinion_inertia))?;
    let gear = b.add_body(Body::torsional("gear", p.gear_inertia))?;
    let (t1, t2) = (b.dof(pinion, Axis::RotZ)?, b.dof(gear, Axis::RotZ)?);
    let phase = b.add_phase(PhaseSource::nominal(1.0, 0.0))?;
    let mut law = MeshLaw::new(model.stiffness.clone(), model.damping, 0.0, false)?
        .with_phase(phase, 0.0)?
        .with_error(MeshError::Phase {
            amplitude: model.error.amplitude,
            phase: model.error.phase,
        })?;
    law.backlash = model.backlash;
    law.switching = model.switching;
    let coupling = Coupling::new(&[(t1, p.pinion_base_radius), (t2, -p.gear_base_radius)])?;
    let mesh = b.add_element("mesh", GearMesh::from_coupling(coupling, law)?)?;
    let torque = |scale: f64| TimeLaw::Harmonic {
        offset: scale * p.pinion_torque,
        amplitude: scale * p.fluctuating_torque,
        frequency_hz: p.fluctuating_frequency / TAU,
        phase: FRAC_PI_2,
    };
    let ratio = p.gear_base_radius / p.pinion_base_radius;
    b.add_element("pinion_torque", AppliedLoad::new(t1, torque(1.0))?)?;
    b.add_element("gear_torque", AppliedLoad::new(t2, torque(-ratio))?)?;
    for (name, element) in [("mesh_force", "force"), ("dte", "deflection")] {
        let spec = b.element_output(mesh, element)?;
        b.add_output(name, spec)?;
    }
    Ok(AssembledSpurPair {
        assembly: b.build()?,
        pinion: t1,
        gear: t2,
        mesh,
    })
}

impl AssembledSpurPair {
    /// Rotations `(θ, θ̇)` of both gears with DTE `(q, q')` at `t` and the
    /// gear at `(θ_2, θ̇_2)`: `θ_1 = (q + e(t) + r_b2 θ_2)/r_b1` [rad, rad/s].
    pub fn state_from_dte(
        model: &SpurPair,
        t: f64,
        dte: (f64, f64),
        gear: (f64, f64),
    ) -> ([f64; 2], [f64; 2]) {
        let p = &model.params;
        let e = model.error.value(t);
        let de = model.error.rate(t);
        let th1 = (dte.0 + e + p.gear_base_radius * gear.0) / p.pinion_base_radius;
        let w1 = (dte.1 + de + p.gear_base_radius * gear.1) / p.pinion_base_radius;
        ([th1, gear.0], [w1, gear.1])
    }

    /// DTE acceleration `q'' = r_b1 θ̈_1 − r_b2 θ̈_2 − ë(t)` [m/s²] from the
    /// rotations' accelerations.
    pub fn dte_acceleration(model: &SpurPair, t: f64, a: &[f64]) -> f64 {
        let p = &model.params;
        p.pinion_base_radius * a[0] - p.gear_base_radius * a[1] - model.error.acceleration(t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::spur_pair::{SpurPairParams, StiffnessShape};
    use crate::system::StructuralSystem;
    use rand_chacha::ChaCha8Rng;
    use rand_core::{Rng, SeedableRng};

    fn uniform(rng: &mut ChaCha8Rng, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A random valid parameter set around the example.
    fn random_params(rng: &mut ChaCha8Rng) -> SpurPairParams {
        let e = SpurPairParams::example();
        let scale = |rng: &mut ChaCha8Rng, x: f64| x * uniform(rng, 0.5, 2.0);
        let shape = if rng.next_u64().is_multiple_of(2) {
            StiffnessShape::Harmonic
        } else {
            StiffnessShape::Rectangular
        };
        let mean = scale(rng, e.mesh_stiffness_mean);
        SpurPairParams {
            pinion_teeth: 15 + (rng.next_u64() % 30) as u32,
            gear_teeth: 15 + (rng.next_u64() % 60) as u32,
            pinion_inertia: scale(rng, e.pinion_inertia),
            gear_inertia: scale(rng, e.gear_inertia),
            pinion_base_radius: scale(rng, e.pinion_base_radius),
            gear_base_radius: scale(rng, e.gear_base_radius),
            mesh_stiffness_mean: mean,
            mesh_stiffness_amplitude: uniform(rng, 0.0, 0.2) * mean,
            stiffness_shape: shape,
            contact_ratio: uniform(rng, 1.1, 1.9),
            damping_ratio: uniform(rng, 0.0, 0.2),
            switching_damping: rng.next_u64().is_multiple_of(2),
            half_backlash: uniform(rng, 0.0, 30e-6),
            transmission_error: uniform(rng, 0.0, 5e-6),
            transmission_error_phase: uniform(rng, -3.0, 3.0),
            pinion_torque: uniform(rng, -50.0, 50.0),
            fluctuating_torque: uniform(rng, 0.0, 20.0),
            fluctuating_frequency: uniform(rng, 0.0, 5e3),
            pinion_speed: scale(rng, e.pinion_speed),
            stiffness_table: Vec::new(),
        }
    }

    #[test]
    fn rhs_equals_the_hand_written_model_on_random_states_and_parameters() {
        // The hand-written single-DOF equation (SpurPair::force) against the
        // assembly mapped to the DTE coordinate, 1e-12 relative to the largest
        // term |F_m| + |F| + m_e |ë| of the equation (over m_e).
        let mut rng = ChaCha8Rng::seed_from_u64(20260611);
        let mut worst = 0.0_f64;
        for _ in 0..200 {
            let model = SpurPair::new(random_params(&mut rng)).unwrap();
            let asm = assemble(&model).unwrap();
            let b = model.backlash.half_clearance.max(1e-6);
            for _ in 0..10 {
                // t ≤ 20 ms keeps the phase ω_m t ≤ 1e3 rad, whose round-off
                // (1e-16 |ω_m t|) bounds how closely two equally correct
                // evaluations of sin(ω_m t + φ_e) can agree.
                let t = uniform(&mut rng, 0.0, 0.02);
                let q = uniform(&mut rng, -4.0 * b, 4.0 * b);
                let v = uniform(&mut rng, -0.05, 0.05);
                let gear = (uniform(&mut rng, -1e-3, 1e-3), uniform(&mut rng, -1.0, 1.0));
                let (th, w) = AssembledSpurPair::state_from_dte(&model, t, (q, v), gear);
                let mut f = [0.0; 2];
                asm.assembly.force(t, &th, &w, &mut f);
                let a = [
                    f[0] / model.params.pinion_inertia,
                    f[1] / model.params.gear_inertia,
                ];
                let assembled = AssembledSpurPair::dte_acceleration(&model, t, &a);
                let mut fh = [0.0];
                model.force(t, &[q], &[v], &mut fh);
                let hand = fh[0] / model.equivalent_mass;
                let scale = (model.mean_force.abs()
                    + model.fluctuating_force.abs()
                    + model.mesh_force(t, q, v).abs()
                    + model.equivalent_mass * model.error.acceleration(t).abs())
                    / model.equivalent_mass;
                let rel = (assembled - hand).abs() / scale;
                worst = worst.max(rel);
                assert!(rel < 1e-12, "{rel:e}: {assembled} vs {hand}");
                // The mesh force and the switching functions agree too, to the
                // round-off of the mapping and of the error's phase argument
                // (ω_m t up to 1e4 rad: 1e-12 rad, times the error amplitude).
                let deflections = b + q.abs() + model.error.amplitude;
                let mut out = [0.0; 2];
                asm.assembly.outputs(t, &th, &w, &[0.0; 2], &mut out);
                let fm = model.mesh_force(t, q, v);
                let force_scale =
                    fm.abs() + model.mean_force.abs() + model.stiffness.mean() * deflections;
                assert!(
                    (out[0] - fm).abs() <= 1e-12 * force_scale,
                    "{} vs {fm}",
                    out[0]
                );
                let mut g = vec![0.0; asm.assembly.switching_count()];
                asm.assembly.switching_functions(t, &th, &w, &mut g);
                let mut gh = vec![0.0; model.switching_count()];
                model.switching_functions(t, &[q], &[v], &mut gh);
                assert_eq!(g.len(), gh.len());
                for (x, y) in g.iter().zip(&gh) {
                    assert!((x - y).abs() <= 1e-12 * deflections, "{x} vs {y}");
                }
            }
        }
        eprintln!("spur pair: worst relative RHS difference {worst:.2e}");
    }
}
