//! The speed peer of `bench/peers/`: fixed-step RK4 on the dimensionless spur
//! pair (Kahraman & Singh form, the example pair's parameters) for N steps,
//! printing the final state and the time per step. `bench/peers/run` runs the
//! hand-written C version of the same equation beside it.
//!
//! `cargo run --release -p geardyn --example peer_rk4 -- [steps] [--params]`
use geardyn::integrate::{integrate, Discard, Method, Span};
use geardyn::model::spur_pair::{SpurPair, SpurPairParams};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let model = SpurPair::new(SpurPairParams::example())?.dimensionless();
    if args.iter().any(|a| a == "--params") {
        // zeta kappa W Fm e b x0 : what the C peer reads.
        let (lo, hi) = model.stiffness.range();
        let kappa = 0.5 * (hi - lo) / model.mean_stiffness;
        println!(
            "{:e} {:e} {:e} {:e} {:e} {:e} {:e}",
            model.damping_ratio,
            kappa,
            model.frequency_ratio,
            model.mean_force,
            model.error_amplitude,
            model.backlash.half_clearance,
            model.mean_force + model.backlash.half_clearance
        );
        return Ok(());
    }
    let steps: u64 = args
        .first()
        .and_then(|a| a.parse().ok())
        .unwrap_or(10_000_000);
    let h = std::f64::consts::TAU / model.frequency_ratio / 64.0;
    let t_end = h * steps as f64;
    let x0 = [model.mean_force + model.backlash.half_clearance, 0.0];
    let start = Instant::now();
    let out = integrate(
        &model,
        &Method::Rk4 { step: h },
        &x0,
        &Span::new(0.0, t_end, t_end),
        &mut Discard,
    )?;
    let secs = start.elapsed().as_secs_f64();
    println!(
        "geardyn rk4: {} steps, {:.2} ns/step, final x = {:.16e} {:.16e}",
        out.stats.steps,
        1e9 * secs / out.stats.steps as f64,
        out.state[0],
        out.state[1]
    );
    Ok(())
}
