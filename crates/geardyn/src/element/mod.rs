//! Force elements, one file each.
//!
//! Every element states its equation, the symbol-to-field map with units, its
//! validity range and its source. Two layers: the small laws (`Copy` values
//! evaluated inline in the hand-written models' right-hand sides), and the
//! [`ForceElement`]s of the model language built on them, which an
//! [`Assembly`](crate::system::assembly::Assembly) connects to bodies. None
//! allocates per evaluation.
//!
//! | force element (model language) | what it connects | source |
//! |---|---|---|
//! | [`GearMesh`] | external/internal, spur/helical mesh: stiffness law, backlash, switching damping, transmission and composite errors, axial force `F_t tan β`, tilting moments | seed 001 §5.1, Lin & Parker 1999 |
//! | [`RackPinion`] | pinion rotation to rack translation, with backlash | — |
//! | [`Bearing`] | linear isotropic/anisotropic support (room for nonlinear laws) | — |
//! | [`TorsionalShaft`] | torsional shaft or coupling, optional clearance | — |
//! | [`LinearSpring`] | a spring–damper along any coordinate combination | — |
//! | [`Lever`] | a lever with (time-varying) arms | seed 000 §2 |
//! | [`ThreadContact`] | screw–nut / roller thread pair with clearance and friction | seed 002 §2.1 |
//! | [`OrbitingMesh`], [`PlanetPin`] | a mesh and a pin on an orbiting (carrier) body | seed 002 §2 |
//! | [`FrictionContact`] | regularised Coulomb friction between two coordinates | seed 002 §2.1 |
//! | [`AppliedLoad`], [`GravityTorque`] | constant, harmonic or tabulated loads; gravity | — |
//! | [`SpeedDrive`], [`TorqueDrive`] | speed- or torque-controlled drives | — |
//!
//! | law | equation | source |
//! |---|---|---|
//! | [`Backlash`] | dead zone `g(x) = x ∓ b` outside `|x| ≤ b` | seed 001 Eq. 6, seed 000 Eqs. 4/10, seed 002 §2.1 |
//! | [`SwitchingDamping`] | `c ẋ` only while in contact | seed 000 Eqs. 5/11 |
//! | [`HarmonicError`] | `e sin(μ t + φ)` | seed 000 Eqs. 6/12 |
//! | [`CompositeMeshError`] | STE + projected eccentricities | seed 001 Eqs. 3–5 |
//! | [`MeshStiffness`] | harmonic, rectangular or tabulated `k(ψ)` | seed 001 Eq. 1 |
//! | [`mesh_damping_from_ratio`] | `c = 2 ζ sqrt(k m_e)` | seed 001 Eq. 8 |
//! | [`Viscous`] | `−c v` | — |
//! | [`CoulombFriction`] | `−μ N s(v/v_ε)`, regularised | seed 002 §2.1 |
mod backlash;
mod bearing;
mod damping_ratio;
mod drive;
mod friction;
mod friction_contact;
mod gear_mesh;
mod lever;
mod load;
mod mesh_damping;
mod mesh_error;
mod mesh_stiffness;
mod orbit_mesh;
mod phase;
mod planet_pin;
mod rack_pinion;
mod shaft;
mod spring;
mod thread_contact;
mod transmission_error;
mod viscous;

pub use crate::system::assembly::ForceElement;
pub use backlash::Backlash;
pub use bearing::{Bearing, BearingLaw};
pub use damping_ratio::{equivalent_mass_torsional, mesh_damping_from_ratio};
pub use drive::{DriveFrame, SpeedDrive, TorqueDrive};
pub use friction::{CoulombFriction, Regularisation};
pub use friction_contact::FrictionContact;
pub use gear_mesh::{
    GearMesh, GearSide, MeshError, MeshGeometry, MeshKind, MeshLaw, MeshState, ToothDefect,
};
pub use lever::{Lever, LeverArm};
pub use load::{AppliedLoad, GravityTorque, GRAVITY};
pub use mesh_damping::SwitchingDamping;
pub use mesh_error::CompositeMeshError;
pub use mesh_stiffness::MeshStiffness;
pub use orbit_mesh::OrbitingMesh;
pub use phase::sin_cos;
pub use planet_pin::PlanetPin;
pub use rack_pinion::RackPinion;
pub use shaft::TorsionalShaft;
pub use spring::LinearSpring;
pub use thread_contact::{FlankDefect, ThreadContact, ThreadSide};
pub use transmission_error::{mesh_frequency_from_rpm, HarmonicError};
pub use viscous::Viscous;
