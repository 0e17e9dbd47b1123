//! PNG line plots (plotters, bitmap back-end, embedded DejaVu Sans font).
use anyhow::{anyhow, Result};
use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

/// One curve.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend label.
    pub name: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates (same length).
    pub y: Vec<f64>,
    /// Draw markers instead of a line.
    pub points: bool,
}

impl Series {
    /// A line series.
    pub fn line(name: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Series {
            name: name.into(),
            x,
            y,
            points: false,
        }
    }
    /// A marker series.
    #[allow(dead_code)]
    pub fn points(name: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Series {
            name: name.into(),
            x,
            y,
            points: true,
        }
    }
}

/// A plot: title, axis labels, curves and optional vertical markers.
#[derive(Debug, Clone, Default)]
pub struct PlotSpec {
    /// Title.
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// Curves.
    pub series: Vec<Series>,
    /// Vertical marker lines `(x, label)`, e.g. mesh frequencies.
    pub markers: Vec<(f64, String)>,
}

/// Tick label: plain decimals in [1e-2, 1e5), scientific otherwise.
fn tick(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 {
        "0".into()
    } else if (1e-2..1e5).contains(&a) {
        let s = format!("{v:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        format!("{v:.2e}")
    }
}

static FONT: Once = Once::new();

fn register_font() {
    FONT.call_once(|| {
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
    });
}

const COLOURS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

/// Min/max decimation to about `buckets` pairs so that long series plot fast
/// without losing their envelope.
fn decimate(x: &[f64], y: &[f64], buckets: usize) -> Vec<(f64, f64)> {
    let n = x.len().min(y.len());
    if n <= 2 * buckets {
        return x
            .iter()
            .zip(y)
            .map(|(a, b)| (*a, *b))
            .filter(|(a, b)| a.is_finite() && b.is_finite())
            .collect();
    }
    let per = n.div_ceil(buckets);
    let mut out = Vec::with_capacity(2 * buckets + 2);
    for chunk in (0..n).step_by(per) {
        let end = (chunk + per).min(n);
        let (mut imin, mut imax) = (chunk, chunk);
        for i in chunk..end {
            if y[i] < y[imin] {
                imin = i;
            }
            if y[i] > y[imax] {
                imax = i;
            }
        }
        let (a, b) = if imin < imax {
            (imin, imax)
        } else {
            (imax, imin)
        };
        out.push((x[a], y[a]));
        out.push((x[b], y[b]));
    }
    out
}

/// Draws `spec` to the PNG file `path` (1000 × 600), atomically.
pub fn plot(path: &Path, spec: &PlotSpec) -> Result<()> {
    register_font();
    let data: Vec<Vec<(f64, f64)>> = spec
        .series
        .iter()
        .map(|s| decimate(&s.x, &s.y, 1500))
        .collect();
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for d in &data {
        for (x, y) in d {
            x0 = x0.min(*x);
            x1 = x1.max(*x);
            y0 = y0.min(*y);
            y1 = y1.max(*y);
        }
    }
    if !x0.is_finite() {
        (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
    }
    if x1 <= x0 {
        x1 = x0 + 1.0;
    }
    if y1 <= y0 {
        let pad = y0.abs().max(1e-12);
        y0 -= pad;
        y1 += pad;
    }
    let pad = 0.05 * (y1 - y0);
    let (y0, y1) = (y0 - pad, y1 + pad);
    // The bitmap encoder picks the format from the extension: keep `.png`.
    let target = crate::stage::resolve(path);
    let tmp = crate::stage::temporary_path(&target, "tmp.png")?;
    {
        let root = BitMapBackend::new(&tmp, (1000, 600)).into_drawing_area();
        root.fill(&WHITE)
            .map_err(|e| anyhow!("plot {}: {e}", path.display()))?;
        let mut chart = ChartBuilder::on(&root)
            .caption(&spec.title, ("sans-serif", 24))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(80)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| anyhow!("plot {}: {e}", path.display()))?;
        chart
            .configure_mesh()
            .x_desc(&spec.x_label)
            .y_desc(&spec.y_label)
            .label_style(("sans-serif", 15))
            .y_label_formatter(&|v| tick(*v))
            .x_label_formatter(&|v| tick(*v))
            .draw()
            .map_err(|e| anyhow!("plot {}: {e}", path.display()))?;
        for (x, label) in &spec.markers {
            if *x >= x0 && *x <= x1 {
                let style = ShapeStyle::from(&RGBColor(120, 120, 120)).stroke_width(1);
                chart
                    .draw_series(LineSeries::new(vec![(*x, y0), (*x, y1)], style))
                    .map_err(|e| anyhow!("{e}"))?;
                chart
                    .draw_series(std::iter::once(Text::new(
                        label.clone(),
                        (*x, y1 - pad),
                        ("sans-serif", 14),
                    )))
                    .map_err(|e| anyhow!("{e}"))?;
            }
        }
        for (i, (s, d)) in spec.series.iter().zip(&data).enumerate() {
            let colour = COLOURS[i % COLOURS.len()];
            if s.points {
                chart
                    .draw_series(d.iter().map(|p| Circle::new(*p, 3, colour.filled())))
                    .map_err(|e| anyhow!("{e}"))?
                    .label(s.name.clone())
                    .legend(move |(x, y)| Circle::new((x + 10, y), 3, colour.filled()));
            } else {
                // Thick polylines are drawn with mitred joins, which overshoot
                // far past the sharp vertices of a dense spectrum (spikes
                // below zero); dense curves get a 1-pixel line.
                let width = if d.len() > 400 { 1 } else { 2 };
                chart
                    .draw_series(LineSeries::new(
                        d.iter().copied(),
                        colour.stroke_width(width),
                    ))
                    .map_err(|e| anyhow!("{e}"))?
                    .label(s.name.clone())
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                    });
            }
        }
        if spec.series.len() > 1 || spec.series.iter().any(|s| !s.name.is_empty()) {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .label_font(("sans-serif", 15))
                .draw()
                .map_err(|e| anyhow!("{e}"))?;
        }
        root.present()
            .map_err(|e| anyhow!("plot {}: {e}", path.display()))?;
    }
    std::fs::rename(&tmp, &target).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        anyhow!("plot {}: {e}", path.display())
    })?;
    Ok(())
}

/// Shorthand: a plot of `series` with a title and axis labels.
pub fn line_plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: Vec<Series>,
) -> Result<()> {
    plot(
        path,
        &PlotSpec {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series,
            markers: vec![],
        },
    )
}

/// A scatter plot of every point of `series` (no decimation: a bifurcation
/// diagram or a Poincaré map is the cloud itself), markers of `radius`
/// pixels, to the PNG file `path` (1000 × 600), atomically.
pub fn scatter_plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: Vec<Series>,
    radius: u32,
) -> Result<()> {
    register_font();
    let finite = |s: &Series| {
        s.x.iter()
            .zip(&s.y)
            .filter(|(x, y)| x.is_finite() && y.is_finite())
            .map(|(x, y)| (*x, *y))
            .collect::<Vec<(f64, f64)>>()
    };
    let data: Vec<Vec<(f64, f64)>> = series.iter().map(finite).collect();
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for (x, y) in data.iter().flatten() {
        x0 = x0.min(*x);
        x1 = x1.max(*x);
        y0 = y0.min(*y);
        y1 = y1.max(*y);
    }
    if !x0.is_finite() {
        (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
    }
    if x1 <= x0 {
        let pad = x0.abs().max(1e-12);
        x0 -= pad;
        x1 += pad;
    }
    if y1 <= y0 {
        let pad = y0.abs().max(1e-12);
        y0 -= pad;
        y1 += pad;
    }
    let (px, py) = (0.02 * (x1 - x0), 0.05 * (y1 - y0));
    let (x0, x1, y0, y1) = (x0 - px, x1 + px, y0 - py, y1 + py);
    let target = crate::stage::resolve(path);
    let tmp = crate::stage::temporary_path(&target, "tmp.png")?;
    {
        let root = BitMapBackend::new(&tmp, (1000, 600)).into_drawing_area();
        root.fill(&WHITE)
            .map_err(|e| anyhow!("plot {}: {e}", path.display()))?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 24))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(80)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| anyhow!("plot {}: {e}", path.display()))?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .label_style(("sans-serif", 15))
            .y_label_formatter(&|v| tick(*v))
            .x_label_formatter(&|v| tick(*v))
            .draw()
            .map_err(|e| anyhow!("plot {}: {e}", path.display()))?;
        for (i, (s, d)) in series.iter().zip(&data).enumerate() {
            let colour = COLOURS[i % COLOURS.len()];
            let r = radius.max(1);
            chart
                .draw_series(d.iter().map(|p| Circle::new(*p, r, colour.filled())))
                .map_err(|e| anyhow!("{e}"))?
                .label(s.name.clone())
                .legend(move |(x, y)| Circle::new((x + 10, y), 3, colour.filled()));
        }
        if series.len() > 1 || series.iter().any(|s| !s.name.is_empty()) {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .label_font(("sans-serif", 15))
                .draw()
                .map_err(|e| anyhow!("{e}"))?;
        }
        root.present()
            .map_err(|e| anyhow!("plot {}: {e}", path.display()))?;
    }
    std::fs::rename(&tmp, &target).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        anyhow!("plot {}: {e}", path.display())
    })?;
    Ok(())
}
