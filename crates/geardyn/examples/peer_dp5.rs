//! The adaptive peer of `bench/peers/`: Dormand–Prince 5(4) with event
//! location on the dimensionless spur pair (Kahraman & Singh form, the
//! example pair's parameters, backlash contact switches as events) over a
//! number of mesh periods. `bench/peers/run` runs scipy's `solve_ivp` RK45 on
//! the same right-hand side beside it and compares counts, wall times and the
//! final state.
//!
//! `cargo run --release --example peer_dp5 -- [periods] [rtol] [--w W] [--params]`
//!
//! Prints one JSON document: the dimensionless parameters the peers read
//! (`zeta kappa W Fm e b x0`, harmonic stiffness, no switching damping, no
//! fluctuating load, error phase 0, as in `spur_rk4.c`), the settings, the
//! work counters, the best-of-5 wall time [s] and the final state; with
//! `--params` only the parameters.
use geardyn::integrate::{integrate, Discard, DormandPrince, Method, Span};
use geardyn::model::spur_pair::{SpurPair, SpurPairParams};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut model = SpurPair::new(SpurPairParams::example())?.dimensionless();
    // `--w W`: the frequency ratio Ω (default 0.9, near the primary resonance
    // of the softening dead zone, where the pair loses contact every mesh
    // period and the events matter; the example pair runs at 0.603).
    let w_at = args.iter().position(|a| a == "--w");
    model.frequency_ratio = match w_at {
        Some(i) => args
            .get(i + 1)
            .and_then(|a| a.parse().ok())
            .ok_or("--w needs a number")?,
        None => 0.9,
    };
    let (lo, hi) = model.stiffness.range();
    let kappa = 0.5 * (hi - lo) / model.mean_stiffness;
    let x0 = [model.mean_force + model.backlash.half_clearance, 0.0];
    let params = format!(
        "{{\"zeta\": {:e}, \"kappa\": {:e}, \"W\": {:e}, \"Fm\": {:e}, \"e\": {:e}, \"b\": {:e}, \"x0\": {:e}}}",
        model.damping_ratio,
        kappa,
        model.frequency_ratio,
        model.mean_force,
        model.error_amplitude,
        model.backlash.half_clearance,
        x0[0]
    );
    if args.iter().any(|a| a == "--params") {
        println!("{params}");
        return Ok(());
    }
    let positional: Vec<&String> = args
        .iter()
        .enumerate()
        .filter(|(i, a)| !a.starts_with("--") && w_at.is_none_or(|w| *i != w + 1))
        .map(|(_, a)| a)
        .collect();
    let periods: f64 = positional
        .first()
        .and_then(|a| a.parse().ok())
        .unwrap_or(1000.0);
    let rtol: f64 = positional
        .get(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(1e-8);
    let period = std::f64::consts::TAU / model.frequency_ratio;
    let t_end = periods * period;
    let settings = DormandPrince {
        rtol,
        atol: rtol,
        max_step: period / 4.0,
        ..DormandPrince::default()
    };
    let method = Method::DormandPrince(settings.clone());
    let span = Span::new(0.0, t_end, t_end);
    let mut best = f64::INFINITY;
    let mut out = None;
    for _ in 0..5 {
        let start = Instant::now();
        let o = integrate(&model, &method, &x0, &span, &mut Discard)?;
        best = best.min(start.elapsed().as_secs_f64());
        out = Some(o);
    }
    let out = out.expect("five runs");
    let s = &out.stats;
    println!(
        "{{\"params\": {params}, \"t_end\": {t_end:e}, \"rtol\": {rtol:e}, \"atol\": {:e}, \
         \"max_step\": {:e}, \"status\": \"{}\", \"steps\": {}, \"rejected_steps\": {}, \
         \"event_rejected_steps\": {}, \"rhs_evaluations\": {}, \"events\": {}, \
         \"wall_s\": {best:e}, \"final\": [{:.17e}, {:.17e}]}}",
        settings.atol,
        settings.max_step,
        out.status,
        s.steps,
        s.rejected_steps,
        s.event_rejected_steps,
        s.rhs_evaluations,
        s.total_events(),
        out.state[0],
        out.state[1]
    );
    Ok(())
}
