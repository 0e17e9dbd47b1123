//! Analyses of the single-DOF spur pair (`geardyn spur-pair ...`).
use crate::integrate::{Monitor, Observer};
use crate::model::spur_pair::analysis::{self, SpectrumResponse, TimeResponse};
use crate::model::spur_pair::{frequency_sweep, SweepResult};
use crate::scenario::spur_pair::SpurPairScenario;
use crate::Result;

/// Time response at the scenario's speed (`[run]`, `[solver]`, `[initial]`).
pub fn time(s: &SpurPairScenario, monitor: &dyn Monitor) -> Result<TimeResponse> {
    let model = s.model()?;
    analysis::time(&model, &s.time_settings(&model)?, monitor)
}

/// [`time`] with the samples streamed to `sink` as they are computed
/// (columns `t` and [`output_names`]): memory independent of the duration;
/// the result's `series` is empty.
pub fn time_streamed(
    s: &SpurPairScenario,
    monitor: &dyn Monitor,
    sink: &mut dyn Observer,
) -> Result<TimeResponse> {
    let model = s.model()?;
    analysis::time_streamed(&model, &s.time_settings(&model)?, monitor, sink)
}

/// The names of the spur pair's outputs, the columns after `t` of its time series.
pub fn output_names() -> Vec<String> {
    crate::model::spur_pair::OUTPUTS
        .iter()
        .map(|s| s.to_string())
        .collect()
}

/// Frequency-response curve up and down (`[sweep]`, with the `[solver]` method).
pub fn sweep(s: &SpurPairScenario) -> Result<SweepResult> {
    let model = s.model()?;
    let method = s.method(&model)?;
    frequency_sweep(&model, &s.sweep, &method).map_err(|e| e.in_section("sweep"))
}

/// Spectrum of the steady-state DTE with the time response it comes from.
pub fn spectrum(s: &SpurPairScenario, monitor: &dyn Monitor) -> Result<SpectrumResponse> {
    let model = s.model()?;
    analysis::spectrum(&model, &s.time_settings(&model)?, monitor)
}
