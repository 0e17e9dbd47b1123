//! `mechanism time`: the time response of every `[[output]]`.
use super::MechanismFile;
use crate::integrate::{
    solve, DormandPrince, Method, Monitor, Monitored, Observer, Recorder, Span, Stats,
};
use crate::signal::{SeriesStats, SteadyWindow};
use crate::system::assembly::OperatingPoint;
use crate::system::StructuralSystem;
use crate::table::{Table, Tables};
use crate::{Error, Result};
use serde::Serialize;

/// Statistics of one output over the steady window.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ColumnStats {
    /// Output name.
    pub name: String,
    /// Range, mean and RMS about the mean (unit of the output).
    #[serde(flatten)]
    pub stats: SeriesStats,
}

/// Result of [`time`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MechanismTime {
    /// Mechanism name.
    pub name: String,
    /// Integrator (`euler`, `rk4`, `dopri`, `newmark`).
    pub method: &'static str,
    /// Statistics from `steady_from_s` on, one per output.
    pub steady: Vec<ColumnStats>,
    /// Work counters.
    pub stats: Stats,
    /// Output sample rate `[run] sample_rate_hz` [Hz].
    pub sample_rate_hz: f64,
    /// Mesh frequency of every mesh at the reference speed,
    /// `f_m = ρ Ω_ref / 2π` [Hz], as `(mesh name, f_m)`.
    pub mesh_hz: Vec<(String, f64)>,
    /// `t` [s] and every output (every coordinate, velocity and acceleration
    /// without `[[output]]`).
    #[serde(skip)]
    pub series: Table,
}

impl Tables for MechanismTime {
    fn tables(&self) -> Vec<(String, Table)> {
        vec![("time".into(), self.series.clone())]
    }
}

/// Forwards each sample to a sink and to the steady-window statistics.
struct Tee<'a> {
    sink: &'a mut dyn Observer,
    steady: SteadyWindow,
}

impl Observer for Tee<'_> {
    fn observe(&mut self, t: f64, outputs: &[f64]) {
        self.steady.add(t, outputs);
        self.sink.observe(t, outputs);
    }
    fn cancelled(&self) -> bool {
        self.sink.cancelled()
    }
}

/// Time response of the mechanism of `file` (`[run]`, `[solver]`; without
/// `[solver]`, Dormand–Prince at rtol 1e-7, atol 1e-12), every sample kept
/// in `series`. A run that does not complete is [`Error::Run`] with its
/// samples. The statistics are [`time_streamed`]'s (the same one pass).
pub fn time(file: &MechanismFile, monitor: &dyn Monitor) -> Result<MechanismTime> {
    let run = file.validate_run()?;
    let names = output_names(file)?;
    let span = Span::new(0.0, run.duration_s, 1.0 / run.sample_rate_hz);
    let mut recorder = Recorder::new(names, span.sample_count());
    match time_streamed(file, monitor, &mut recorder) {
        Ok(mut r) => {
            r.series = Table::from_recorder(&recorder);
            Ok(r)
        }
        Err(Error::Run { what, status, .. }) => Err(Error::Run {
            what,
            status,
            samples: Box::new(Table::from_recorder(&recorder)),
        }),
        Err(e) => Err(e),
    }
}

/// The output columns of [`time`] after `t` (the `[[output]]` names, or
/// every coordinate, velocity and acceleration without `[[output]]`).
pub fn output_names(file: &MechanismFile) -> Result<Vec<String>> {
    Ok(file.build()?.assembly.output_names())
}

/// [`time`] with the samples passed to `sink` as they are computed (in time
/// order; columns [`output_names`]) instead of being kept: the memory of the
/// run does not grow with its duration. The result's `series` is empty; its
/// statistics equal [`time`]'s bit for bit. A sink that answers
/// `cancelled()` stops the run (e.g. after a failed write).
pub fn time_streamed(
    file: &MechanismFile,
    monitor: &dyn Monitor,
    sink: &mut dyn Observer,
) -> Result<MechanismTime> {
    let run = file.validate_run()?;
    let m = file.build()?;
    let a = &m.assembly;
    let n = a.free_dofs();
    let q0 = if run.from_static {
        a.static_equilibrium(0.0, None)?.0
    } else {
        vec![0.0; n]
    };
    let v0 = vec![0.0; n];
    // Default step: 1/20 of the shortest natural period and 1/32 of the
    // shortest mesh period.
    let lin = a
        .linearise_at(&OperatingPoint::Reference { t: 0.0 })?
        .linearisation;
    let f_max = crate::modal::generalized_eigen(&lin.mass.data, &lin.stiffness.data, n)
        .map(|e| e.frequencies_hz.iter().fold(0.0_f64, |x, y| x.max(*y)))
        .unwrap_or(0.0);
    let f_mesh = m
        .meshes
        .iter()
        .map(|r| r.phase_rate * m.reference_speed / std::f64::consts::TAU)
        .fold(0.0_f64, f64::max);
    let default_step = (1.0 / (20.0 * f_max.max(1e-9))).min(1.0 / (32.0 * f_mesh.max(1e-9)));
    let method = match &file.solver {
        Some(s) => s.resolve(default_step)?,
        None => Method::DormandPrince(DormandPrince {
            rtol: 1e-7,
            atol: 1e-12,
            ..Default::default()
        }),
    };
    let span = Span::new(0.0, run.duration_s, 1.0 / run.sample_rate_hz);
    let names = a.output_names();
    let mut tee = Tee {
        // (1e-12 s of slack: a sample at the window's start counts.)
        steady: SteadyWindow::new(names.len(), run.steady_from_s - 1e-12),
        sink,
    };
    let outcome = {
        let mut obs = Monitored {
            inner: &mut tee,
            monitor,
            label: "mechanism",
        };
        solve(a, &method, &q0, &v0, &span, &mut obs)?
    };
    if !outcome.status.is_completed() {
        return Err(Error::Run {
            what: format!("mechanism {} time", m.name),
            status: outcome.status,
            samples: Box::new(Table::new()),
        });
    }
    let w = &tee.steady;
    let steady = names
        .iter()
        .enumerate()
        .map(|(j, name)| ColumnStats {
            name: name.clone(),
            stats: w.stats(j),
        })
        .collect();
    Ok(MechanismTime {
        name: m.name.clone(),
        method: method.name(),
        steady,
        stats: outcome.stats,
        sample_rate_hz: run.sample_rate_hz,
        mesh_hz: m
            .meshes
            .iter()
            .map(|r| {
                (
                    r.name.clone(),
                    r.phase_rate * m.reference_speed / std::f64::consts::TAU,
                )
            })
            .collect(),
        series: Table::new(),
    })
}
