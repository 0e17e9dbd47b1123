//! Active–passive variable stiffness actuator (APVSA), seed 000 (Wang et al.,
//! *Actuators* 14 (2025) 169), §2.3. Every equation and choice by seed number:
//! `docs/models/apvsa.md`.
//!
//! Generalised coordinates (`n_p` planets, `n = n_p + 3`), all rotations \[rad\]
//! about the fixed carrier (planet frame 14 taken as grounded, as the seed's
//! mesh deflections `r θ_gear − r_xx θ_xx` imply):
//! ```text
//! q = [θ_m, θ_nn, θ_xx1 … θ_xx(n_p), θ_wk]
//!      sun = input shaft, internal gear, planets (+cams), output housing
//! ```
//! Equations of motion (seed Eqs. 1, 2, 8, 14/15, 20, rebuilt):
//! ```text
//! J_ty θ̈_m  = T_i − T_s − Σ_i r_ty F_t,i                          (Eq. 8)
//! J_nn θ̈_nn = T_s − Σ_i r_nn F_n,i                                 (Eq. 2)
//! J_xx θ̈_xi = r_xx F_t,i − s r_xx F_n,i − a_p F_h,i                 (Eq. 15, T_hk,i = a_p F_h,i)
//! J_wk θ̈_wk = Σ_i a_o F_h,i − C_wk θ̇_wk − K_wk θ_wk + T_load(t, θ_wk) (Eq. 20)
//! T_s   = 2 k r_m l_s (θ_m − θ_nn) + B_k r_m l_s (θ̇_m − θ̇_nn)        (Eq. 1)
//! F_t,i = K_ty(ψ_t) f(δ_t,i, b_xt) + f_2 C_ty δ̇_t,i,  δ_t,i = r_ty θ_m − r_xx θ_xi − e_xt   (Eqs. 9–12)
//! F_n,i = K_nn(ψ_n) f(δ_n,i, b_xn) + f_1 C_nn δ̇_n,i,  δ_n,i = r_nn θ_nn + s r_xx θ_xi − e_xn  (Eqs. 3–6)
//! s = +1 (Willis, default: ω_nn/ω_m = −z_ty/z_nn with the carrier grounded), −1 as first printed
//! e_xt = e_t sin(z_ty θ_m),  e_xn = e_n sin(z_nn θ_nn);   ψ_t = z_ty θ_m, ψ_n = z_nn θ_nn
//! K(ψ) = K (1 + κ cos ψ)                                            (time-varying mesh stiffness)
//! F_h,i = k_hk δ_h,i + c_hk δ̇_h,i,   δ_h,i = a_p(H) θ_xi − a_o(H) θ_wk
//! a_p = H/2,  a_o = ℓ − H/2                                          (variable lever, Fig. 1; Eqs. 19/26)
//! ```
//! `f(δ, b)` is the dead zone [`Backlash`], `f_1, f_2` the switch
//! [`SwitchingDamping`]. `H(t)` is the input [`SliderSchedule`]; the ball-screw
//! drive (Eqs. 21–25) follows from it as outputs: motor angle, screw force, current.
pub mod analysis;
pub mod assemble;
mod drive;
pub mod identification;
mod params;

pub use drive::{InputDrive, Load, PulseShape, Sine, SliderSchedule, GRAVITY};
pub use params::{ApvsaParams, MeshStiffnessUnit, RingMeshSign, TABLE_2_MESH_STIFFNESS};

use crate::element::{Backlash, SwitchingDamping};
use crate::system::{DenseMatrix, Linearisation, StructuralSystem};
use crate::Result;

/// The APVSA model: validated parameters plus its inputs `H(t)`, drive and load.
#[derive(Debug, Clone, PartialEq)]
pub struct Apvsa {
    /// Physical parameters.
    pub params: ApvsaParams,
    /// Slider distance `H(t)`.
    pub slider: SliderSchedule,
    /// Main-motor drive on the input shaft.
    pub drive: InputDrive,
    /// Load on the output housing.
    pub load: Load,
    sun_backlash: Backlash,
    ring_backlash: Backlash,
    sun_switch: SwitchingDamping,
    ring_switch: SwitchingDamping,
    spring_k: f64,
    spring_c: f64,
}

/// Index of the sun (input shaft) coordinate.
pub const SUN: usize = 0;
/// Index of the internal-gear coordinate.
pub const RING: usize = 1;
/// Index of planet `i` (0-based).
pub const fn planet(i: usize) -> usize {
    2 + i
}

impl Apvsa {
    /// Builds the model; fails with field, value, unit and range of the first
    /// invalid parameter, or when `H` leaves `(0, 2ℓ)`.
    pub fn new(
        params: ApvsaParams,
        slider: SliderSchedule,
        drive: InputDrive,
        load: Load,
    ) -> Result<Self> {
        params.validate()?;
        let (lo, hi) = slider.bounds();
        crate::check::Checker::new()
            .require(lo > 0.0, "slider_distance", lo, "m", "> 0")
            .require(
                hi < 2.0 * params.lever_half_length,
                "slider_distance",
                hi,
                "m",
                &format!("< 2 lever_half_length = {}", 2.0 * params.lever_half_length),
            )
            .non_negative("pulse_duration", load.pulse_duration, "s")
            .finish()?;
        let sun_gap = Backlash::new(params.sun_backlash)?;
        let ring_gap = Backlash::new(params.ring_backlash)?;
        let elastic = |gap: Backlash| {
            if params.backlash_dead_zone {
                gap
            } else {
                Backlash {
                    half_clearance: 0.0,
                }
            }
        };
        Ok(Apvsa {
            sun_switch: SwitchingDamping {
                backlash: sun_gap,
                enabled: params.switching_damping,
            },
            ring_switch: SwitchingDamping {
                backlash: ring_gap,
                enabled: params.switching_damping,
            },
            sun_backlash: elastic(sun_gap),
            ring_backlash: elastic(ring_gap),
            spring_k: params.spring_torsional_stiffness(),
            spring_c: params.spring_torsional_damping(),
            params,
            slider,
            drive,
            load,
        })
    }

    /// A model at fixed `H` \[m\] with the input held at zero and no load.
    pub fn at_slider_distance(params: ApvsaParams, h: f64) -> Result<Self> {
        Self::new(
            params,
            SliderSchedule::Constant(h),
            InputDrive::default(),
            Load::default(),
        )
    }

    /// Index of the housing coordinate.
    pub fn housing(&self) -> usize {
        self.params.planets + 2
    }

    /// Lever arms `(a_p, a_o) = (H/2, ℓ − H/2)` \[m\] for slider distance `h` \[m\].
    #[inline]
    pub fn lever_arms(&self, h: f64) -> (f64, f64) {
        (0.5 * h, self.params.lever_half_length - 0.5 * h)
    }

    /// Rigid-body ratio `G = θ_wk/θ_m = (a_p/a_o)(r_ty/r_xx)` at slider distance `h` [-].
    pub fn kinematic_ratio(&self, h: f64) -> f64 {
        let (ap, ao) = self.lever_arms(h);
        ap / ao * self.params.sun_radius / self.params.planet_radius
    }

    /// Input torque `T_i` of the servo drive [N·m].
    #[inline]
    pub fn input_torque(&self, t: f64, theta: f64, omega: f64) -> f64 {
        let p = &self.params;
        let d = &self.drive;
        p.drive_stiffness * (d.reference.value(t) - theta)
            + p.drive_damping * (d.reference.rate(t) - omega)
            + d.torque.value(t)
    }

    /// Spring torque `T_s` of Eq. 1 [N·m].
    #[inline]
    pub fn spring_torque(&self, q: &[f64], v: &[f64]) -> f64 {
        self.spring_k * (q[SUN] - q[RING]) + self.spring_c * (v[SUN] - v[RING])
    }

    /// Sun–planet mesh: `(δ_t, δ̇_t, F_t)` for a planet at `(θ_x, θ̇_x)` [m, m/s, N] (Eqs. 9–12).
    #[inline]
    pub fn sun_mesh(&self, q: &[f64], v: &[f64], theta_x: f64, omega_x: f64) -> (f64, f64, f64) {
        self.mesh(MeshSide::Sun, q, v, theta_x, omega_x)
    }

    /// Ring–planet mesh: `(δ_n, δ̇_n, F_n)` [m, m/s, N] (Eqs. 3–6).
    #[inline]
    pub fn ring_mesh(&self, q: &[f64], v: &[f64], theta_x: f64, omega_x: f64) -> (f64, f64, f64) {
        self.mesh(MeshSide::Ring, q, v, theta_x, omega_x)
    }

    /// One planet mesh, the same law for both sides (Eqs. 3–6 and 9–12):
    /// ```text
    /// e  = A sin(z θ_g),   δ = r_g θ_g + s_g r_x θ_x − e,   k = k_m (1 + κ cos(z θ_g))
    /// F  = k g(δ) + f(δ) c δ̇          s_sun = −1, s_ring = RingMeshSign::planet_coefficient
    /// ```
    #[inline]
    fn mesh(
        &self,
        side: MeshSide,
        q: &[f64],
        v: &[f64],
        theta_x: f64,
        omega_x: f64,
    ) -> (f64, f64, f64) {
        let p = &self.params;
        let (gear, teeth, radius, amplitude, stiffness, damping, backlash, switch) = match side {
            MeshSide::Sun => (
                SUN,
                p.sun_teeth as f64,
                p.sun_radius,
                p.sun_error_amplitude,
                p.sun_mesh_stiffness,
                p.sun_mesh_damping,
                &self.sun_backlash,
                &self.sun_switch,
            ),
            MeshSide::Ring => (
                RING,
                p.ring_teeth as f64,
                p.ring_radius,
                p.ring_error_amplitude,
                p.ring_mesh_stiffness,
                p.ring_mesh_damping,
                &self.ring_backlash,
                &self.ring_switch,
            ),
        };
        let (s, c) = (teeth * q[gear]).sin_cos();
        let e = amplitude * s;
        let de = amplitude * teeth * v[gear] * c;
        let sx = self.planet_coefficient(side) * p.planet_radius;
        let d = radius * q[gear] + sx * theta_x - e;
        let dd = radius * v[gear] + sx * omega_x - de;
        let k = stiffness * (1.0 + p.mesh_stiffness_variation * c);
        (
            d,
            dd,
            k * backlash.deflection(d) + switch.force(damping, d, dd),
        )
    }

    /// Coefficient `s_g` of `r_xx θ_x` in the mesh deflection of `side`:
    /// −1 on the sun, [`RingMeshSign::planet_coefficient`] on the ring.
    #[inline]
    fn planet_coefficient(&self, side: MeshSide) -> f64 {
        match side {
            MeshSide::Sun => -1.0,
            MeshSide::Ring => self.params.ring_mesh_sign.planet_coefficient(),
        }
    }

    /// Slider contact force `F_h` of a planet at `(θ_x, θ̇_x)` \[N\].
    #[inline]
    pub fn slider_force(&self, t: f64, q: &[f64], v: &[f64], theta_x: f64, omega_x: f64) -> f64 {
        let (h, dh, _) = self.slider.at(t);
        let (ap, ao) = self.lever_arms(h);
        let w = self.housing();
        let d = ap * theta_x - ao * q[w];
        let dd = ap * omega_x + 0.5 * dh * theta_x - ao * v[w] + 0.5 * dh * q[w];
        self.params.slider_contact_stiffness * d + self.params.slider_contact_damping * dd
    }

    /// Output torque on the housing `T_hk = Σ_i a_o F_h,i` [N·m].
    pub fn output_torque(&self, t: f64, q: &[f64], v: &[f64]) -> f64 {
        let (h, _, _) = self.slider.at(t);
        let (_, ao) = self.lever_arms(h);
        (0..self.params.planets)
            .map(|i| ao * self.slider_force(t, q, v, q[planet(i)], v[planet(i)]))
            .sum()
    }

    /// Flexible angle `ρ = θ_wk − G(H) θ_m` \[rad\]: output rotation beyond the rigid-body motion.
    pub fn flexible_angle(&self, t: f64, q: &[f64]) -> f64 {
        let (h, _, _) = self.slider.at(t);
        q[self.housing()] - self.kinematic_ratio(h) * q[SUN]
    }

    /// Linear matrices `(K, C)` at mean mesh stiffness with flanks in contact,
    /// zero backlash and transmission error, at slider distance `h` \[m\],
    /// assembled independently of [`force`](StructuralSystem::force) from
    /// [`linear_elements`](Self::linear_elements):
    /// ```text
    /// K = Σ_e k_e w_e w_eᵀ,  C = Σ_e c_e w_e w_eᵀ      (δ_e = w_eᵀ q for each element e)
    /// ```
    pub fn linear_matrices(&self, h: f64) -> (DenseMatrix, DenseMatrix) {
        let n = self.dofs();
        let mut k = DenseMatrix::zeros(n, n);
        let mut c = DenseMatrix::zeros(n, n);
        for e in self.linear_elements(h) {
            for &(i, wi) in &e.direction {
                for &(j, wj) in &e.direction {
                    k.add(i, j, e.stiffness * wi * wj);
                    c.add(i, j, e.damping * wi * wj);
                }
            }
        }
        (k, c)
    }

    /// Every linear spring–damper of the model at slider distance `h` \[m\]
    /// (mean mesh stiffness, flanks in contact): the servo, the rack spring
    /// (Eq. 1), both meshes and the slider contact of each planet, the housing
    /// support. Each has its deflection `δ = wᵀ q`.
    pub fn linear_elements(&self, h: f64) -> Vec<LinearElement> {
        let p = &self.params;
        let (ap, ao) = self.lever_arms(h);
        let hw = self.housing();
        let sr = p.ring_mesh_sign.planet_coefficient();
        let mut out = vec![
            LinearElement::new("drive", &[(SUN, 1.0)], p.drive_stiffness, p.drive_damping),
            LinearElement::new(
                "spring",
                &[(SUN, 1.0), (RING, -1.0)],
                self.spring_k,
                self.spring_c,
            ),
        ];
        for i in 0..p.planets {
            let x = planet(i);
            out.push(LinearElement::new(
                "sun_mesh",
                &[(SUN, p.sun_radius), (x, -p.planet_radius)],
                p.sun_mesh_stiffness,
                p.sun_mesh_damping,
            ));
            out.push(LinearElement::new(
                "ring_mesh",
                &[(RING, p.ring_radius), (x, sr * p.planet_radius)],
                p.ring_mesh_stiffness,
                p.ring_mesh_damping,
            ));
            out.push(LinearElement::new(
                "slider",
                &[(x, ap), (hw, -ao)],
                p.slider_contact_stiffness,
                p.slider_contact_damping,
            ));
        }
        out.push(LinearElement::new(
            "housing",
            &[(hw, 1.0)],
            p.housing_stiffness,
            p.housing_damping,
        ));
        out
    }

    /// Names of the outputs (see [`StructuralSystem::outputs`]).
    pub fn names(&self) -> Vec<String> {
        let mut names: Vec<String> = (0..self.dofs()).map(|i| self.dof_name(i)).collect();
        names.extend((0..self.dofs()).map(|i| format!("d_{}", self.dof_name(i))));
        for s in [
            "input_torque",
            "spring_torque",
            "output_torque",
            "flexible_angle",
            "slider_distance",
            "motor_angle",
            "screw_force",
            "motor_current",
        ] {
            names.push(s.into());
        }
        for i in 1..=self.params.planets {
            for s in [
                "sun_mesh_deflection",
                "ring_mesh_deflection",
                "sun_backlash_fn",
                "ring_backlash_fn",
                "planet_output_torque",
            ] {
                names.push(format!("{s}_{i}"));
            }
        }
        names
    }
}

impl StructuralSystem for Apvsa {
    fn dofs(&self) -> usize {
        self.params.planets + 3
    }

    fn dof_name(&self, i: usize) -> String {
        match i {
            SUN => "theta_sun".into(),
            RING => "theta_ring".into(),
            _ if i == self.housing() => "theta_housing".into(),
            _ => format!("theta_planet_{}", i - 1),
        }
    }

    fn mass_matrix(&self) -> DenseMatrix {
        let p = &self.params;
        let mut d = vec![p.planet_inertia; self.dofs()];
        d[SUN] = p.sun_inertia;
        d[RING] = p.ring_inertia;
        d[self.housing()] = p.housing_inertia;
        DenseMatrix::from_diagonal(&d)
    }

    #[inline]
    fn force(&self, t: f64, q: &[f64], v: &[f64], f: &mut [f64]) {
        let p = &self.params;
        let hw = self.housing();
        let (h, _, _) = self.slider.at(t);
        let (ap, ao) = self.lever_arms(h);
        let ts = self.spring_torque(q, v);
        let sr = p.ring_mesh_sign.planet_coefficient();
        f[SUN] = self.input_torque(t, q[SUN], v[SUN]) - ts;
        f[RING] = ts;
        f[hw] = -p.housing_damping * v[hw] - p.housing_stiffness * q[hw]
            + self.load.torque_at(t, q[hw]);
        for i in 0..p.planets {
            let x = planet(i);
            let (_, _, ft) = self.sun_mesh(q, v, q[x], v[x]);
            let (_, _, fn_) = self.ring_mesh(q, v, q[x], v[x]);
            let fh = self.slider_force(t, q, v, q[x], v[x]);
            f[SUN] -= p.sun_radius * ft;
            f[RING] -= p.ring_radius * fn_;
            f[x] = p.planet_radius * (ft - sr * fn_) - ap * fh;
            f[hw] += ao * fh;
        }
    }

    fn linearise(&self) -> Linearisation {
        let (h, _, _) = self.slider.at(0.0);
        let (stiffness, damping) = self.linear_matrices(h);
        Linearisation {
            mass: self.mass_matrix(),
            damping,
            stiffness,
        }
    }

    fn switching_count(&self) -> usize {
        let mut n = 0;
        if self.sun_backlash.half_clearance > 0.0 {
            n += 2 * self.params.planets;
        }
        if self.ring_backlash.half_clearance > 0.0 {
            n += 2 * self.params.planets;
        }
        n
    }

    fn switching_functions(&self, _t: f64, q: &[f64], v: &[f64], g: &mut [f64]) {
        let mut k = 0;
        for i in 0..self.params.planets {
            let x = planet(i);
            if self.sun_backlash.half_clearance > 0.0 {
                let (d, _, _) = self.sun_mesh(q, v, q[x], v[x]);
                g[k..k + 2].copy_from_slice(&self.sun_backlash.switching(d));
                k += 2;
            }
            if self.ring_backlash.half_clearance > 0.0 {
                let (d, _, _) = self.ring_mesh(q, v, q[x], v[x]);
                g[k..k + 2].copy_from_slice(&self.ring_backlash.switching(d));
                k += 2;
            }
        }
    }

    fn output_names(&self) -> Vec<String> {
        self.names()
    }

    /// Writes, in order: `q`, `q'`, input torque `T_i` [N·m], spring torque
    /// `T_s` [N·m], output torque `T_hk` [N·m], flexible angle `ρ` \[rad\], `H`
    /// \[m\], stiffness-motor angle `θ_h = 2π (H/2)/l` \[rad\] (Eq. 21), screw
    /// force `F_bj = Σ_i (m_hk Ḧ/2 + F_h,i sin ρ)` \[N\] (Eqs. 22–23), motor
    /// current `I = F_bj l/(2π K_t)` \[A\] (Eq. 24), then per planet: both mesh
    /// deflections \[m\], both backlash functions `f(δ, b)` \[m\] and the planet's
    /// output torque `T_hk,i = a_p F_h,i` [N·m] (Eq. 16).
    fn outputs(&self, t: f64, q: &[f64], v: &[f64], _a: &[f64], out: &mut [f64]) {
        let p = &self.params;
        let n = self.dofs();
        out[..n].copy_from_slice(q);
        out[n..2 * n].copy_from_slice(v);
        let (h, _, ddh) = self.slider.at(t);
        let (ap, ao) = self.lever_arms(h);
        let rho = self.flexible_angle(t, q);
        let mut k = 2 * n;
        out[k] = self.input_torque(t, q[SUN], v[SUN]);
        out[k + 1] = self.spring_torque(q, v);
        let mut torque = 0.0;
        let mut screw = 0.0;
        let base = k + 8;
        for i in 0..p.planets {
            let x = planet(i);
            let (dt, _, _) = self.sun_mesh(q, v, q[x], v[x]);
            let (dn, _, _) = self.ring_mesh(q, v, q[x], v[x]);
            let fh = self.slider_force(t, q, v, q[x], v[x]);
            torque += ao * fh;
            screw += p.slider_mass * 0.5 * ddh + fh * rho.sin();
            let o = &mut out[base + 5 * i..base + 5 * i + 5];
            o[0] = dt;
            o[1] = dn;
            o[2] = self.sun_switch.backlash.deflection(dt);
            o[3] = self.ring_switch.backlash.deflection(dn);
            o[4] = ap * fh;
        }
        out[k + 2] = torque;
        out[k + 3] = rho;
        out[k + 4] = h;
        out[k + 5] = std::f64::consts::TAU * 0.5 * h / p.screw_lead;
        out[k + 6] = screw;
        out[k + 7] = screw * p.screw_lead / (std::f64::consts::TAU * p.motor_torque_constant);
        k += 8;
        debug_assert_eq!(k, base);
    }
}

/// One linear spring–damper of [`Apvsa::linear_elements`]: deflection
/// `δ = wᵀ q`, stiffness `k` and damping `c` in the units of `δ` (N/m and
/// N·s/m for length deflections, N·m/rad and N·m·s/rad for angles).
#[derive(Debug, Clone, PartialEq)]
pub struct LinearElement {
    /// `"drive"`, `"spring"`, `"sun_mesh"`, `"ring_mesh"`, `"slider"` or `"housing"`.
    pub name: &'static str,
    /// Sparse direction `w`: `(coordinate, coefficient)`.
    pub direction: Vec<(usize, f64)>,
    /// Stiffness `k`.
    pub stiffness: f64,
    /// Damping `c`.
    pub damping: f64,
}

impl LinearElement {
    fn new(name: &'static str, w: &[(usize, f64)], stiffness: f64, damping: f64) -> Self {
        LinearElement {
            name,
            direction: w.to_vec(),
            stiffness,
            damping,
        }
    }

    /// Deflection `δ = wᵀ q`.
    pub fn deflection(&self, q: &[f64]) -> f64 {
        self.direction.iter().map(|&(i, w)| w * q[i]).sum()
    }
}

/// Which central gear a planet mesh engages.
#[derive(Debug, Clone, Copy)]
enum MeshSide {
    Sun,
    Ring,
}

#[cfg(test)]
mod tests;
