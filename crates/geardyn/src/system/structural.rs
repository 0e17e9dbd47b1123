//! The structural form `M q'' = F(t, q, q')` and its first-order wrapper.
use super::{Cholesky, DenseMatrix, OdeSystem, TimeTerms};
use crate::Result;

/// The matrices of the linearised structural model
/// `M q'' + C q' + K q = F_0(t)` [SI: kg or kg·m², N·s/m or N·m·s/rad, N/m or N·m/rad].
#[derive(Debug, Clone, PartialEq)]
pub struct Linearisation {
    /// Mass matrix `M`.
    pub mass: DenseMatrix,
    /// Damping matrix `C` (may include gyroscopic terms, then not symmetric).
    pub damping: DenseMatrix,
    /// Stiffness matrix `K` (mean mesh stiffness for time-varying meshes).
    pub stiffness: DenseMatrix,
}

/// A model in structural form `M q'' = F(t, q, q')` with constant `M`.
///
/// `force` returns the whole generalised force, internal and external, so that
/// `q'' = M⁻¹ F`. Models with time-varying stiffness linearise about their
/// mean mesh stiffness in [`linearise`](Self::linearise).
pub trait StructuralSystem: Send + Sync {
    /// Number of generalised coordinates `n`.
    fn dofs(&self) -> usize;

    /// Name of coordinate `i` (e.g. `"theta_sun"`).
    fn dof_name(&self, i: usize) -> String {
        format!("q{i}")
    }

    /// The constant mass matrix `M` (`n × n`, symmetric positive definite).
    fn mass_matrix(&self) -> DenseMatrix;

    /// Writes the generalised force `F(t, q, v)` into `force`; allocates nothing.
    fn force(&self, t: f64, q: &[f64], v: &[f64], force: &mut [f64]);

    /// The [`TimeTerms`] of `F` at `t` (default: none, zeros); see
    /// [`OdeSystem::time_terms`].
    #[inline]
    fn time_terms(&self, _t: f64) -> TimeTerms {
        [0.0; 4]
    }

    /// `F(t, q, v)` with `terms = time_terms(t)` precomputed: bit for bit
    /// equal to [`force`](Self::force) (default: calls it).
    #[inline]
    fn force_with(&self, t: f64, _terms: &TimeTerms, q: &[f64], v: &[f64], force: &mut [f64]) {
        self.force(t, q, v, force)
    }

    /// The linearised matrices. The default differentiates `force` by central
    /// differences about `q = v = 0` at `t = 0`; models with time-varying
    /// stiffness or dead zones override it to linearise at mean stiffness in
    /// contact.
    fn linearise(&self) -> Linearisation {
        let n = self.dofs();
        let mut stiffness = DenseMatrix::zeros(n, n);
        let mut damping = DenseMatrix::zeros(n, n);
        let zero = vec![0.0; n];
        let mut q = vec![0.0; n];
        let mut fp = vec![0.0; n];
        let mut fm = vec![0.0; n];
        let h = 1e-7;
        for j in 0..n {
            q[j] = h;
            self.force(0.0, &q, &zero, &mut fp);
            q[j] = -h;
            self.force(0.0, &q, &zero, &mut fm);
            q[j] = 0.0;
            for i in 0..n {
                stiffness[(i, j)] = -(fp[i] - fm[i]) / (2.0 * h);
            }
            q[j] = h;
            self.force(0.0, &zero, &q, &mut fp);
            q[j] = -h;
            self.force(0.0, &zero, &q, &mut fm);
            q[j] = 0.0;
            for i in 0..n {
                damping[(i, j)] = -(fp[i] - fm[i]) / (2.0 * h);
            }
        }
        Linearisation {
            mass: self.mass_matrix(),
            damping,
            stiffness,
        }
    }

    /// Analytic tangents `∂F/∂q` and `∂F/∂v` at `(t, q, v)` for the implicit
    /// solver. Return `false` (the default) to let the solver difference `force`.
    fn tangent(
        &self,
        _t: f64,
        _q: &[f64],
        _v: &[f64],
        _dforce_dq: &mut DenseMatrix,
        _dforce_dv: &mut DenseMatrix,
    ) -> bool {
        false
    }

    /// Number of switching functions.
    fn switching_count(&self) -> usize {
        0
    }

    /// Writes the switching functions `g_i(t, q, v)`.
    fn switching_functions(&self, _t: f64, _q: &[f64], _v: &[f64], _g: &mut [f64]) {}

    /// Names of the outputs; the default is every `q`, then every `q'`, then every `q''`.
    fn output_names(&self) -> Vec<String> {
        let n = self.dofs();
        let mut names: Vec<String> = (0..n).map(|i| self.dof_name(i)).collect();
        names.extend((0..n).map(|i| format!("d_{}", self.dof_name(i))));
        names.extend((0..n).map(|i| format!("dd_{}", self.dof_name(i))));
        names
    }

    /// Writes the outputs at `(t, q, v, a)`; the default writes `q`, `v`, `a`.
    fn outputs(&self, _t: f64, q: &[f64], v: &[f64], a: &[f64], out: &mut [f64]) {
        let n = q.len();
        out[..n].copy_from_slice(q);
        out[n..2 * n].copy_from_slice(v);
        out[2 * n..3 * n].copy_from_slice(a);
    }
}

impl<T: StructuralSystem + ?Sized> StructuralSystem for &T {
    fn dofs(&self) -> usize {
        (**self).dofs()
    }
    fn dof_name(&self, i: usize) -> String {
        (**self).dof_name(i)
    }
    fn mass_matrix(&self) -> DenseMatrix {
        (**self).mass_matrix()
    }
    #[inline]
    fn force(&self, t: f64, q: &[f64], v: &[f64], force: &mut [f64]) {
        (**self).force(t, q, v, force)
    }
    #[inline]
    fn time_terms(&self, t: f64) -> TimeTerms {
        (**self).time_terms(t)
    }
    #[inline]
    fn force_with(&self, t: f64, terms: &TimeTerms, q: &[f64], v: &[f64], force: &mut [f64]) {
        (**self).force_with(t, terms, q, v, force)
    }
    fn linearise(&self) -> Linearisation {
        (**self).linearise()
    }
    fn tangent(
        &self,
        t: f64,
        q: &[f64],
        v: &[f64],
        dforce_dq: &mut DenseMatrix,
        dforce_dv: &mut DenseMatrix,
    ) -> bool {
        (**self).tangent(t, q, v, dforce_dq, dforce_dv)
    }
    fn switching_count(&self) -> usize {
        (**self).switching_count()
    }
    fn switching_functions(&self, t: f64, q: &[f64], v: &[f64], g: &mut [f64]) {
        (**self).switching_functions(t, q, v, g)
    }
    fn output_names(&self) -> Vec<String> {
        (**self).output_names()
    }
    fn outputs(&self, t: f64, q: &[f64], v: &[f64], a: &[f64], out: &mut [f64]) {
        (**self).outputs(t, q, v, a, out)
    }
}

enum MassInverse {
    Diagonal(Vec<f64>),
    Dense(Cholesky),
}

/// A [`StructuralSystem`] as a first-order [`OdeSystem`] with state
/// `x = [q, q']` and `dx/dt = [q', M⁻¹ F(t, q, q')]`.
///
/// `M` is factorised once at construction: a diagonal `M` is inverted entry by
/// entry, a full one by Cholesky; the right-hand side then allocates nothing.
pub struct FirstOrder<S> {
    /// The wrapped structural model.
    pub system: S,
    n: usize,
    inverse: MassInverse,
}

impl<S: StructuralSystem> FirstOrder<S> {
    /// Wraps `system`; fails when `M` is not symmetric positive definite.
    pub fn new(system: S) -> Result<Self> {
        let n = system.dofs();
        let m = system.mass_matrix();
        let inverse = if m.is_diagonal() {
            let d = m.diagonal();
            for (i, v) in d.iter().enumerate() {
                if !(*v > 0.0) || !v.is_finite() {
                    return Err(crate::Error::NotPositiveDefinite {
                        what: format!("mass matrix ({})", system.dof_name(i)),
                        pivot: i,
                        value: *v,
                    });
                }
            }
            MassInverse::Diagonal(d.iter().map(|v| 1.0 / v).collect())
        } else {
            MassInverse::Dense(Cholesky::new(&m, "mass matrix")?)
        };
        Ok(FirstOrder { system, n, inverse })
    }

    /// `dv ← M⁻¹ dv`: entry by entry for a diagonal `M`, by the Cholesky
    /// factor otherwise.
    #[inline]
    fn apply_inverse(&self, dv: &mut [f64]) {
        match &self.inverse {
            MassInverse::Diagonal(inv) => dv.iter_mut().zip(inv).for_each(|(a, m)| *a *= m),
            MassInverse::Dense(ch) => ch.solve_in_place(dv),
        }
    }

    /// Initial state `[q0, v0]`.
    pub fn state(&self, q0: &[f64], v0: &[f64]) -> Vec<f64> {
        let mut x = q0.to_vec();
        x.extend_from_slice(v0);
        x
    }
}

impl<S: StructuralSystem> OdeSystem for FirstOrder<S> {
    fn dimension(&self) -> usize {
        2 * self.n
    }

    #[inline]
    fn rhs(&self, t: f64, x: &[f64], dxdt: &mut [f64]) {
        let n = self.n;
        let (q, v) = x.split_at(n);
        let (dq, dv) = dxdt.split_at_mut(n);
        dq.copy_from_slice(v);
        self.system.force(t, q, v, dv);
        self.apply_inverse(dv);
    }

    #[inline]
    fn time_terms(&self, t: f64) -> TimeTerms {
        self.system.time_terms(t)
    }

    #[inline]
    fn rhs_with(&self, t: f64, terms: &TimeTerms, x: &[f64], dxdt: &mut [f64]) {
        let n = self.n;
        let (q, v) = x.split_at(n);
        let (dq, dv) = dxdt.split_at_mut(n);
        dq.copy_from_slice(v);
        self.system.force_with(t, terms, q, v, dv);
        self.apply_inverse(dv);
    }

    fn state_name(&self, i: usize) -> String {
        if i < self.n {
            self.system.dof_name(i)
        } else {
            format!("d_{}", self.system.dof_name(i - self.n))
        }
    }

    fn switching_count(&self) -> usize {
        self.system.switching_count()
    }

    fn switching_functions(&self, t: f64, x: &[f64], g: &mut [f64]) {
        let (q, v) = x.split_at(self.n);
        self.system.switching_functions(t, q, v, g)
    }

    fn output_names(&self) -> Vec<String> {
        self.system.output_names()
    }

    fn outputs(&self, t: f64, x: &[f64], dxdt: &[f64], out: &mut [f64]) {
        let (q, v) = x.split_at(self.n);
        self.system.outputs(t, q, v, &dxdt[self.n..], out)
    }
}
