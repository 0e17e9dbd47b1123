//! Single-DOF nonlinear spur gear pair (Kahraman & Singh, *J. Sound Vib.* 142
//! (1990) 49–75; Blankenship & Kahraman 1995), the first model on the core.
//!
//! Coordinate: the mesh deflection `q = r_b1 θ_1 − r_b2 θ_2 − e(t)` along the
//! line of action [m] (the dynamic transmission error relative to the static
//! one). With `x = r_b1 θ_1 − r_b2 θ_2` the equation of motion of the
//! semi-definite pair reduces to
//! ```text
//! m_e q'' + f_c(q) c q' + k(ψ) g(q) = F_m + F_a cos(Ω_T t) − m_e ë(t)
//! m_e = I_1 I_2 / (I_1 r_b2² + I_2 r_b1²)          equivalent mass [kg]
//! F_m = T_1 / r_b1,  F_a = T_a / r_b1              mean and fluctuating load [N]
//! ψ = ω_m t,  ω_m = z_1 Ω_1                        mesh phase, mesh frequency [rad/s]
//! e(t) = e sin(ω_m t + φ_e)                        static transmission error [m]
//! g(q)  = backlash dead zone (seed 001 Eq. 6),  f_c = switching damping (seed 000 Eq. 5)
//! c = 2 ζ sqrt(k_m m_e)                            (seed 001 Eq. 8)
//! ```
//! Dimensionless form (`τ = ω_n t`, `ω_n = sqrt(k_m/m_e)`, `x̄ = q/b`):
//! ```text
//! x̄'' + 2ζ f_c x̄' + (1 + κ k̃(Ω τ)) ḡ(x̄) = F̄_m + F̄_a cos(Ω_T/ω_n τ) + ē Ω² sin(Ω τ + φ_e)
//! Ω = ω_m/ω_n,  F̄ = F/(k_m b),  ē = e/b,  ḡ = dead zone with half clearance 1
//! ```
//! where `k(ψ) = k_m (1 + κ k̃(ψ))`. For a zero backlash the dimensionless
//! scale is the static deflection `F_m/k_m` instead of `b`.
pub mod analysis;
pub mod assemble;
mod params;
mod sweep;

pub use params::{SpurPairParams, StiffnessShape};
pub use sweep::{
    frequency_sweep, jumps, Jump, SweepDirection, SweepPoint, SweepResult, SweepSettings,
    JUMP_THRESHOLD,
};

use crate::element::{Backlash, HarmonicError, MeshStiffness, SwitchingDamping};
use crate::system::{DenseMatrix, Linearisation, StructuralSystem};
use crate::Result;

/// The dimensional spur-pair model, built from validated [`SpurPairParams`].
#[derive(Debug, Clone, PartialEq)]
pub struct SpurPair {
    /// The parameters it was built from.
    pub params: SpurPairParams,
    /// Equivalent mass `m_e` [kg].
    pub equivalent_mass: f64,
    /// Mesh damping `c` [N·s/m].
    pub damping: f64,
    /// Mean load `F_m` [N].
    pub mean_force: f64,
    /// Fluctuating load amplitude `F_a` [N].
    pub fluctuating_force: f64,
    /// Mesh frequency `ω_m` [rad/s].
    pub mesh_frequency: f64,
    /// Time-varying mesh stiffness `k(ψ)`.
    pub stiffness: MeshStiffness,
    /// Dead zone.
    pub backlash: Backlash,
    /// Damping switch.
    pub switching: SwitchingDamping,
    /// Static transmission error.
    pub error: HarmonicError,
    /// `cos φ_e` of the error phase (precomputed).
    error_phase_cos: f64,
    /// `sin φ_e`.
    error_phase_sin: f64,
}

/// Output names of [`SpurPair`], in order.
pub const OUTPUTS: [&str; 6] = [
    "dte",
    "dte_velocity",
    "dte_acceleration",
    "mesh_force",
    "mesh_stiffness",
    "contact",
];

impl SpurPair {
    /// Builds the model; fails with the field, value, unit and range of the
    /// first invalid parameter.
    pub fn new(params: SpurPairParams) -> Result<Self> {
        params.validate()?;
        let p = &params;
        let equivalent_mass = crate::element::equivalent_mass_torsional(
            p.pinion_inertia,
            p.pinion_base_radius,
            p.gear_inertia,
            p.gear_base_radius,
        );
        let stiffness = p.mesh_stiffness()?;
        let damping = 2.0 * p.damping_ratio * (stiffness.mean() * equivalent_mass).sqrt();
        let mesh_frequency = p.pinion_teeth as f64 * p.pinion_speed;
        let backlash = Backlash::new(p.half_backlash)?;
        Ok(SpurPair {
            equivalent_mass,
            damping,
            mean_force: p.pinion_torque / p.pinion_base_radius,
            fluctuating_force: p.fluctuating_torque / p.pinion_base_radius,
            mesh_frequency,
            stiffness,
            backlash,
            switching: SwitchingDamping {
                backlash,
                enabled: p.switching_damping,
            },
            error: HarmonicError {
                amplitude: p.transmission_error,
                frequency: mesh_frequency,
                phase: p.transmission_error_phase,
            },
            error_phase_cos: p.transmission_error_phase.cos(),
            error_phase_sin: p.transmission_error_phase.sin(),
            params,
        })
    }

    /// Natural frequency at mean stiffness `ω_n = sqrt(k_m/m_e)` [rad/s].
    pub fn natural_frequency(&self) -> f64 {
        (self.stiffness.mean() / self.equivalent_mass).sqrt()
    }

    /// Static deflection under the mean load, in contact: `F_m/k_m + sign(F_m) b` [m].
    pub fn static_deflection(&self) -> f64 {
        let f = self.mean_force;
        f / self.stiffness.mean() + f.signum() * self.backlash.half_clearance
    }

    /// Mesh stiffness `k(ω_m t)` [N/m].
    #[inline]
    pub fn mesh_stiffness_at(&self, t: f64) -> f64 {
        self.stiffness.at_phase(self.mesh_frequency * t)
    }

    /// Elastic plus damping mesh force `k g(q) + f_c c q'` [N].
    #[inline]
    pub fn mesh_force(&self, t: f64, q: f64, v: f64) -> f64 {
        self.mesh_stiffness_at(t) * self.backlash.deflection(q)
            + self.switching.force(self.damping, q, v)
    }

    /// External load along the line of action, `F_m + F_a cos(Ω_T t) − m_e ë(t)` [N].
    #[inline]
    pub fn excitation(&self, t: f64) -> f64 {
        self.mean_force + self.fluctuating_force * (self.params.fluctuating_frequency * t).cos()
            - self.equivalent_mass * self.error.acceleration(t)
    }

    /// The whole generalised force `F_m + F_a cos(Ω_T t) − m_e ë − k(ψ) g(q) − f_c c q'`
    /// [N] with one `sin_cos` of the mesh phase `ψ = ω_m t` shared by the
    /// stiffness law and the transmission error (`sin(ψ + φ) = sin ψ cos φ +
    /// cos ψ sin φ`), and the fluctuating load's cosine only when `F_a ≠ 0`:
    /// the right-hand side at the cost of one trigonometric call.
    #[inline]
    pub fn force_at(&self, t: f64, q: f64, v: f64) -> f64 {
        self.force_with_terms(&self.force_terms(t), q, v)
    }

    /// The time terms of [`force_at`](Self::force_at) at `t`: the external
    /// load `F_m + F_a cos(Ω_T t) − m_e ë(t)` [N] and the stiffness `k(ψ)`
    /// [N/m], from one `sin_cos` of `ψ = ω_m t` (the layout of
    /// [`crate::system::TimeTerms`] for this model: `[load, k, 0, 0]`).
    #[inline(always)]
    pub fn force_terms(&self, t: f64) -> crate::system::TimeTerms {
        let psi = self.mesh_frequency * t;
        let (s, c) = crate::element::sin_cos(psi);
        let k = self.stiffness.at_phase_cos(psi, c);
        let e = &self.error;
        let sin_e = s * self.error_phase_cos + c * self.error_phase_sin;
        let error_acceleration = -e.amplitude * e.frequency * e.frequency * sin_e;
        let fluctuating = if self.fluctuating_force != 0.0 {
            self.fluctuating_force * (self.params.fluctuating_frequency * t).cos()
        } else {
            0.0
        };
        let load = self.mean_force + fluctuating - self.equivalent_mass * error_acceleration;
        [load, k, 0.0, 0.0]
    }

    /// [`force_at`](Self::force_at) from its time terms
    /// ([`force_terms`](Self::force_terms)): `load − (k g(q) + f_c c q')` [N].
    #[inline]
    pub fn force_with_terms(&self, terms: &crate::system::TimeTerms, q: f64, v: f64) -> f64 {
        let [load, k, _, _] = *terms;
        load - (k * self.backlash.deflection(q) + self.switching.force(self.damping, q, v))
    }

    /// The equivalent dimensionless model.
    pub fn dimensionless(&self) -> SpurPairDimensionless {
        let km = self.stiffness.mean();
        let wn = self.natural_frequency();
        let length = self.length_scale();
        SpurPairDimensionless {
            damping_ratio: self.params.damping_ratio,
            stiffness: self.stiffness.clone(),
            mean_stiffness: km,
            frequency_ratio: self.mesh_frequency / wn,
            mean_force: self.mean_force / (km * length),
            fluctuating_force: self.fluctuating_force / (km * length),
            fluctuating_frequency_ratio: self.params.fluctuating_frequency / wn,
            error_amplitude: self.error.amplitude / length,
            error_phase: self.error.phase,
            backlash: Backlash {
                half_clearance: self.backlash.half_clearance / length,
            },
            switching_damping: self.switching.enabled,
        }
    }

    /// Length scale of the dimensionless form: `b`, or `F_m/k_m` without backlash [m].
    pub fn length_scale(&self) -> f64 {
        if self.backlash.half_clearance > 0.0 {
            self.backlash.half_clearance
        } else {
            (self.mean_force / self.stiffness.mean()).abs().max(1e-12)
        }
    }
}

impl StructuralSystem for SpurPair {
    fn dofs(&self) -> usize {
        1
    }
    fn dof_name(&self, _i: usize) -> String {
        "dte".into()
    }
    fn mass_matrix(&self) -> DenseMatrix {
        DenseMatrix::from_diagonal(&[self.equivalent_mass])
    }
    #[inline]
    fn force(&self, t: f64, q: &[f64], v: &[f64], force: &mut [f64]) {
        force[0] = self.force_at(t, q[0], v[0]);
    }
    #[inline]
    fn time_terms(&self, t: f64) -> crate::system::TimeTerms {
        self.force_terms(t)
    }
    #[inline]
    fn force_with(
        &self,
        _t: f64,
        terms: &crate::system::TimeTerms,
        q: &[f64],
        v: &[f64],
        force: &mut [f64],
    ) {
        force[0] = self.force_with_terms(terms, q[0], v[0]);
    }
    fn tangent(
        &self,
        t: f64,
        q: &[f64],
        v: &[f64],
        dq: &mut DenseMatrix,
        dv: &mut DenseMatrix,
    ) -> bool {
        dq[(0, 0)] = -self.mesh_stiffness_at(t) * self.backlash.slope(q[0]);
        dv[(0, 0)] = -self.damping * self.switching.factor(q[0]);
        let _ = v;
        true
    }
    fn linearise(&self) -> Linearisation {
        Linearisation {
            mass: self.mass_matrix(),
            damping: DenseMatrix::from_diagonal(&[self.damping]),
            stiffness: DenseMatrix::from_diagonal(&[self.stiffness.mean()]),
        }
    }
    fn switching_count(&self) -> usize {
        if self.backlash.half_clearance > 0.0 {
            2
        } else {
            0
        }
    }
    fn switching_functions(&self, _t: f64, q: &[f64], _v: &[f64], g: &mut [f64]) {
        g.copy_from_slice(&self.backlash.switching(q[0]));
    }
    fn output_names(&self) -> Vec<String> {
        OUTPUTS.iter().map(|s| s.to_string()).collect()
    }
    fn outputs(&self, t: f64, q: &[f64], v: &[f64], a: &[f64], out: &mut [f64]) {
        out[0] = q[0];
        out[1] = v[0];
        out[2] = a[0];
        out[3] = self.mesh_force(t, q[0], v[0]);
        out[4] = self.mesh_stiffness_at(t);
        out[5] = if q[0] > self.backlash.half_clearance {
            1.0
        } else if q[0] < -self.backlash.half_clearance {
            -1.0
        } else {
            0.0
        };
    }
}

/// The dimensionless spur pair (time `τ = ω_n t`, displacement `x̄ = q / b`).
#[derive(Debug, Clone, PartialEq)]
pub struct SpurPairDimensionless {
    /// `ζ` [-].
    pub damping_ratio: f64,
    /// Dimensional stiffness law; normalised by `mean_stiffness`.
    pub stiffness: MeshStiffness,
    /// `k_m` [N/m], the normalisation of `stiffness`.
    pub mean_stiffness: f64,
    /// `Ω = ω_m / ω_n` [-].
    pub frequency_ratio: f64,
    /// `F̄_m` [-].
    pub mean_force: f64,
    /// `F̄_a` [-].
    pub fluctuating_force: f64,
    /// `Ω_T / ω_n` [-].
    pub fluctuating_frequency_ratio: f64,
    /// `ē` [-].
    pub error_amplitude: f64,
    /// `φ_e` [rad].
    pub error_phase: f64,
    /// Dead zone in units of the length scale (half clearance 1, or 0).
    pub backlash: Backlash,
    /// Switching damping on.
    pub switching_damping: bool,
}

impl SpurPairDimensionless {
    /// Normalised stiffness `k(Ω τ)/k_m`.
    #[inline]
    pub fn stiffness_ratio(&self, tau: f64) -> f64 {
        self.stiffness.at_phase(self.frequency_ratio * tau) / self.mean_stiffness
    }
}

impl crate::system::OdeSystem for SpurPairDimensionless {
    fn dimension(&self) -> usize {
        2
    }
    /// One `sin_cos` of `Ω τ` per evaluation, shared by the stiffness law and
    /// the error (`sin(Ω τ + φ_e) = sin Ω τ cos φ_e + cos Ω τ sin φ_e`); the
    /// fluctuating load's cosine only when `F̄_a ≠ 0`.
    #[inline]
    fn rhs(&self, tau: f64, x: &[f64], d: &mut [f64]) {
        self.rhs_with(tau, &self.time_terms(tau), x, d)
    }
    /// `[F̄_m + F̄_a cos(Ω_T/ω_n τ) + ē Ω² sin(Ω τ + φ_e), k(Ω τ)/k_m, 0, 0]`:
    /// everything in `f` that depends on `τ` alone, from one `sin_cos`.
    #[inline(always)]
    fn time_terms(&self, tau: f64) -> crate::system::TimeTerms {
        let w = self.frequency_ratio;
        let psi = w * tau;
        let (s, c) = crate::element::sin_cos(psi);
        let (sin_phi, cos_phi) = if self.error_phase == 0.0 {
            (0.0, 1.0)
        } else {
            self.error_phase.sin_cos()
        };
        let fluctuating = if self.fluctuating_force != 0.0 {
            self.fluctuating_force * (self.fluctuating_frequency_ratio * tau).cos()
        } else {
            0.0
        };
        let load = self.mean_force
            + fluctuating
            + self.error_amplitude * w * w * (s * cos_phi + c * sin_phi);
        let stiffness = self.stiffness.at_phase_cos(psi, c) / self.mean_stiffness;
        [load, stiffness, 0.0, 0.0]
    }
    /// `x̄'' = load − 2ζ f_c x̄' − k̄ ḡ(x̄)` from the time terms.
    #[inline]
    fn rhs_with(&self, _tau: f64, terms: &crate::system::TimeTerms, x: &[f64], d: &mut [f64]) {
        let [load, stiffness, _, _] = *terms;
        let (x0, x1) = (x[0], x[1]);
        let damp = if !self.switching_damping || x0.abs() >= self.backlash.half_clearance {
            1.0
        } else {
            0.0
        };
        d[0] = x1;
        d[1] =
            load - 2.0 * self.damping_ratio * damp * x1 - stiffness * self.backlash.deflection(x0);
    }
    fn state_name(&self, i: usize) -> String {
        ["x", "dx"][i].into()
    }
    fn switching_count(&self) -> usize {
        if self.backlash.half_clearance > 0.0 {
            2
        } else {
            0
        }
    }
    #[inline]
    fn switching_functions(&self, _t: f64, x: &[f64], g: &mut [f64]) {
        g.copy_from_slice(&self.backlash.switching(x[0]));
    }
}

#[cfg(test)]
mod tests;
