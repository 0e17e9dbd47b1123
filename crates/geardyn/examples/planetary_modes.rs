//! Planetary modes from the library: the two-stage reducer of seed 001
//! (`scenarios/reducer.toml`), its natural frequencies at mean mesh stiffness
//! and their classes (rotational, translational, planet modes; Lin & Parker).
//!
//! `cargo run -p geardyn --example planetary_modes`
use geardyn::analysis::planetary::modes;
use geardyn::scenario::planetary::PlanetaryFile;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let file = PlanetaryFile::reducer();
    let r = modes(&file)?;
    let c = &r.counts;
    println!(
        "{} DOF ({}): {} rotational, {} translational, {} planet, {} mixed, {} rigid-body modes",
        r.dofs, r.formulation, c.rotational, c.translational, c.planet, c.mixed, c.rigid_body
    );
    for m in r.modes.iter().filter(|m| m.hz > 1e-6).take(8) {
        println!(
            "  mode {:2}: {:9.1} Hz  {:<13} (multiplicity {})",
            m.order, m.hz, m.kind, m.multiplicity
        );
    }
    Ok(())
}
