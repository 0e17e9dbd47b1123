//! Studies: the table is bit-identical at any thread count and sharding, a
//! diverging run is a row with its status, the Parquet file reads back with
//! the parquet crate, and the mechanism bifurcation of the rack and pinion.
use geardyn::integrate::Silent;
use geardyn::study::{merge, run_shard, Cell, Plan, Shard, StudyTable};
use std::path::{Path, PathBuf};

/// 2 steps × 2 backlashes × 3 Latin-hypercube stiffnesses = 12 short spur-pair
/// runs with fixed-step RK4. RK4 is stable for `ω_n h < 2.8` (its stability
/// limit on the imaginary axis, Hairer–Wanner I §IV.2); the pair has
/// `ω_n ≈ 3.9e4 rad/s`, so `h = 1e-4 s` (`ω_n h ≈ 3.9`) diverges and
/// `h = 2e-6 s` does not.
const STUDY: &str = r#"
[study]
name = "determinism check"
model = "spur-pair"
analysis = "time"
seed = 99
chunk_runs = 2
[base]
run.duration = 0.004
run.steady_state_from = 0.002
run.sample_rate_hz = 50000.0
solver.method = "rk4"
[[vary]]
fields = [{ path = "solver.step", values = [2e-6, 1e-4] }]
[[vary]]
fields = [{ path = "mesh.half_backlash_um", values = [0.0, 10.0] }]
[[vary]]
sampling = "latin-hypercube"
samples = 3
fields = [{ path = "mesh.stiffness_mean", name = "k_m", uniform = [2.7e8, 3.3e8] }]
[[metric]]
path = "dynamic_factor"
[[metric]]
path = "dte_rms_ac"
unit = "m"
[series]
table = "time"
columns = ["t", "dte"]
every = 20
"#;

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("geardyn-it-study-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn bytes(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn the_table_is_byte_identical_on_1_and_2_threads_and_as_3_merged_shards() {
    let plan = Plan::from_text(STUDY, "determinism.toml", None).unwrap();
    assert_eq!(plan.runs(), 12);
    let one = scratch("one");
    let two = scratch("two");
    let s1 = run_shard(&plan, Shard::ALL, 1, &one, &Silent).unwrap();
    let s2 = run_shard(&plan, Shard::ALL, 2, &two, &Silent).unwrap();
    assert_eq!((s1.computed_runs, s1.reused_runs), (12, 0));
    assert_eq!(s1.status, s2.status);
    let parts: Vec<PathBuf> = (0..3).map(|i| scratch(&format!("part{i}"))).collect();
    for (i, d) in parts.iter().enumerate() {
        // Shards on different thread counts too.
        let s = run_shard(&plan, Shard { index: i, count: 3 }, 1 + i % 2, d, &Silent).unwrap();
        assert_eq!(s.runs, 4);
    }
    let merged = scratch("merged");
    // Merge in a scrambled order: the result does not depend on it.
    let order = vec![parts[2].clone(), parts[0].clone(), parts[1].clone()];
    let m = merge(&order, &merged).unwrap();
    assert_eq!((m.runs, m.shards), (12, 3));
    for f in ["results.parquet", "results.csv", "schema.json"] {
        let a = bytes(&one.join(f));
        assert!(a == bytes(&two.join(f)), "{f}: 1 vs 2 threads");
        assert!(a == bytes(&merged.join(f)), "{f}: unsharded vs merged");
    }
    // Series: the unsharded file holds every run's rows, the shards' files
    // together the same rows.
    let series =
        StudyTable::from_parquet(&bytes(&one.join("series/shard-0-of-1.parquet"))).unwrap();
    let mut parts_rows = 0;
    for i in 0..3 {
        let t = StudyTable::from_parquet(&bytes(
            &merged.join(format!("series/shard-{i}-of-3.parquet")),
        ))
        .unwrap();
        parts_rows += t.rows.len();
    }
    assert_eq!(series.rows.len(), parts_rows);
    assert!(!series.rows.is_empty());

    // A merge with a shard missing, or of another study, is refused.
    let e = merge(&parts[..2], &scratch("bad")).unwrap_err().to_string();
    assert!(e.contains("2/3 is missing"), "{e}");
    let e = merge(&[one.clone(), parts[0].clone()], &scratch("bad2"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("out of 1") || e.contains("shard"), "{e}");
    for d in [one, two, merged].iter().chain(&parts) {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn the_parquet_table_reads_back_with_the_values_the_plan_set_and_diverged_runs_recorded() {
    let plan = Plan::from_text(STUDY, "readback.toml", None).unwrap();
    let dir = scratch("readback");
    run_shard(&plan, Shard::ALL, 2, &dir, &Silent).unwrap();
    // Read with the parquet crate's own row API (not our arrow reader).
    use parquet::file::reader::{FileReader, SerializedFileReader};
    let reader =
        SerializedFileReader::new(std::fs::File::open(dir.join("results.parquet")).unwrap())
            .unwrap();
    let meta = reader.metadata().file_metadata();
    assert_eq!(meta.num_rows(), 12);
    assert_eq!(
        meta.created_by(),
        Some(format!("geardyn {}", env!("CARGO_PKG_VERSION")).as_str())
    );
    let names: Vec<String> = meta
        .schema_descr()
        .columns()
        .iter()
        .map(|c| c.name().to_string())
        .collect();
    assert_eq!(
        names,
        [
            "run",
            "solver.step",
            "mesh.half_backlash_um",
            "k_m",
            "dynamic_factor",
            "dte_rms_ac",
            "status",
            "message",
            "steps",
            "rhs_evaluations"
        ]
    );
    let rows: Vec<parquet::record::Row> = reader
        .get_row_iter(None)
        .unwrap()
        .map(|r| r.unwrap())
        .collect();
    for (r, row) in rows.iter().enumerate() {
        use parquet::record::RowAccessor;
        assert_eq!(row.get_ulong(0).unwrap(), r as u64);
        let values = plan.values(r);
        for (j, v) in values.iter().enumerate() {
            assert_eq!(
                row.get_double(1 + j).unwrap(),
                v.as_float().unwrap(),
                "run {r}"
            );
        }
        let step = values[0].as_float().unwrap();
        let status = row.get_string(6).unwrap();
        let message = row.get_string(7).unwrap();
        if step > 1e-5 {
            // The diverging point (see STUDY) is a row with its status, its
            // message naming time and coordinate, and null metrics.
            assert_eq!(status, "failed", "run {r}: {message}");
            assert!(
                message.contains("diverged") && message.contains("t = "),
                "{message}"
            );
            assert!(
                row.get_double(4).is_err(),
                "run {r}: metric of a failed run is null"
            );
        } else {
            assert_eq!(status, "ok", "run {r}: {message}");
            let k = row.get_double(4).unwrap();
            assert!(k > 1.0 && k < 3.0, "run {r}: dynamic factor {k}");
            // The solver's steps: h = 2e-6 s over 4 ms (RK4 is fixed-step), closed form.
            assert_eq!(row.get_ulong(8).unwrap(), 2000, "run {r}");
        }
    }
    // Our own reader gives the same cells as a recomputation of one run.
    let t = StudyTable::from_parquet(&bytes(&dir.join("results.parquet"))).unwrap();
    let again = plan.compute(5, &Silent);
    assert!(t.rows[5].iter().zip(&again.row).all(|(a, b)| a.same(b)));
    assert!(matches!(t.rows[5][0], Cell::UInt(5)));
    // CSV: header and one line per run.
    let csv = std::fs::read_to_string(dir.join("results.csv")).unwrap();
    assert_eq!(csv.lines().count(), 13);
    assert!(csv.starts_with("run,solver.step,mesh.half_backlash_um,k_m,dynamic_factor"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_rerun_reuses_every_finished_chunk_and_a_folder_of_another_study_is_refused() {
    let plan = Plan::from_text(STUDY, "resume.toml", None).unwrap();
    let dir = scratch("resume");
    let first = run_shard(&plan, Shard { index: 1, count: 2 }, 1, &dir, &Silent).unwrap();
    let table = bytes(&dir.join("results.parquet"));
    // Lose the final table and half the chunks' worth: simulate by rerunning
    // on the finished folder (all reused) …
    let again = run_shard(&plan, Shard { index: 1, count: 2 }, 2, &dir, &Silent).unwrap();
    assert_eq!((again.reused_runs, again.computed_runs), (first.runs, 0));
    assert_eq!(bytes(&dir.join("results.parquet")), table);
    // … and another study (or shard) in the same folder is bad input.
    let other = Plan::from_text(&STUDY.replace("seed = 99", "seed = 98"), "o.toml", None).unwrap();
    let e = run_shard(&other, Shard { index: 1, count: 2 }, 1, &dir, &Silent).unwrap_err();
    assert!(e.is_input() && e.to_string().contains("fingerprint"), "{e}");
    let e = run_shard(&plan, Shard::ALL, 1, &dir, &Silent).unwrap_err();
    assert!(e.is_input(), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_rack_and_pinion_is_period_1_without_impact_at_low_speed_and_impacts_near_resonance() {
    // scenarios/mechanism-rack-pinion.toml: linear mesh mode 3585 Hz, reached
    // by the mesh frequency 20 n/60 at n = 10 756 rpm (the file's comment);
    // the static deflection is 0.2 b, so a response of more than 0.8 b
    // amplitude leaves the loaded flank. Far below resonance (6500 rpm,
    // 0.6 of it) the response is the forced period-1 orbit in permanent
    // contact (the linear regime).
    let file = geardyn::model::mechanism::MechanismFile::parse(
        geardyn::scenario::mechanism::EXAMPLES[1].1,
        "rack-pinion",
    )
    .unwrap();
    let settings = geardyn::nonlinear::BifurcationSettings {
        start: 6500.0,
        end: 11500.0,
        points: 6,
        transient_periods: 150,
        sampled_periods: 48,
        ..Default::default()
    };
    let r = geardyn::study::bifurcation::mechanism_bifurcation(&file, "contact", &settings, 40)
        .unwrap();
    assert_eq!(r.diagram.points.len(), 12);
    assert_eq!(r.loaded_flank.abs(), 1.0);
    let up: Vec<_> = r
        .diagram
        .points
        .iter()
        .zip(&r.points)
        .filter(|(p, _)| p.branch == geardyn::nonlinear::Branch::Up)
        .collect();
    let (low, low_m) = up[0];
    assert_eq!(low.motion_label, "period-1", "{low:?}");
    assert_eq!(
        low_m.impact.unwrap().class,
        geardyn::nonlinear::ImpactClass::NoImpact,
        "{low_m:?}"
    );
    // Near resonance the mesh loses contact on at least one point of a branch.
    let impacting = r
        .points
        .iter()
        .filter(|p| p.impact.is_some_and(|i| i.gap_fraction > 0.0))
        .count();
    assert!(impacting > 0, "{:?}", r.points);
    eprintln!(
        "rack-pinion: {:?}",
        r.diagram
            .points
            .iter()
            .zip(&r.points)
            .map(|(p, m)| (
                p.branch,
                p.parameter,
                p.motion_label.clone(),
                m.impact.map(|i| i.class),
                m.deflection_max - m.deflection_min
            ))
            .collect::<Vec<_>>()
    );
}
