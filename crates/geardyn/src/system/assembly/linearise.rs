//! Operating points and the linearisation about them.
//!
//! ```text
//! static equilibrium:  F̄(t, q*, 0) = 0,  Newton  J Δq = −F̄,  J = ∂F̄/∂q (dead zones in contact)
//! linearisation:       K = −∂F/∂q,  C = −∂F/∂q'  at the operating point,   M constant
//! ```
//! `F̄` is the force with mean laws ([`EvalMode::Mean`]): mean mesh
//! stiffness, no transmission error, the constant part of every load.
use super::assembly::Assembly;
use super::context::{EvalMode, TangentRule};
use crate::system::{DenseMatrix, Linearisation, LuWorkspace};
use crate::{Error, Result};

/// Where to linearise.
#[derive(Debug, Clone, PartialEq)]
pub enum OperatingPoint {
    /// The static equilibrium under the constant loads, solved for by Newton
    /// on the mean-law tangent (dead zones in contact, so the loaded flank is
    /// taken up); mean laws in the linearisation.
    StaticEquilibrium {
        /// Time `t` [s] of the laws (ramps, the reference motion).
        t: f64,
        /// Starting guess `q_0` [m, rad] (`None`: zero).
        guess: Option<Vec<f64>>,
    },
    /// The reference configuration `q = q' = 0` at `t`, mean laws: the
    /// unloaded linear model with every mesh in contact.
    Reference {
        /// Time `t` [s].
        t: f64,
    },
    /// A given state with the actual laws at `t` and the exact tangent
    /// (a mesh in its gap contributes no stiffness).
    State {
        /// Time `t` [s].
        t: f64,
        /// Positions `q` [m, rad].
        q: Vec<f64>,
        /// Velocities `q'` [m/s, rad/s].
        v: Vec<f64>,
    },
}

impl OperatingPoint {
    /// The static equilibrium at `t = 0` from `q_0 = 0`.
    pub fn static_equilibrium() -> Self {
        OperatingPoint::StaticEquilibrium {
            t: 0.0,
            guess: None,
        }
    }
}

/// A linearisation and the state it was taken at.
#[derive(Debug, Clone, PartialEq)]
pub struct OperatingLinearisation {
    /// `M`, `C`, `K`.
    pub linearisation: Linearisation,
    /// Time [s].
    pub t: f64,
    /// Positions at the operating point [m, rad].
    pub q: Vec<f64>,
    /// Velocities [m/s, rad/s].
    pub v: Vec<f64>,
    /// Newton iterations of the static solve (0 otherwise).
    pub iterations: usize,
    /// Largest remaining force `‖F̄‖∞` [N or N·m] (0 when not solved for).
    pub residual: f64,
}

/// Newton iteration budget of the static solve.
pub const STATIC_MAX_ITERATIONS: usize = 200;

/// The static solve also stops (after its first step) when
/// `‖F̄‖∞ ≤ ROUND_OFF_RESIDUAL ‖J‖∞ ‖q‖∞`: the residual is at the round-off of the
/// internal forces `J q` [-].
pub const ROUND_OFF_RESIDUAL: f64 = 1e-13;

/// `max_i Σ_j |a_ij|`.
fn row_sum_norm(a: &DenseMatrix) -> f64 {
    (0..a.rows)
        .map(|i| (0..a.cols).map(|j| a[(i, j)].abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

impl Assembly {
    /// Solves `F̄(t, q, 0) = 0`. Converged when `‖Δq‖∞ ≤ 1e-13 ‖q‖∞ + 1e-30`,
    /// `‖F̄‖∞ ≤ 1e-12 × (largest constant force, 1e-12 N floor)`, or (after the
    /// first step) `‖F̄‖∞ ≤` [`ROUND_OFF_RESIDUAL`] `‖J‖∞ ‖q‖∞`. Fails on a
    /// singular tangent (a free rigid-body motion: give the mechanism a drive
    /// or support) or after [`STATIC_MAX_ITERATIONS`].
    pub fn static_equilibrium(
        &self,
        t: f64,
        guess: Option<&[f64]>,
    ) -> Result<(Vec<f64>, usize, f64)> {
        let n = self.free_dofs();
        let mut q = match guess {
            Some(g) if g.len() == n => g.to_vec(),
            Some(g) => {
                return Err(Error::Dimension {
                    what: "static equilibrium guess".into(),
                    expected: n,
                    actual: g.len(),
                })
            }
            None => vec![0.0; n],
        };
        let v = vec![0.0; n];
        let mut f = vec![0.0; n];
        let mut dq = DenseMatrix::zeros(n, n);
        let mut dv = DenseMatrix::zeros(n, n);
        let mut lu = LuWorkspace::new(n);
        let scale = self
            .constant_force()
            .iter()
            .fold(1e-12_f64, |a, b| a.max(b.abs()));
        for iteration in 1..=STATIC_MAX_ITERATIONS {
            self.force_with(t, EvalMode::Mean, &q, &v, &mut f);
            let residual = f.iter().fold(0.0_f64, |a, b| a.max(b.abs()));
            if residual <= 1e-12 * scale {
                return Ok((q, iteration - 1, residual));
            }
            self.tangent_with(
                t,
                EvalMode::Mean,
                TangentRule::Contact,
                &q,
                &v,
                &mut dq,
                &mut dv,
            );
            // At the round-off of the internal forces: with stiff parts (a rigid
            // housing, a stiff mount) ‖K q‖ is many orders above the load, and
            // neither test above can be met in floating point.
            let internal = row_sum_norm(&dq) * q.iter().fold(0.0_f64, |a, b| a.max(b.abs()));
            if iteration > 1 && residual <= ROUND_OFF_RESIDUAL * internal {
                return Ok((q, iteration - 1, residual));
            }
            if !lu.factor(&dq.data) {
                return Err(Error::mechanism(format!(
                    "static equilibrium: the tangent stiffness is singular, so the mechanism \
                     has a motion no support or drive resists (free coordinates: {}); add a \
                     drive, a support or a load path to ground, or linearise about the \
                     reference configuration",
                    (0..n)
                        .map(|i| self.coordinate_name(super::DofId::free(i)).to_string())
                        .collect::<Vec<_>>()
                        .join(", ")
                )));
            }
            // J Δq = −F with J = ∂F/∂q.
            f.iter_mut().for_each(|x| *x = -*x);
            lu.solve_in_place(&mut f);
            let step = f.iter().fold(0.0_f64, |a, b| a.max(b.abs()));
            for (qi, d) in q.iter_mut().zip(&f) {
                *qi += d;
            }
            let size = q.iter().fold(0.0_f64, |a, b| a.max(b.abs()));
            if !step.is_finite() {
                break;
            }
            if step <= 1e-13 * size + 1e-30 {
                self.force_with(t, EvalMode::Mean, &q, &v, &mut f);
                let residual = f.iter().fold(0.0_f64, |a, b| a.max(b.abs()));
                return Ok((q, iteration, residual));
            }
        }
        Err(Error::mechanism(format!(
            "static equilibrium: Newton did not converge in {STATIC_MAX_ITERATIONS} iterations"
        )))
    }

    /// The linearisation about `point`.
    pub fn linearise_at(&self, point: &OperatingPoint) -> Result<OperatingLinearisation> {
        let n = self.free_dofs();
        match point {
            OperatingPoint::StaticEquilibrium { t, guess } => {
                let (q, iterations, residual) = self.static_equilibrium(*t, guess.as_deref())?;
                let v = vec![0.0; n];
                Ok(OperatingLinearisation {
                    linearisation: self.linearisation_at(
                        *t,
                        EvalMode::Mean,
                        TangentRule::Contact,
                        &q,
                        &v,
                    ),
                    t: *t,
                    q,
                    v,
                    iterations,
                    residual,
                })
            }
            OperatingPoint::Reference { t } => {
                let zero = vec![0.0; n];
                Ok(OperatingLinearisation {
                    linearisation: self.linearisation_at(
                        *t,
                        EvalMode::Mean,
                        TangentRule::Contact,
                        &zero,
                        &zero,
                    ),
                    t: *t,
                    q: zero.clone(),
                    v: zero,
                    iterations: 0,
                    residual: 0.0,
                })
            }
            OperatingPoint::State { t, q, v } => {
                for (what, x) in [("operating point q", q), ("operating point v", v)] {
                    if x.len() != n {
                        return Err(Error::Dimension {
                            what: what.into(),
                            expected: n,
                            actual: x.len(),
                        });
                    }
                }
                Ok(OperatingLinearisation {
                    linearisation: self.linearisation_at(
                        *t,
                        EvalMode::Actual,
                        TangentRule::Exact,
                        q,
                        v,
                    ),
                    t: *t,
                    q: q.clone(),
                    v: v.clone(),
                    iterations: 0,
                    residual: 0.0,
                })
            }
        }
    }
}

/// The linearisation split into its speed-independent part and the frame
/// terms (Lin & Parker 1999, Eq. 1):
/// ```text
/// M q'' + (C + Ω G) q' + (K − Ω² K_Ω) q = 0
/// ```
/// `C`, `K` here exclude the frame terms, so modes can be computed at any
/// frame speed `Ω` with [`crate::modal::GyroscopicSystem`].
#[derive(Debug, Clone, PartialEq)]
pub struct GyroscopicLinearisation {
    /// Diagonal of `M` [kg or kg·m²].
    pub mass_diagonal: Vec<f64>,
    /// `C` without `Ω G` [N·s/m].
    pub damping: DenseMatrix,
    /// `K` without `−Ω² K_Ω` [N/m].
    pub stiffness: DenseMatrix,
    /// `G` per unit `Ω` [kg].
    pub gyroscopic: DenseMatrix,
    /// `K_Ω` per unit `Ω²` [kg].
    pub centripetal: DenseMatrix,
    /// Frame speed at the operating point `Ω` [rad/s].
    pub speed: f64,
}

impl GyroscopicLinearisation {
    /// The system to solve at any frame speed.
    pub fn system(&self) -> crate::modal::GyroscopicSystem<'_> {
        crate::modal::GyroscopicSystem {
            mass_diagonal: &self.mass_diagonal,
            damping: &self.damping.data,
            gyroscopic: &self.gyroscopic.data,
            stiffness: &self.stiffness.data,
            centripetal: &self.centripetal.data,
            n: self.mass_diagonal.len(),
        }
    }
}

impl Assembly {
    /// The linearisation about `point` with the frame terms split off.
    pub fn linearise_gyroscopic(&self, point: &OperatingPoint) -> Result<GyroscopicLinearisation> {
        if self.has_full_mass() {
            return Err(Error::mechanism(
                "gyroscopic modes need a diagonal mass matrix; a flexible body adds a full \
                 block (use the undamped or damped modes of the linearisation instead)"
                    .to_string(),
            ));
        }
        let op = self.linearise_at(point)?;
        let omega = self.frame_speed(op.t);
        let (g, kw) = self.frame_matrices();
        let mut k = op.linearisation.stiffness;
        let mut c = op.linearisation.damping;
        for (x, w) in k.data.iter_mut().zip(&kw.data) {
            *x += omega * omega * w;
        }
        for (x, w) in c.data.iter_mut().zip(&g.data) {
            *x -= omega * w;
        }
        Ok(GyroscopicLinearisation {
            mass_diagonal: self.masses().to_vec(),
            damping: c,
            stiffness: k,
            gyroscopic: g,
            centripetal: kw,
            speed: omega,
        })
    }
}
