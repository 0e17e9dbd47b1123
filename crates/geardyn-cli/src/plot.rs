//! Line plots as PNG and SVG (plotters' bitmap and SVG back-ends, embedded
//! DejaVu Sans font), legends outside the data area, marker labels that never
//! overprint.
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
    /// Marker radius [px] of a marker series.
    pub radius: u32,
    /// Colour (RGB); `None`: the palette colour of the series' index.
    pub colour: Option<(u8, u8, u8)>,
}

impl Series {
    /// A line series.
    pub fn line(name: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Series {
            name: name.into(),
            x,
            y,
            points: false,
            radius: 3,
            colour: None,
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
            radius: 3,
            colour: None,
        }
    }
    /// The same series drawn in `rgb`.
    pub fn coloured(self, rgb: (u8, u8, u8)) -> Self {
        Series {
            colour: Some(rgb),
            ..self
        }
    }
}

/// The colour of series `i`: its own, or the palette's.
fn series_colour(i: usize, s: &Series) -> RGBColor {
    s.colour
        .map(|(r, g, b)| RGBColor(r, g, b))
        .unwrap_or(COLOURS[i % COLOURS.len()])
}

/// Colour of a planetary mode kind on the Campbell diagram and the mode
/// shapes: rotational blue, translational orange, planet green, mixed purple,
/// rigid-body grey.
pub fn kind_colour(kind: &str) -> (u8, u8, u8) {
    match kind {
        "rotational" => (31, 119, 180),
        "translational" => (255, 127, 14),
        "planet" => (44, 160, 44),
        "mixed" => (148, 103, 189),
        _ => (110, 110, 110),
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
    // Below 1e-14 a tick is the rounding residue of a zero crossing of the
    // axis (2.78e-17 for 0): no quantity is plotted in such small units.
    if a < 1e-14 {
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

/// What a vertical marker line stands for; each kind has its colour and a
/// legend entry.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MarkerKind {
    /// A mesh order `k f_m` (grey).
    Order,
    /// A natural frequency (red).
    Natural,
    /// A sideband `k f_m ± j f_s` (green).
    Sideband,
    /// Any other marker (grey, no legend entry): [`PlotSpec::markers`].
    Other,
}

impl MarkerKind {
    fn colour(self) -> RGBColor {
        match self {
            MarkerKind::Order | MarkerKind::Other => RGBColor(110, 110, 110),
            MarkerKind::Natural => RGBColor(200, 30, 30),
            MarkerKind::Sideband => RGBColor(40, 150, 60),
        }
    }
    fn legend(self) -> Option<&'static str> {
        match self {
            MarkerKind::Order => Some("mesh orders"),
            MarkerKind::Natural => Some("natural frequencies"),
            MarkerKind::Sideband => Some("sidebands"),
            MarkerKind::Other => None,
        }
    }
}

/// A vertical marker line at abscissa `x` with a label.
#[derive(Debug, Clone, PartialEq)]
pub struct Marker {
    /// Abscissa (in the plot's x unit).
    pub x: f64,
    /// Label drawn at the top of the line (stacked in rows so that no two overlap).
    pub label: String,
    /// What it marks.
    pub kind: MarkerKind,
}

impl Marker {
    /// A marker of `kind` at `x`.
    pub fn new(kind: MarkerKind, x: f64, label: impl Into<String>) -> Self {
        Marker {
            x,
            label: label.into(),
            kind,
        }
    }
}

pub use geardyn::signal::{last_window, to_db};

const W: u32 = 1000;
const H: u32 = 600;
/// Approximate advance of one character of the 13-px label font [px].
const CHAR_PX: i32 = 7;

struct Frame {
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
}

struct LegendEntry {
    name: String,
    colour: RGBColor,
    points: bool,
}

fn frame(data: &[Vec<(f64, f64)>]) -> Frame {
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for d in data {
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
    Frame {
        x0,
        x1,
        y0: y0 - pad,
        y1: y1 + pad,
    }
}

/// Greedy rows for labels spanning `[start, end)` pixels (sorted by start):
/// each goes to the lowest row whose last label ends before it starts;
/// `None` when all `rows` are taken there (the label is left out, the line stays).
fn label_rows(spans: &[(i32, i32)], rows: usize) -> Vec<Option<usize>> {
    let mut ends = vec![i32::MIN; rows];
    spans
        .iter()
        .map(|(s, e)| {
            let r = ends.iter().position(|end| *end + 4 <= *s)?;
            ends[r] = *e;
            Some(r)
        })
        .collect()
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    spec: &PlotSpec,
    markers: &[Marker],
    data: &[Vec<(f64, f64)>],
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("{e}");
    root.fill(&WHITE).map_err(e)?;
    let mut f = frame(data);
    let mut legend: Vec<LegendEntry> = spec
        .series
        .iter()
        .enumerate()
        .filter(|(_, s)| !s.name.is_empty())
        .map(|(i, s)| LegendEntry {
            name: s.name.clone(),
            colour: series_colour(i, s),
            points: s.points,
        })
        .collect();
    for kind in [MarkerKind::Order, MarkerKind::Natural, MarkerKind::Sideband] {
        if let (true, Some(name)) = (
            markers
                .iter()
                .any(|m| m.kind == kind && m.x >= f.x0 && m.x <= f.x1),
            kind.legend(),
        ) {
            legend.push(LegendEntry {
                name: name.into(),
                colour: kind.colour(),
                points: false,
            });
        }
    }
    let show_legend =
        spec.series.len() > 1 || spec.series.iter().any(|s| !s.name.is_empty()) || legend.len() > 1;
    // The legend stands in its own strip right of the chart, outside the data.
    let legend_w = if show_legend {
        let chars = legend
            .iter()
            .map(|l| l.name.chars().count())
            .max()
            .unwrap_or(0) as i32;
        (chars * 8 + 50).clamp(110, 320) as u32
    } else {
        0
    };
    let (width, height) = root.dim_in_pixel();
    // Head room for the marker labels above the data: the rows they need,
    // from the x → pixel map of the data area (margins 15 px, y labels
    // 80 px, caption ≈ 40 px, x labels 45 px).
    let plot_w = (width - legend_w) as f64 - 110.0;
    let plot_h = height as f64 - 115.0;
    let mut xs: Vec<&Marker> = markers
        .iter()
        .filter(|m| m.x >= f.x0 && m.x <= f.x1)
        .collect();
    xs.sort_by(|a, b| a.x.total_cmp(&b.x));
    let approx: Vec<(i32, i32)> = xs
        .iter()
        .map(|m| {
            let px = (95.0 + (m.x - f.x0) / (f.x1 - f.x0) * plot_w) as i32;
            let w = CHAR_PX * m.label.chars().count() as i32;
            (px + 3, px + 3 + w)
        })
        .collect();
    let used = label_rows(&approx, 4)
        .iter()
        .flatten()
        .map(|r| r + 1)
        .max()
        .unwrap_or(0);
    if used > 0 && plot_h > 100.0 {
        let room = (16 * used + 6) as f64;
        f.y1 += (f.y1 - f.y0) * room / (plot_h - room);
    }
    let (area, strip) = root.split_horizontally(width - legend_w);
    let mut chart = ChartBuilder::on(&area)
        .caption(&spec.title, ("sans-serif", 22))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(80)
        .build_cartesian_2d(f.x0..f.x1, f.y0..f.y1)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc(&spec.x_label)
        .y_desc(&spec.y_label)
        .label_style(("sans-serif", 15))
        .y_label_formatter(&|v| tick(*v))
        .x_label_formatter(&|v| tick(*v))
        .draw()
        .map_err(e)?;
    let mut shown: Vec<&Marker> = markers
        .iter()
        .filter(|m| m.x >= f.x0 && m.x <= f.x1)
        .collect();
    shown.sort_by(|a, b| a.x.total_cmp(&b.x));
    for m in &shown {
        let style = ShapeStyle::from(&m.kind.colour()).stroke_width(1);
        chart
            .draw_series(LineSeries::new(vec![(m.x, f.y0), (m.x, f.y1)], style))
            .map_err(e)?;
    }
    // Labels: just right of their line, in rows of 16 px from the top of the
    // data area, never overlapping (greedy row assignment in pixels).
    let spans: Vec<(i32, i32)> = shown
        .iter()
        .map(|m| {
            let (px, _) = chart.backend_coord(&(m.x, f.y1));
            let w = CHAR_PX * m.label.chars().count() as i32;
            (px + 3, px + 3 + w)
        })
        .collect();
    let rows = label_rows(&spans, 4);
    // Labels are drawn on `root`, whose coordinates start at its base pixel.
    let (bx, by) = root.get_base_pixel();
    let (_, top) = chart.backend_coord(&(f.x0, f.y1));
    for ((m, (s, _)), row) in shown.iter().zip(&spans).zip(rows) {
        if let Some(r) = row {
            root.draw(&Text::new(
                m.label.clone(),
                (*s - bx, top - by + 3 + 16 * r as i32),
                ("sans-serif", 13).into_font().color(&m.kind.colour()),
            ))
            .map_err(e)?;
        }
    }
    for (i, (s, d)) in spec.series.iter().zip(data).enumerate() {
        let colour = series_colour(i, s);
        if s.points {
            chart
                .draw_series(
                    d.iter()
                        .map(|p| Circle::new(*p, s.radius.max(1), colour.filled())),
                )
                .map_err(e)?;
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
                .map_err(e)?;
        }
    }
    if show_legend {
        for (k, l) in legend.iter().enumerate() {
            let y = 60 + 22 * k as i32;
            if l.points {
                strip
                    .draw(&Circle::new((15, y), 3, l.colour.filled()))
                    .map_err(e)?;
            } else {
                strip
                    .draw(&PathElement::new(
                        vec![(5, y), (25, y)],
                        l.colour.stroke_width(2),
                    ))
                    .map_err(e)?;
            }
            strip
                .draw(&Text::new(
                    l.name.clone(),
                    (32, y - 7),
                    ("sans-serif", 14).into_font(),
                ))
                .map_err(e)?;
        }
    }
    Ok(())
}

/// Draws `spec` to the PNG file `path` (1000 × 600) and the same figure as
/// SVG beside it (`path` with extension `.svg`), atomically.
pub fn plot(path: &Path, spec: &PlotSpec) -> Result<()> {
    plot_marked(path, spec, &[])
}

/// [`plot`] with typed markers `markers` (drawn besides `spec.markers`'s
/// untyped ones): mesh orders, natural frequencies and sidebands in their
/// colours with a legend entry each.
pub fn plot_marked(path: &Path, spec: &PlotSpec, markers: &[Marker]) -> Result<()> {
    register_font();
    let data: Vec<Vec<(f64, f64)>> = spec
        .series
        .iter()
        .map(|s| decimate(&s.x, &s.y, 1500))
        .collect();
    let mut all: Vec<Marker> = markers.to_vec();
    for (x, l) in &spec.markers {
        let m = Marker::new(MarkerKind::Other, *x, l.clone());
        if !all.contains(&m) {
            all.push(m);
        }
    }
    render(path, spec, &all, &data)
}

/// One panel of a figure: its spec, typed markers and prepared data.
struct Panel<'a> {
    spec: &'a PlotSpec,
    markers: &'a [Marker],
    data: Vec<Vec<(f64, f64)>>,
}

fn draw_panels<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    panels: &[Panel],
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let areas = root.split_evenly((panels.len(), 1));
    for (area, p) in areas.into_iter().zip(panels) {
        draw(area, p.spec, p.markers, &p.data)?;
    }
    root.present().map_err(|e| anyhow!("{e}"))
}

/// Draws `panels` stacked top to bottom, each 1000 × 600, to the PNG `path`
/// and the SVG beside it (`path` with extension `.svg`), both through the
/// output folder's staging.
fn render(path: &Path, spec: &PlotSpec, all: &[Marker], data: &[Vec<(f64, f64)>]) -> Result<()> {
    render_panels(
        path,
        &[Panel {
            spec,
            markers: all,
            data: data.to_vec(),
        }],
    )
}

fn render_panels(path: &Path, panels: &[Panel]) -> Result<()> {
    render_figure(path, &Panels(panels, H))
}

/// Small multiples: `specs` stacked top to bottom in panels of 1000 ×
/// `panel_h` pixels, one curve set each (so that no curve hides another), to
/// the PNG `path` and its SVG.
pub fn plot_stacked(path: &Path, specs: &[PlotSpec], panel_h: u32) -> Result<()> {
    register_font();
    let none: Vec<Marker> = Vec::new();
    let panels: Vec<Panel> = specs
        .iter()
        .map(|spec| Panel {
            spec,
            markers: &none,
            data: spec
                .series
                .iter()
                .map(|s| decimate(&s.x, &s.y, 1500))
                .collect(),
        })
        .collect();
    render_figure(path, &Panels(&panels, panel_h.max(200)))
}

/// Something drawn on a root area of `size()` pixels by either back-end.
trait Figure {
    fn size(&self) -> (u32, u32);
    fn draw_on<DB: DrawingBackend>(
        &self,
        root: DrawingArea<DB, plotters::coord::Shift>,
    ) -> Result<()>
    where
        DB::ErrorType: 'static;
}

/// Panels stacked top to bottom, each `W × .1` pixels.
struct Panels<'a>(&'a [Panel<'a>], u32);

impl Figure for Panels<'_> {
    fn size(&self) -> (u32, u32) {
        (W, self.1 * self.0.len() as u32)
    }
    fn draw_on<DB: DrawingBackend>(
        &self,
        root: DrawingArea<DB, plotters::coord::Shift>,
    ) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        draw_panels(root, self.0)
    }
}

/// Draws `figure` to the PNG `path` and the SVG beside it (`path` with
/// extension `.svg`), both through the output folder's staging.
fn render_figure(path: &Path, figure: &impl Figure) -> Result<()> {
    let size = figure.size();
    let fail = |e: anyhow::Error| anyhow!("plot {}: {e}", path.display());
    // The bitmap encoder picks the format from the extension: keep `.png`.
    let target = crate::stage::resolve(path);
    let tmp = crate::stage::temporary_path(&target, "tmp.png")?;
    let drawn = figure.draw_on(BitMapBackend::new(&tmp, size).into_drawing_area());
    if let Err(err) = drawn {
        let _ = std::fs::remove_file(&tmp);
        return Err(fail(err));
    }
    std::fs::rename(&tmp, &target).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        anyhow!("plot {}: {e}", path.display())
    })?;
    let mut svg = String::new();
    figure
        .draw_on(SVGBackend::with_string(&mut svg, size).into_drawing_area())
        .map_err(fail)?;
    crate::output::write_atomic(&path.with_extension("svg"), svg.as_bytes())?;
    Ok(())
}

/// A colour map (x × y cells of value `z`, e.g. a run-up waterfall in dB)
/// with line overlays (order lines, natural frequencies) and, in the strip
/// right of the data, the colour bar and the overlays' legend.
#[derive(Debug, Clone, Default)]
pub struct HeatmapSpec {
    /// Title.
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// Colour-bar label with unit.
    pub z_label: String,
    /// Cell centres along x, ascending.
    pub x: Vec<f64>,
    /// Cell centres along y, ascending.
    pub y: Vec<f64>,
    /// `z[i][j]` at `(x[i], y[j])`.
    pub z: Vec<Vec<f64>>,
    /// Colour range `(low, high)`: values are clamped into it.
    pub z_range: (f64, f64),
    /// Lines drawn over the map (only `name`d ones enter the legend).
    pub overlays: Vec<Series>,
}

/// Grey scale from white (low) to black (high): coloured overlays stay
/// visible on every cell. `t ∈ [0, 1]`.
fn grey(t: f64) -> RGBColor {
    let v = (255.0 * (1.0 - t.clamp(0.0, 1.0))).round() as u8;
    RGBColor(v, v, v)
}

/// Cell edges of centres `c`: midpoints, the ends extended by half a cell.
fn edges(c: &[f64]) -> Vec<f64> {
    let n = c.len();
    let mut e = Vec::with_capacity(n + 1);
    if n == 0 {
        return e;
    }
    let half = |i: usize| 0.5 * (c[i + 1] - c[i]);
    let first = if n > 1 { half(0) } else { 0.5 };
    let last = if n > 1 { half(n - 2) } else { 0.5 };
    e.push(c[0] - first);
    for i in 0..n - 1 {
        e.push(0.5 * (c[i] + c[i + 1]));
    }
    e.push(c[n - 1] + last);
    e
}

impl Figure for HeatmapSpec {
    fn size(&self) -> (u32, u32) {
        (W, H + 100)
    }
    fn draw_on<DB: DrawingBackend>(
        &self,
        root: DrawingArea<DB, plotters::coord::Shift>,
    ) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        let e = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("{e}");
        root.fill(&WHITE).map_err(e)?;
        let (xe, ye) = (edges(&self.x), edges(&self.y));
        let (x0, x1) = (
            xe.first().copied().unwrap_or(0.0),
            xe.last().copied().unwrap_or(1.0),
        );
        let (y0, y1) = (
            ye.first().copied().unwrap_or(0.0),
            ye.last().copied().unwrap_or(1.0),
        );
        let (width, _) = root.dim_in_pixel();
        let legend_w = 230;
        let (area, strip) = root.split_horizontally(width - legend_w);
        let mut chart = ChartBuilder::on(&area)
            .caption(&self.title, ("sans-serif", 20))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(80)
            .build_cartesian_2d(x0..x1.max(x0 + 1e-9), y0..y1.max(y0 + 1e-9))
            .map_err(e)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .label_style(("sans-serif", 15))
            .y_label_formatter(&|v| tick(*v))
            .x_label_formatter(&|v| tick(*v))
            .draw()
            .map_err(e)?;
        let (lo, hi) = self.z_range;
        let span = (hi - lo).max(f64::MIN_POSITIVE);
        let mut cells = Vec::with_capacity(self.x.len() * self.y.len());
        for (i, row) in self.z.iter().enumerate().take(self.x.len()) {
            for (j, v) in row.iter().enumerate().take(self.y.len()) {
                if v.is_finite() {
                    cells.push(Rectangle::new(
                        [(xe[i], ye[j]), (xe[i + 1], ye[j + 1])],
                        grey((v - lo) / span).filled(),
                    ));
                }
            }
        }
        chart.draw_series(cells).map_err(e)?;
        let inside = |p: &(f64, f64)| p.0 >= x0 && p.0 <= x1 && p.1 >= y0 && p.1 <= y1;
        let mut legend: Vec<(String, RGBColor)> = Vec::new();
        for (i, s) in self.overlays.iter().enumerate() {
            let colour = series_colour(i, s);
            // Clip to the map: keep the points inside, a segment stops at the top.
            let pts: Vec<(f64, f64)> =
                s.x.iter()
                    .zip(&s.y)
                    .map(|(a, b)| (*a, *b))
                    .filter(|p| p.0.is_finite() && p.1.is_finite())
                    .collect();
            let mut run: Vec<(f64, f64)> = Vec::new();
            for w in pts.windows(2) {
                let (a, b) = (w[0], w[1]);
                if inside(&a) {
                    run.push(a);
                    if !inside(&b) && b.1 > y1 && b.1 != a.1 {
                        // Cut at the top edge.
                        let t = (y1 - a.1) / (b.1 - a.1);
                        run.push((a.0 + t * (b.0 - a.0), y1));
                    }
                }
            }
            if let Some(l) = pts.last() {
                if inside(l) {
                    run.push(*l);
                }
            }
            if run.len() > 1 {
                chart
                    .draw_series(LineSeries::new(run, colour.stroke_width(1)))
                    .map_err(e)?;
            }
            if !s.name.is_empty() {
                legend.push((s.name.clone(), colour));
            }
        }
        // Colour bar: 200 px tall, high at the top.
        let (bar_x, bar_y, bar_h) = (10, 60, 200);
        for k in 0..bar_h {
            let t = 1.0 - k as f64 / (bar_h - 1) as f64;
            strip
                .draw(&Rectangle::new(
                    [(bar_x, bar_y + k), (bar_x + 20, bar_y + k + 1)],
                    grey(t).filled(),
                ))
                .map_err(e)?;
        }
        strip
            .draw(&Rectangle::new(
                [(bar_x, bar_y), (bar_x + 20, bar_y + bar_h)],
                BLACK.stroke_width(1),
            ))
            .map_err(e)?;
        let font = ("sans-serif", 13).into_font();
        for (k, v) in [(0, hi), (bar_h / 2, 0.5 * (lo + hi)), (bar_h - 1, lo)] {
            strip
                .draw(&Text::new(
                    tick(v),
                    (bar_x + 26, bar_y + k - 6),
                    font.clone(),
                ))
                .map_err(e)?;
        }
        strip
            .draw(&Text::new(
                self.z_label.clone(),
                (bar_x, bar_y - 22),
                ("sans-serif", 14).into_font(),
            ))
            .map_err(e)?;
        for (k, (name, colour)) in legend.iter().enumerate() {
            let y = bar_y + bar_h + 40 + 22 * k as i32;
            strip
                .draw(&PathElement::new(
                    vec![(5, y), (25, y)],
                    colour.stroke_width(2),
                ))
                .map_err(e)?;
            strip
                .draw(&Text::new(
                    name.clone(),
                    (32, y - 7),
                    ("sans-serif", 14).into_font(),
                ))
                .map_err(e)?;
        }
        root.present().map_err(e)
    }
}

/// Draws the colour map `spec` (1000 × 700) to the PNG `path` and its SVG.
pub fn heatmap(path: &Path, spec: &HeatmapSpec) -> Result<()> {
    register_font();
    render_figure(path, spec)
}

/// A time series figure of two panels: the whole run on top and, below it,
/// the window of the last `window` [x units] of the same series (the last
/// few mesh cycles, which the whole run draws as a solid band).
pub fn plot_zoomed(path: &Path, spec: &PlotSpec, window: f64, zoom_title: &str) -> Result<()> {
    register_font();
    let whole: Vec<Vec<(f64, f64)>> = spec
        .series
        .iter()
        .map(|s| decimate(&s.x, &s.y, 1500))
        .collect();
    let zoom_spec = PlotSpec {
        title: zoom_title.into(),
        series: spec
            .series
            .iter()
            .map(|s| {
                let k = last_window(&s.x, window);
                Series {
                    x: s.x[k..].to_vec(),
                    y: s.y[k.min(s.y.len())..].to_vec(),
                    ..s.clone()
                }
            })
            .collect(),
        ..spec.clone()
    };
    let zoom: Vec<Vec<(f64, f64)>> = zoom_spec
        .series
        .iter()
        .map(|s| decimate(&s.x, &s.y, 1500))
        .collect();
    let untyped = |sp: &PlotSpec| -> Vec<Marker> {
        sp.markers
            .iter()
            .map(|(x, l)| Marker::new(MarkerKind::Other, *x, l.clone()))
            .collect()
    };
    let (m0, m1) = (untyped(spec), untyped(&zoom_spec));
    render_panels(
        path,
        &[
            Panel {
                spec,
                markers: &m0,
                data: whole,
            },
            Panel {
                spec: &zoom_spec,
                markers: &m1,
                data: zoom,
            },
        ],
    )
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
/// pixels, to the PNG file `path` (1000 × 600) and its SVG, atomically.
pub fn scatter_plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: Vec<Series>,
    radius: u32,
) -> Result<()> {
    register_font();
    let series: Vec<Series> = series
        .into_iter()
        .map(|s| Series {
            points: true,
            radius: radius.max(1),
            ..s
        })
        .collect();
    let data: Vec<Vec<(f64, f64)>> = series
        .iter()
        .map(|s| {
            s.x.iter()
                .zip(&s.y)
                .filter(|(x, y)| x.is_finite() && y.is_finite())
                .map(|(x, y)| (*x, *y))
                .collect()
        })
        .collect();
    let spec = PlotSpec {
        title: title.into(),
        x_label: x_label.into(),
        y_label: y_label.into(),
        series,
        markers: vec![],
    };
    render(path, &spec, &[], &data)
}

/// A circle of a mechanism drawing: at rest and displaced.
#[derive(Debug, Clone, PartialEq)]
pub struct DrawnBody {
    /// Centre at rest `(x, y)` [drawing units, e.g. m].
    pub centre: (f64, f64),
    /// Radius [drawing units].
    pub radius: f64,
    /// Drawn translation `(dx, dy)` [drawing units], already scaled.
    pub translation: (f64, f64),
    /// Drawn rotation [rad], already scaled: the marked radius turns by it
    /// from straight up (counter-clockwise positive).
    pub rotation: f64,
    /// Colour of the displaced circle.
    pub colour: (u8, u8, u8),
    /// Label at the body (empty: none).
    pub label: String,
}

/// One panel of a mechanism drawing.
#[derive(Debug, Clone, PartialEq)]
pub struct ShapePanel {
    /// Caption.
    pub title: String,
    /// Its bodies.
    pub bodies: Vec<DrawnBody>,
}

struct ShapeFigure<'a> {
    title: &'a str,
    note: &'a str,
    panels: &'a [ShapePanel],
}

const SHAPE_COLS: usize = 3;
const SHAPE_W: u32 = 1000 / SHAPE_COLS as u32;
const SHAPE_H: u32 = 330;

impl Figure for ShapeFigure<'_> {
    fn size(&self) -> (u32, u32) {
        let rows = self.panels.len().div_ceil(SHAPE_COLS).max(1) as u32;
        (SHAPE_W * SHAPE_COLS as u32, 50 + SHAPE_H * rows + 30)
    }
    fn draw_on<DB: DrawingBackend>(
        &self,
        root: DrawingArea<DB, plotters::coord::Shift>,
    ) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        let e = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("{e}");
        root.fill(&WHITE).map_err(e)?;
        let (w, h) = root.dim_in_pixel();
        root.draw(&Text::new(
            self.title.to_string(),
            (15, 12),
            ("sans-serif", 20).into_font(),
        ))
        .map_err(e)?;
        root.draw(&Text::new(
            self.note.to_string(),
            (15, h as i32 - 24),
            ("sans-serif", 13).into_font().color(&RGBColor(80, 80, 80)),
        ))
        .map_err(e)?;
        // One scale for every panel: the extent of the bodies at rest.
        let (mut x0, mut x1, mut y0, mut y1) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for b in self.panels.iter().flat_map(|p| &p.bodies) {
            x0 = x0.min(b.centre.0 - b.radius);
            x1 = x1.max(b.centre.0 + b.radius);
            y0 = y0.min(b.centre.1 - b.radius);
            y1 = y1.max(b.centre.1 + b.radius);
        }
        if !(x0.is_finite() && x1 > x0 && y1 > y0) {
            return root.present().map_err(e);
        }
        let (pw, ph) = (SHAPE_W as f64 - 30.0, SHAPE_H as f64 - 60.0);
        // Room for displacements of up to a quarter of the extent.
        let scale = (pw / ((x1 - x0) * 1.3)).min(ph / ((y1 - y0) * 1.3));
        let grey_c = RGBColor(190, 190, 190);
        let _ = w;
        for (k, p) in self.panels.iter().enumerate() {
            let (col, row) = ((k % SHAPE_COLS) as i32, (k / SHAPE_COLS) as i32);
            let (ox, oy) = (col * SHAPE_W as i32, 50 + row * SHAPE_H as i32);
            root.draw(&Text::new(
                p.title.clone(),
                (ox + 10, oy + 4),
                ("sans-serif", 14).into_font(),
            ))
            .map_err(e)?;
            let (cx, cy) = (
                ox as f64 + SHAPE_W as f64 / 2.0,
                oy as f64 + 30.0 + ph / 2.0,
            );
            let (mx, my) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
            let px = |x: f64, y: f64| -> (i32, i32) {
                (
                    (cx + (x - mx) * scale).round() as i32,
                    (cy - (y - my) * scale).round() as i32,
                )
            };
            for b in &p.bodies {
                let r = ((b.radius * scale).round() as u32).max(2);
                let rest = px(b.centre.0, b.centre.1);
                root.draw(&Circle::new(rest, r, grey_c.stroke_width(1)))
                    .map_err(e)?;
                let (dx, dy) = (b.centre.0 + b.translation.0, b.centre.1 + b.translation.1);
                let moved = px(dx, dy);
                let c = RGBColor(b.colour.0, b.colour.1, b.colour.2);
                root.draw(&Circle::new(moved, r, c.stroke_width(2)))
                    .map_err(e)?;
                // Translation: an arrow from the rest centre to the displaced one.
                if moved != rest {
                    root.draw(&PathElement::new(vec![rest, moved], c.stroke_width(1)))
                        .map_err(e)?;
                }
                root.draw(&Circle::new(moved, 2, c.filled())).map_err(e)?;
                // Rotation: the marked radius, turned from straight up.
                let a = std::f64::consts::FRAC_PI_2 + b.rotation;
                let tip = px(dx + b.radius * a.cos(), dy + b.radius * a.sin());
                root.draw(&PathElement::new(vec![moved, tip], c.stroke_width(2)))
                    .map_err(e)?;
                if !b.label.is_empty() {
                    root.draw(&Text::new(
                        b.label.clone(),
                        (rest.0 - 12, rest.1 + r as i32 + 2),
                        ("sans-serif", 11).into_font().color(&RGBColor(90, 90, 90)),
                    ))
                    .map_err(e)?;
                }
            }
        }
        root.present().map_err(e)
    }
}

/// Mode shapes drawn on the mechanism: `panels` in a grid of three columns,
/// each body at rest (grey) and displaced (coloured, with its rotation as a
/// marked radius), one drawing scale for all panels, to the PNG `path` and
/// its SVG.
pub fn shape_drawing(path: &Path, title: &str, note: &str, panels: &[ShapePanel]) -> Result<()> {
    register_font();
    render_figure(
        path,
        &ShapeFigure {
            title,
            note,
            panels,
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn label_rows_never_overlap() {
        // Three labels of 20 px: the second overlaps the first, the third fits after the first.
        let rows = label_rows(&[(0, 20), (10, 30), (30, 50)], 2);
        assert_eq!(rows, vec![Some(0), Some(1), Some(0)]);
        // All rows taken: the label is left out.
        assert_eq!(label_rows(&[(0, 20), (1, 21), (2, 22)], 2)[2], None);
    }
}
