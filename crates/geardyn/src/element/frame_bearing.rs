use super::spring::non_negative;
use crate::system::assembly::{
    Context, Coordinates, DofId, ForceElement, Forces, Jacobian, LinearStamp, PhaseId,
};
use crate::Result;

/// An isotropic bearing between a body measured in a rotating frame (the
/// carrier frame of a planetary model, Lin & Parker 1999) and a body measured
/// in the fixed frame (a housing's bearing seat):
/// ```text
/// R(ψ) = [cos ψ  −sin ψ; sin ψ  cos ψ]      rotating-frame components → fixed-frame components
/// δ  = q_a − R(ψ)ᵀ q_b                       deflection in the rotating frame [m]
/// δ̇  = q̇_a − R(ψ)ᵀ q̇_b                      relative velocity (the frame-rate term −Ṙᵀ q_b is
///                                           neglected, as the carrier-frame model neglects its own)
/// f  = k δ + c δ̇                             force of a on b, rotating-frame components [N]
/// F_a = −f,   F_b = R(ψ) f                   generalised forces
/// ψ(t) = the frame angle, a shared phase ρ θ_ref(t) + φ_0 (the carrier angle); none: R = I
/// ```
/// `q_a = (x_a, y_a)` are two translations of body `a` along the rotating
/// frame's axes, `q_b = (x_b, y_b)` two translations of body `b` along the
/// fixed axes that coincide with them at `ψ = 0`. The stiffness matrix is
/// symmetric, `k [I, −Rᵀ; −R, I]`, and stores `½ k |δ|²`. Without a phase the
/// element is linear and time-invariant and is stamped once.
///
/// | symbol | field | unit | range |
/// |---|---|---|---|
/// | `k` | `stiffness` | N/m | `≥ 0` |
/// | `c` | `damping` | N·s/m | `≥ 0` |
/// | `ψ` | `phase` | rad | a phase of the assembly (or none) |
///
/// Validity: small displacements; frame terms of the relative velocity
/// neglected (`|Ω q_b| ≪ |q̇|`: at the seed 001 reducer's carrier speeds,
/// Ω ≤ 26 rad/s against vibration at ≥ 10³ rad/s). Source: the carrier-frame
/// coordinates of Lin & Parker (1999) rotated into the fixed frame, as the
/// planetary model's housing sensor does (`docs/models/planetary.md`).
///
/// Outputs: `force_x`, `force_y` (components of `f` in the rotating frame)
/// and `fixed_force_x`, `fixed_force_y` (the force on `b`, `R f`) [N].
#[derive(Debug, Clone, PartialEq)]
pub struct FrameBearing {
    dofs: [DofId; 4],
    phase: [PhaseId; 1],
    has_phase: bool,
    /// `k` [N/m].
    pub stiffness: f64,
    /// `c` [N·s/m].
    pub damping: f64,
}

impl FrameBearing {
    /// A bearing of `a = (x_a, y_a)` (rotating frame of angle `phase`; `None`:
    /// fixed) on `b = (x_b, y_b)` (fixed frame) [N/m, N·s/m].
    pub fn new(
        a: [DofId; 2],
        b: [DofId; 2],
        phase: Option<PhaseId>,
        stiffness: f64,
        damping: f64,
    ) -> Result<Self> {
        non_negative("frame bearing stiffness", stiffness, "N/m")?;
        non_negative("frame bearing damping", damping, "N·s/m")?;
        let all = [a[0], a[1], b[0], b[1]];
        for (i, d) in all.iter().enumerate() {
            if all[..i].contains(d) {
                return Err(crate::Error::mechanism(format!(
                    "frame bearing: coordinate {d:?} given twice (a and b need four distinct coordinates)"
                )));
            }
        }
        Ok(FrameBearing {
            dofs: all,
            phase: [phase.unwrap_or(PhaseId(0))],
            has_phase: phase.is_some(),
            stiffness,
            damping,
        })
    }

    /// `(sin ψ, cos ψ)` of the frame at this evaluation.
    #[inline]
    fn rotation(&self, ctx: &Context, q: &Coordinates, v: &Coordinates) -> (f64, f64) {
        if self.has_phase {
            let p = ctx.phase(self.phase[0], q, v);
            (p.sin, p.cos)
        } else {
            (0.0, 1.0)
        }
    }

    /// `f = k δ + c δ̇` in rotating-frame components [N], and `(sin ψ, cos ψ)`.
    #[inline]
    fn force_vector(
        &self,
        ctx: &Context,
        q: &Coordinates,
        v: &Coordinates,
    ) -> ([f64; 2], (f64, f64)) {
        let (s, c) = self.rotation(ctx, q, v);
        let d = self.dofs;
        // Rᵀ q_b = (c x_b + s y_b, −s x_b + c y_b)
        let rel = |x: &Coordinates| {
            let (xb, yb) = (x.get(d[2]), x.get(d[3]));
            [
                x.get(d[0]) - (c * xb + s * yb),
                x.get(d[1]) - (-s * xb + c * yb),
            ]
        };
        let (dq, dv) = (rel(q), rel(v));
        (
            [
                self.stiffness * dq[0] + self.damping * dv[0],
                self.stiffness * dq[1] + self.damping * dv[1],
            ],
            (s, c),
        )
    }

    /// `∂δ/∂q` rows: `[I, −Rᵀ]`, as 2 × 4 over `(x_a, y_a, x_b, y_b)`.
    fn direction(s: f64, c: f64) -> [[f64; 4]; 2] {
        [[1.0, 0.0, -c, -s], [0.0, 1.0, s, -c]]
    }
}

impl ForceElement for FrameBearing {
    fn kind(&self) -> &'static str {
        "frame-bearing"
    }
    fn dofs(&self) -> &[DofId] {
        &self.dofs
    }
    fn phases(&self) -> &[PhaseId] {
        if self.has_phase {
            &self.phase
        } else {
            &[]
        }
    }
    fn add_force(&self, ctx: &Context, q: &Coordinates, v: &Coordinates, f: &mut Forces) {
        let (force, (s, c)) = self.force_vector(ctx, q, v);
        let d = self.dofs;
        f.sub(d[0], force[0]);
        f.sub(d[1], force[1]);
        // R f = (c f_x − s f_y, s f_x + c f_y)
        f.add(d[2], c * force[0] - s * force[1]);
        f.add(d[3], s * force[0] + c * force[1]);
    }
    fn add_jacobian(
        &self,
        ctx: &Context,
        q: &Coordinates,
        v: &Coordinates,
        jac: &mut Jacobian,
    ) -> bool {
        let (s, c) = self.rotation(ctx, q, v);
        let a = Self::direction(s, c);
        // ∂F/∂q = −k aᵀ a (F = −aᵀ f with f = k a q + c a q̇)
        for i in 0..4 {
            for j in 0..4 {
                let g = a[0][i] * a[0][j] + a[1][i] * a[1][j];
                if g != 0.0 {
                    if self.stiffness != 0.0 {
                        jac.add_dq(self.dofs[i], self.dofs[j], -self.stiffness * g);
                    }
                    if self.damping != 0.0 {
                        jac.add_dv(self.dofs[i], self.dofs[j], -self.damping * g);
                    }
                }
            }
        }
        true
    }
    fn stamp_linear(&self, stamp: &mut dyn LinearStamp) -> bool {
        if self.has_phase {
            return false;
        }
        let a = Self::direction(0.0, 1.0);
        for i in 0..4 {
            for j in 0..4 {
                let g = a[0][i] * a[0][j] + a[1][i] * a[1][j];
                stamp.stiffness(self.dofs[i], self.dofs[j], self.stiffness * g);
                stamp.damping(self.dofs[i], self.dofs[j], self.damping * g);
            }
        }
        true
    }
    fn output_names(&self) -> &'static [&'static str] {
        &["force_x", "force_y", "fixed_force_x", "fixed_force_y"]
    }
    fn output(&self, ctx: &Context, q: &Coordinates, v: &Coordinates, channel: usize) -> f64 {
        let (f, (s, c)) = self.force_vector(ctx, q, v);
        match channel {
            0 => f[0],
            1 => f[1],
            2 => c * f[0] - s * f[1],
            3 => s * f[0] + c * f[1],
            _ => 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::element::{Bearing, BearingLaw};
    use crate::system::assembly::{Assembly, AssemblyBuilder, Axis, Body, PhaseSource, TimeLaw};
    use crate::system::{DenseMatrix, StructuralSystem};

    /// Body `a` (x, y, rz) in a frame turning at ψ = 0.7 θ_ref + 0.3, θ_ref = 40 t;
    /// body `b` (x, y, rz) fixed; a frame bearing between them and a spring of `b` to ground.
    fn pair(k: f64, c: f64, rotating: bool) -> Assembly {
        let mut b = AssemblyBuilder::new();
        b.set_reference(TimeLaw::Polynomial {
            coefficients: [0.0, 40.0, 0.0],
        })
        .unwrap();
        let a = b.add_body(Body::planar("a", 2.0, 0.1)).unwrap();
        let h = b.add_body(Body::planar("b", 5.0, 0.3)).unwrap();
        let phase = b.add_phase(PhaseSource::nominal(0.7, 0.3)).unwrap();
        let d = |b: &AssemblyBuilder, id, ax| b.dof(id, ax).unwrap();
        let e = FrameBearing::new(
            [d(&b, a, Axis::X), d(&b, a, Axis::Y)],
            [d(&b, h, Axis::X), d(&b, h, Axis::Y)],
            rotating.then_some(phase),
            k,
            c,
        )
        .unwrap();
        b.add_element("bearing", e).unwrap();
        b.add_element(
            "ground",
            Bearing::new(
                b.body_dofs(h).unwrap(),
                None,
                [0.0; 2],
                BearingLaw::radial(3e6, 0.0),
            )
            .unwrap(),
        )
        .unwrap();
        b.build().unwrap()
    }

    #[test]
    fn analytic_tangent_equals_central_differences_of_the_force() {
        let asm = pair(2e7, 300.0, true);
        let n = asm.dofs();
        let q = [1e-4, -2e-4, 0.0, 3e-5, 7e-5, 0.0];
        let v = [0.02, -0.01, 0.0, 0.03, 0.05, 0.0];
        let t = 0.013;
        let (mut dq, mut dv) = (DenseMatrix::zeros(n, n), DenseMatrix::zeros(n, n));
        assert!(asm.tangent(t, &q, &v, &mut dq, &mut dv));
        let (mut fp, mut fm) = (vec![0.0; n], vec![0.0; n]);
        for j in 0..n {
            for (velocity, m) in [(false, &dq), (true, &dv)] {
                let h = 1e-7;
                let (mut qp, mut vp) = (q, v);
                let (mut qm, mut vm) = (q, v);
                if velocity {
                    vp[j] += h;
                    vm[j] -= h;
                } else {
                    qp[j] += h;
                    qm[j] -= h;
                }
                asm.force(t, &qp, &vp, &mut fp);
                asm.force(t, &qm, &vm, &mut fm);
                for i in 0..n {
                    let fd = (fp[i] - fm[i]) / (2.0 * h);
                    let scale = 2e7_f64.max(1.0);
                    assert!(
                        (fd - m[(i, j)]).abs() <= 1e-7 * scale,
                        "∂F{i}/∂{}{j}: {} vs {fd}",
                        if velocity { "v" } else { "q" },
                        m[(i, j)]
                    );
                }
            }
        }
        // Symmetric stiffness k [I, −Rᵀ; −R, I] (with the ground spring on b).
        assert!(dq.asymmetry() < 1e-15, "{}", dq.asymmetry());
    }

    #[test]
    fn a_rigid_joint_motion_loads_nothing_and_forces_balance() {
        // q_a = Rᵀ q_b (a moves with b, seen from the rotating frame): δ = 0, no force.
        let asm = pair(2e7, 0.0, true);
        let t = 0.021;
        let psi = 0.7 * 40.0 * t + 0.3;
        let (s, c) = f64::sin_cos(psi);
        let (xb, yb) = (3e-5, -4e-5);
        let q = [c * xb + s * yb, -s * xb + c * yb, 0.0, xb, yb, 0.0];
        let mut f = vec![0.0; 6];
        asm.force(t, &q, &[0.0; 6], &mut f);
        // Only the ground spring of b acts: −3e6 (x_b, y_b).
        assert!(f[0].abs() < 1e-9 && f[1].abs() < 1e-9, "{f:?}");
        assert!((f[3] + 3e6 * xb).abs() < 1e-9 && (f[4] + 3e6 * yb).abs() < 1e-9);
        // A deflection: the force on b is R f, of the same magnitude as on a.
        let q = [1e-5, 2e-5, 0.0, 0.0, 0.0, 0.0];
        asm.force(t, &q, &[0.0; 6], &mut f);
        let fa = (f[0] * f[0] + f[1] * f[1]).sqrt();
        let fb = (f[3] * f[3] + f[4] * f[4]).sqrt();
        assert!((fa - 2e7 * 5e-10_f64.sqrt()).abs() < 1e-9 * fa);
        assert!((fa - fb).abs() < 1e-12 * fa);
        // R(−f_a) is the force on b: f_b = R f with f = −F_a.
        let fbx = -(c * f[0] - s * f[1]);
        let fby = -(s * f[0] + c * f[1]);
        assert!((fbx - f[3]).abs() < 1e-9 && (fby - f[4]).abs() < 1e-9);
    }

    #[test]
    fn without_a_phase_it_is_the_isotropic_bearing_and_is_stamped() {
        let fixed = pair(2e7, 300.0, false);
        let mut b = AssemblyBuilder::new();
        let a = b.add_body(Body::planar("a", 2.0, 0.1)).unwrap();
        let h = b.add_body(Body::planar("b", 5.0, 0.3)).unwrap();
        b.add_element(
            "bearing",
            Bearing::new(
                b.body_dofs(a).unwrap(),
                Some(b.body_dofs(h).unwrap()),
                [0.0; 2],
                BearingLaw::radial(2e7, 300.0),
            )
            .unwrap(),
        )
        .unwrap();
        b.add_element(
            "ground",
            Bearing::new(
                b.body_dofs(h).unwrap(),
                None,
                [0.0; 2],
                BearingLaw::radial(3e6, 0.0),
            )
            .unwrap(),
        )
        .unwrap();
        let reference = b.build().unwrap();
        let (l1, l2) = (fixed.linearise(), reference.linearise());
        assert_eq!(l1.stiffness, l2.stiffness);
        assert_eq!(l1.damping, l2.damping);
    }
}
