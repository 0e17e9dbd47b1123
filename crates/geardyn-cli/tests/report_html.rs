//! `report.html` opened in headless Chromium: the tables' text and every
//! figure decoded to a non-zero size, as the browser renders them.
//!
//! Skipped (with a note on standard error) only when no browser is installed
//! AND `GEARDYN_REQUIRE_BROWSER` is unset; `.ci/run` installs Debian's
//! `chromium` and sets the variable, so in CI a missing browser fails.
use std::path::{Path, PathBuf};
use std::process::Command;

fn geardyn(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_geardyn"))
        .args(args)
        .output()
        .unwrap()
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("geardyn-html-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn browser() -> Option<PathBuf> {
    for name in ["chromium", "chromium-browser", "google-chrome"] {
        let found = std::env::var_os("PATH").and_then(|paths| {
            std::env::split_paths(&paths)
                .map(|d| d.join(name))
                .find(|p| p.is_file())
        });
        if found.is_some() {
            return found;
        }
    }
    None
}

/// The DOM of `page` after load (scripts run), from headless Chromium.
fn rendered_dom(browser: &Path, page: &Path, profile: &Path) -> String {
    let out = Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--no-first-run",
            "--disable-extensions",
            "--virtual-time-budget=15000",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg("--dump-dom")
        .arg(format!("file://{}", page.canonicalize().unwrap().display()))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{} failed: {}",
        browser.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).to_string()
}

/// Every `<img` of `dom` with its `data-decoded="WxH"` size; panics on an
/// image the script did not mark.
fn decoded_sizes(dom: &str) -> Vec<(u32, u32)> {
    dom.split("<img")
        .skip(1)
        .map(|tag| {
            let tag = &tag[..tag.find('>').unwrap()];
            let v = tag.split("data-decoded=\"").nth(1).unwrap_or_else(|| {
                panic!("image without data-decoded: {}", &tag[..tag.len().min(120)])
            });
            let v = &v[..v.find('"').unwrap()];
            let (w, h) = v.split_once('x').unwrap();
            (w.parse().unwrap(), h.parse().unwrap())
        })
        .collect()
}

fn require_browser() -> Option<PathBuf> {
    match browser() {
        Some(b) => Some(b),
        None if std::env::var_os("GEARDYN_REQUIRE_BROWSER").is_some() => {
            panic!("GEARDYN_REQUIRE_BROWSER is set but no chromium is installed (apt-get install chromium)")
        }
        None => {
            eprintln!("skipped: no chromium on PATH and GEARDYN_REQUIRE_BROWSER unset");
            None
        }
    }
}

/// `geardyn reproduce spur-pair`: the seed-vs-ours rows of report.json appear
/// in the rendered table, and every figure decodes to the PNG's 1000 px width.
#[test]
fn reproduce_report_renders_its_tables_and_figures() {
    let Some(b) = require_browser() else {
        return;
    };
    let dir = tmp("reproduce");
    let out = dir.join("out");
    let o = geardyn(&["reproduce", "spur-pair", "-o", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let dom = rendered_dom(&b, &out.join("report.html"), &dir.join("profile"));
    // The table header and every row of report.json, as rendered text.
    assert!(
        dom.contains("<th>quantity</th><th>seed</th><th>geardyn</th><th>difference</th>"),
        "no comparison table in the rendered DOM"
    );
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("report.json")).unwrap()).unwrap();
    let rows = json[0]["comparisons"].as_array().unwrap();
    assert!(!rows.is_empty());
    for r in rows {
        let ours = r["ours"].as_str().unwrap();
        let escaped = ours
            .replace('&', "&amp;")
            .replace('<', "&lt;")
            .replace('>', "&gt;");
        assert!(dom.contains(&escaped), "row value {ours:?} not rendered");
    }
    let sizes = decoded_sizes(&dom);
    // Figures the section lists in report.md (`![caption](path)` lines).
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    let listed = md.lines().filter(|l| l.starts_with("![")).count();
    assert!(listed > 0);
    assert_eq!(
        sizes.len(),
        listed,
        "every figure of report.md inline in report.html"
    );
    // plot.rs draws every single-panel figure 1000 px wide (W), 600 px per panel (H).
    for (w, h) in &sizes {
        assert_eq!(*w, 1000, "decoded width");
        assert!(*h >= 600 && h % 600 == 0, "decoded height {h}");
    }
    assert!(
        dom.contains(&format!("{n} of {n} figures rendered", n = sizes.len())),
        "footer count"
    );
    // Self-contained: nothing fetched from elsewhere.
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(!html.contains("http://") && !html.contains("https://") && !html.contains("src=\"/"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// An analysis with `-o`: the generated report.html shows the result's
/// scalars (the dynamic factor of summary.json) and its figures.
#[test]
fn analysis_report_renders_summary_and_figures() {
    let Some(b) = require_browser() else {
        return;
    };
    let dir = tmp("analysis");
    let out = dir.join("out");
    let o = geardyn(&[
        "spur-pair",
        "time",
        "--set",
        "run.duration=0.01",
        "--set",
        "run.steady_state_from=0.005",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let dom = rendered_dom(&b, &out.join("report.html"), &dir.join("profile"));
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    let k = summary["dynamic_factor"].to_string();
    assert!(
        dom.contains(&format!("<td>dynamic_factor</td><td>{k}</td>")),
        "dynamic factor {k} not in the rendered table"
    );
    let sizes = decoded_sizes(&dom);
    let pngs = std::fs::read_dir(&out)
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .path()
                .extension()
                .is_some_and(|x| x == "png")
        })
        .count();
    assert!(pngs >= 2);
    assert_eq!(sizes.len(), pngs);
    assert!(sizes.iter().all(|(w, h)| *w == 1000 && *h >= 600));
    let _ = std::fs::remove_dir_all(&dir);
}
