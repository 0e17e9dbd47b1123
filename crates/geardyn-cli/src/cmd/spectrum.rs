//! `geardyn spectrum FILE.csv --column NAME`: amplitude spectrum, dominant
//! peak, largest peaks and condition-monitoring features of one CSV column.
use crate::common::{input_error, prepare_out_dir};
use crate::output::{emit_json, write_json, write_tables};
use crate::plot::{plot_marked, to_db, Marker, MarkerKind, PlotSpec, Series};
use anyhow::Result;
use geardyn::analysis::signal::SpectrumSettings;
use geardyn::signal::Window;
use std::path::{Path, PathBuf};

/// Window names accepted on the command line.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum WindowName {
    /// No window.
    Rectangular,
    /// Hann (default).
    Hann,
    /// Hamming.
    Hamming,
    /// Blackman.
    Blackman,
    /// Flat top (amplitude accuracy).
    FlatTop,
}

/// Arguments of `geardyn spectrum`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// CSV file with a header row.
    pub file: PathBuf,
    /// Column to analyse.
    #[arg(long)]
    pub column: String,
    /// Time column [s] that gives the sample rate (ignored with --sample-rate-hz).
    #[arg(long, default_value = "t")]
    pub time_column: String,
    /// Sample rate [Hz], when the file has no time column.
    #[arg(long)]
    pub sample_rate_hz: Option<f64>,
    /// Window.
    #[arg(long, value_enum, default_value = "hann")]
    pub window: WindowName,
    /// Only use samples from this time on [s] (steady state).
    #[arg(long, default_value_t = 0.0)]
    pub from: f64,
    /// Reference frequency of the order column, e.g. a mesh frequency [Hz]
    /// (default: the dominant line).
    /// Marked as the mesh orders k·f_m on the plots; a warning when it is
    /// above the Nyquist frequency.
    #[arg(long, value_name = "F")]
    pub mesh_hz: Option<f64>,
    /// Mesh orders k = 1 … N marked on the plots (with --mesh-hz) [-].
    #[arg(long, value_name = "N", default_value_t = 5)]
    pub orders: usize,
    /// Output folder for spectrum.csv, spectrum.png (linear), spectrum_db.png (dB re 1 unit of the column), their SVGs and spectrum.json.
    #[arg(short = 'o', long = "out")]
    pub out: Option<PathBuf>,
    /// Print one JSON document on standard output.
    #[arg(long)]
    pub json: bool,
}

/// Reads columns `names` of a CSV file (`None` for a column it does not have).
pub fn read_columns(path: &Path, names: &[&str]) -> Result<Vec<Option<Vec<f64>>>> {
    let label = path.display().to_string();
    let mut reader = csv::Reader::from_path(path)
        .map_err(|e| input_error(format!("{label}: cannot read CSV: {e}")))?;
    let headers = reader
        .headers()
        .map_err(|e| input_error(format!("{label}: no header row: {e}")))?
        .clone();
    let idx: Vec<Option<usize>> = names
        .iter()
        .map(|n| headers.iter().position(|h| h.trim() == *n))
        .collect();
    let mut cols: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
    for (row, rec) in reader.records().enumerate() {
        let rec = rec.map_err(|e| input_error(format!("{label}: row {}: {e}", row + 2)))?;
        for (k, i) in idx.iter().enumerate() {
            if let Some(i) = i {
                let text = rec.get(*i).unwrap_or("").trim();
                let v: f64 = text.parse().map_err(|_| {
                    input_error(format!(
                        "{label}: row {}, column {}: '{text}' is not a number",
                        row + 2,
                        names[k]
                    ))
                })?;
                cols[k].push(v);
            }
        }
    }
    Ok(idx.iter().zip(cols).map(|(i, c)| i.map(|_| c)).collect())
}

/// Runs `geardyn spectrum`.
pub fn run(args: Args) -> Result<()> {
    let label = args.file.display().to_string();
    let cols = read_columns(&args.file, &[&args.column, &args.time_column])?;
    let Some(signal) = cols[0].clone() else {
        return Err(input_error(format!(
            "{label}: no column named '{}'",
            args.column
        )));
    };
    if !args.from.is_finite() {
        return Err(input_error(format!(
            "--from = {} s: must be finite",
            args.from
        )));
    }
    let (fs, start) = match (args.sample_rate_hz, &cols[1]) {
        (Some(fs), _) => {
            if !(fs > 0.0 && fs.is_finite()) {
                return Err(input_error(format!(
                    "--sample-rate-hz = {fs} Hz: must be finite and > 0"
                )));
            }
            (fs, (args.from * fs).ceil().max(0.0) as usize)
        }
        (None, Some(t)) if t.len() >= 2 => {
            let dt = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
            if !(dt > 0.0) {
                return Err(input_error(format!(
                    "{label}: column '{}' is not increasing",
                    args.time_column
                )));
            }
            (1.0 / dt, t.partition_point(|x| *x < args.from))
        }
        _ => {
            return Err(input_error(format!(
                "{label}: no time column '{}'; give --sample-rate-hz",
                args.time_column
            )))
        }
    };
    let x = &signal[start.min(signal.len())..];
    let window = match args.window {
        WindowName::Rectangular => Window::Rectangular,
        WindowName::Hann => Window::Hann,
        WindowName::Hamming => Window::Hamming,
        WindowName::Blackman => Window::Blackman,
        WindowName::FlatTop => Window::FlatTop,
    };
    let settings = SpectrumSettings {
        sample_rate_hz: fs,
        window,
        reference_hz: args.mesh_hz,
    };
    if let Some(f) = args.mesh_hz {
        if !(f > 0.0 && f.is_finite()) {
            return Err(input_error(format!(
                "--mesh-hz = {f} Hz: must be finite and > 0"
            )));
        }
        crate::common::warn_aliasing(
            &format!("column {}", args.column),
            &[("the".into(), f)],
            fs,
            "its sample rate",
        );
    }
    if args.orders > 100 {
        return Err(input_error(format!(
            "--orders = {}: must be in 0 ..= 100",
            args.orders
        )));
    }
    let r = geardyn::analysis::signal::spectrum(x, &settings)
        .map_err(|e| input_error(format!("{label}: column {}: {e}", args.column)))?;
    if let Some(dir) = &args.out {
        prepare_out_dir(dir)?;
        write_tables(dir, &r)?;
        let markers: Vec<Marker> = match args.mesh_hz {
            Some(f) => (1..=args.orders)
                .map(|k| Marker::new(MarkerKind::Order, k as f64 * f, format!("{k}×f_m")))
                .collect(),
            None => vec![],
        };
        let spec = |title: String, y_label: &str, y: Vec<f64>| PlotSpec {
            title,
            x_label: "f [Hz]".into(),
            y_label: y_label.into(),
            series: vec![Series::line(
                &args.column,
                r.spectrum.frequencies_hz.clone(),
                y,
            )],
            markers: vec![],
        };
        plot_marked(
            &dir.join("spectrum.png"),
            &spec(
                format!("Amplitude spectrum of {}", args.column),
                "amplitude [unit of the column]",
                r.spectrum.amplitude.clone(),
            ),
            &markers,
        )?;
        plot_marked(
            &dir.join("spectrum_db.png"),
            &spec(
                format!("Amplitude spectrum of {}, dB re 1", args.column),
                "amplitude [dB re 1 unit of the column]",
                to_db(&r.spectrum.amplitude, 1.0),
            ),
            &markers,
        )?;
        write_json(&dir.join("spectrum.json"), &r)?;
    }
    if args.json {
        emit_json(&r)?;
    } else {
        eprintln!(
            "{}: {} samples at {:.1} Hz; dominant {:.3} Hz (amplitude {:.4e}); rms {:.4e}, crest {:.3}, kurtosis {:.3}",
            args.column,
            x.len(),
            fs,
            r.dominant.map_or(f64::NAN, |p| p.frequency_hz),
            r.dominant.map_or(f64::NAN, |p| p.amplitude),
            r.features.rms,
            r.features.crest_factor,
            r.features.kurtosis
        );
    }
    Ok(())
}
