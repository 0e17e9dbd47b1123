//! Load distribution over the engaged threads of one roller and the axial
//! stiffness it gives (bar–spring model; seed 002 §4.2 leaves the combination
//! of the `n` engaged thread pairs open).
//!
//! Model (the "direct"/bar–spring method of roller-screw stiffness: Jones &
//! Velinsky, *Mech. Based Des. Struct. Mach.* 42 (2014) 17–34; the beam–bar–spring
//! load-distribution models of Zhang et al. 2016 and Hao et al., doi
//! 10.1080/15397734.2022.2162080, whose axial part this is; in bolted joints the
//! same model is Sopwith's, *Proc. IMechE* 159 (1948)). Per roller, stations
//! `j = 0 … n−1` one pitch apart, station 0 at the nut's loaded end (its
//! flange); the screw, the roller and the nut are axial bars between the
//! stations, each engaged thread pair a nonlinear spring:
//! ```text
//! bars     k_s = E A_s/(n_r p),  k_r = E A_r/p,  k_n = E A_n/(n_r p)        (screw and nut shared by n_r rollers)
//! threads  δ(P) = κ P^(2/3) + P (1/K_t,1 + 1/K_t,2)                         axial approach of one pair [m]
//!          κ P^(2/3) = δ_n(Q)/(cos(β/2) cos λ),  Q = P/(cos(β/2) cos λ)     (Hertz, `hertz.rs`; projection as `thread.rs`)
//! balance  Σ_j P_j = F,  Σ_j Q_j = F,  F = F_a/n_r                          P: screw–roller, Q: roller–nut pair loads
//! bars     T_n,j = Σ_{i≤j} Q_i − F,  T_r,j = Σ_{i≤j} (P_i − Q_i),
//!          T_s,j = −Σ_{i≤j} P_i (support far from the flange) or F − Σ_{i≤j} P_i (support on the flange side)
//!          u[j+1] = u[j] + T_j/k_b          (u along the load, the screw fixed at its support-side end station)
//! compat.  u_r[j] − u_s[j] = δ_s(P_j),   u_n[j] − u_r[j] = δ_n(Q_j)        j = 0 … n−1
//! ```
//! `2n + 2` unknowns (`P_j`, `Q_j`, `u_r[0]`, `u_n[0]`) solved by Newton. The
//! stiffness the lumped model needs, per roller (the roller's axial
//! coordinate is its mean displacement `ū_r`, the screw's its support-side
//! end, the nut's its flange):
//! ```text
//! K_sca = F / ū_r,   K_Nca = F / (u_n[0] − ū_r),   1/K_roller = 1/K_sca + 1/K_Nca = u_n[0]/F   (secant)
//! tangent: the same with dF/d(·) (central difference in F)
//! ```
//! With rigid bars every pair carries `F/n` (equal sharing, `n` pairs in
//! parallel); the seed's literal "series combination of all n engaged thread
//! pairs" (`K_pair/n`) would need the threads to carry the load one after the
//! other, which no bar arrangement does.
use serde::{Deserialize, Serialize};

use super::error::{positive, StiffnessError};
use super::thread::{tooth_stiffness, ThreadPairParams};
use crate::linalg::LuWorkspace;

/// Where the screw's axial support sits relative to the nut's loaded end.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SupportSide {
    /// The screw's support is at the far end of the nut from its flange: the
    /// load flows through the nut and the screw in the same direction
    /// (screw and nut both in compression, "compression–compression").
    Opposite,
    /// The support is on the flange side: the screw is in tension where the
    /// nut is in compression ("tension–compression").
    Same,
}

/// The thread load-distribution problem of one roller.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ThreadLoadModel {
    /// Screw–roller pair: body I the screw, body II the roller (section areas
    /// are those of the whole screw and of one roller).
    pub screw_pair: ThreadPairParams,
    /// Roller–nut pair: body I the nut, body II the roller.
    pub nut_pair: ThreadPairParams,
    /// Screw support side.
    pub support: SupportSide,
}

/// Load distribution and stiffness of one roller at one axial load.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ThreadLoadDistribution {
    /// Axial load on the whole screw `F_a` [N].
    pub axial_load: f64,
    /// Load of one roller `F = F_a/n_r` [N].
    pub roller_load: f64,
    /// Axial load of each screw–roller pair `P_j`, station 0 at the nut's loaded end [N].
    pub screw_thread_loads: Vec<f64>,
    /// Axial load of each roller–nut pair `Q_j` [N].
    pub nut_thread_loads: Vec<f64>,
    /// Largest `P_j` over its mean `F/n` [-] (1 for equal sharing).
    pub screw_peak_to_mean: f64,
    /// Largest `Q_j` over `F/n` [-].
    pub nut_peak_to_mean: f64,
    /// Secant screw-side stiffness `K_sca = F/ū_r` [N/m].
    pub screw_side_secant: f64,
    /// Secant nut-side stiffness `K_Nca = F/(u_n[0] − ū_r)` [N/m].
    pub nut_side_secant: f64,
    /// Secant screw-to-nut stiffness of the roller `F/u_n[0]` [N/m].
    pub roller_secant: f64,
    /// Tangent screw-side stiffness `dF/dū_r` [N/m].
    pub screw_side_tangent: f64,
    /// Tangent nut-side stiffness `dF/d(u_n[0] − ū_r)` [N/m].
    pub nut_side_tangent: f64,
    /// Tangent screw-to-nut stiffness `dF/du_n[0]` [N/m].
    pub roller_tangent: f64,
    /// Equal sharing with rigid bodies, screw side: `F/δ_s(F/n)` [N/m].
    pub equal_sharing_screw_side: f64,
    /// Equal sharing with rigid bodies, nut side: `F/δ_n(F/n)` [N/m].
    pub equal_sharing_nut_side: f64,
    /// Newton iterations of the solve at `F` [-].
    pub iterations: usize,
}

/// One thread pair's axial law `δ(P) = κ P^(2/3) + P/k_t` (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
struct PairLaw {
    /// Hertz coefficient κ [m/N^(2/3)] (0: linear pair).
    kappa: f64,
    /// Series stiffness of the two teeth k_t [N/m].
    teeth: f64,
}

impl PairLaw {
    fn new(p: &ThreadPairParams) -> Result<Self, StiffnessError> {
        p.validate()?;
        let proj = (0.5 * p.profile_angle).cos() * p.lead_angle.cos();
        // Any reference load: δ_x ∝ P^(2/3) exactly.
        let p0 = 1.0;
        let s = p.contact.state(p0 / proj)?;
        let kappa = s.approach / proj / p0.powf(2.0 / 3.0);
        let teeth = 1.0 / (1.0 / tooth_stiffness(&p.body_1) + 1.0 / tooth_stiffness(&p.body_2));
        Ok(PairLaw { kappa, teeth })
    }
    /// `δ(P)` [m].
    fn deflection(&self, load: f64) -> f64 {
        self.kappa * load.max(0.0).powf(2.0 / 3.0) + load / self.teeth
    }
    /// `dδ/dP` [m/N].
    fn compliance(&self, load: f64) -> f64 {
        2.0 / 3.0 * self.kappa * load.max(1e-300).powf(-1.0 / 3.0) + 1.0 / self.teeth
    }
}

/// Bar and spring data of one roller's chain.
struct Chain {
    n: usize,
    screw_law: PairLaw,
    nut_law: PairLaw,
    /// Bar stiffness of one pitch [N/m]: screw share, roller, nut share.
    k_s: f64,
    k_r: f64,
    k_n: f64,
    support: SupportSide,
}

/// Displacements of the three bars for loads `p`, `q`, roller and nut offsets.
struct Fields {
    u_s: Vec<f64>,
    u_r: Vec<f64>,
    u_n: Vec<f64>,
}

impl Chain {
    fn fields(&self, y: &[f64], f: f64, out: &mut Fields) {
        let n = self.n;
        let (p, q) = (&y[..n], &y[n..2 * n]);
        let (a, c) = (y[2 * n], y[2 * n + 1]);
        // Roller and nut from their first station.
        out.u_r[0] = a;
        out.u_n[0] = c;
        let (mut sp, mut sq) = (0.0, 0.0);
        for j in 0..n - 1 {
            sp += p[j];
            sq += q[j];
            out.u_r[j + 1] = out.u_r[j] + (sp - sq) / self.k_r;
            out.u_n[j + 1] = out.u_n[j] + (sq - f) / self.k_n;
        }
        // Screw from its fixed station.
        match self.support {
            SupportSide::Opposite => {
                out.u_s[n - 1] = 0.0;
                let mut cum: f64 = p[..n - 1].iter().sum();
                for j in (0..n - 1).rev() {
                    // Segment j (between j and j + 1) carries T = −Σ_{i≤j} P_i.
                    out.u_s[j] = out.u_s[j + 1] + cum / self.k_s;
                    cum -= p[j];
                }
            }
            SupportSide::Same => {
                out.u_s[0] = 0.0;
                let mut sp = 0.0;
                for j in 0..n - 1 {
                    sp += p[j];
                    out.u_s[j + 1] = out.u_s[j] + (f - sp) / self.k_s;
                }
            }
        }
    }

    /// Residual of the compatibility and balance equations.
    fn residual(&self, y: &[f64], f: f64, w: &mut Fields, r: &mut [f64]) {
        let n = self.n;
        self.fields(y, f, w);
        for j in 0..n {
            r[j] = w.u_r[j] - w.u_s[j] - self.screw_law.deflection(y[j]);
            r[n + j] = w.u_n[j] - w.u_r[j] - self.nut_law.deflection(y[n + j]);
        }
        r[2 * n] = y[..n].iter().sum::<f64>() - f;
        r[2 * n + 1] = y[n..2 * n].iter().sum::<f64>() - f;
    }
}

impl ThreadLoadModel {
    /// Checks the two pairs (same roller count, pitch and engaged threads).
    pub fn validate(&self) -> Result<(), StiffnessError> {
        self.screw_pair.validate()?;
        self.nut_pair.validate()?;
        if self.screw_pair.engaged_threads != self.nut_pair.engaged_threads {
            return Err(StiffnessError::Geometry(format!(
                "screw side has {} engaged threads, nut side {}: one roller engages both over the same length",
                self.screw_pair.engaged_threads, self.nut_pair.engaged_threads
            )));
        }
        if self.screw_pair.rollers != self.nut_pair.rollers {
            return Err(StiffnessError::Geometry(
                "screw and nut pairs give different roller counts".into(),
            ));
        }
        Ok(())
    }

    fn chain(&self) -> Result<Chain, StiffnessError> {
        self.validate()?;
        let s = &self.screw_pair;
        let nr = s.rollers as f64;
        let n = s.engaged_threads as usize;
        Ok(Chain {
            n,
            screw_law: PairLaw::new(s)?,
            nut_law: PairLaw::new(&self.nut_pair)?,
            k_s: s.body_1.youngs_modulus * s.body_1.section_area / (nr * s.pitch),
            k_r: s.body_2.youngs_modulus * s.body_2.section_area / s.pitch,
            k_n: self.nut_pair.body_1.youngs_modulus * self.nut_pair.body_1.section_area
                / (nr * self.nut_pair.pitch),
            support: self.support,
        })
    }

    /// Solves the distribution at one roller load `f` [N]; returns the unknowns
    /// `[P, Q, u_r[0], u_n[0]]`, the fields and the iteration count.
    fn solve(&self, chain: &Chain, f: f64) -> Result<(Vec<f64>, Fields, usize), StiffnessError> {
        let n = chain.n;
        let m = 2 * n + 2;
        let mut w = Fields {
            u_s: vec![0.0; n],
            u_r: vec![0.0; n],
            u_n: vec![0.0; n],
        };
        // Start: equal sharing, offsets from the station-0 compatibility.
        let mut y = vec![f / n as f64; m];
        y[2 * n] = 0.0;
        y[2 * n + 1] = 0.0;
        chain.fields(&y, f, &mut w);
        y[2 * n] = w.u_s[0] + chain.screw_law.deflection(f / n as f64);
        chain.fields(&y, f, &mut w);
        y[2 * n + 1] = w.u_r[0] + chain.nut_law.deflection(f / n as f64);
        // The map from y to the fields is affine: its linear part once, by columns.
        let mut lin = vec![0.0; m * m];
        let (mut r0, mut r1) = (vec![0.0; m], vec![0.0; m]);
        let zero = vec![0.0; m];
        let linear_residual = |yy: &[f64], ww: &mut Fields, out: &mut [f64]| {
            chain.fields(yy, f, ww);
            for j in 0..n {
                out[j] = ww.u_r[j] - ww.u_s[j];
                out[n + j] = ww.u_n[j] - ww.u_r[j];
            }
            out[2 * n] = yy[..n].iter().sum::<f64>();
            out[2 * n + 1] = yy[n..2 * n].iter().sum::<f64>();
        };
        linear_residual(&zero, &mut w, &mut r0);
        let mut e = zero.clone();
        for k in 0..m {
            e[k] = 1.0;
            linear_residual(&e, &mut w, &mut r1);
            e[k] = 0.0;
            for i in 0..m {
                lin[i + k * m] = r1[i] - r0[i];
            }
        }
        let mut lu = LuWorkspace::new(m);
        let mut jac = vec![0.0; m * m];
        let (mut r, mut trial, mut r_trial) = (vec![0.0; m], vec![0.0; m], vec![0.0; m]);
        chain.residual(&y, f, &mut w, &mut r);
        let scale_u =
            chain.screw_law.deflection(f / n as f64) + chain.nut_law.deflection(f / n as f64);
        let norm = |r: &[f64]| {
            let mut s: f64 = 0.0;
            for j in 0..2 * n {
                s = s.max(r[j].abs() / scale_u);
            }
            s.max(r[2 * n].abs() / f).max(r[2 * n + 1].abs() / f)
        };
        for it in 1..=60 {
            jac.copy_from_slice(&lin);
            for j in 0..n {
                jac[j + j * m] -= chain.screw_law.compliance(y[j]);
                jac[(n + j) + (n + j) * m] -= chain.nut_law.compliance(y[n + j]);
            }
            if !lu.factor(&jac) {
                return Err(StiffnessError::NoConvergence(
                    "thread load distribution: singular Jacobian".into(),
                ));
            }
            let mut dy: Vec<f64> = r.iter().map(|v| -v).collect();
            lu.solve_in_place(&mut dy);
            // Damped step keeping every thread in contact (P, Q > 0).
            let before = norm(&r);
            let mut step = 1.0;
            loop {
                for i in 0..m {
                    trial[i] = y[i] + step * dy[i];
                }
                let positive_loads = trial[..2 * n].iter().all(|v| *v > 0.0);
                if positive_loads {
                    chain.residual(&trial, f, &mut w, &mut r_trial);
                    if norm(&r_trial) < before || step < 1e-3 {
                        break;
                    }
                }
                step *= 0.5;
                if step < 1e-12 {
                    return Err(StiffnessError::NoConvergence(format!(
                        "thread load distribution at F = {f} N: a thread would unload (P ≤ 0); the bar–spring model assumes every engaged pair in contact"
                    )));
                }
            }
            y.copy_from_slice(&trial);
            r.copy_from_slice(&r_trial);
            if norm(&r) < 1e-13 {
                chain.fields(&y, f, &mut w);
                return Ok((y, w, it));
            }
        }
        Err(StiffnessError::NoConvergence(format!(
            "thread load distribution at F = {f} N: Newton did not converge in 60 iterations"
        )))
    }

    /// Load distribution and stiffness at the total axial load `axial_load`
    /// `F_a` [N] (`> 0`), shared equally by the `n_r` rollers (see the module docs).
    pub fn distribution(&self, axial_load: f64) -> Result<ThreadLoadDistribution, StiffnessError> {
        positive("axial_load", axial_load, "N")?;
        let chain = self.chain()?;
        let n = chain.n;
        let f = axial_load / self.screw_pair.rollers as f64;
        let (y, w, iterations) = self.solve(&chain, f)?;
        let mean_roller = |w: &Fields| w.u_r.iter().sum::<f64>() / n as f64;
        let (ur, un) = (mean_roller(&w), w.u_n[0]);
        // Tangent by central differences in F.
        let h = 1e-4 * f;
        let (_, wp, _) = self.solve(&chain, f + h)?;
        let (_, wm, _) = self.solve(&chain, f - h)?;
        let (urp, urm) = (mean_roller(&wp), mean_roller(&wm));
        let mean = f / n as f64;
        let peak = |v: &[f64]| v.iter().cloned().fold(0.0, f64::max) / mean;
        Ok(ThreadLoadDistribution {
            axial_load,
            roller_load: f,
            screw_peak_to_mean: peak(&y[..n]),
            nut_peak_to_mean: peak(&y[n..2 * n]),
            screw_thread_loads: y[..n].to_vec(),
            nut_thread_loads: y[n..2 * n].to_vec(),
            screw_side_secant: f / ur,
            nut_side_secant: f / (un - ur),
            roller_secant: f / un,
            screw_side_tangent: 2.0 * h / (urp - urm),
            nut_side_tangent: 2.0 * h / ((wp.u_n[0] - urp) - (wm.u_n[0] - urm)),
            roller_tangent: 2.0 * h / (wp.u_n[0] - wm.u_n[0]),
            equal_sharing_screw_side: f / chain.screw_law.deflection(mean),
            equal_sharing_nut_side: f / chain.nut_law.deflection(mean),
            iterations,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stiffness::hertz::HertzPointContact;
    use crate::stiffness::thread::{prs_curvatures, Linearisation, ThreadBody, ThreadTooth};
    use approx::assert_relative_eq;
    use std::f64::consts::PI;

    fn body(area: f64, r: f64, e: f64) -> ThreadBody {
        ThreadBody {
            youngs_modulus: e,
            poisson: 0.3,
            section_area: area,
            tooth: ThreadTooth {
                root_thickness: 0.6e-3,
                contact_thickness: 0.35e-3,
                load_height: 0.25e-3,
                effective_width: 2.0 * PI * r,
            },
        }
    }

    /// The default roller screw's proportions (scenario `thread_pairs`):
    /// r_s = 9.75, r_c = 3.25, r_n = 16.25 mm, pitch 1 mm, 20 threads, 5 rollers.
    fn model(body_modulus: f64, support: SupportSide) -> ThreadLoadModel {
        let p = 1e-3;
        let (rs, rc, rn) = (9.75e-3, 3.25e-3, 16.25e-3);
        let pair = |internal: bool| {
            let rb = if internal { rn } else { rs };
            let (a, b, c, d) = prs_curvatures(PI / 2.0, rb, rc, internal);
            let area_1 = if internal {
                PI * ((rn + 3e-3f64).powi(2) - (rn + 0.3 * p).powi(2))
            } else {
                PI * (rs - 0.3 * p).powi(2)
            };
            ThreadPairParams {
                profile_angle: PI / 2.0,
                lead_angle: (5e-3 / (2.0 * PI * rb)).atan(),
                pitch: p,
                engaged_threads: 20,
                rollers: 5,
                contact: HertzPointContact::new(a, b, c, d, 2.06e11, 0.3, 2.06e11, 0.3).unwrap(),
                body_1: body(area_1, rb, body_modulus),
                body_2: body(PI * (rc - 0.3 * p).powi(2), rc, body_modulus),
                linearisation: Linearisation::Secant,
            }
        };
        ThreadLoadModel {
            screw_pair: pair(false),
            nut_pair: pair(true),
            support,
        }
    }

    /// Balance holds and, with (nearly) rigid bars, every pair carries F/n and
    /// the stiffness is n pairs in parallel (closed form of equal sharing).
    #[test]
    fn rigid_bars_share_the_load_equally() {
        let mut m = model(2.06e11, SupportSide::Opposite);
        for b in [
            &mut m.screw_pair.body_1,
            &mut m.screw_pair.body_2,
            &mut m.nut_pair.body_1,
        ] {
            b.section_area *= 1e9;
        }
        m.nut_pair.body_2.section_area *= 1e9;
        let d = m.distribution(100.0).unwrap();
        let mean = 100.0 / 5.0 / 20.0;
        for (p, q) in d.screw_thread_loads.iter().zip(&d.nut_thread_loads) {
            assert_relative_eq!(*p, mean, max_relative = 1e-6);
            assert_relative_eq!(*q, mean, max_relative = 1e-6);
        }
        assert_relative_eq!(
            d.screw_side_secant,
            d.equal_sharing_screw_side,
            max_relative = 1e-6
        );
        assert_relative_eq!(
            d.nut_side_secant,
            d.equal_sharing_nut_side,
            max_relative = 1e-6
        );
        // Hertz with linear teeth: tangent between 1× and 1.5× the secant.
        assert!(d.screw_side_tangent > d.screw_side_secant);
        assert!(d.screw_side_tangent < 1.5 * d.screw_side_secant);
    }

    /// Steel bars concentrate the load at the ends: balance to round-off,
    /// every thread loaded, series rule of the split, stiffness below equal sharing.
    #[test]
    fn elastic_bars_concentrate_the_load() {
        for support in [SupportSide::Opposite, SupportSide::Same] {
            let d = model(2.06e11, support).distribution(100.0).unwrap();
            let sp: f64 = d.screw_thread_loads.iter().sum();
            let sq: f64 = d.nut_thread_loads.iter().sum();
            assert_relative_eq!(sp, 20.0, max_relative = 1e-12);
            assert_relative_eq!(sq, 20.0, max_relative = 1e-12);
            assert!(d.screw_thread_loads.iter().all(|p| *p > 0.0));
            assert!(d.screw_peak_to_mean > 1.0 && d.nut_peak_to_mean > 1.0);
            assert_relative_eq!(
                1.0 / d.roller_secant,
                1.0 / d.screw_side_secant + 1.0 / d.nut_side_secant,
                max_relative = 1e-12
            );
            assert!(d.screw_side_secant < d.equal_sharing_screw_side);
            assert!(d.nut_side_secant < d.equal_sharing_nut_side);
            eprintln!(
                "{support:?}: K_sca {:.4e} (tangent {:.4e}), K_Nca {:.4e} (tangent {:.4e}), equal sharing {:.4e} / {:.4e}, peak/mean {:.3} / {:.3}, {} iterations",
                d.screw_side_secant,
                d.screw_side_tangent,
                d.nut_side_secant,
                d.nut_side_tangent,
                d.equal_sharing_screw_side,
                d.equal_sharing_nut_side,
                d.screw_peak_to_mean,
                d.nut_peak_to_mean,
                d.iterations
            );
        }
    }

    /// Oracle: a displacement-method assembly of the same bars, with each pair
    /// replaced by its secant spring at the solved load, must reproduce the
    /// force-method fields (the linear system has one solution), which checks
    /// the bar forces, the support and the signs independently.
    #[test]
    fn matches_a_displacement_method_assembly() {
        let m = model(2.06e11, SupportSide::Opposite);
        let chain = m.chain().unwrap();
        let f = 20.0;
        let (y, w, _) = m.solve(&chain, f).unwrap();
        let n = chain.n;
        // Secant spring of each pair at its own solved load: the displacement
        // method with these linear springs must reproduce the same fields.
        let ks: Vec<f64> = (0..n)
            .map(|j| y[j] / chain.screw_law.deflection(y[j]))
            .collect();
        let kn: Vec<f64> = (0..n)
            .map(|j| y[n + j] / chain.nut_law.deflection(y[n + j]))
            .collect();
        // Nodes: screw 0..n (node n−1 fixed → removed), roller n..2n, nut 2n..3n.
        let dof = 3 * n;
        let mut k = vec![0.0; dof * dof];
        let mut add = |a: usize, b: usize, s: f64| {
            k[a + a * dof] += s;
            k[b + b * dof] += s;
            k[a + b * dof] -= s;
            k[b + a * dof] -= s;
        };
        for j in 0..n - 1 {
            add(j, j + 1, chain.k_s);
            add(n + j, n + j + 1, chain.k_r);
            add(2 * n + j, 2 * n + j + 1, chain.k_n);
        }
        for j in 0..n {
            add(j, n + j, ks[j]);
            add(n + j, 2 * n + j, kn[j]);
        }
        // Fix screw node n − 1 by a penalty-free substitution: replace its row/column.
        let fixed = n - 1;
        for i in 0..dof {
            k[fixed + i * dof] = 0.0;
            k[i + fixed * dof] = 0.0;
        }
        k[fixed + fixed * dof] = 1.0;
        let mut rhs = vec![0.0; dof];
        rhs[2 * n] = f;
        let mut lu = LuWorkspace::new(dof);
        assert!(lu.factor(&k));
        lu.solve_in_place(&mut rhs);
        for j in 0..n {
            assert_relative_eq!(rhs[j], w.u_s[j], epsilon = 1e-18, max_relative = 1e-9);
            assert_relative_eq!(rhs[n + j], w.u_r[j], max_relative = 1e-9);
            assert_relative_eq!(rhs[2 * n + j], w.u_n[j], max_relative = 1e-9);
        }
    }

    #[test]
    fn rejects_bad_input() {
        let m = model(2.06e11, SupportSide::Opposite);
        assert!(matches!(
            m.distribution(0.0),
            Err(StiffnessError::OutOfRange {
                field: "axial_load",
                ..
            })
        ));
        let mut m2 = m;
        m2.nut_pair.engaged_threads = 10;
        assert!(matches!(
            m2.distribution(100.0),
            Err(StiffnessError::Geometry(_))
        ));
    }
}
