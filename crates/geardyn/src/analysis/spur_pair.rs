//! Analyses of the single-DOF spur pair (`geardyn spur-pair ...`).
use crate::integrate::{Monitor, Observer};
use crate::model::spur_pair::analysis::{self, SpectrumResponse, TimeResponse};
use crate::model::spur_pair::{frequency_sweep, SweepResult};
use crate::scenario::spur_pair::{DerivedInputs, SpurPairScenario};
use crate::Result;

/// Time response at the scenario's speed (`[run]`, `[solver]`, `[initial]`).
pub fn time(s: &SpurPairScenario, monitor: &dyn Monitor) -> Result<TimeResponse> {
    let model = s.model()?;
    let mut r = analysis::time(&model, &s.time_settings(&model)?, monitor)?;
    r.inputs = inputs(s)?;
    Ok(r)
}

/// The scenario's [`DerivedInputs`] when it uses face width or material.
pub fn inputs(s: &SpurPairScenario) -> Result<Option<DerivedInputs>> {
    Ok(if s.uses_derived_inputs() {
        Some(s.derived_inputs()?)
    } else {
        None
    })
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
    let mut r = analysis::time_streamed(&model, &s.time_settings(&model)?, monitor, sink)?;
    r.inputs = inputs(s)?;
    Ok(r)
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
    let mut r = analysis::spectrum(&model, &s.time_settings(&model)?, monitor)?;
    r.time.inputs = inputs(s)?;
    Ok(r)
}
