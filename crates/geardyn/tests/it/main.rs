//! Reference and integration tests (one binary, nalgebra-style).
mod alloc;
mod analysis;
mod apvsa;
mod assembly;
mod determinism;
mod fem;
mod field_matrix;
mod fuzz;
mod housing;
mod mesh_stiffness;
mod nonlinear;
mod planetary;
mod reference;
mod roller_screw;
mod stft;
mod study;
