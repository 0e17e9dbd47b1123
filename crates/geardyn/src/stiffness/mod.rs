//! Stiffness models of the planetary roller screw (seed 002, Section 4).
//!
//! * `mesh_energy`: potential-energy (Yang & Lin 1987, Tian 2004, Sainsot 2004)
//!   time-varying mesh stiffness of an involute spur pair, external or internal
//!   (roller end gear / nut ring gear, seed Section 4.1).
//! * `hertz`: Hertz elliptic point-contact coefficients a*, b*, δ* computed
//!   from complete elliptic integrals (Harris, *Rolling Bearing Analysis*).
//! * `thread`: axial thread-pair stiffness of the screw–roller and roller–nut
//!   pairs (seed Section 4.2).
//! * `thread_load`: load distribution over the engaged threads of a roller
//!   (bar–spring model) and the per-roller axial stiffness it gives.
//!
//! All quantities are SI: [m], [N], [Pa], [rad], [N/m].

pub mod error;
pub mod hertz;
pub mod iso6336;
pub mod mesh_energy;
pub mod quadrature;
pub mod thread;
pub mod thread_load;

pub use error::StiffnessError;
