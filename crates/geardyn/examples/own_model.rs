//! Your own model from bodies and elements: a motor inertia on a shaft to a
//! flywheel that is held by a torsional spring to ground, built with the
//! assembly language (`geardyn::system::assembly`), its natural frequencies
//! beside the 2-DOF closed form.
//!
//! `cargo run -p geardyn --example own_model`
use geardyn::element::LinearSpring;
use geardyn::modal::generalized_eigen;
use geardyn::system::assembly::{AssemblyBuilder, Axis, Body, Coupling};
use geardyn::system::StructuralSystem;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (j1, j2) = (2e-3, 5e-3); // kg·m²
    let (k_shaft, k_ground) = (4e3, 1e3); // N·m/rad
    let mut b = AssemblyBuilder::new();
    let motor = b.add_body(Body::torsional("motor", j1))?;
    let flywheel = b.add_body(Body::torsional("flywheel", j2))?;
    let (t1, t2) = (b.dof(motor, Axis::RotZ)?, b.dof(flywheel, Axis::RotZ)?);
    b.add_element(
        "shaft",
        LinearSpring::new(Coupling::new(&[(t1, 1.0), (t2, -1.0)])?, k_shaft, 0.0)?,
    )?;
    b.add_element(
        "ground",
        LinearSpring::new(Coupling::new(&[(t2, 1.0)])?, k_ground, 0.0)?,
    )?;
    let model = b.build()?;
    let lin = model.linearise();
    let modes = generalized_eigen(&lin.mass.data, &lin.stiffness.data, 2)?;
    // Closed form: det(K − ω² M) = 0 for M = diag(J1, J2),
    // K = [[k_s, −k_s], [−k_s, k_s + k_g]]:
    // ω² = (p ∓ √(p² − 4 k_s k_g/(J1 J2)))/2, p = k_s/J1 + (k_s + k_g)/J2.
    let p = k_shaft / j1 + (k_shaft + k_ground) / j2;
    let d = (p * p - 4.0 * k_shaft * k_ground / (j1 * j2)).sqrt();
    let closed = [(0.5 * (p - d)).sqrt(), (0.5 * (p + d)).sqrt()];
    for (f, w) in modes.frequencies_hz.iter().zip(closed) {
        println!(
            "mode: {:8.3} Hz (closed form {:8.3} Hz)",
            f,
            w / std::f64::consts::TAU
        );
    }
    Ok(())
}
