//! Planetary roller screw: the torsional–translational–axial lumped model of
//! seed 002 (screw, carrier, nut with ring gear and `n_r` rollers), generic
//! over the number of rollers.
//!
//! Generalised coordinates, exactly the seed's `q` (Section 1):
//! ```text
//! q = [x_s, y_s, z_s, θ_s, x_p, y_p, θ_p, x_N, y_N, z_N, θ_N,
//!      x_c1, y_c1, z_c1, θ_c1, …, x_cn, y_cn, z_cn, θ_cn]        n = 11 + 4 n_r
//! ```
//! Translations \[m\] in fixed axes; the roller centre `(x_ci, y_ci)` is its
//! absolute position (≈ r_pb (cos φ_i, sin φ_i)), as the seed's spring term
//! `K_cp[x_ci − x_p − r_pb cos φ_i]` shows. Rotations \[rad\] are absolute.
//!
//! Per roller `i` (seed §2, rebuilt; `e_r = (cos φ_i, sin φ_i)`,
//! `e_t = (−sin φ_i, cos φ_i)`, `e_g = (cos Ψ_Ngi, sin Ψ_Ngi)`):
//! ```text
//! φ_i   = 2π(i−1)/n_r + θ_p,   Ψ_Ngi = π/2 + α_0 + φ_i                         (Eqs. 2, 3)
//! δ_sai = z_s + (θ_s − θ_N) L_p/2π − z_ci,   δ_Nai = z_ci − z_N                 (Eq. 9, θ_N added)
//! F_sai = K_sca f(δ_sai, b_s) + C_sca δ̇_sai,   F_Nai = K_Nca f(δ_Nai, b_N) + C_Nca δ̇_Nai
//! F_Rsi = F_sai / (cos(β/2) cos λ_s)
//! v_rel = r_s θ̇_s + ẋ_s·e_t − (Ẋ_ci·e_t − r_c θ̇_ci)                              slip at the screw contact
//! f_Rsi = μ_sc |F_Rsi| tanh(v_rel/v_ε) + c_sc v_rel                            (Coulomb §2.1 + viscous §5.1)
//! F_sdi = f_Rsi cos λ_s + F_Rsi cos(β/2) sin λ_s,   F_sri = |F_sai| tan(β/2)     (Eq. 5)
//! F_Ndi = F_Nai tan λ_N,   F_Nri = |F_Nai| tan(β/2)                              (Eq. 6)
//! u_i   = (x_ci, y_ci) − r_pb e_r                                              roller centre off its pin seat
//! δ_Nci = ((x_N, y_N) − u_i)·e_g + r_Nb θ_N − r_cb θ_ci − r_pb θ_p cos α_0        (Eq. 10)
//! F_Nci = K̃_m(ψ_i) f(δ_Nci, b_g) + C_m δ̇_Nci,   ψ_i = Z_N (θ_p − θ_N) + γ_i      (Eq. 7)
//! ```
//! Equations of motion (seed §3, rebuilt; `d_i = (x_p, y_p) + r_pb e_r − (x_ci, y_ci)`
//! is the pin deflection, `P_i = K_cp d_i + C_cp ḋ_i` the pin force on the roller):
//! ```text
//! nut     m_N ẍ_N + C_N ẋ_N + K_N x_N + C_pN(ẋ_N−ẋ_p) + K_pN(x_N−x_p) = Σ[F_Nri e_r − F_Nci e_g + F_Ndi e_t]
//!         J_N θ̈_N + C_Nd θ̇_N + C_pNd(θ̇_N−θ̇_p) + K_Nd θ_N = −r_Nb Σ F_Nci + r_N Σ F_Ndi + (L_p/2π) Σ F_sai
//!         m_N z̈_N + C_Na ż_N = −F_a + Σ F_Nai
//! screw   m_s ẍ_s + C_s ẋ_s + K_s x_s = −Σ[f_Rsi cos λ_s e_t + F_sri e_r]
//!         m_s z̈_s + C_sa ż_s + K_sa z_s = −Σ F_sai
//!         J_s θ̈_s + C_sd θ̇_s = T_s − r_s Σ F_sdi,   T_s = k_d(ω_s t − θ_s) + c_d(ω_s − θ̇_s)
//! carrier m_p ẍ_p + C_pN(ẋ_p−ẋ_N) + K_pN(x_p−x_N) + Σ P_i = 0
//!         J_p θ̈_p + C_pNd(θ̇_p−θ̇_N) = −r_pb Σ P_i·e_t
//! roller  m_c Ẍ_ci = P_i + F_Nci e_g + (f_Rsi cos λ_s − F_Ndi) e_t + (F_sri − F_Nri) e_r
//!         J_c θ̈_ci = r_cb F_Nci − r_c (f_Rsi cos λ_s + F_Ndi)
//!         m_c z̈_ci = F_sai − F_Nai
//! ```
//! Energy consistency (a choice; see the docs): the helix part
//! `F_sai tan λ_s = F_sai L_p/(2π r_s)` of the seed's `F_sdi` is the generalised
//! force of `δ_sai` on `θ_s`; its reaction goes to the nut through the `θ_N`
//! in `δ_sai`, not to the roller, whose tangential load at the screw contact
//! is the traction `f_Rsi cos λ_s` only. With the seed's literal roller terms
//! the screw would push the nut with no drive torque once traction balances
//! the roller.
//!
//! The centrifugal force of the seed's roller equations (`m_c ω_p² r_pb`) is
//! the inertial reaction of the orbit: with absolute roller coordinates it is
//! contained in `m_c Ẍ_ci` and the pins carry it (adding it again would count
//! it twice; see `docs/models/roller-screw.md`).
pub mod analysis;
pub mod assemble;
mod forces;
mod params;

pub use forces::RollerForces;
pub use params::{ChippedTooth, InitialConditions, MeshPhasing, PittedFlank, RollerScrewParams};

use crate::element::{Backlash, CoulombFriction, MeshStiffness, Regularisation};
use crate::system::{DenseMatrix, Linearisation, StructuralSystem};
use crate::Result;
use std::f64::consts::TAU;

/// Number of body coordinates before the rollers' (screw 4, carrier 3, nut 4).
pub const BODY_DOFS: usize = 11;
/// Coordinates per roller.
pub const ROLLER_DOFS: usize = 4;

/// Index of the screw's x [-].
pub const XS: usize = 0;
/// Index of the screw's y [-].
pub const YS: usize = 1;
/// Index of the screw's z [-].
pub const ZS: usize = 2;
/// Index of the screw's θ [-].
pub const TS: usize = 3;
/// Index of the carrier's x [-].
pub const XP: usize = 4;
/// Index of the carrier's y [-].
pub const YP: usize = 5;
/// Index of the carrier's θ [-].
pub const TP: usize = 6;
/// Index of the nut's x [-].
pub const XN: usize = 7;
/// Index of the nut's y [-].
pub const YN: usize = 8;
/// Index of the nut's z [-].
pub const ZN: usize = 9;
/// Index of the nut's θ [-].
pub const TN: usize = 10;

/// Index of roller `i`'s first coordinate `x_ci` [-].
#[inline]
pub const fn roller_index(i: usize) -> usize {
    BODY_DOFS + ROLLER_DOFS * i
}

/// Names of the body coordinates, in the order of `q` (seed §1).
pub const BODY_DOF_NAMES: [&str; BODY_DOFS] = [
    "x_s", "y_s", "z_s", "theta_s", "x_p", "y_p", "theta_p", "x_N", "y_N", "z_N", "theta_N",
];

/// Name of coordinate `i` of a screw with any number of rollers: the body
/// coordinates of [`BODY_DOF_NAMES`], then `x_c1, y_c1, z_c1, theta_c1, …`.
pub fn coordinate_name(i: usize) -> String {
    if i < BODY_DOFS {
        BODY_DOF_NAMES[i].to_string()
    } else {
        let k = (i - BODY_DOFS) / ROLLER_DOFS + 1;
        let name = ["x", "y", "z", "theta"][(i - BODY_DOFS) % ROLLER_DOFS];
        format!("{name}_c{k}")
    }
}

/// Index of the coordinate called `name` in a screw with `rollers` rollers
/// (`None` when there is no such coordinate).
pub fn coordinate_index(name: &str, rollers: usize) -> Option<usize> {
    (0..BODY_DOFS + ROLLER_DOFS * rollers).find(|i| coordinate_name(*i) == name)
}

/// Extra outputs after `q`, `q'`, `q''`, in order.
pub const EXTRA_OUTPUTS: [&str; 11] = [
    "velocity_ratio",
    "nut_circumferential_acceleration",
    "nut_axial_acceleration",
    "screw_thread_force",
    "nut_thread_force",
    "mesh_force",
    "mesh_stiffness_1",
    "slip_velocity_1",
    "pin_radial_deflection_1",
    "drive_torque",
    "open_thread_pairs",
];

/// The planetary roller screw model, built from validated [`RollerScrewParams`].
#[derive(Debug, Clone, PartialEq)]
pub struct RollerScrew {
    /// The parameters it was built from.
    pub params: RollerScrewParams,
    screw_gap: Backlash,
    nut_gap: Backlash,
    gear_gap: Backlash,
    friction: CoulombFriction,
    /// cos(β/2) cos λ_s [-].
    screw_projection: f64,
    tan_half_profile: f64,
    tan_screw_lead: f64,
    tan_nut_lead: f64,
    lead_per_rad: f64,
    /// Orbit angle offsets 2π(i−1)/n_r [rad].
    orbit_offsets: Vec<f64>,
    /// Mesh phase offsets γ_i [rad].
    mesh_offsets: Vec<f64>,
}

impl RollerScrew {
    /// Builds the model; fails with the field, value, unit and range of the
    /// first invalid parameter.
    pub fn new(params: RollerScrewParams) -> Result<Self> {
        params.validate()?;
        let p = &params;
        let n = p.rollers;
        let orbit_offsets: Vec<f64> = (0..n).map(|i| TAU * i as f64 / n as f64).collect();
        let mesh_offsets = orbit_offsets
            .iter()
            .map(|a| match p.phasing {
                MeshPhasing::Physical => (p.ring_teeth as f64 * a).rem_euclid(TAU),
                MeshPhasing::Sequential => *a,
            })
            .collect();
        let half = 0.5 * p.profile_angle;
        Ok(RollerScrew {
            screw_gap: Backlash::new(p.screw_half_clearance)?,
            nut_gap: Backlash::new(p.nut_half_clearance)?,
            gear_gap: Backlash::new(p.half_backlash)?,
            friction: CoulombFriction::new(
                p.friction_coefficient,
                p.friction_velocity_width,
                Regularisation::Tanh,
            )?,
            screw_projection: half.cos() * p.screw_lead_angle.cos(),
            tan_half_profile: half.tan(),
            tan_screw_lead: p.screw_lead_angle.tan(),
            tan_nut_lead: p.nut_lead_angle.tan(),
            lead_per_rad: p.lead / TAU,
            orbit_offsets,
            mesh_offsets,
            params,
        })
    }

    /// Number of rollers `n_r`.
    pub fn rollers(&self) -> usize {
        self.params.rollers
    }

    /// Orbit angle of roller `i` (0-based) `φ_i = 2π i/n_r + θ_p` [rad].
    #[inline]
    pub fn orbit_angle(&self, i: usize, carrier_angle: f64) -> f64 {
        self.orbit_offsets[i] + carrier_angle
    }

    /// Mesh phase of roller `i`: `ψ_i = Z_N (θ_p − θ_N) + γ_i` [rad].
    #[inline]
    pub fn mesh_phase(&self, i: usize, carrier_angle: f64, nut_angle: f64) -> f64 {
        self.params.ring_teeth as f64 * (carrier_angle - nut_angle) + self.mesh_offsets[i]
    }

    /// Mesh stiffness of roller `i` at mesh phase `ψ` with the chipped-tooth
    /// fault applied [N/m].
    #[inline]
    pub fn roller_mesh_stiffness(&self, i: usize, phase: f64) -> f64 {
        let k = self.params.mesh_stiffness.at_phase(phase);
        match &self.params.chipped_tooth {
            Some(f) if f.roller == i => {
                let tooth = (phase / TAU)
                    .floor()
                    .rem_euclid(self.params.roller_teeth as f64)
                    as usize;
                if tooth == f.tooth {
                    k * (1.0 - f.stiffness_loss)
                } else {
                    k
                }
            }
            _ => k,
        }
    }

    /// Screw–roller thread stiffness of roller `i` with the pitted-flank fault
    /// applied; the contact sits at screw angle `φ_i − θ_s` [N/m].
    #[inline]
    pub fn screw_thread_stiffness(&self, orbit_angle: f64, screw_angle: f64) -> f64 {
        let k = self.params.screw_thread_stiffness;
        match &self.params.pitted_flank {
            Some(f) if (orbit_angle - screw_angle - f.angle).rem_euclid(TAU) < f.width => {
                k * (1.0 - f.stiffness_loss)
            }
            _ => k,
        }
    }

    /// Drive torque `T_s = k_d(ω_s t − θ_s) + c_d(ω_s − θ̇_s)` [N·m].
    #[inline]
    pub fn drive_torque(&self, t: f64, screw_angle: f64, screw_rate: f64) -> f64 {
        let p = &self.params;
        p.drive_stiffness * (p.screw_speed * t - screw_angle)
            + p.drive_damping * (p.screw_speed - screw_rate)
    }

    /// Gear mesh frequency `f_m = f_p Z_N` at the set-point speed (rigid-body
    /// carrier speed) [Hz].
    pub fn mesh_frequency_hz(&self) -> f64 {
        self.params.mesh_frequency_hz()
    }

    /// Initial state `(q0, v0)`.
    ///
    /// Positions: rollers on their pins at carrier angle `carrier_angle`, every
    /// thread pair and gear mesh at its static deflection under the axial load
    /// (`F = F_a/n_r` per roller: `δ_sa = F/K_sca + b_s`, `δ_Na = F/K_Nca + b_N`,
    /// `z_s = −F_a/K_sa`, `δ_Nc = r_c F tan λ_N/(r_cb k̄_m) + b_g`, the gear load
    /// when screw–roller traction cancels the helix force so that `F_sd = 0`).
    /// Velocities: with `rolling`, the rigid-body motion at the set-point speed
    /// (`θ̇_p = ω_s ω_p/ω_s`, rollers orbiting and spinning without slip, nut
    /// travelling at `ω_s L_p/2π`); otherwise only the screw turns.
    pub fn initial_state(&self, carrier_angle: f64, rolling: bool) -> (Vec<f64>, Vec<f64>) {
        let p = &self.params;
        let n = self.dofs();
        let mut q = vec![0.0; n];
        let mut v = vec![0.0; n];
        let per_roller = p.axial_load / p.rollers as f64;
        let sign = if per_roller >= 0.0 { 1.0 } else { -1.0 };
        let d_sa = per_roller / p.screw_thread_stiffness + sign * p.screw_half_clearance;
        let d_na = per_roller / p.nut_thread_stiffness + sign * p.nut_half_clearance;
        let mesh_load = p.roller_radius * per_roller * self.tan_nut_lead / p.roller_base_radius;
        let d_nc = mesh_load / p.mesh_stiffness.mean()
            + if mesh_load >= 0.0 { 1.0 } else { -1.0 } * p.half_backlash;
        q[ZS] = -p.axial_load / p.screw_axial_stiffness;
        q[TP] = carrier_angle;
        let spin_per_orbit = p.carrier_radius * p.pressure_angle.cos() / p.roller_base_radius;
        let ratio = p.geometric_velocity_ratio();
        let w_p = if rolling { p.screw_speed * ratio } else { 0.0 };
        let z_rate = if rolling {
            p.screw_speed * self.lead_per_rad
        } else {
            0.0
        };
        v[TS] = p.screw_speed;
        v[TP] = w_p;
        for i in 0..p.rollers {
            let j = roller_index(i);
            let phi = self.orbit_angle(i, carrier_angle);
            let (s, c) = phi.sin_cos();
            q[j] = p.carrier_radius * c;
            q[j + 1] = p.carrier_radius * s;
            q[j + 2] = q[ZS] - d_sa;
            q[j + 3] = -(spin_per_orbit * carrier_angle) - d_nc / p.roller_base_radius;
            v[j] = -p.carrier_radius * s * w_p;
            v[j + 1] = p.carrier_radius * c * w_p;
            v[j + 2] = z_rate;
            v[j + 3] = -spin_per_orbit * w_p;
        }
        q[ZN] = q[ZS] - d_sa - d_na;
        v[ZN] = z_rate;
        (q, v)
    }

    /// Initial state from [`InitialConditions`]: the base state of
    /// [`initial_state`](Self::initial_state) (rolling or at rest, at the
    /// carrier angle `ic.carrier_angle`; `default_rolling` when `ic.rolling`
    /// is `None`) plus the offsets. Fails naming `initial.displacement` or
    /// `initial.velocity` when a coordinate index is out of range.
    pub fn initial_state_from(
        &self,
        ic: &InitialConditions,
        default_rolling: bool,
    ) -> Result<(Vec<f64>, Vec<f64>)> {
        let (mut q, mut v) =
            self.initial_state(ic.carrier_angle, ic.rolling.unwrap_or(default_rolling));
        let n = self.dofs();
        for (field, offsets, target) in [
            ("initial.displacement", &ic.displacement, &mut q),
            ("initial.velocity", &ic.velocity, &mut v),
        ] {
            for (i, d) in offsets {
                if *i >= n || !d.is_finite() {
                    return Err(crate::Error::out_of_range(
                        field,
                        *i as f64,
                        "coordinate index",
                        &format!("< {n} with a finite offset"),
                    ));
                }
                target[*i] += d;
            }
        }
        Ok((q, v))
    }

    /// The same screw with every clearance closed (`b_s = b_N = b_g = 0`),
    /// the mean mesh stiffness `k̄_m` in place of `K̃_m(ψ)`, no fault and a
    /// steady axial load: the linear model of the loaded screw whose flanks
    /// all stay in contact (a dead zone only shifts the static position of a
    /// loaded flank, seed Eq. 4).
    pub fn closed_contacts(&self) -> RollerScrew {
        let mut m = self.clone();
        m.screw_gap = Backlash {
            half_clearance: 0.0,
        };
        m.nut_gap = Backlash {
            half_clearance: 0.0,
        };
        m.gear_gap = Backlash {
            half_clearance: 0.0,
        };
        let p = &mut m.params;
        p.screw_half_clearance = 0.0;
        p.nut_half_clearance = 0.0;
        p.half_backlash = 0.0;
        p.mesh_stiffness = MeshStiffness::Constant {
            mean: p.mesh_stiffness.mean(),
        };
        p.chipped_tooth = None;
        p.pitted_flank = None;
        p.axial_load_amplitude = 0.0;
        m
    }

    /// Forces of roller `i` at `(t, q, v)` (seed §2).
    #[inline]
    pub fn roller_forces(&self, i: usize, q: &[f64], v: &[f64]) -> RollerForces {
        forces::roller_forces(self, i, q, v)
    }
}

impl StructuralSystem for RollerScrew {
    fn dofs(&self) -> usize {
        BODY_DOFS + ROLLER_DOFS * self.params.rollers
    }

    fn dof_name(&self, i: usize) -> String {
        coordinate_name(i)
    }

    fn mass_matrix(&self) -> DenseMatrix {
        let p = &self.params;
        let mut d = vec![
            p.screw_mass,
            p.screw_mass,
            p.screw_mass,
            p.screw_inertia,
            p.carrier_mass,
            p.carrier_mass,
            p.carrier_inertia,
            p.nut_mass,
            p.nut_mass,
            p.nut_mass + p.payload_mass,
            p.nut_inertia,
        ];
        for _ in 0..p.rollers {
            d.extend_from_slice(&[
                p.roller_mass,
                p.roller_mass,
                p.roller_mass,
                p.roller_inertia,
            ]);
        }
        DenseMatrix::from_diagonal(&d)
    }

    fn force(&self, t: f64, q: &[f64], v: &[f64], f: &mut [f64]) {
        forces::assemble(self, t, q, v, f);
    }

    /// Linearisation about the loaded static configuration at rest
    /// (`initial_state(0, false)` of [`closed_contacts`](RollerScrew::closed_contacts),
    /// `t = 0`, carrier angle 0): central differences of the generalised force,
    /// ```text
    /// K = −∂F/∂q |(q₀, 0),   C = −∂F/∂q' |(q₀, 0),   h = 1e-9 (m or rad) relative to max(1, |q₀|)
    /// ```
    /// with every flank in contact and the mean mesh stiffness, so the result
    /// does not depend on the clearances. `K` is not symmetric: the seed's
    /// roller–nut tangential force `F_Nd = F_Na tan λ_N` (Eq. 6) and the
    /// friction are not derived from a potential.
    fn linearise(&self) -> Linearisation {
        let m = self.closed_contacts();
        let n = m.dofs();
        let (q0, _) = m.initial_state(0.0, false);
        let zero = vec![0.0; n];
        let mut stiffness = DenseMatrix::zeros(n, n);
        let mut damping = DenseMatrix::zeros(n, n);
        let (mut fp, mut fm) = (vec![0.0; n], vec![0.0; n]);
        let mut q = q0.clone();
        let mut v = zero.clone();
        for j in 0..n {
            let h = 1e-9 * q0[j].abs().max(1.0);
            q[j] = q0[j] + h;
            m.force(0.0, &q, &zero, &mut fp);
            q[j] = q0[j] - h;
            m.force(0.0, &q, &zero, &mut fm);
            q[j] = q0[j];
            for i in 0..n {
                stiffness[(i, j)] = -(fp[i] - fm[i]) / (2.0 * h);
            }
            let h = 1e-9;
            v[j] = h;
            m.force(0.0, &q0, &v, &mut fp);
            v[j] = -h;
            m.force(0.0, &q0, &v, &mut fm);
            v[j] = 0.0;
            for i in 0..n {
                damping[(i, j)] = -(fp[i] - fm[i]) / (2.0 * h);
            }
        }
        Linearisation {
            mass: m.mass_matrix(),
            damping,
            stiffness,
        }
    }

    fn switching_count(&self) -> usize {
        let p = &self.params;
        let per = 2 * [
            p.screw_half_clearance,
            p.nut_half_clearance,
            p.half_backlash,
        ]
        .iter()
        .filter(|b| **b > 0.0)
        .count();
        per * p.rollers
    }

    fn switching_functions(&self, _t: f64, q: &[f64], v: &[f64], g: &mut [f64]) {
        let p = &self.params;
        let mut k = 0;
        for i in 0..p.rollers {
            let r = self.roller_forces(i, q, v);
            for (b, d) in [
                (p.screw_half_clearance, r.screw_deflection),
                (p.nut_half_clearance, r.nut_deflection),
                (p.half_backlash, r.mesh_deflection),
            ] {
                if b > 0.0 {
                    g[k] = d - b;
                    g[k + 1] = d + b;
                    k += 2;
                }
            }
        }
    }

    fn output_names(&self) -> Vec<String> {
        let n = self.dofs();
        let mut names: Vec<String> = (0..n).map(|i| self.dof_name(i)).collect();
        names.extend((0..n).map(|i| format!("d_{}", self.dof_name(i))));
        names.extend((0..n).map(|i| format!("dd_{}", self.dof_name(i))));
        names.extend(EXTRA_OUTPUTS.iter().map(|s| s.to_string()));
        names
    }

    fn outputs(&self, t: f64, q: &[f64], v: &[f64], a: &[f64], out: &mut [f64]) {
        let n = q.len();
        out[..n].copy_from_slice(q);
        out[n..2 * n].copy_from_slice(v);
        out[2 * n..3 * n].copy_from_slice(a);
        let p = &self.params;
        let e = &mut out[3 * n..];
        e[0] = if v[TS] != 0.0 { v[TP] / v[TS] } else { 0.0 };
        e[1] = p.nut_radius * a[TN];
        e[2] = a[ZN];
        let (mut fs, mut fnut, mut fm) = (0.0, 0.0, 0.0);
        let mut open = 0.0;
        for i in 0..p.rollers {
            let r = self.roller_forces(i, q, v);
            open += f64::from(u8::from(r.screw_deflection.abs() <= p.screw_half_clearance))
                + f64::from(u8::from(r.nut_deflection.abs() <= p.nut_half_clearance));
            fs += r.screw_axial;
            fnut += r.nut_axial;
            fm += r.mesh;
            if i == 0 {
                e[6] = r.mesh_stiffness;
                e[7] = r.slip_velocity;
                let j = roller_index(0);
                let phi = self.orbit_angle(0, q[TP]);
                let (s, c) = phi.sin_cos();
                e[8] = (q[j] - q[XP] - p.carrier_radius * c) * c
                    + (q[j + 1] - q[YP] - p.carrier_radius * s) * s;
            }
        }
        e[3] = fs;
        e[4] = fnut;
        e[5] = fm;
        e[9] = self.drive_torque(t, q[TS], v[TS]);
        e[10] = open;
    }
}

#[cfg(test)]
mod tests;
