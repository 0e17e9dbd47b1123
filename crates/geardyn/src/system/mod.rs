//! Equations of motion.
//!
//! Two forms, both object-safe and `Send + Sync` so that a sweep can share one
//! model between threads:
//!
//! * [`OdeSystem`]: the first-order form `dx/dt = f(t, x)` that every explicit
//!   integrator advances. Its right-hand side writes into a caller's buffer and
//!   must allocate nothing.
//! * [`StructuralSystem`]: the second-order form
//!   ```text
//!   M q'' = F(t, q, q')          F = F_ext(t) − C q' − K(t) q + F_nl(t, q, q')
//!   ```
//!   with a constant mass matrix `M`. It is what the implicit Newmark/HHT solver
//!   and the modal analysis need; [`FirstOrder`] wraps it as an [`OdeSystem`]
//!   with the state `x = [q, q']`.
//!
//! Both carry *switching functions* `g_i(t, x)`: smooth scalars whose sign
//! changes mark non-smooth events (backlash contact and separation, stick–slip).
//! The adaptive integrator locates every sign change instead of stepping across
//! it, and counts them.
pub mod assembly;
pub mod jacobian;
mod structural;

pub use crate::linalg::{Cholesky, DenseMatrix, LuWorkspace};
pub use structural::{FirstOrder, Linearisation, StructuralSystem};

/// Time terms of a right-hand side: the part of `f(t, x)` that depends on
/// `t` alone (a mesh phase's sine and cosine, a fluctuating load), computed
/// once per time by [`OdeSystem::time_terms`] and shared by every state
/// evaluated at that time through [`OdeSystem::rhs_with`]. RK4 evaluates two
/// states at each of its stage times (`k2`, `k3` at `t + h/2`; `k4` and the
/// next step's `f` at `t + h`), so a model whose time terms are its
/// trigonometry pays for half of it. Four numbers, no allocation; what they
/// mean is the model's business.
pub type TimeTerms = [f64; 4];

/// A first-order system `dx/dt = f(t, x)`.
pub trait OdeSystem: Send + Sync {
    /// Number of state variables.
    fn dimension(&self) -> usize;

    /// Writes `f(t, x)` into `dxdt` (length [`dimension`](Self::dimension)).
    /// Must not allocate.
    fn rhs(&self, t: f64, x: &[f64], dxdt: &mut [f64]);

    /// The [`TimeTerms`] of `f` at `t` (default: none, zeros).
    #[inline]
    fn time_terms(&self, _t: f64) -> TimeTerms {
        [0.0; 4]
    }

    /// `f(t, x)` with the time terms `terms = time_terms(t)` precomputed:
    /// bit for bit equal to [`rhs`](Self::rhs) (default: calls it).
    #[inline]
    fn rhs_with(&self, t: f64, _terms: &TimeTerms, x: &[f64], dxdt: &mut [f64]) {
        self.rhs(t, x, dxdt)
    }

    /// Name of state `i`, used in divergence messages and CSV headers.
    fn state_name(&self, i: usize) -> String {
        format!("x{i}")
    }

    /// Number of switching functions (0 for a smooth system).
    fn switching_count(&self) -> usize {
        0
    }

    /// Writes the switching functions `g_i(t, x)` into `g`.
    fn switching_functions(&self, _t: f64, _x: &[f64], _g: &mut [f64]) {}

    /// Names of the outputs that observers sample.
    fn output_names(&self) -> Vec<String> {
        (0..self.dimension()).map(|i| self.state_name(i)).collect()
    }

    /// Writes the outputs at `(t, x)` into `out`; `dxdt = f(t, x)` is given so
    /// that accelerations cost nothing. The default outputs the state.
    fn outputs(&self, _t: f64, x: &[f64], _dxdt: &[f64], out: &mut [f64]) {
        out.copy_from_slice(x);
    }
}

impl<T: OdeSystem + ?Sized> OdeSystem for &T {
    fn dimension(&self) -> usize {
        (**self).dimension()
    }
    #[inline]
    fn rhs(&self, t: f64, x: &[f64], dxdt: &mut [f64]) {
        (**self).rhs(t, x, dxdt)
    }
    #[inline]
    fn time_terms(&self, t: f64) -> TimeTerms {
        (**self).time_terms(t)
    }
    #[inline]
    fn rhs_with(&self, t: f64, terms: &TimeTerms, x: &[f64], dxdt: &mut [f64]) {
        (**self).rhs_with(t, terms, x, dxdt)
    }
    fn state_name(&self, i: usize) -> String {
        (**self).state_name(i)
    }
    fn switching_count(&self) -> usize {
        (**self).switching_count()
    }
    fn switching_functions(&self, t: f64, x: &[f64], g: &mut [f64]) {
        (**self).switching_functions(t, x, g)
    }
    fn output_names(&self) -> Vec<String> {
        (**self).output_names()
    }
    fn outputs(&self, t: f64, x: &[f64], dxdt: &[f64], out: &mut [f64]) {
        (**self).outputs(t, x, dxdt, out)
    }
}
