//! The spectrum of one measured (or any) signal (`geardyn spectrum FILE.csv`).
use crate::signal::{
    amplitude_spectrum, dominant_peak, features, find_peaks, order_table, welch_psd, Features,
    OrderPeak, Peak, Spectrum, Window,
};
use crate::table::{columns, Table, Tables};
use crate::{Error, Result};

/// Settings of a signal's spectrum.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SpectrumSettings {
    /// Sample rate [Hz].
    pub sample_rate_hz: f64,
    /// Window of the amplitude spectrum and the Welch PSD.
    pub window: Window,
    /// Reference frequency of the order column, e.g. a mesh frequency [Hz] (`None`: orders of the dominant line).
    pub reference_hz: Option<f64>,
}

/// Amplitude spectrum, largest lines and condition-monitoring features of a signal.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SignalSpectrum {
    /// Samples analysed.
    pub samples: usize,
    /// Sample rate [Hz].
    pub sample_rate_hz: f64,
    /// Bin spacing `fs / N` [Hz].
    pub resolution_hz: f64,
    /// Largest line (interpolated).
    pub dominant: Option<Peak>,
    /// Up to ten largest lines at least two bins apart, with their orders of the reference frequency.
    pub peaks: Vec<OrderPeak>,
    /// Reference of the orders [Hz].
    pub reference_hz: Option<f64>,
    /// Time-domain features.
    pub features: Features,
    /// Total power of the Welch PSD (the mean square) [signal units²].
    pub psd_total_power: Option<f64>,
    /// The amplitude spectrum.
    #[serde(skip)]
    pub spectrum: Spectrum,
}

impl Tables for SignalSpectrum {
    fn tables(&self) -> Vec<(String, Table)> {
        vec![(
            "spectrum".into(),
            columns(vec![
                ("frequency_hz", self.spectrum.frequencies_hz.clone()),
                ("amplitude", self.spectrum.amplitude.clone()),
            ]),
        )]
    }
}

/// The spectrum of `x` sampled at `settings.sample_rate_hz`.
pub fn spectrum(x: &[f64], settings: &SpectrumSettings) -> Result<SignalSpectrum> {
    let fs = settings.sample_rate_hz;
    if !(fs > 0.0 && fs.is_finite()) {
        return Err(Error::out_of_range(
            "sample_rate_hz",
            fs,
            "Hz",
            "finite and > 0",
        ));
    }
    let spec = amplitude_spectrum(x, fs, settings.window, true)?;
    let feat = features(x)?;
    let dominant = dominant_peak(&spec, 0.0, fs / 2.0);
    let reference = settings.reference_hz.or(dominant.map(|p| p.frequency_hz));
    let peaks = order_table(
        &find_peaks(&spec, 10, 2.0 * fs / x.len() as f64),
        reference.unwrap_or(0.0),
    );
    let seg = x.len().clamp(8, 4096).next_power_of_two() / 2;
    let psd = welch_psd(x, fs, seg.max(8), 0.5, settings.window).ok();
    Ok(SignalSpectrum {
        samples: x.len(),
        sample_rate_hz: fs,
        resolution_hz: fs / x.len() as f64,
        dominant,
        peaks,
        reference_hz: reference,
        features: feat,
        psd_total_power: psd.as_ref().map(|p| p.total_power()),
        spectrum: spec,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tone_reads_its_frequency_amplitude_and_features() {
        // 2 sin(2π 50 t) + 0.5 at 1 kHz for 1 s: the dominant line is 50 Hz
        // with amplitude 2 (Hann, coherent-gain corrected, on a bin), the mean
        // 0.5, the RMS sqrt(0.5² + 2²/2) (closed forms).
        let x: Vec<f64> = (0..1000)
            .map(|k| 0.5 + 2.0 * (std::f64::consts::TAU * 50.0 * k as f64 / 1000.0).sin())
            .collect();
        let r = spectrum(
            &x,
            &SpectrumSettings {
                sample_rate_hz: 1000.0,
                window: Window::Hann,
                reference_hz: Some(25.0),
            },
        )
        .unwrap();
        let d = r.dominant.unwrap();
        assert!((d.frequency_hz - 50.0).abs() < 1e-6, "{}", d.frequency_hz);
        assert!((d.amplitude - 2.0).abs() < 1e-3, "{}", d.amplitude);
        assert!((r.features.mean - 0.5).abs() < 1e-12);
        assert!((r.features.rms - (0.25f64 + 2.0).sqrt()).abs() < 1e-9);
        assert!(
            (r.peaks[0].order - 2.0).abs() < 1e-6,
            "order of 50 Hz over 25 Hz"
        );
        let mean_square = 0.25 + 2.0;
        assert!((r.psd_total_power.unwrap() / mean_square - 1.0).abs() < 0.02);
        assert!(spectrum(
            &x,
            &SpectrumSettings {
                sample_rate_hz: -1.0,
                window: Window::Hann,
                reference_hz: None
            }
        )
        .is_err());
    }
}
