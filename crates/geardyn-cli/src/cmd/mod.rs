//! One module per command group: each parses its arguments, calls the
//! library's analysis, serialises the typed result and draws its figures.
pub mod apvsa;
pub mod mechanism;
pub mod planetary;
pub mod roller_screw;
pub mod spectrum;
pub mod spur_pair;
pub mod study;
