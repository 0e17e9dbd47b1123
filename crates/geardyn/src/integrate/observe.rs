//! Observers receive output samples as a run proceeds.

/// Receives output samples `(t, outputs)` in time order, and progress reports.
pub trait Observer {
    /// One sample of the system's outputs at time `t` [s].
    fn observe(&mut self, t: f64, outputs: &[f64]);

    /// Fraction of the span done, in `[0, 1]`; called about a hundred times per run.
    fn progress(&mut self, _fraction: f64) {}

    /// Asked right after each [`progress`](Self::progress) call: `true` stops
    /// the run with [`Status::Cancelled`](super::Status::Cancelled).
    fn cancelled(&self) -> bool {
        false
    }

    /// Whether the fixed-step methods (Euler, RK4) should locate switching
    /// events for [`event`](Self::event): they then bracket each sign change
    /// of a switching function within a step on the step's cubic Hermite
    /// interpolant (the one the samples use) by the Illinois method to
    /// `1e-12` of the step. Extra switching-function evaluations only: the
    /// steps, the samples and the results are unchanged. Dormand–Prince
    /// locates events whenever its `locate_events` is on, whatever this says.
    /// Default `false`.
    fn wants_events(&self) -> bool {
        false
    }

    /// A located zero of switching function `index` (of
    /// [`OdeSystem::switching_functions`](crate::system::OdeSystem::switching_functions))
    /// at time `t` [s]; `state` is the state there, just past the surface (the
    /// function already has its new sign). Calls come in time order,
    /// interleaved with [`observe`](Self::observe). Made by Dormand–Prince
    /// with event location (at its located events, and at a crossing that
    /// falls on a step end) and by Euler and RK4 when
    /// [`wants_events`](Self::wants_events); Newmark makes none. Default: nothing.
    fn event(&mut self, _t: f64, _index: usize, _state: &[f64]) {}
}

/// Watches long analyses from outside: progress reports and a stop request,
/// shared by the threads of a parallel analysis (hence `Sync` and `&self`).
/// The CLI draws a progress bar with it; the Python package checks Ctrl-C.
pub trait Monitor: Sync {
    /// `label` is `fraction` (in `[0, 1]`) done.
    fn progress(&self, _label: &str, _fraction: f64) {}
    /// `true` asks every run watched by this monitor to stop.
    fn cancelled(&self) -> bool {
        false
    }
}

/// A [`Monitor`] that reports nothing and never cancels.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl Monitor for Silent {}

/// An observer that forwards samples to `inner` and progress to a [`Monitor`].
pub struct Monitored<'a, O: Observer + ?Sized> {
    /// The observer that keeps the samples.
    pub inner: &'a mut O,
    /// The monitor.
    pub monitor: &'a dyn Monitor,
    /// Label of the run in progress reports.
    pub label: &'a str,
}

impl<O: Observer + ?Sized> Observer for Monitored<'_, O> {
    fn observe(&mut self, t: f64, outputs: &[f64]) {
        self.inner.observe(t, outputs)
    }
    fn progress(&mut self, fraction: f64) {
        self.monitor.progress(self.label, fraction)
    }
    fn cancelled(&self) -> bool {
        self.monitor.cancelled()
    }
    fn wants_events(&self) -> bool {
        self.inner.wants_events()
    }
    fn event(&mut self, t: f64, index: usize, state: &[f64]) {
        self.inner.event(t, index, state)
    }
}

/// Records every sample in memory, row by row.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Recorder {
    /// Output names, one per column.
    pub names: Vec<String>,
    /// Sample times [s].
    pub times: Vec<f64>,
    /// Row-major samples: `values[k * names.len() + j]` is output `j` at `times[k]`.
    pub values: Vec<f64>,
}

impl Recorder {
    /// An empty recorder for the given outputs, with room for `capacity` samples.
    pub fn new(names: Vec<String>, capacity: usize) -> Self {
        let width = names.len();
        Recorder {
            names,
            times: Vec::with_capacity(capacity),
            values: Vec::with_capacity(capacity * width),
        }
    }

    /// Number of samples recorded.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// True when nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// Index of the output called `name`.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// The whole time series of output `name`.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.index_of(name)?;
        Some(self.column_at(j))
    }

    /// The time series of output column `j`.
    pub fn column_at(&self, j: usize) -> Vec<f64> {
        let w = self.names.len();
        self.values.iter().skip(j).step_by(w).copied().collect()
    }

    /// Sample `k` as a row.
    pub fn row(&self, k: usize) -> &[f64] {
        let w = self.names.len();
        &self.values[k * w..(k + 1) * w]
    }
}

impl Observer for Recorder {
    fn observe(&mut self, t: f64, outputs: &[f64]) {
        self.times.push(t);
        self.values.extend_from_slice(outputs);
    }
}

/// Records a few chosen output columns only (for long runs sampled fast,
/// e.g. before anti-alias decimation): `data[c]` is the series of output
/// `columns[c]`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ChannelRecorder {
    /// Indices of the recorded outputs in the system's output list.
    pub columns: Vec<usize>,
    /// Sample times [s].
    pub times: Vec<f64>,
    /// One series per recorded column.
    pub data: Vec<Vec<f64>>,
}

impl ChannelRecorder {
    /// Records the outputs `names` (looked up in `output_names`), with room for
    /// `capacity` samples; `None` if a name is not an output.
    pub fn new(output_names: &[String], names: &[&str], capacity: usize) -> Option<Self> {
        let columns = names
            .iter()
            .map(|n| output_names.iter().position(|o| o == n))
            .collect::<Option<Vec<usize>>>()?;
        Some(ChannelRecorder {
            data: (0..columns.len())
                .map(|_| Vec::with_capacity(capacity))
                .collect(),
            columns,
            times: Vec::with_capacity(capacity),
        })
    }
}

impl Observer for ChannelRecorder {
    fn observe(&mut self, t: f64, outputs: &[f64]) {
        self.times.push(t);
        for (series, &j) in self.data.iter_mut().zip(&self.columns) {
            series.push(outputs[j]);
        }
    }
}

/// Discards every sample (for benchmarks and final-state runs).
#[derive(Debug, Clone, Copy, Default)]
pub struct Discard;

impl Observer for Discard {
    fn observe(&mut self, _t: f64, _outputs: &[f64]) {}
}
