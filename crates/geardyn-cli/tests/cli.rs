//! End-to-end checks of the `geardyn` binary: the README commands, JSON on
//! stdout, exit code 2 and one clear line for bad input.
use std::path::PathBuf;
use std::process::{Command, Output};

fn geardyn(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_geardyn"))
        .args(args)
        .output()
        .expect("geardyn runs")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("geardyn-cli-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).to_string()
}

#[test]
fn example_then_time_writes_csv_summary_and_plots() {
    let dir = tmp("time");
    let scenario = dir.join("s.toml");
    let ex = geardyn(&["example", "spur-pair"]);
    assert!(ex.status.success());
    std::fs::write(&scenario, &ex.stdout).unwrap();
    let out = dir.join("out");
    let o = geardyn(&[
        "spur-pair",
        "time",
        "--params",
        scenario.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value =
        serde_json::from_slice(&o.stdout).expect("stdout is one JSON document");
    // The example runs below resonance with stiffness variation and
    // transmission error: the dynamic factor exceeds 1 (F_max > F_m).
    assert!(v["stats"]["steps"].as_u64().unwrap() > 0);
    assert!(v["dynamic_factor"].as_f64().unwrap() > 1.0);
    for f in ["time.csv", "summary.json", "dte.png", "mesh_force.png"] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let csv = std::fs::read_to_string(out.join("time.csv")).unwrap();
    assert!(csv.starts_with("t,dte,dte_velocity"));
    // No temporary files left behind.
    assert!(std::fs::read_dir(&out).unwrap().all(|e| !e
        .unwrap()
        .file_name()
        .to_string_lossy()
        .contains(".tmp")));
}

#[test]
fn sweep_json_reports_the_backlash_jump() {
    let o = geardyn(&["spur-pair", "sweep", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(!v["jumps"].as_array().unwrap().is_empty());
    assert_eq!(v["points"].as_array().unwrap().len(), 122);
}

fn assert_input_error(o: &Output, needles: &[&str]) {
    assert_eq!(o.status.code(), Some(2), "stderr: {}", stderr(o));
    let e = stderr(o);
    assert_eq!(e.trim().lines().count(), 1, "one line expected: {e}");
    for n in needles {
        assert!(e.contains(n), "'{n}' not in: {e}");
    }
    assert!(!e.contains("panicked"));
    assert!(o.stdout.is_empty());
}

#[test]
fn bad_input_gives_one_line_and_exit_code_2() {
    let dir = tmp("bad");
    let ex = String::from_utf8(geardyn(&["example", "spur-pair"]).stdout).unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    let cases: Vec<(String, Vec<&str>)> = vec![
        (
            write(
                "unknown.toml",
                &ex.replace("[mesh]", "[mesh]\nstifness_mean = 1.0"),
            ),
            vec!["unknown.toml", "stifness_mean"],
        ),
        (
            write(
                "type.toml",
                &ex.replace("stiffness_mean = 3.0e8", "stiffness_mean = \"high\""),
            ),
            vec!["type.toml", "mesh.stiffness_mean"],
        ),
        (
            write(
                "duplicate.toml",
                &ex.replace("[gears]", "[gears]\npinion_teeth = 30"),
            ),
            vec!["duplicate.toml", "gears.pinion_teeth"],
        ),
        (
            write(
                "negative.toml",
                &ex.replace("pinion_inertia = 4.8769e-4", "pinion_inertia = -2.0"),
            ),
            vec!["negative.toml", "pinion_inertia", "kg·m²", "> 0"],
        ),
        (
            write("zerostep.toml", &ex.replace("step = 2e-6", "step = 0.0")),
            vec!["zerostep.toml", "solver.step", "s"],
        ),
        (
            write(
                "nan.toml",
                &ex.replace("stiffness_mean = 3.0e8", "stiffness_mean = nan"),
            ),
            vec!["nan.toml", "mesh.stiffness_mean", "N/m"],
        ),
    ];
    for (file, needles) in cases {
        let o = geardyn(&["spur-pair", "time", "--params", &file, "--json"]);
        assert_input_error(&o, &needles);
    }
    let o = geardyn(&["spur-pair", "time", "--params", "/nonexistent/x.toml"]);
    assert_input_error(&o, &["/nonexistent/x.toml"]);
    // Unwritable output folder: a path below a regular file.
    let file = write("plain", "x");
    let o = geardyn(&["spur-pair", "time", "-o", &format!("{file}/sub")]);
    assert_input_error(&o, &["output folder"]);
}

#[test]
fn spectrum_of_a_csv_column_finds_the_tone() {
    // 1 s of a 50 Hz sine sampled at 1 kHz: the dominant peak is 50 Hz (closed form).
    let dir = tmp("spec");
    let mut text = String::from("t,x\n");
    for k in 0..1000 {
        let t = k as f64 / 1000.0;
        text.push_str(&format!(
            "{t},{}\n",
            (std::f64::consts::TAU * 50.0 * t).sin()
        ));
    }
    let f = dir.join("sig.csv");
    std::fs::write(&f, text).unwrap();
    let o = geardyn(&["spectrum", f.to_str().unwrap(), "--column", "x", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!((v["dominant"]["frequency_hz"].as_f64().unwrap() - 50.0).abs() < 0.05);
    let o = geardyn(&["spectrum", f.to_str().unwrap(), "--column", "nope"]);
    assert_input_error(&o, &["nope"]);
}

/// `geardyn roller-screw modes --json`: one JSON document whose damped modes
/// include the nut's axial mode; a bad `[run]`/`[clearance_sweep]` value is
/// one line naming the file and field.
#[test]
fn roller_screw_modes_json_and_bad_input() {
    let o = geardyn(&["roller-screw", "modes", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("one JSON document");
    // 11 + 4 n_r coordinates with the example's 5 rollers.
    assert_eq!(v["dofs"], 31);
    let damped = v["damped"].as_array().unwrap();
    let nut = damped
        .iter()
        .find(|m| m["dominant_coordinate"] == "z_N")
        .expect("a nut axial mode");
    // The 3-DOF axial chain of the example (screw on its bearing, rollers
    // between the thread stiffnesses, nut; tests/it/roller_screw.rs solves it)
    // puts the nut mode at 5183 Hz; the damped full model's natural frequency
    // |s|/2π sits 1.1 % above it (measured), so 3 % is allowed.
    let f = nut["frequency_hz"].as_f64().unwrap();
    assert!((f / 5183.0 - 1.0).abs() < 0.03, "{f}");

    let dir = tmp("roller-bad");
    let ex = String::from_utf8(geardyn(&["example", "roller-screw"]).stdout).unwrap();
    for (name, from, to, needles) in [
        (
            "oversample.toml",
            "oversample = 10",
            "oversample = 0",
            vec!["oversample.toml", "run.oversample"],
        ),
        (
            "reversing.toml",
            "reversing_load_frequency_hz = 20.0",
            "reversing_load_frequency_hz = 50000.0",
            vec![
                "reversing.toml",
                "clearance_sweep.reversing_load_frequency_hz",
                "Hz",
            ],
        ),
    ] {
        assert!(ex.contains(from), "{from} not in the example");
        let p = dir.join(name);
        std::fs::write(&p, ex.replace(from, to)).unwrap();
        let o = geardyn(&[
            "roller-screw",
            "clearance-sweep",
            "--params",
            p.to_str().unwrap(),
            "--json",
        ]);
        assert_input_error(&o, &needles);
    }
}

/// A run that diverges is not bad input: exit code 1 and one line with the
/// time and the coordinate; nothing on standard output.
#[test]
fn a_diverging_run_exits_1_and_names_time_and_coordinate() {
    // Forward Euler on the undamped pair with ω_n h = 2 (ω_n = 2π 6220.7 Hz
    // for the example): the amplitude grows by sqrt(1 + (ω_n h)²) per step.
    let dir = tmp("diverge");
    let ex = String::from_utf8(geardyn(&["example", "spur-pair"]).stdout).unwrap();
    let text = ex
        .replace("method = \"dopri\"", "method = \"euler\"")
        .replace("step = 2e-6", "step = 5.1e-5")
        .replace("damping_ratio = 0.05", "damping_ratio = 0.0");
    let p = dir.join("euler.toml");
    std::fs::write(&p, text).unwrap();
    let o = geardyn(&[
        "spur-pair",
        "time",
        "--params",
        p.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(1), "stderr: {}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("diverged at t =") && e.contains("coordinate"),
        "{e}"
    );
    assert_eq!(e.trim().lines().count(), 1, "{e}");
    assert!(o.stdout.is_empty());
}

/// `modes-compare` on geardyn's own `modes.csv`: the descriptor columns are
/// not shape coordinates, so every mode's MAC with itself is 1 and the
/// Table 1 errors are 0.
#[test]
fn modes_compare_reads_geardyns_own_modes_csv() {
    let dir = tmp("modes-rt");
    let out = dir.join("modes");
    let o = geardyn(&["planetary", "modes", "-o", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = out.join("modes.csv");
    let o = geardyn(&[
        "modes-compare",
        "--reference",
        csv.to_str().unwrap(),
        "--model",
        csv.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["max_rel_error"].as_f64().unwrap(), 0.0);
    let mac = v["mac"].as_array().unwrap();
    let mut off = Vec::new();
    for (i, row) in mac.iter().enumerate() {
        let d = row[i].as_f64().unwrap();
        assert!((d - 1.0).abs() < 1e-9, "MAC[{i}][{i}] = {d}");
        for (j, x) in row.as_array().unwrap().iter().enumerate() {
            if j != i {
                off.push(x.as_f64().unwrap());
            }
        }
    }
    // Two different modes: the unweighted MAC of two mass-orthogonal modes is
    // not 0 in general (coordinates of different bodies and units), but
    // modes of different symmetry classes are orthogonal outright: measured,
    // the median pair of the 36 modes reads 3e-31 and the largest 0.64
    // (modes 23 and 29). With the descriptor columns read as coordinates
    // (issue 14 item 4) every pair shared them and read up to 0.96.
    off.sort_by(f64::total_cmp);
    let median = off[off.len() / 2];
    let largest = off[off.len() - 1];
    eprintln!("MAC of two different modes: median {median:e}, largest {largest}");
    assert!(median < 1e-6, "median off-diagonal MAC {median}");
    assert!(largest < 0.9, "largest off-diagonal MAC {largest}");
}

/// Issue 14 item 7: results carry no wall-clock numbers, so two identical
/// runs of `apvsa identify` and `planetary time` (shortened) write
/// byte-identical `summary.json` files.
#[test]
fn identical_runs_write_identical_summaries() {
    let dir = tmp("identical");
    for (name, args) in [
        (
            "identify",
            &["apvsa", "identify", "--set", "identify.duration=0.2"][..],
        ),
        (
            "planetary",
            &[
                "planetary",
                "time",
                "--set",
                "time.t_end_s=0.05",
                "--set",
                "time.steady_after_s=0.02",
            ][..],
        ),
    ] {
        let mut summaries = Vec::new();
        for run in ["a", "b"] {
            let out = dir.join(format!("{name}-{run}"));
            let mut a = args.to_vec();
            a.extend(["-o", out.to_str().unwrap()]);
            let o = geardyn(&a);
            assert!(o.status.success(), "{name}: {}", stderr(&o));
            summaries.push(std::fs::read(out.join("summary.json")).unwrap());
        }
        assert!(!summaries[0].is_empty(), "{name}");
        assert!(
            summaries[0] == summaries[1],
            "{name}: the two summaries differ"
        );
        let text = String::from_utf8(summaries.remove(0)).unwrap();
        for word in ["elapsed", "wall", "seconds_taken", "runtime"] {
            assert!(!text.contains(word), "{name}: `{word}` in summary.json");
        }
    }
}

/// `identify --data`: a CSV error names the CSV (not the scenario file),
/// the row and the column; exit 2.
#[test]
fn identify_csv_errors_name_the_csv_row_and_column() {
    let dir = tmp("identify-csv");
    let out = dir.join("sim");
    // The simulated record of a short run is written as data.csv: a valid
    // --data file to break.
    let o = geardyn(&[
        "apvsa",
        "identify",
        "--set",
        "identify.duration=0.05",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let good = std::fs::read_to_string(out.join("data.csv")).unwrap();
    let lines: Vec<&str> = good.lines().collect();
    assert!(lines.len() > 200, "{} rows", lines.len());
    let header: Vec<&str> = lines[0].split(',').collect();
    let with_row = |row: usize, cell: usize, value: &str| {
        let mut l: Vec<String> = lines.iter().map(|s| s.to_string()).collect();
        let mut cells: Vec<String> = l[row - 1].split(',').map(String::from).collect();
        cells[cell] = value.into();
        l[row - 1] = cells.join(",");
        l.join("\n") + "\n"
    };
    let column = |name: &str| header.iter().position(|h| *h == name).unwrap();
    for (file, text, needles) in [
        (
            "word.csv",
            with_row(7, column("omega_ring"), "fast"),
            vec!["word.csv", "row 7", "omega_ring"],
        ),
        (
            "nan.csv",
            with_row(9, column("spring_torque"), "NaN"),
            vec!["nan.csv", "row 9", "spring_torque", "finite"],
        ),
        (
            "gap.csv",
            with_row(50, column("t"), "1.0"),
            vec!["gap.csv", "row 50", "column t"],
        ),
        (
            "short.csv",
            lines[..20].join("\n") + "\n",
            vec!["short.csv", "rows"],
        ),
    ] {
        let p = dir.join(file);
        std::fs::write(&p, text).unwrap();
        let o = geardyn(&["apvsa", "identify", "--data", p.to_str().unwrap(), "--json"]);
        assert_input_error(&o, &needles);
        assert!(!stderr(&o).contains("built-in defaults"), "{}", stderr(&o));
    }
}

/// Planetary files written before `[solver]` existed name the move.
#[test]
fn planetary_old_integrator_field_names_its_new_place() {
    let dir = tmp("old-planetary");
    let ex = String::from_utf8(geardyn(&["example", "reducer"]).stdout).unwrap();
    let p = dir.join("old.toml");
    std::fs::write(
        &p,
        ex.replace("oversample = 4 ", "integrator = \"hht\"\noversample = 4 "),
    )
    .unwrap();
    let o = geardyn(&["planetary", "modes", "--params", p.to_str().unwrap()]);
    assert_input_error(&o, &["old.toml", "time.integrator", "[solver] method"]);
}

/// A partial file merges onto the defaults and `--set` overrides a field by
/// its dotted path: halving the speed halves the mesh frequency
/// (z_1 n / 60 = 25 · 4500 / 60 = 1875 Hz, closed form); a bad `--set`
/// names itself.
#[test]
fn partial_files_and_set_overrides() {
    let dir = tmp("partial");
    let p = dir.join("partial.toml");
    std::fs::write(&p, "[run]\nduration = 0.004\nsteady_state_from = 0.002\n").unwrap();
    let o = geardyn(&[
        "spur-pair",
        "time",
        "--params",
        p.to_str().unwrap(),
        "--set",
        "load.speed_rpm=4500",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!((v["mesh_frequency_hz"].as_f64().unwrap() - 1875.0).abs() < 1e-9);
    assert_eq!(v["steady_state_from"].as_f64().unwrap(), 0.002);
    let o = geardyn(&["spur-pair", "time", "--set", "mesh.half_backlash_um=-1"]);
    assert_input_error(&o, &["--set", "half_backlash"]);
    let o = geardyn(&["spur-pair", "time", "--set", "mesh.no_such_field=1"]);
    assert_input_error(&o, &["no_such_field"]);
}

fn names_in(dir: &std::path::Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .collect();
    v.sort();
    v
}

/// A symbolic link planted at an output name is replaced, never written
/// through; a failed run into a folder that holds a complete set leaves that
/// set as it was (no mixed set) and no staging folder behind.
#[cfg(unix)]
#[test]
fn outputs_replace_planted_links_and_a_failed_run_keeps_the_old_set() {
    let dir = tmp("staging");
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    let victim = dir.join("victim.txt");
    std::fs::write(&victim, "precious").unwrap();
    std::os::unix::fs::symlink(&victim, out.join("time.csv")).unwrap();
    let short = [
        "--set",
        "run.duration=0.004",
        "--set",
        "run.steady_state_from=0.002",
    ];
    let mut args = vec!["spur-pair", "time", "-o", out.to_str().unwrap()];
    args.extend(short);
    let o = geardyn(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "precious");
    let meta = std::fs::symlink_metadata(out.join("time.csv")).unwrap();
    assert!(meta.file_type().is_file(), "time.csv is a regular file now");
    let before: Vec<(String, Vec<u8>)> = names_in(&out)
        .into_iter()
        .map(|n| (n.clone(), std::fs::read(out.join(&n)).unwrap()))
        .collect();
    assert!(
        before.iter().all(|(n, _)| !n.starts_with('.')),
        "{before:?}"
    );
    // The same command with a diverging explicit Euler step (ω_n h ≈ 2, see
    // `a_diverging_run_exits_1_and_names_time_and_coordinate`).
    let mut bad = args.clone();
    bad.extend([
        "--set",
        "solver.method=\"euler\"",
        "--set",
        "solver.step=5.1e-5",
        "--set",
        "mesh.damping_ratio=0.0",
    ]);
    let o = geardyn(&bad);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let after: Vec<(String, Vec<u8>)> = names_in(&out)
        .into_iter()
        .map(|n| (n.clone(), std::fs::read(out.join(&n)).unwrap()))
        .collect();
    assert_eq!(before, after, "the failed run changed the output folder");
}

/// SIGINT during a run: exit code 130, and neither a staging folder nor a
/// temporary file is left in the output folder.
#[cfg(unix)]
#[test]
fn an_interrupted_run_leaves_no_staging_or_temporary_files() {
    let dir = tmp("sigint");
    let out = dir.join("out");
    // 2 s of the pair at 200 kHz: long enough to be interrupted.
    let mut child = Command::new(env!("CARGO_BIN_EXE_geardyn"))
        .args(["spur-pair", "time", "-o", out.to_str().unwrap()])
        .args([
            "--set",
            "run.duration=2.0",
            "--set",
            "run.steady_state_from=0.1",
        ])
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    // Wait until the staging folder exists (the run has started).
    let t0 = std::time::Instant::now();
    while !(out.is_dir()
        && names_in(&out)
            .iter()
            .any(|n| n.starts_with(".geardyn-staging-")))
    {
        assert!(t0.elapsed().as_secs() < 60, "no staging folder appeared");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let pid = child.id().to_string();
    let k = Command::new("kill").args(["-INT", &pid]).status().unwrap();
    assert!(k.success());
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130), "{status:?}");
    assert_eq!(names_in(&out), Vec::<String>::new());
}

/// The visible entries of `dir` (names not starting with `.`) with their bytes.
fn visible_set(dir: &std::path::Path) -> Vec<(String, Vec<u8>)> {
    names_in(dir)
        .into_iter()
        .filter(|n| !n.starts_with('.'))
        .map(|n| (n.clone(), std::fs::read(dir.join(&n)).unwrap()))
        .collect()
}

/// Writes a complete short `spur-pair time` set into `out` (the "old set"
/// that an interrupted run must leave as it was).
fn old_set(out: &std::path::Path) -> Vec<(String, Vec<u8>)> {
    let o = geardyn(&[
        "spur-pair",
        "time",
        "-o",
        out.to_str().unwrap(),
        "--set",
        "run.duration=0.004",
        "--set",
        "run.steady_state_from=0.002",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let set = visible_set(out);
    let names: Vec<&str> = set.iter().map(|(n, _)| n.as_str()).collect();
    assert!(
        names.contains(&"time.csv") && names.contains(&"summary.json"),
        "{names:?}"
    );
    set
}

/// Starts a long `spur-pair time -o out` (20 s at the default 200 kHz: far
/// longer than the test waits) and returns once its `time.csv` is streaming
/// into the staging folder (a staged file holds data). Returns the child
/// and the staging folder.
#[cfg(unix)]
#[allow(clippy::zombie_processes)] // the child is returned: every caller waits for it
fn streaming_run(out: &std::path::Path) -> (std::process::Child, PathBuf) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_geardyn"))
        .args(["spur-pair", "time", "-o", out.to_str().unwrap()])
        .args([
            "--set",
            "run.duration=20.0",
            "--set",
            "run.steady_state_from=0.1",
        ])
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let t0 = std::time::Instant::now();
    loop {
        if t0.elapsed().as_secs() > 120 {
            let _ = child.kill();
            let _ = child.wait();
            panic!("no streamed data appeared");
        }
        let staging = names_in(out)
            .into_iter()
            .find(|n| n.starts_with(".geardyn-staging-"))
            .map(|n| out.join(n));
        if let Some(st) = staging {
            let streamed = std::fs::read_dir(&st).is_ok_and(|mut r| {
                r.any(|e| {
                    e.and_then(|e| e.metadata())
                        .is_ok_and(|m| m.is_file() && m.len() > 0)
                })
            });
            if streamed {
                return (child, st);
            }
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
}

/// kill -9 while `time.csv` streams (no handler can run): the output folder
/// still holds exactly the complete old set; what the run left is one hidden
/// staging folder, private to the user (mode 0700), holding the partial
/// files; the next run into the folder removes it (its process is gone) and
/// commits a complete new set.
#[cfg(unix)]
#[test]
fn a_killed_run_leaves_the_old_set_and_a_private_staging_folder_the_next_run_removes() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tmp("sigkill");
    let out = dir.join("out");
    let before = old_set(&out);
    let (mut child, staging) = streaming_run(&out);
    let k = Command::new("kill")
        .args(["-KILL", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(k.success());
    let status = child.wait().unwrap();
    assert_eq!(status.code(), None, "killed by a signal: {status:?}");
    assert_eq!(visible_set(&out), before, "the old set changed");
    let hidden: Vec<String> = names_in(&out)
        .into_iter()
        .filter(|n| n.starts_with('.'))
        .collect();
    let staging_name = staging.file_name().unwrap().to_string_lossy().to_string();
    assert_eq!(
        hidden,
        vec![staging_name],
        "only the staging folder is left"
    );
    let mode = std::fs::metadata(&staging).unwrap().permissions().mode();
    assert_eq!(mode & 0o777, 0o700, "staging folder mode {mode:o}");
    // The next run: the dead process's staging folder goes, a new set lands.
    let after = old_set(&out);
    assert_eq!(
        names_in(&out).iter().filter(|n| n.starts_with('.')).count(),
        0,
        "{:?}",
        names_in(&out)
    );
    assert_eq!(
        after.iter().map(|(n, _)| n).collect::<Vec<_>>(),
        before.iter().map(|(n, _)| n).collect::<Vec<_>>()
    );
}

/// SIGTERM (like SIGINT) while `time.csv` streams: the handler removes the
/// staging folder and exits 130; the output folder holds exactly the old set.
#[cfg(unix)]
#[test]
fn a_terminated_run_removes_its_staging_folder_and_keeps_the_old_set() {
    for (signal, name) in [("-TERM", "sigterm"), ("-INT", "sigint-set")] {
        let dir = tmp(name);
        let out = dir.join("out");
        let before = old_set(&out);
        let (mut child, _) = streaming_run(&out);
        let k = Command::new("kill")
            .args([signal, &child.id().to_string()])
            .status()
            .unwrap();
        assert!(k.success());
        let status = child.wait().unwrap();
        assert_eq!(status.code(), Some(130), "{signal}: {status:?}");
        assert_eq!(visible_set(&out), before, "{signal}: the old set changed");
        assert_eq!(
            names_in(&out).len(),
            before.len(),
            "{signal}: {:?}",
            names_in(&out)
        );
    }
}

/// Issue 14 item 3, the exit-code contract both ways: a step-limited run
/// exits 1 with its time; bad input exits 2 naming its field (an output rate
/// that leaves too few samples, one so high it would be a single sample, a
/// NaN flag, a parameter file that never ends); no case exits 0.
#[test]
fn exit_codes_keep_the_contract_both_ways() {
    let o = geardyn(&["spur-pair", "time", "--set", "solver.step=1e-300", "--json"]);
    assert_eq!(o.status.code(), Some(1), "stderr: {}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("step limit") && e.contains("t ="), "{e}");
    assert_eq!(e.trim().lines().count(), 1, "{e}");
    assert!(o.stdout.is_empty());

    let o = geardyn(&[
        "spur-pair",
        "time",
        "--set",
        "run.sample_rate_hz=10",
        "--json",
    ]);
    assert_input_error(&o, &["run.sample_rate_hz", "Hz"]);
    let o = geardyn(&[
        "spur-pair",
        "time",
        "--set",
        "run.sample_rate_hz=1e308",
        "--json",
    ]);
    assert_input_error(&o, &["run.sample_rate_hz", "Hz"]);
    let o = geardyn(&["spur-pair", "time", "--params", "/dev/zero", "--json"]);
    assert_input_error(&o, &["/dev/zero", "MiB"]);

    let dir = tmp("exit-codes");
    let o = geardyn(&["spur-pair", "time", "-o", dir.join("run").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "stderr: {}", stderr(&o));
    let csv = dir.join("run/time.csv");
    let o = geardyn(&[
        "spectrum",
        csv.to_str().unwrap(),
        "--column",
        "dte",
        "--from",
        "NaN",
        "--json",
    ]);
    assert_input_error(&o, &["--from"]);
}

/// Issue 14 item 6: `spur-pair time -o` streams its samples; the streamed
/// `time.csv` holds every sample (rows = duration × rate + 1) and the same
/// statistics as `--json` without `-o` (the same one-pass reduction).
#[test]
fn a_streamed_time_csv_is_complete_and_agrees_with_json() {
    let dir = tmp("streamed");
    let out = dir.join("run");
    let o = geardyn(&["spur-pair", "time", "-o", out.to_str().unwrap(), "--json"]);
    assert_eq!(o.status.code(), Some(0), "stderr: {}", stderr(&o));
    let with_files: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let o = geardyn(&["spur-pair", "time", "--json"]);
    let bare: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for k in [
        "dte_mean",
        "dte_rms_ac",
        "dynamic_factor",
        "contact_loss_fraction",
        "samples",
    ] {
        assert_eq!(with_files[k], bare[k], "{k}");
    }
    let text = std::fs::read_to_string(out.join("time.csv")).unwrap();
    // Example: 0.05 s at 200 kHz, both ends included (scenarios/spur-pair.toml).
    assert_eq!(text.lines().count(), 1 + 10_001);
    assert_eq!(bare["samples"], 10_001);
    assert!(text.starts_with("t,dte,"), "{}", &text[..40]);
}

/// `mesh-stiffness --teeth`: any external spur pair, potential energy beside
/// ISO 6336-1 Method B (c′ of the 19/48 pair, m = 3.2 mm: 0.8 · 0.975/q′ =
/// 12.83 N/(mm·µm) with q′ = 0.04723 + 0.15551/19 + 0.25791/48, E = 206 GPa),
/// the PE/ISO ratio inside the ±20 % band of docs/models/stiffness.md.
#[test]
fn mesh_stiffness_of_any_spur_pair_beside_iso() {
    let d = tmp("gear-stiffness");
    let o = geardyn(&[
        "mesh-stiffness",
        "--teeth",
        "19,48",
        "--module-mm",
        "3.2",
        "--face-width-mm",
        "16",
        "--samples",
        "90",
        "--json",
        "-o",
        d.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let q = 0.04723 + 0.15551 / 19.0 + 0.25791 / 48.0;
    let c_iso = v["iso"]["c_prime"].as_f64().unwrap() * 1e-9;
    assert!((c_iso - 0.8 * 0.975 / q).abs() < 1e-9, "{c_iso}");
    let ratio = v["c_gamma_alpha_ratio"].as_f64().unwrap();
    assert!((ratio - 1.0).abs() < 0.2, "{ratio}");
    assert!(d.join("mesh_stiffness.csv").is_file());
    assert!(d.join("mesh_stiffness.png").is_file());
    let bad = geardyn(&[
        "mesh-stiffness",
        "--teeth",
        "19,48",
        "--slices",
        "0",
        "--helix-angle-deg",
        "10",
    ]);
    assert_input_error(&bad, &["slices"]);
}

/// `planetary campbell -o`: `campbell.csv` lists every (stage, harmonic,
/// natural line) with its crossing speed on the order line
/// (`f_i = order_hz_per_rpm · n`, closed form), the waterfall and the order
/// tracks are written with their figures (PNG and SVG), and `planetary
/// modes -o` draws the shapes on the mechanism.
#[test]
fn campbell_writes_its_table_waterfall_and_order_tracks() {
    let dir = tmp("campbell");
    let out = dir.join("c");
    let o = geardyn(&[
        "planetary",
        "campbell",
        "--set",
        "campbell.runup_duration_s=0.3",
        "--set",
        "campbell.runup_from_rpm=1000",
        "--set",
        "campbell.runup_to_rpm=1300",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(out.join("campbell.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "stage,harmonic,order_hz_per_rpm,mode_index,mode_hz,mode_kind,crossing_speed_rpm"
    );
    let mut crossings = 0;
    for l in lines {
        let c: Vec<&str> = l.split(',').collect();
        assert_eq!(c.len(), 7, "{l}");
        assert!(
            ["rotational", "translational", "planet", "mixed"].contains(&c[5]),
            "{l}"
        );
        if !c[6].is_empty() {
            let (k, f, n): (f64, f64, f64) = (
                c[2].parse().unwrap(),
                c[4].parse().unwrap(),
                c[6].parse().unwrap(),
            );
            assert!((k * n - f).abs() < 1e-9 * f, "{l}");
            assert!(n <= 3000.0, "{l}");
            crossings += 1;
        }
    }
    assert!(crossings > 0);
    for f in [
        "campbell.png",
        "campbell.svg",
        "waterfall_s1.png",
        "waterfall_s1.svg",
        "waterfall_s1.csv",
        "order_tracks_s1.png",
        "order_tracks_s1.csv",
        "order_tracks_s2.csv",
    ] {
        assert!(out.join(f).is_file(), "{f} missing: {:?}", names_in(&out));
    }
    let tracks = std::fs::read_to_string(out.join("order_tracks_s1.csv")).unwrap();
    assert!(tracks
        .lines()
        .next()
        .unwrap()
        .starts_with("t_s,speed_rpm,s1_h1_hz,s1_h1_amplitude,"));
    let m = dir.join("m");
    let o = geardyn(&["planetary", "modes", "-o", m.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(m.join("mode_drawing.png").is_file() && m.join("mode_drawing.svg").is_file());
}
