//! The Rust side of the Python-overhead measurement (bench/overhead.py):
//! `N` spur-pair time runs through the library's registry, each followed by
//! what the Python package hands over (the JSON summary and the tables).
//!
//! ```sh
//! cargo run --release -p geardyn-py --example loop_overhead -- 1000
//! ```
//! Prints the wall time of the loop [s] and per run [ms]. A measurement, not a test.
use geardyn::analysis::registry::Scenario;
use geardyn::integrate::Silent;
use std::time::Instant;

fn main() -> Result<(), geardyn::Error> {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(1000);
    let mut s = Scenario::example("spur-pair")?;
    // The same shortened scenario as bench/overhead.py.
    s.set("run.duration", toml::Value::Float(0.01))?;
    s.set("run.steady_state_from", toml::Value::Float(0.004))?;
    let mut check = 0.0;
    let start = Instant::now();
    for _ in 0..n {
        let r = s.run("time", &Silent)?;
        let summary = r.summary();
        let tables = r.tables();
        check += summary["dynamic_factor"].as_f64().unwrap_or(0.0) + tables.len() as f64;
    }
    let wall = start.elapsed().as_secs_f64();
    println!(
        "rust: {n} runs in {wall:.3} s ({:.3} ms per run; checksum {check:.6})",
        1e3 * wall / n as f64
    );
    Ok(())
}
