//! The catalogue of analyses: scenario in, typed result out.
//!
//! Every analysis the CLI offers is a function here that takes a parsed
//! scenario (the file structs of [`crate::scenario`]) and returns a
//! `#[derive(Serialize)]` result whose scalars serialise (SI units unless the
//! field name carries one) and whose series are [`Tables`](crate::table::Tables).
//! The CLI only parses, calls, serialises and draws; the Python package and
//! the study runner call the same functions.
//!
//! | model | analyses | module |
//! |---|---|---|
//! | single-DOF spur pair | `time`, `sweep`, `spectrum` | [`spur_pair`] |
//! | APVSA (seed 000) | `stiffness`, `impact`, `identify`, `nonlinear_effects`, `dynamic_stiffness`, `compare` | [`apvsa`] |
//! | planetary trains (seed 001) | `modes`, `time`, `campbell`, `modes_compare` | [`planetary`] |
//! | roller screw (seed 002) | `kinematics`, `vibration`, `clearance_sweep`, `fault`, `modes`, `mesh_stiffness` | [`roller_screw`] |
//! | any mechanism file (model language) | `modes`, `time`, `sweep` | [`crate::model::mechanism`] |
//! | a measured signal | `spectrum` | [`signal`] |
//!
//! [`registry`] runs any of them by name on a scenario document with
//! dotted-path overrides (the entry point of the Python package and the
//! study runner).
//!
//! Long analyses take a [`Monitor`](crate::integrate::Monitor) for progress
//! reports and cancellation ([`Silent`](crate::integrate::Silent) for none).
pub mod apvsa;
pub mod gear_stiffness;
pub mod planetary;
pub mod registry;
pub mod roller_screw;
pub mod signal;
pub mod spur_pair;
