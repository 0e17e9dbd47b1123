//! `geardyn reproduce`: runs the library's reproductions, writes every
//! analysis's files and figures, and renders the sections as `report.md` and
//! `report.json`.
use crate::common::{info, lib_error, prepare_out_dir, Bar};
use anyhow::Result;
use geardyn::reproduce::{self, Section};
use std::path::Path;

/// A figure an analysis drew: its file (relative to the analysis folder) and caption.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Figure {
    /// File name, e.g. `dte.png`.
    pub file: String,
    /// Caption (the image's alt text).
    pub caption: String,
}

impl Figure {
    /// A figure of `file` with `caption`.
    pub fn new(file: &str, caption: &str) -> Self {
        Figure {
            file: file.into(),
            caption: caption.into(),
        }
    }
}

/// A section and the figures written for it (paths relative to the report).
pub struct Written {
    /// The library's section.
    pub section: Section,
    /// Markdown image lines.
    pub figures: Vec<String>,
}

fn figures(prefix: &str, figs: Vec<Figure>) -> Vec<String> {
    figs.into_iter()
        .map(|f| format!("![{}]({prefix}/{})", f.caption, f.file))
        .collect()
}

fn sub(out: &Path, rel: &str) -> Result<std::path::PathBuf> {
    let d = out.join(rel);
    prepare_out_dir(&d)?;
    Ok(d)
}

fn spur_pair(out: &Path) -> Result<Written> {
    let (section, r) = reproduce::spur_pair(&Bar::new()).map_err(lib_error("built-in defaults"))?;
    let mut figs = figures(
        "spur-pair",
        crate::cmd::spur_pair::write_spectrum(&sub(out, "spur-pair")?, &r.spectrum)?,
    );
    figs.extend(figures(
        "spur-pair/sweep",
        crate::cmd::spur_pair::write_sweep(&sub(out, "spur-pair/sweep")?, &r.sweep)?,
    ));
    Ok(Written {
        section,
        figures: figs,
    })
}

fn apvsa(out: &Path) -> Result<Written> {
    use crate::cmd::apvsa as c;
    let (section, r) = reproduce::apvsa().map_err(lib_error("built-in defaults"))?;
    let mut figs = Vec::new();
    let mut put = |name: &str, f: Vec<Figure>| figs.extend(figures(&format!("apvsa/{name}"), f));
    put(
        "stiffness",
        c::write_stiffness(&sub(out, "apvsa/stiffness")?, &r.stiffness)?,
    );
    put(
        "impact",
        c::write_impact(&sub(out, "apvsa/impact")?, &r.impact)?,
    );
    put(
        "nonlinear-effects",
        c::write_nonlinear_effects(&sub(out, "apvsa/nonlinear-effects")?, &r.nonlinear_effects)?,
    );
    put(
        "dynamic-stiffness",
        c::write_dynamic_stiffness(&sub(out, "apvsa/dynamic-stiffness")?, &r.dynamic_stiffness)?,
    );
    put(
        "identify",
        c::write_identify(&sub(out, "apvsa/identify")?, &r.identify)?,
    );
    c::write_compare(&sub(out, "apvsa/compare")?, &r.compare)?;
    Ok(Written {
        section,
        figures: figs,
    })
}

fn reducer(out: &Path) -> Result<Written> {
    use crate::cmd::planetary as c;
    let (section, r) = reproduce::reducer(&Bar::new()).map_err(lib_error("built-in defaults"))?;
    c::write_compare(&sub(out, "reducer/modes_compare")?, &r.table_1)?;
    let mut figs = Vec::new();
    figs.extend(figures(
        "reducer/time",
        c::write_time(&sub(out, "reducer/time")?, &r.time)?,
    ));
    figs.extend(figures(
        "reducer/modes",
        c::write_modes(&sub(out, "reducer/modes")?, &r.modes)?,
    ));
    figs.extend(figures(
        "reducer/campbell",
        c::write_campbell(&sub(out, "reducer/campbell")?, &r.campbell)?,
    ));
    use crate::cmd::housing as h;
    let hr = &r.housing;
    figs.extend(figures(
        "reducer/housing/modes",
        h::write_modes(&sub(out, "reducer/housing/modes")?, &hr.modes)?,
    ));
    crate::output::write_result(
        &sub(out, "reducer/housing/coupled_modes")?,
        &hr.coupled_modes,
    )?;
    let d = sub(out, "reducer/housing/coupled_time")?;
    crate::output::write_result(&d, &hr.time)?;
    figs.extend(figures(
        "reducer/housing/coupled_time",
        h::write_sensor_plot(&d, &hr.time)?,
    ));
    Ok(Written {
        section,
        figures: figs,
    })
}

fn roller_screw(out: &Path) -> Result<Written> {
    use crate::cmd::roller_screw as c;
    let (section, r) = reproduce::roller_screw().map_err(lib_error("built-in defaults"))?;
    let mut figs = Vec::new();
    let mut put =
        |name: &str, f: Vec<Figure>| figs.extend(figures(&format!("roller-screw/{name}"), f));
    put(
        "mesh-stiffness",
        c::write_mesh_stiffness(&sub(out, "roller-screw/mesh-stiffness")?, &r.mesh_stiffness)?,
    );
    put(
        "kinematics",
        c::write_kinematics(&sub(out, "roller-screw/kinematics")?, &r.kinematics)?,
    );
    put(
        "vibration",
        c::write_vibration(&sub(out, "roller-screw/vibration")?, &r.vibration)?,
    );
    put(
        "clearance-sweep",
        c::write_clearance_sweep(
            &sub(out, "roller-screw/clearance-sweep")?,
            &r.clearance_sweep,
        )?,
    );
    put(
        "fault",
        c::write_fault(&sub(out, "roller-screw/fault")?, &r.fault)?,
    );
    c::write_modes(&sub(out, "roller-screw/modes")?, &r.modes)?;
    c::write_axial_readings(&sub(out, "roller-screw/axial-readings")?, &r.axial_readings)?;
    put(
        "clearance-sweep-consistent",
        c::write_clearance_sweep(
            &sub(out, "roller-screw/clearance-sweep-consistent")?,
            &r.clearance_sweep_consistent,
        )?,
    );
    Ok(Written {
        section,
        figures: figs,
    })
}

/// `(caption, path)` of a Markdown image line `![caption](path)`.
fn image_line(line: &str) -> Option<(&str, &str)> {
    let rest = line.strip_prefix("![")?;
    let (caption, rest) = rest.split_once("](")?;
    Some((caption, rest.strip_suffix(')')?))
}

/// The self-contained `report.html`: per section its narrative, every figure
/// inline (the staged PNGs, base64) and the seed-vs-ours table.
fn html_report(out: &Path, written: &[Written]) -> Result<String> {
    use crate::html::{escape, figure, markdown, page, table};
    let mut body = String::from(
        "<p>Generated by <code>geardyn reproduce</code>. Every number the seeds report stands beside ours; the CSV and JSON files are in the sub-folders.</p>\n",
    );
    body.push_str("<ul>\n");
    for w in written {
        body.push_str(&format!(
            "<li><a href=\"#{}\">{}</a></li>\n",
            escape(&w.section.id),
            escape(&w.section.title)
        ));
    }
    body.push_str("</ul>\n");
    for w in written {
        let s = &w.section;
        body.push_str(&format!(
            "<section id=\"{}\">\n<h2>{}</h2>\n",
            escape(&s.id),
            escape(&s.title)
        ));
        body.push_str(&markdown(&s.markdown));
        if !s.comparisons.is_empty() {
            body.push_str("<h3>Seed beside geardyn</h3>\n");
            let rows: Vec<Vec<String>> = s
                .comparisons
                .iter()
                .map(|c| {
                    let q = if c.reading.is_empty() {
                        c.quantity.to_string()
                    } else {
                        format!("{} [{}]", c.quantity, c.reading)
                    };
                    vec![
                        q,
                        c.seed.to_string(),
                        c.ours.to_string(),
                        c.difference.to_string(),
                    ]
                })
                .collect();
            body.push_str(&table(
                &["quantity", "seed", "geardyn", "difference"],
                &rows,
            ));
        }
        for (caption, rel) in w.figures.iter().filter_map(|f| image_line(f)) {
            let png = std::fs::read(crate::stage::resolve(&out.join(rel)))
                .map_err(|e| anyhow::anyhow!("report.html: cannot read figure {rel}: {e}"))?;
            body.push_str(&figure(&png, &format!("{caption} ({rel})")));
        }
        body.push_str("</section>\n");
    }
    Ok(page("geardyn seed reproductions", &body))
}

/// Which reproductions `geardyn reproduce` runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Target {
    /// Every one.
    All,
    /// The core spur pair.
    SpurPair,
    /// Seed 000.
    Apvsa,
    /// Seed 001.
    Reducer,
    /// Seed 002.
    RollerScrew,
}

/// Runs the reproductions of `target` into `out` and writes the report.
pub fn run(target: Target, out: &Path) -> Result<()> {
    prepare_out_dir(out)?;
    type Runner = fn(&Path) -> Result<Written>;
    let all: [(Target, &str, &str, Runner); 4] = [
        (
            Target::SpurPair,
            "spur-pair",
            "Spur pair (core model)",
            spur_pair,
        ),
        (Target::Apvsa, "apvsa", "APVSA (seed 000)", apvsa),
        (
            Target::Reducer,
            "reducer",
            "Two-stage planetary reducer (seed 001)",
            reducer,
        ),
        (
            Target::RollerScrew,
            "roller-screw",
            "Planetary roller screw (seed 002)",
            roller_screw,
        ),
    ];
    let mut written = Vec::new();
    let mut failures = Vec::new();
    for (t, id, title, runner) in all {
        if target != Target::All && target != t {
            continue;
        }
        info(format!("reproduce {id} ..."));
        match runner(out) {
            Ok(w) => written.push(w),
            Err(e) => {
                failures.push(format!("{id}: {e:#}"));
                written.push(Written {
                    section: Section {
                        id: id.into(),
                        title: title.into(),
                        markdown: format!("**Failed:** {e:#}\n"),
                        comparisons: vec![],
                    },
                    figures: vec![],
                });
            }
        }
    }
    let mut md = String::from("# geardyn seed reproductions\n\nGenerated by `geardyn reproduce`. Every number the seeds report stands beside ours; plots are in the sub-folders.\n\n");
    for w in &written {
        md.push_str(&w.section.to_markdown(&w.figures));
    }
    crate::output::write_atomic(&out.join("report.md"), md.as_bytes())?;
    crate::output::write_atomic(
        &out.join("report.html"),
        html_report(out, &written)?.as_bytes(),
    )?;
    let sections: Vec<&Section> = written.iter().map(|w| &w.section).collect();
    crate::output::write_json(&out.join("report.json"), &sections)?;
    info(format!("wrote {}", out.join("report.md").display()));
    if !failures.is_empty() {
        anyhow::bail!(
            "{} reproduction(s) failed: {}",
            failures.len(),
            failures.join("; ")
        );
    }
    Ok(())
}
