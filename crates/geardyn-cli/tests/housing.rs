//! End-to-end checks of `geardyn housing modes|reduce|couple` on the built-in example
//! (`scenarios/housing.toml`: the coarse linear-tetrahedral housing, 8 202 DOF, and
//! `scenarios/housing-coupled.toml`): JSON on stdout, the files of `-o`, exit code 2
//! and one line for bad input.
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn geardyn(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_geardyn"))
        .args(args)
        .output()
        .expect("geardyn runs")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "geardyn-housing-test-{}-{name}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).to_string()
}

fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "{}", stderr(o));
    serde_json::from_slice(&o.stdout).expect("stdout is one JSON document")
}

fn floats(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .expect("an array")
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect()
}

/// Every file of `dir`, and that no staging folder or temporary file is left.
fn files(dir: &Path) -> Vec<String> {
    let names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .collect();
    for n in &names {
        assert!(
            !n.starts_with(".geardyn-staging") && !n.ends_with(".tmp"),
            "left behind: {n}"
        );
    }
    names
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
fn modes_and_reduce_write_their_files_and_the_reduction_bounds_the_modes_from_above() {
    let dir = tmp("modes");
    let out = dir.join("modes");
    let o = geardyn(&[
        "housing",
        "modes",
        "--set",
        "modes=10",
        "--export-matrices",
        "-o",
        out.to_str().unwrap(),
        "--json",
    ]);
    let v = json(&o);
    let hz = floats(&v["frequencies_hz"]);
    assert_eq!(hz.len(), 10);
    // Free–free: the six rigid-body modes first, then elastic modes in ascending order.
    assert_eq!(v["rigid_body_modes"].as_u64(), Some(6));
    assert!(hz[..6].iter().all(|&f| f == 0.0), "{hz:?}");
    assert!(
        hz[6] > 100.0 && hz.windows(2).all(|w| w[0] <= w[1]),
        "{hz:?}"
    );
    let dofs = v["dofs"].as_u64().unwrap() as usize;
    let names = files(&out);
    for f in [
        "modes.csv",
        "summary.json",
        "modes.vtu",
        "frequencies.png",
        "housing_K.mtx",
        "housing_M.mtx",
    ] {
        assert!(names.iter().any(|n| n == f), "{f} missing: {names:?}");
    }
    // summary.json is the same document as stdout.
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary, v);
    // modes.csv: one row per mode, the frequencies as in the JSON.
    let csv = std::fs::read_to_string(out.join("modes.csv")).unwrap();
    let mut lines = csv.lines();
    assert!(lines
        .next()
        .unwrap()
        .starts_with("order,hz,kind_code,residual,4:x"));
    let csv_hz: Vec<f64> = lines
        .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
        .collect();
    // (serde_json's default float parser may miss the last bit: 1e-14 relative)
    assert_eq!(csv_hz.len(), hz.len());
    for (c, j) in csv_hz.iter().zip(&hz) {
        assert!((c - j).abs() <= 1e-14 * j.abs(), "{c} vs {j}");
    }
    // modes.vtu: one point-data vector per mode over the mesh nodes.
    let vtu = std::fs::read_to_string(out.join("modes.vtu")).unwrap();
    assert_eq!(vtu.matches("NumberOfComponents=\"3\"").count() - 1, 10);
    // The Matrix Market header gives the FE model's size.
    let k = std::fs::read_to_string(out.join("housing_K.mtx")).unwrap();
    let size = k.lines().find(|l| !l.starts_with('%')).unwrap();
    assert!(size.starts_with(&format!("{dofs} {dofs} ")), "{size}");

    // Craig–Bampton to the four bearing seats plus 4 fixed-interface modes: a Ritz
    // basis of the same model, so each reduced frequency bounds the full one from
    // above (Rayleigh–Ritz; docs/models/housing.md), and six rigid-body modes remain.
    let red = dir.join("reduce");
    let o = geardyn(&[
        "housing",
        "reduce",
        "--set",
        "reduction.interface_modes=4",
        "-o",
        red.to_str().unwrap(),
        "--json",
    ]);
    let r = json(&o);
    assert_eq!(r["body"]["size"].as_u64(), Some(4 * 6 + 4));
    let rhz = floats(&r["reduced_hz"]);
    assert!(rhz[..6].iter().all(|&f| f.abs() < 1e-3 * hz[6]), "{rhz:?}");
    for j in 6..10 {
        assert!(
            rhz[j] >= hz[j] * (1.0 - 1e-9),
            "mode {}: {} < {}",
            j + 1,
            rhz[j],
            hz[j]
        );
    }
    let names = files(&red);
    for f in [
        "reduced.csv",
        "interface_modes.csv",
        "summary.json",
        "interface_modes.vtu",
    ] {
        assert!(names.iter().any(|n| n == f), "{f} missing: {names:?}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn couple_modes_only_json_and_files() {
    let dir = tmp("couple");
    let o = geardyn(&[
        "housing",
        "couple",
        "--modes-only",
        "--set",
        "modes.count=10",
        "-o",
        dir.to_str().unwrap(),
        "--json",
    ]);
    let v = json(&o);
    let modes = v["modes"]["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 10);
    // Gear and housing coordinates together: the coupled model has both.
    let (g, h, n) = (
        v["modes"]["gear_dofs"].as_u64().unwrap(),
        v["modes"]["housing_dofs"].as_u64().unwrap(),
        v["modes"]["dofs"].as_u64().unwrap(),
    );
    assert!(g > 0 && h > 0 && g + h == n, "{g} + {h} != {n}");
    assert!(v["time"].is_null());
    let hz: Vec<f64> = modes.iter().map(|m| m["hz"].as_f64().unwrap()).collect();
    assert!(hz[0] > 0.0 && hz.windows(2).all(|w| w[0] <= w[1]), "{hz:?}");
    let names = files(&dir);
    for f in ["modes.csv", "summary.json", "coupled_modes.vtu"] {
        assert!(names.iter().any(|n| n == f), "{f} missing: {names:?}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_housing_input_gives_one_line_and_exit_code_2() {
    let o = geardyn(&["housing", "modes", "--set", "material[0].poisson_ratio=0.6"]);
    assert_input_error(&o, &["material[0].poisson_ratio", "0.6", "(-1, 0.5)"]);
    let o = geardyn(&["housing", "modes", "--set", "mesh=no-such-mesh.msh"]);
    assert_input_error(&o, &["no-such-mesh.msh"]);
    let o = geardyn(&[
        "housing",
        "couple",
        "--modes-only",
        "--set",
        "connection[0].seat=nowhere",
    ]);
    assert_input_error(&o, &["connection[0].seat", "nowhere"]);
    // Nothing was written for a refused run.
    let dir = tmp("bad");
    let o = geardyn(&[
        "housing",
        "reduce",
        "--set",
        "modes=-3",
        "-o",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(files(&dir).is_empty());
    std::fs::remove_dir_all(&dir).ok();
}
