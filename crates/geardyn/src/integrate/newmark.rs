//! Implicit Newmark-β and HHT-α for structural models `M q'' = F(t, q, q')`.
use super::fixed::hermite;
use super::{
    check_initial_state, find_divergence, positive, Observer, Outcome, Span, Stats, Status,
};
use crate::system::{DenseMatrix, LuWorkspace, StructuralSystem};
use crate::{Error, Result};

/// Settings of the Newmark-β family with Hilber–Hughes–Taylor α damping.
///
/// ```text
/// q_{n+1} = q_n + h v_n + h² ((1/2 − β) a_n + β a_{n+1})
/// v_{n+1} = v_n + h ((1 − γ) a_n + γ a_{n+1})
/// M a_{n+1} = (1 + α) F(t_{n+1}, q_{n+1}, v_{n+1}) − α F(t_n, q_n, v_n)
/// ```
/// `α = 0, β = 1/4, γ = 1/2` is the average-acceleration (trapezoidal) rule:
/// unconditionally stable, 2nd order, energy-conserving for linear undamped
/// models. HHT: `α ∈ [−1/3, 0]`, `β = (1 − α)²/4`, `γ = 1/2 − α` damps high
/// frequencies and stays 2nd order (Hilber, Hughes & Taylor 1977). The
/// nonlinear equation for `a_{n+1}` is solved by Newton's method with the
/// iteration matrix
/// ```text
/// J = M − (1 + α) (β h² ∂F/∂q + γ h ∂F/∂v)
/// ```
/// from the model's analytic tangent or, failing that, finite differences;
/// `J` is refreshed at the start of each step and whenever convergence stalls.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Newmark {
    /// Step `h` [s], `> 0`.
    pub step: f64,
    /// Newmark β, in `(0, 1/2]`.
    pub beta: f64,
    /// Newmark γ, in `[1/2, 1]`.
    pub gamma: f64,
    /// HHT α, in `[−1/3, 0]`.
    pub alpha: f64,
    /// Newton convergence: `‖Δa‖∞ ≤ tol · (‖a‖∞ + accel_scale)`, or stagnation
    /// at round-off within `STAGNATION_FACTOR` (1000) of it when the iterations run out.
    pub newton_tolerance: f64,
    /// Acceleration scale in the Newton test [state units/s²], `≥ 0`.
    pub acceleration_scale: f64,
    /// Newton iteration budget per step, `≥ 1`.
    pub max_newton_iterations: usize,
}

impl Newmark {
    /// Average-acceleration rule (`β = 1/4`, `γ = 1/2`, `α = 0`).
    pub fn average_acceleration(step: f64) -> Self {
        Newmark {
            step,
            beta: 0.25,
            gamma: 0.5,
            alpha: 0.0,
            newton_tolerance: 1e-10,
            acceleration_scale: 1e-9,
            max_newton_iterations: 25,
        }
    }

    /// HHT-α with `β = (1 − α)²/4`, `γ = 1/2 − α`.
    pub fn hht(step: f64, alpha: f64) -> Self {
        Newmark {
            beta: (1.0 - alpha).powi(2) / 4.0,
            gamma: 0.5 - alpha,
            alpha,
            ..Self::average_acceleration(step)
        }
    }

    /// Checks the settings.
    pub fn validate(&self) -> Result<()> {
        positive("step", self.step, "s")?;
        if !(self.beta > 0.0 && self.beta <= 0.5) {
            return Err(Error::out_of_range("beta", self.beta, "", "in (0, 0.5]"));
        }
        if !(0.5..=1.0).contains(&self.gamma) {
            return Err(Error::out_of_range("gamma", self.gamma, "", "in [0.5, 1]"));
        }
        if !(-1.0 / 3.0..=0.0).contains(&self.alpha) {
            return Err(Error::out_of_range("alpha", self.alpha, "", "in [-1/3, 0]"));
        }
        positive("newton_tolerance", self.newton_tolerance, "")?;
        if !(self.acceleration_scale >= 0.0) {
            return Err(Error::out_of_range(
                "acceleration_scale",
                self.acceleration_scale,
                "",
                ">= 0",
            ));
        }
        if self.max_newton_iterations == 0 {
            return Err(Error::out_of_range(
                "max_newton_iterations",
                0.0,
                "",
                ">= 1",
            ));
        }
        Ok(())
    }
}

/// A Newton loop that exhausts its iterations still counts as converged when
/// its last correction stopped shrinking (`‖Δa_k‖ ≥ ‖Δa_{k−1}‖ / 2`) within
/// `STAGNATION_FACTOR` times the tolerance: the iterates then cycle at the
/// round-off of the forces, which no further iteration improves.
pub const STAGNATION_FACTOR: f64 = 1000.0;

struct Work {
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    f_old: Vec<f64>,
    q1: Vec<f64>,
    v1: Vec<f64>,
    a1: Vec<f64>,
    f1: Vec<f64>,
    res: Vec<f64>,
    tmp: Vec<f64>,
    fp: Vec<f64>,
    fm: Vec<f64>,
    qs: Vec<f64>,
    vs: Vec<f64>,
    as_: Vec<f64>,
    out: Vec<f64>,
    dfdq: DenseMatrix,
    dfdv: DenseMatrix,
    jac: Vec<f64>,
    lu: LuWorkspace,
    mass: DenseMatrix,
    g_old: Vec<f64>,
    g_new: Vec<f64>,
}

fn tangent<S: StructuralSystem + ?Sized>(system: &S, t: f64, w: &mut Work, stats: &mut Stats) {
    let n = w.q1.len();
    if system.tangent(t, &w.q1, &w.v1, &mut w.dfdq, &mut w.dfdv) {
        return;
    }
    // Central differences, step scaled to each coordinate.
    for j in 0..n {
        for (which, base) in [(0, w.q1[j]), (1, w.v1[j])] {
            let d = 1e-7 * base.abs().max(1e-6);
            if which == 0 {
                w.q1[j] = base + d;
                system.force(t, &w.q1, &w.v1, &mut w.fp);
                w.q1[j] = base - d;
                system.force(t, &w.q1, &w.v1, &mut w.fm);
                w.q1[j] = base;
            } else {
                w.v1[j] = base + d;
                system.force(t, &w.q1, &w.v1, &mut w.fp);
                w.v1[j] = base - d;
                system.force(t, &w.q1, &w.v1, &mut w.fm);
                w.v1[j] = base;
            }
            stats.rhs_evaluations += 2;
            let m = if which == 0 { &mut w.dfdq } else { &mut w.dfdv };
            for i in 0..n {
                m[(i, j)] = (w.fp[i] - w.fm[i]) / (2.0 * d);
            }
        }
    }
}

/// Integrates a structural model with Newmark/HHT from `(q0, v0)` over `span`,
/// sampling `system.outputs(t, q, v, a)` into `observer`. The outcome's state
/// is `[q, v]`.
pub fn newmark_integrate<S: StructuralSystem + ?Sized>(
    system: &S,
    settings: &Newmark,
    q0: &[f64],
    v0: &[f64],
    span: &Span,
    observer: &mut dyn Observer,
) -> Result<Outcome> {
    settings.validate()?;
    span.validate()?;
    super::check_step_budget(settings.step, span)?;
    let n = system.dofs();
    check_initial_state(n, q0, |i| system.dof_name(i))?;
    check_initial_state(n, v0, |i| format!("d_{}", system.dof_name(i)))?;
    let mass = system.mass_matrix();
    if mass.rows != n || mass.cols != n {
        return Err(Error::Dimension {
            what: "mass matrix".into(),
            expected: n,
            actual: mass.rows,
        });
    }
    let n_out = system.output_names().len();
    let n_g = system.switching_count();
    let v = || vec![0.0; n];
    let mut w = Work {
        q: q0.to_vec(),
        v: v0.to_vec(),
        a: v(),
        f_old: v(),
        q1: v(),
        v1: v(),
        a1: v(),
        f1: v(),
        res: v(),
        tmp: v(),
        fp: v(),
        fm: v(),
        qs: v(),
        vs: v(),
        as_: v(),
        out: vec![0.0; n_out],
        dfdq: DenseMatrix::zeros(n, n),
        dfdv: DenseMatrix::zeros(n, n),
        jac: vec![0.0; n * n],
        lu: LuWorkspace::new(n),
        mass,
        g_old: vec![0.0; n_g],
        g_new: vec![0.0; n_g],
    };
    let mut stats = Stats {
        events: vec![0; n_g],
        ..Stats::default()
    };
    let Newmark {
        step: h_nominal,
        beta,
        gamma,
        alpha,
        ..
    } = *settings;

    // Initial acceleration M a0 = F(t0, q0, v0).
    let mut t = span.t0;
    system.force(t, &w.q, &w.v, &mut w.f_old);
    stats.rhs_evaluations += 1;
    if !w.lu.factor(&w.mass.data) {
        return Err(Error::Singular {
            what: "mass matrix".into(),
            hint: "every coordinate needs a positive mass or inertia".into(),
        });
    }
    w.a.copy_from_slice(&w.f_old);
    w.lu.solve_in_place(&mut w.a);
    system.outputs(t, &w.q, &w.v, &w.a, &mut w.out);
    observer.observe(t, &w.out);
    stats.samples += 1;
    if n_g > 0 {
        system.switching_functions(t, &w.q, &w.v, &mut w.g_old);
    }
    let n_samples = span.sample_count();
    let mut next_sample = 1;
    let total = ((span.t_end - span.t0) / h_nominal - 1e-9).ceil().max(1.0) as u64;
    let progress_every = (total / 100).max(1);
    let mut status = Status::Completed;

    'steps: for k in 0..total {
        let t1 = if k + 1 == total {
            span.t_end
        } else {
            span.t0 + (k + 1) as f64 * h_nominal
        };
        let h = t1 - t;
        // Predictor: a_{n+1} = a_n.
        w.a1.copy_from_slice(&w.a);
        let mut fresh = false;
        let mut converged = false;
        let mut at_round_off = false;
        let mut last_dmax = f64::INFINITY;
        let mut iterations = 0;
        while iterations < settings.max_newton_iterations {
            iterations += 1;
            for i in 0..n {
                w.q1[i] = w.q[i] + h * w.v[i] + h * h * ((0.5 - beta) * w.a[i] + beta * w.a1[i]);
                w.v1[i] = w.v[i] + h * ((1.0 - gamma) * w.a[i] + gamma * w.a1[i]);
            }
            system.force(t1, &w.q1, &w.v1, &mut w.f1);
            stats.rhs_evaluations += 1;
            // Residual R = M a1 − (1+α) F1 + α F0.
            w.mass.mul_vec(&w.a1, &mut w.res);
            for i in 0..n {
                w.res[i] -= (1.0 + alpha) * w.f1[i] - alpha * w.f_old[i];
            }
            if iterations == 1 || (iterations == 4 && !fresh) {
                tangent(system, t1, &mut w, &mut stats);
                stats.jacobian_evaluations += 1;
                for idx in 0..n * n {
                    w.jac[idx] = w.mass.data[idx]
                        - (1.0 + alpha)
                            * (beta * h * h * w.dfdq.data[idx] + gamma * h * w.dfdv.data[idx]);
                }
                if !w.lu.factor(&w.jac) {
                    status = Status::NewtonFailed { t: t1, iterations };
                    break 'steps;
                }
                fresh = iterations > 1;
            }
            w.tmp.copy_from_slice(&w.res);
            w.lu.solve_in_place(&mut w.tmp);
            let mut dmax = 0.0_f64;
            let mut amax = 0.0_f64;
            for i in 0..n {
                w.a1[i] -= w.tmp[i];
                dmax = dmax.max(w.tmp[i].abs());
                amax = amax.max(w.a1[i].abs());
            }
            stats.newton_iterations += 1;
            if !dmax.is_finite() {
                break;
            }
            let tolerance = settings.newton_tolerance * (amax + settings.acceleration_scale);
            if dmax <= tolerance {
                converged = true;
                break;
            }
            // Stagnation at round-off: a correction that no longer shrinks
            // while within STAGNATION_FACTOR of the tolerance (a static state
            // has ‖a‖ ≈ 0 and the iterates cycle at the forces' round-off).
            at_round_off = dmax >= 0.5 * last_dmax && dmax <= STAGNATION_FACTOR * tolerance;
            last_dmax = dmax;
        }
        // Final update with the converged acceleration.
        for i in 0..n {
            w.q1[i] = w.q[i] + h * w.v[i] + h * h * ((0.5 - beta) * w.a[i] + beta * w.a1[i]);
            w.v1[i] = w.v[i] + h * ((1.0 - gamma) * w.a[i] + gamma * w.a1[i]);
        }
        if !converged && !at_round_off {
            status = Status::NewtonFailed { t: t1, iterations };
            break;
        }
        if let Some((i, value)) = find_divergence(&w.q1, span.divergence_limit)
            .or_else(|| find_divergence(&w.v1, span.divergence_limit))
        {
            let name = if find_divergence(&w.q1, span.divergence_limit).is_some() {
                system.dof_name(i)
            } else {
                format!("d_{}", system.dof_name(i))
            };
            status = Status::Diverged {
                t: t1,
                coordinate: name,
                value,
            };
            break;
        }
        system.force(t1, &w.q1, &w.v1, &mut w.f1);
        stats.rhs_evaluations += 1;
        stats.steps += 1;
        while next_sample < n_samples {
            let ts = span.sample_time(next_sample);
            if ts > t1 + 1e-9 * h {
                break;
            }
            let theta = ((ts - t) / h).clamp(0.0, 1.0);
            hermite(theta, h, &w.q, &w.v, &w.q1, &w.v1, &mut w.qs);
            hermite(theta, h, &w.v, &w.a, &w.v1, &w.a1, &mut w.vs);
            for i in 0..n {
                w.as_[i] = (1.0 - theta) * w.a[i] + theta * w.a1[i];
            }
            system.outputs(ts, &w.qs, &w.vs, &w.as_, &mut w.out);
            observer.observe(ts, &w.out);
            stats.samples += 1;
            next_sample += 1;
        }
        if n_g > 0 {
            system.switching_functions(t1, &w.q1, &w.v1, &mut w.g_new);
            super::fixed::count_sign_changes(&w.g_old, &w.g_new, &mut stats.events);
            std::mem::swap(&mut w.g_old, &mut w.g_new);
        }
        std::mem::swap(&mut w.q, &mut w.q1);
        std::mem::swap(&mut w.v, &mut w.v1);
        std::mem::swap(&mut w.a, &mut w.a1);
        std::mem::swap(&mut w.f_old, &mut w.f1);
        t = t1;
        let report = (k + 1) % progress_every == 0;
        if report {
            observer.progress((t - span.t0) / (span.t_end - span.t0));
        }
        if (report || (k + 1) % super::fixed::CANCEL_POLL_STEPS == 0) && observer.cancelled() {
            status = Status::Cancelled { t };
            break;
        }
    }
    let mut state = w.q.clone();
    state.extend_from_slice(&w.v);
    Ok(Outcome {
        status,
        stats,
        t,
        state,
    })
}
