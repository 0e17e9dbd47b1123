//! # geardyn — nonlinear dynamics of gear-driven mechanisms
//!
//! A guided tour, bottom up:
//!
//! * [`system`]: the equations of motion. A model is either a first-order system
//!   `dx/dt = f(t, x)` ([`system::OdeSystem`]) or a structural one
//!   `M q'' = F(t, q, q')` ([`system::StructuralSystem`]) whose linearisation
//!   gives the matrices `M`, `C`, `K`; [`system::FirstOrder`] turns the second
//!   into the first.
//! * [`element`]: one file per force element (backlash dead zone, switching mesh
//!   damping, transmission and composite mesh errors, time-varying mesh
//!   stiffness, viscous damping, regularised Coulomb friction).
//! * [`integrate`]: forward Euler, classical RK4, adaptive Dormand–Prince 5(4)
//!   with event location, and implicit Newmark-β / HHT-α. A method is its
//!   settings; a run returns an [`integrate::Outcome`] with work counters and a
//!   [`integrate::Status`] instead of panicking.
//! * [`model`]: the mechanisms (single-DOF spur pair, APVSA, planetary trains,
//!   roller screw), each with its model-level analyses.
//! * [`nonlinear`]: Poincaré sections, bifurcation diagrams, period detection,
//!   Lyapunov exponents and impact classification.
//! * [`scenario`]: the TOML files, loaded as defaults ← partial file ←
//!   dotted-path overrides ([`scenario::load`]), with errors that name the
//!   file, the field, its unit and the range.
//! * [`analysis`]: every analysis by model, scenario in, typed result out
//!   (scalars serialise, series are [`table::Tables`]);
//!   [`analysis::registry`] runs any of them by name.
//! * [`reference`] and [`reproduce`]: the seeds' published numbers with their
//!   provenance, and the reproductions that set ours beside them.
//!
//! ```no_run
//! use geardyn::analysis::registry::{scalar, Scenario};
//! use geardyn::integrate::Silent;
//! let mut s = Scenario::example("spur-pair")?;
//! s.set("mesh.half_backlash_um", toml::Value::Float(5.0))?;
//! let r = s.run("time", &Silent)?;
//! println!("dynamic factor {}", scalar(&r.summary(), "dynamic_factor").unwrap());
//! # Ok::<(), geardyn::Error>(())
//! ```
//!
//! ## Conventions
//! * SI units everywhere: m, kg, s, N, N·m, rad, rad/s. Degrees, µm, mm and rpm
//!   appear only in scenario-file fields whose names say so (`backlash_um`).
//! * Angles are in rad; frequencies in the API are in Hz when the name ends in
//!   `_hz` and in rad/s otherwise.
//! * Dynamic transmission error (DTE) is the relative displacement along the
//!   line of action `x = r_b1 θ_1 − r_b2 θ_2 − e(t)` [m]; positive `x` means the
//!   drive flank is loaded; the backlash dead zone is `|x| ≤ b` with `b` the
//!   half clearance.
//! * State ordering of structural models: `x = [q_0 … q_{n−1}, q'_0 … q'_{n−1}]`.
//! * Spectra are one-sided and amplitude-scaled (a sinusoid of amplitude A on a
//!   bin reads A); see [`signal`].
#![deny(missing_docs)]
// `!(x > 0.0)` is deliberate throughout: it rejects NaN, which `x <= 0.0` lets through.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
// Numerical kernels index several equal-length arrays in one loop; iterators obscure them.
#![allow(clippy::needless_range_loop)]
// Units are written `[m]`, `[N·m]` as the style guide asks; rustdoc would read them as links.
#![allow(rustdoc::broken_intra_doc_links)]

pub mod analysis;
pub mod check;
pub mod element;
pub mod error;
pub mod fem;
pub mod identify;
pub mod integrate;
pub mod linalg;
pub mod modal;
pub mod model;
pub mod nonlinear;
pub mod reference;
pub mod reproduce;
pub mod scenario;
pub mod signal;
pub mod stiffness;
pub mod study;
pub mod system;
pub mod table;

pub use error::{Context, Error, Result};
