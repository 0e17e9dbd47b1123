//! Time integration: problem, method, workspace, outcome.
//!
//! A *method* is its settings ([`Method`], [`Newmark`]); a run allocates its
//! workspace once, advances step by step and hands samples to an [`Observer`]
//! at the user's output interval, independent of the step size (a 10 s run at
//! 1 µs steps sampled at 10 kHz keeps 10⁵ rows, not 10⁷). Between steps the
//! state is interpolated — cubic Hermite for the fixed-step methods and
//! Newmark, the 4th-order dense output for Dormand–Prince — and the right-hand
//! side is evaluated at each sample so that accelerations are consistent.
//!
//! Runtime trouble is a [`Status`] carried by the [`Outcome`] together with the
//! samples recorded up to that point: a divergence names the time and the
//! coordinate; invalid settings are an [`crate::Error`] before any work.
//!
//! | method | order | use |
//! |---|---|---|
//! | [`Method::ForwardEuler`] | 1 | seed 000 §3.1 discretisation |
//! | [`Method::Rk4`] | 4 | seed 002 ("ode4") |
//! | [`Method::DormandPrince`] | 5(4), adaptive, dense output, event location | default for non-smooth models |
//! | [`Method::Newmark`] ([`solve`]) | 2 (average acceleration), HHT-α | structural models, seed 001 "Full" transient |
//!
//! [`solve`] is the one entry point for structural models with any method;
//! [`integrate`] advances a first-order [`OdeSystem`] with an explicit one.
mod dopri;
mod fixed;
mod newmark;
mod observe;

pub use dopri::DormandPrince;
pub use newmark::{newmark_integrate, Newmark};
pub use observe::{ChannelRecorder, Discard, Monitor, Monitored, Observer, Recorder, Silent};

use crate::system::{FirstOrder, OdeSystem, StructuralSystem};
use crate::{Error, Result};

/// An integration method and its settings: the one method type of every
/// scenario and analysis (the `[solver]` table of a scenario file resolves to
/// it, see [`crate::scenario::solver`]).
///
/// The explicit methods advance any [`OdeSystem`]; [`Method::Newmark`] needs
/// a structural model and is reached through [`solve`], which takes a
/// [`StructuralSystem`] and wraps it in [`FirstOrder`] for the explicit ones.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// Forward Euler, `x_{k+1} = x_k + h f(t_k, x_k)`, fixed step `step` [s].
    ForwardEuler {
        /// Step size `h` [s], `> 0`.
        step: f64,
    },
    /// Classical 4th-order Runge–Kutta, fixed step `step` [s].
    Rk4 {
        /// Step size `h` [s], `> 0`.
        step: f64,
    },
    /// Adaptive Dormand–Prince 5(4) with dense output and event location.
    DormandPrince(DormandPrince),
    /// Implicit Newmark-β / HHT-α with Newton iterations (structural models only).
    Newmark(Newmark),
}

impl Method {
    /// Checks the settings.
    pub fn validate(&self) -> Result<()> {
        match self {
            Method::ForwardEuler { step } | Method::Rk4 { step } => positive("step", *step, "s"),
            Method::DormandPrince(d) => d.validate(),
            Method::Newmark(n) => n.validate(),
        }
    }

    /// The method's name as a scenario file writes it (`euler`, `rk4`, `dopri`, `newmark`).
    pub fn name(&self) -> &'static str {
        match self {
            Method::ForwardEuler { .. } => "euler",
            Method::Rk4 { .. } => "rk4",
            Method::DormandPrince(_) => "dopri",
            Method::Newmark(_) => "newmark",
        }
    }

    /// The fixed step [s] of a fixed-step method (`None` for Dormand–Prince).
    pub fn fixed_step(&self) -> Option<f64> {
        match self {
            Method::ForwardEuler { step } | Method::Rk4 { step } => Some(*step),
            Method::Newmark(n) => Some(n.step),
            Method::DormandPrince(_) => None,
        }
    }

    /// The same method with its fixed step set to `step` [s] (Dormand–Prince:
    /// its largest step).
    pub fn with_step(&self, step: f64) -> Method {
        match self {
            Method::ForwardEuler { .. } => Method::ForwardEuler { step },
            Method::Rk4 { .. } => Method::Rk4 { step },
            Method::Newmark(n) => Method::Newmark(Newmark { step, ..n.clone() }),
            Method::DormandPrince(d) => Method::DormandPrince(DormandPrince {
                max_step: step,
                ..d.clone()
            }),
        }
    }
}

/// Most steps a fixed-step run may take (Euler, RK4, Newmark): about an hour
/// of the spur pair; a smaller step or a longer span is refused up front.
pub const MAX_FIXED_STEPS: f64 = 1e10;

/// Checks that a fixed step `h` [s] covers `span` within [`MAX_FIXED_STEPS`].
pub(crate) fn check_step_budget(h: f64, span: &Span) -> Result<()> {
    let steps = (span.t_end - span.t0) / h;
    if !(steps <= MAX_FIXED_STEPS) {
        return Err(Error::out_of_range(
            "solver.step",
            h,
            "s",
            &format!(
                ">= (t_end − t0) / {MAX_FIXED_STEPS:e} = {} s (at most {MAX_FIXED_STEPS:e} steps)",
                crate::error::show((span.t_end - span.t0) / MAX_FIXED_STEPS)
            ),
        ));
    }
    Ok(())
}

/// Most output samples one run may record (a recorder of 10⁸ rows of a few
/// outputs is gigabytes; longer runs stream or sample less often).
pub const MAX_SAMPLES: usize = 100_000_000;

/// Defaults a model gives the methods when the file leaves a field out.
#[derive(Debug, Clone, PartialEq)]
pub struct SolverDefaults {
    /// Fixed step when `step` is absent [s].
    pub step: f64,
    /// Dormand–Prince relative tolerance when `rtol` is absent.
    pub rtol: f64,
    /// Dormand–Prince absolute tolerance when `atol` is absent [state units].
    pub atol: f64,
    /// Newmark's Newton settings for this model (its `step`, `alpha`, `beta`
    /// and `gamma` are set from the file).
    pub newmark: Newmark,
}

impl SolverDefaults {
    /// The library's defaults with fixed step `step` [s]: rtol 1e-7, atol 1e-12,
    /// Newmark's own Newton settings.
    pub fn with_step(step: f64) -> Self {
        SolverDefaults {
            step,
            rtol: 1e-7,
            atol: 1e-12,
            newmark: Newmark::average_acceleration(step),
        }
    }
}

/// Time span and output sampling of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Span {
    /// Start time [s].
    pub t0: f64,
    /// End time [s], `> t0`.
    pub t_end: f64,
    /// Interval between output samples [s], `> 0`. Samples fall at
    /// `t0 + k · output_interval` up to `t_end`.
    pub output_interval: f64,
    /// A state whose magnitude exceeds this is declared divergent [state units].
    pub divergence_limit: f64,
}

impl Span {
    /// Span from `t0` to `t_end` sampled every `output_interval`, with a
    /// divergence limit of 1e12.
    pub fn new(t0: f64, t_end: f64, output_interval: f64) -> Self {
        Span {
            t0,
            t_end,
            output_interval,
            divergence_limit: 1e12,
        }
    }

    /// Checks the span.
    pub fn validate(&self) -> Result<()> {
        if !self.t0.is_finite() {
            return Err(Error::out_of_range("t0", self.t0, "s", "finite"));
        }
        if !(self.t_end > self.t0) || !self.t_end.is_finite() {
            return Err(Error::out_of_range(
                "t_end",
                self.t_end,
                "s",
                &format!("finite and > t0 = {}", self.t0),
            ));
        }
        positive("output_interval", self.output_interval, "s")?;
        positive("divergence_limit", self.divergence_limit, "")?;
        let intervals = (self.t_end - self.t0) / self.output_interval;
        if !(intervals <= MAX_SAMPLES as f64) {
            return Err(Error::out_of_range(
                "samples (duration × sample rate)",
                intervals,
                "",
                &format!("<= {MAX_SAMPLES:e}: shorten the run or lower the sample rate"),
            ));
        }
        Ok(())
    }

    /// Number of samples the span produces (saturating at `MAX_SAMPLES + 1`
    /// for spans that [`validate`](Self::validate) rejects).
    pub fn sample_count(&self) -> usize {
        let n = ((self.t_end - self.t0) / self.output_interval * (1.0 + 1e-12)).floor();
        if n.is_finite() && n >= 0.0 {
            (n.min(MAX_SAMPLES as f64) as usize).saturating_add(1)
        } else {
            1
        }
    }

    /// Time of sample `k`.
    pub fn sample_time(&self, k: usize) -> f64 {
        self.t0 + k as f64 * self.output_interval
    }
}

pub(crate) fn positive(field: &str, value: f64, unit: &str) -> Result<()> {
    if value > 0.0 && value.is_finite() {
        Ok(())
    } else {
        Err(Error::out_of_range(field, value, unit, "finite and > 0"))
    }
}

/// How a run ended.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum Status {
    /// Reached `t_end`.
    Completed,
    /// The step budget ran out at time `t` [s].
    MaxStepsReached {
        /// Time reached [s].
        t: f64,
        /// Steps taken.
        steps: u64,
    },
    /// The adaptive step fell below the resolvable minimum at `t` [s].
    StepSizeTooSmall {
        /// Time reached [s].
        t: f64,
        /// The rejected step [s].
        step: f64,
    },
    /// A state became non-finite or exceeded the divergence limit.
    Diverged {
        /// Time of the step at which it was detected [s].
        t: f64,
        /// Name of the coordinate.
        coordinate: String,
        /// Its value.
        value: f64,
    },
    /// The observer asked the run to stop (for example on Ctrl-C) at `t` [s].
    Cancelled {
        /// Time reached [s].
        t: f64,
    },
    /// The implicit solver's Newton loop did not converge.
    NewtonFailed {
        /// Time of the failed step [s].
        t: f64,
        /// Iterations taken.
        iterations: usize,
    },
}

impl Status {
    /// True for [`Status::Completed`].
    pub fn is_completed(&self) -> bool {
        matches!(self, Status::Completed)
    }
}

impl std::fmt::Display for Status {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Status::Completed => write!(f, "completed"),
            Status::MaxStepsReached { t, steps } => {
                write!(f, "step limit of {steps} steps reached at t = {t:.6e} s")
            }
            Status::StepSizeTooSmall { t, step } => {
                write!(f, "step size {step:.3e} s too small at t = {t:.6e} s")
            }
            Status::Diverged {
                t,
                coordinate,
                value,
            } => {
                write!(
                    f,
                    "simulation diverged at t = {t:.6e} s: coordinate {coordinate} = {value:.3e}"
                )
            }
            Status::Cancelled { t } => write!(f, "run cancelled at t = {t:.6e} s"),
            Status::NewtonFailed { t, iterations } => {
                write!(f, "Newton iteration did not converge at t = {t:.6e} s after {iterations} iterations")
            }
        }
    }
}

/// Work counters of a run (diffsol-style, for snapshots and benchmarks).
#[derive(Debug, Clone, Default, PartialEq, Eq, serde::Serialize)]
pub struct Stats {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected steps (adaptive methods).
    pub rejected_steps: u64,
    /// Of [`rejected_steps`](Self::rejected_steps), the trials rejected
    /// because they straddled a switching surface (Dormand–Prince with event
    /// location): the steps the events cost. Each such trial is retried once
    /// with the step that ends at the surface (located on the trial's dense
    /// output), and each located event costs one more right-hand side at the
    /// restart (in [`rhs_evaluations`](Self::rhs_evaluations)).
    pub event_rejected_steps: u64,
    /// Right-hand-side (or force) evaluations, including those for samples.
    pub rhs_evaluations: u64,
    /// Sign changes of each switching function (located ones for
    /// Dormand–Prince, detected between steps for fixed-step methods).
    pub events: Vec<u64>,
    /// Newton iterations (implicit methods).
    pub newton_iterations: u64,
    /// Jacobian (tangent) evaluations (implicit methods).
    pub jacobian_evaluations: u64,
    /// Samples handed to the observer.
    pub samples: u64,
}

impl Stats {
    /// Total number of switching events.
    pub fn total_events(&self) -> u64 {
        self.events.iter().sum()
    }
}

/// The result of a run: status, counters and the final state.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// How the run ended.
    pub status: Status,
    /// Work counters.
    pub stats: Stats,
    /// Time reached [s].
    pub t: f64,
    /// State at `t`.
    pub state: Vec<f64>,
}

/// Integrates `system` from `x0` over `span` with an explicit `method`,
/// handing samples of `system.outputs` to `observer`.
///
/// Returns `Err` only for invalid settings; runtime failures are in
/// [`Outcome::status`].
pub fn integrate<S: OdeSystem + ?Sized>(
    system: &S,
    method: &Method,
    x0: &[f64],
    span: &Span,
    observer: &mut dyn Observer,
) -> Result<Outcome> {
    method.validate()?;
    span.validate()?;
    if let Some(h) = method.fixed_step() {
        check_step_budget(h, span)?;
    }
    check_initial_state(system.dimension(), x0, |i| system.state_name(i))?;
    match method {
        Method::ForwardEuler { step } => Ok(fixed::integrate_fixed(
            system,
            fixed::Scheme::Euler,
            *step,
            x0,
            span,
            observer,
        )),
        Method::Rk4 { step } => Ok(fixed::integrate_fixed(
            system,
            fixed::Scheme::Rk4,
            *step,
            x0,
            span,
            observer,
        )),
        Method::DormandPrince(settings) => {
            Ok(dopri::integrate_dopri(system, settings, x0, span, observer))
        }
        Method::Newmark(_) => Err(Error::Unsupported {
            field: "solver.method".into(),
            value: "newmark".into(),
            expected: "euler, rk4 or dopri for a first-order system (newmark needs a structural model: integrate::solve)".into(),
        }),
    }
}

/// Solves a structural model `M q'' = F(t, q, q')` from `(q0, v0)` over `span`
/// with any [`Method`]: the one entry point for structural problems. The
/// explicit methods run on the first-order form `x = [q, q']`
/// ([`FirstOrder`], built here); Newmark/HHT runs on the structural form.
/// The outcome's state is `[q, q']` in either case.
///
/// Returns `Err` only for invalid settings; how the run ended is in
/// [`Outcome::status`] (see [`Solution::completed`] to turn a failed run
/// into [`Error::Run`]).
pub fn solve<S: StructuralSystem + ?Sized>(
    system: &S,
    method: &Method,
    q0: &[f64],
    v0: &[f64],
    span: &Span,
    observer: &mut dyn Observer,
) -> Result<Outcome> {
    match method {
        Method::Newmark(settings) => newmark_integrate(system, settings, q0, v0, span, observer),
        _ => {
            let sys = FirstOrder::new(system)?;
            let n = system.dofs();
            if q0.len() != n || v0.len() != n {
                return Err(Error::Dimension {
                    what: "initial state (q0, v0)".into(),
                    expected: n,
                    actual: q0.len().max(v0.len()),
                });
            }
            let x0 = sys.state(q0, v0);
            integrate(&sys, method, &x0, span, observer)
        }
    }
}

/// A run and its samples: the recorded outputs, the work counters and how it
/// ended, together.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// Every output at every sample time.
    pub samples: Recorder,
    /// How the run ended.
    pub status: Status,
    /// Work counters.
    pub stats: Stats,
    /// Time reached [s].
    pub t: f64,
    /// State at `t` (`[q, q']` for structural models).
    pub state: Vec<f64>,
}

impl Solution {
    /// The solution if the run completed, else [`Error::Run`] naming `what`
    /// and carrying the samples up to the failure.
    pub fn completed(self, what: &str) -> Result<Solution> {
        if self.status.is_completed() {
            Ok(self)
        } else {
            Err(Error::Run {
                what: what.to_string(),
                status: self.status,
                samples: Box::new(crate::table::Table::from_recorder(&self.samples)),
            })
        }
    }
}

/// [`solve`] recording every output into the returned [`Solution`].
pub fn solve_recorded<S: StructuralSystem + ?Sized>(
    system: &S,
    method: &Method,
    q0: &[f64],
    v0: &[f64],
    span: &Span,
) -> Result<Solution> {
    let mut samples = Recorder::new(system.output_names(), span.sample_count());
    let out = solve(system, method, q0, v0, span, &mut samples)?;
    Ok(Solution {
        samples,
        status: out.status,
        stats: out.stats,
        t: out.t,
        state: out.state,
    })
}

/// An [`Outcome`] as a failed-run error when it did not complete.
pub fn require_completed(outcome: Outcome, what: &str) -> Result<Outcome> {
    if outcome.status.is_completed() {
        Ok(outcome)
    } else {
        Err(Error::run(what, outcome.status))
    }
}

pub(crate) fn check_initial_state(
    n: usize,
    x0: &[f64],
    name: impl Fn(usize) -> String,
) -> Result<()> {
    if x0.len() != n {
        return Err(Error::Dimension {
            what: "initial state".into(),
            expected: n,
            actual: x0.len(),
        });
    }
    for (i, v) in x0.iter().enumerate() {
        if !v.is_finite() {
            return Err(Error::out_of_range(
                &format!("initial {}", name(i)),
                *v,
                "",
                "finite",
            ));
        }
    }
    Ok(())
}

/// Index and value of the first state that is not finite or exceeds `limit`.
#[inline]
pub(crate) fn find_divergence(x: &[f64], limit: f64) -> Option<(usize, f64)> {
    x.iter()
        .position(|v| !(v.abs() <= limit))
        .map(|i| (i, x[i]))
}

/// Convenience: integrate and record every output into a [`Recorder`].
pub fn simulate<S: OdeSystem + ?Sized>(
    system: &S,
    method: &Method,
    x0: &[f64],
    span: &Span,
) -> Result<(Recorder, Outcome)> {
    let mut recorder = Recorder::new(system.output_names(), span.sample_count());
    let outcome = integrate(system, method, x0, span, &mut recorder)?;
    Ok((recorder, outcome))
}

#[cfg(test)]
mod tests;
