//! End-to-end checks of `geardyn study` and `geardyn spur-pair|mechanism
//! bifurcation`: a study killed with SIGKILL resumes to the same table as an
//! uninterrupted run, shards merge, bad input exits 2 naming the field.
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_geardyn"))
}

fn geardyn(args: &[&str]) -> Output {
    bin().args(args).output().expect("geardyn runs")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("geardyn-cli-study-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// 48 spur-pair runs of ~0.1 s each on one thread, saved in chunks of 2:
/// long enough to be killed mid-way.
const STUDY: &str = r#"
[study]
name = "kill test"
model = "spur-pair"
analysis = "time"
seed = 5
chunk_runs = 2
[base]
run.duration = 0.03
run.steady_state_from = 0.015
run.sample_rate_hz = 20000.0
[[vary]]
fields = [{ path = "mesh.half_backlash_um", linear = [0.0, 20.0], points = 6 }]
[[vary]]
sampling = "random"
samples = 8
fields = [{ path = "load.pinion_torque", uniform = [5.0, 40.0] }]
[[metric]]
path = "dynamic_factor"
"#;

fn chunks(dir: &Path) -> usize {
    std::fs::read_dir(dir.join("chunks"))
        .map(|d| {
            d.flatten()
                .filter(|e| e.file_name().to_string_lossy().starts_with("runs-"))
                .count()
        })
        .unwrap_or(0)
}

#[test]
fn a_study_killed_with_sigkill_resumes_to_the_uninterrupted_table() {
    let dir = tmp("kill");
    let study = dir.join("study.toml");
    std::fs::write(&study, STUDY).unwrap();
    let whole = dir.join("whole");
    let o = geardyn(&[
        "study",
        "run",
        s(&study),
        "-o",
        s(&whole),
        "--threads",
        "1",
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(summary["runs"], 48);
    assert_eq!(summary["status"]["ok"], 48);

    // Start it again elsewhere, kill -9 once a few chunks are saved.
    let killed = dir.join("killed");
    let mut child = bin()
        .args([
            "study",
            "run",
            s(&study),
            "-o",
            s(&killed),
            "--threads",
            "1",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while chunks(&killed) < 3 && start.elapsed() < Duration::from_secs(120) {
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap(); // SIGKILL on Unix
    child.wait().unwrap();
    let saved = chunks(&killed);
    assert!(saved >= 3, "no chunk saved before the kill");
    assert!(
        !killed.join("results.parquet").exists(),
        "the study finished before it could be killed: make it longer"
    );

    // Resume: the finished runs are not recomputed, the table is the same bytes.
    let o = geardyn(&[
        "study",
        "run",
        s(&study),
        "-o",
        s(&killed),
        "--threads",
        "2",
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let resumed: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let reused = resumed["reused_runs"].as_u64().unwrap();
    assert!(reused >= 2 * saved as u64, "{resumed}");
    assert_eq!(reused + resumed["computed_runs"].as_u64().unwrap(), 48);
    for f in ["results.parquet", "results.csv"] {
        assert!(
            std::fs::read(whole.join(f)).unwrap() == std::fs::read(killed.join(f)).unwrap(),
            "{f} differs after the resume"
        );
    }

    // Two shards merged give the same bytes too.
    let parts: Vec<PathBuf> = (0..2).map(|i| dir.join(format!("part{i}"))).collect();
    for (i, p) in parts.iter().enumerate() {
        let o = geardyn(&[
            "study",
            "run",
            s(&study),
            "-o",
            s(p),
            "--shard",
            &format!("{i}/2"),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let merged = dir.join("merged");
    let o = geardyn(&[
        "study",
        "merge",
        s(&parts[0]),
        s(&parts[1]),
        "-o",
        s(&merged),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        std::fs::read(whole.join("results.parquet")).unwrap()
            == std::fs::read(merged.join("results.parquet")).unwrap()
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_studies_exit_2_with_the_file_and_field() {
    let dir = tmp("bad");
    let study = dir.join("bad.toml");
    for (text, needle) in [
        (
            STUDY.replace("points = 6", "points = 1"),
            "vary[0].fields[0].points",
        ),
        (
            STUDY.replace("mesh.half_backlash_um", "mesh.half_backlash"),
            "half_backlash",
        ),
        (
            STUDY.replace("[0.0, 20.0]", "[-5.0, 20.0]"),
            "half_backlash_um",
        ),
    ] {
        std::fs::write(&study, text).unwrap();
        let o = geardyn(&["study", "run", s(&study), "-o", s(&dir.join("out"))]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{needle}: {err}");
        assert!(
            err.contains(needle) && err.contains("bad.toml"),
            "{needle}: {err}"
        );
    }
    let o = geardyn(&[
        "study",
        "run",
        s(&study),
        "-o",
        s(&dir.join("out")),
        "--shard",
        "3/3",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--shard"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_example_study_is_the_scenario_file() {
    let o = geardyn(&["example", "study"]);
    assert!(o.status.success());
    let file = std::fs::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/study.toml"
    ))
    .unwrap();
    assert_eq!(o.stdout, file);
}
