//! A parallel parameter sweep through the study API: the spur pair's dynamic
//! factor over the pinion speed, 8 short runs on a 2-thread pool. The rows are
//! the same bits at any thread count (each run is a pure function of the plan
//! and its index; docs/studies.md).
//!
//! `cargo run -p geardyn --example parallel_sweep`
use geardyn::integrate::Silent;
use geardyn::study::{compute_rows, Cell, Plan};

const STUDY: &str = r#"
[study]
name = "spur pair: dynamic factor over speed"
model = "spur-pair"
analysis = "time"
seed = 1

[base]
run.duration = 0.01
run.steady_state_from = 0.005
run.sample_rate_hz = 50000.0

[[vary]]
fields = [{ path = "load.speed_rpm", linear = [3000.0, 10000.0], points = 8 }]

[[metric]]
path = "dynamic_factor"
unit = "-"
"#;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let plan = Plan::from_text(STUDY, "parallel_sweep", None)?;
    let indices: Vec<usize> = (0..plan.runs()).collect();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build()?;
    let rows = pool.install(|| compute_rows(&plan, &indices, &Silent));
    let table = plan.table(rows.into_iter().map(|r| r.row).collect());
    let col = |name: &str| table.columns.iter().position(|c| c.name == name);
    let (speed, kv) = (
        col("speed_rpm")
            .or(col("load.speed_rpm"))
            .ok_or("no speed column")?,
        col("dynamic_factor").ok_or("no dynamic_factor column")?,
    );
    println!("{} runs on 2 threads", table.rows.len());
    for row in &table.rows {
        if let (Cell::Float(n), Cell::Float(k)) = (&row[speed], &row[kv]) {
            println!("  {n:7.0} rpm: dynamic factor {k:.3}");
        }
    }
    Ok(())
}
