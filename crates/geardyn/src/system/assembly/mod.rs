//! The model language: bodies with typed coordinate handles, force elements,
//! and the [`Assembly`] that turns them into a [`StructuralSystem`].
//!
//! ```text
//! let mut b = AssemblyBuilder::new();
//! let pinion = b.add_body(Body::torsional("pinion", 1e-3))?;      // coordinates: pinion.rz
//! let gear   = b.add_body(Body::planar("gear", 2.0, 4e-3))?;      // gear.x, gear.y, gear.rz
//! let mesh_phase = b.add_phase(PhaseSource::nominal(25.0, 0.0))?; // ψ = 25 θ_ref(t)
//! b.add_element("mesh", GearMesh::from_geometry(...)?)?;          // crate::element
//! b.add_output("mesh_force", b.element_output(mesh, "force")?)?;  // typed OutputId
//! let assembly = b.build()?;                                       // a StructuralSystem
//! ```
//!
//! | piece | file | what |
//! |---|---|---|
//! | [`DofId`], [`BodyId`], [`ElementId`], [`PhaseId`], [`OutputId`] | `handles.rs` | typed indices |
//! | [`Body`], [`Axis`], [`DofSet`], [`Constraint`] | `body.rs` | torsional, planar, spatial or any set of axes; free, fixed or prescribed |
//! | [`FlexibleBody`], [`FlexibleId`], [`CoordinateOwner`] | `flexible.rs` | super-elements with full `M_f`, `K_f`, `C_f` (a reduced FE housing) |
//! | [`TimeLaw`] | `time_law.rs` | constant, polynomial, harmonic, clamped ramp, table, pulse |
//! | [`Coupling`] | `coupling.rs` | `δ = aᵀ q` |
//! | [`Context`], [`Coordinates`], [`Forces`], [`Jacobian`], [`PhaseSource`] | `context.rs` | what an element sees |
//! | [`ForceElement`], [`LinearStamp`] | `force_element.rs` | the element interface |
//! | [`AssemblyBuilder`], [`Assembly`] | `assembly.rs` | building and evaluating |
//! | [`OperatingPoint`] | `linearise.rs` | static equilibrium (Newton), reference, given state |
//! | [`RotatingFrame`] | `frame.rs` | gyroscopic and centripetal terms of a carrier frame |
//!
//! Hot path: [`Assembly::force_with`] allocates nothing — the linear
//! elements are one sparse matrix stamped at build, the shared phases
//! (`sin`, `cos` of each mesh phase or orbit angle) are computed once per
//! evaluation into a stack array, and every other element adds its force
//! through the [`Forces`] accumulator. Tangents are analytic where an element
//! has one and central differences ([`crate::system::jacobian`]) otherwise.
//!
//! [`StructuralSystem`]: crate::system::StructuralSystem
#[allow(clippy::module_inception)]
mod assembly;
mod body;
mod context;
mod coupling;
mod flexible;
mod force_element;
mod frame;
mod handles;
mod linearise;
mod time_law;

pub use assembly::{Assembly, AssemblyBuilder, BodyRecord, OutputSpec};
pub use body::{Axis, Body, Constraint, DofSet};
pub use context::{
    Context, Coordinates, EvalMode, Forces, Jacobian, PhaseSource, PhaseValue, ReferenceState,
    TangentRule,
};
pub use coupling::{Coupling, MAX_COUPLING_DOFS};
pub use flexible::{
    CoordinateOwner, FlexibleBody, FlexibleId, FlexibleRecord, FLEXIBLE_SYMMETRY_TOLERANCE,
};
pub use force_element::{ForceElement, LinearStamp};
pub use frame::RotatingFrame;
pub use handles::{BodyDofs, BodyId, DofId, ElementId, OutputId, PhaseId};
pub use linearise::{
    GyroscopicLinearisation, OperatingLinearisation, OperatingPoint, ROUND_OFF_RESIDUAL,
    STATIC_MAX_ITERATIONS,
};
pub use time_law::TimeLaw;

#[cfg(test)]
mod tests;
