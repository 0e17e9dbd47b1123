//! Short-time Fourier transform (spectrogram) and order tracks for run-ups.

use super::error::{check_sample_rate, check_signal, SignalError};
use super::spectrum::{Spectrum, SpectrumPlanner, MIN_SPECTRUM_LEN};
use super::window::Window;

/// A short-time amplitude spectrum: one [`Spectrum`]-scaled row per frame.
///
/// ```text
/// hop                 = max(1, round(N·(1 − overlap)))                 [samples]
/// frame m             = x[m·hop … m·hop + N − 1],  m = 0 … M−1,
///                       M = 1 + ⌊(len − N)/hop⌋                        [-]
/// times_s[m]          = (m·hop + N/2) / fs      (frame centre)          [s]
/// frequencies_hz[k]   = k · fs / N,            k = 0 … ⌊N/2⌋            [Hz]
/// amplitude[m][k]     = c_k · |Σ_n (x[m·hop+n] − μ_m)·w[n]·e^{-2πikn/N}| / Σ_n w[n]
///                                                                      [signal units]
/// μ_m = mean of frame m if remove_mean, else 0
/// ```
///
/// The scaling is the coherent-gain correction of [`Spectrum`]: a stationary
/// sinusoid `A·cos(2π f t + φ)` exactly on a bin reads `A` in every frame. With the
/// Hann window and 50 % overlap (`N/2` hop) every sample is weighted equally
/// (the shifted windows sum to 1).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Stft {
    /// Frame length `N` \[samples\].
    pub frame_len: usize,
    /// Hop between frame starts \[samples\].
    pub hop: usize,
    /// Sample rate \[Hz\].
    pub sample_rate_hz: f64,
    /// Frame centre times, from the first sample at `t = 0` \[s\].
    pub times_s: Vec<f64>,
    /// Bin frequencies \[Hz\].
    pub frequencies_hz: Vec<f64>,
    /// Peak amplitude of frame `m`, bin `k`: `amplitude[m][k]` [signal units].
    pub amplitude: Vec<Vec<f64>>,
}

impl Stft {
    /// Sample index of the centre of frame `m`: `m·hop + N/2` \[samples\].
    pub fn centre_index(&self, frame: usize) -> usize {
        frame * self.hop + self.frame_len / 2
    }

    /// Order track: the amplitude of the component at `order · reference_hz[m]` in
    /// every frame `m`, read as the largest bin within ±1 bin of the nearest bin
    /// (a component between two bins loses up to 1.42 dB to scalloping with Hann),
    /// or `NaN` where `order · reference_hz[m]` is outside `[0, fs/2]`.
    ///
    /// ```text
    /// k_m      = round(order · f_ref[m] / Δf),   Δf = fs/N              [-]
    /// track[m] = max_{|k − k_m| ≤ 1} amplitude[m][k]                  [signal units]
    /// ```
    ///
    /// `reference_hz` holds one reference frequency per frame (e.g. the mesh
    /// frequency at the frame centre); missing frames read `NaN`.
    pub fn order_track(&self, reference_hz: &[f64], order: f64) -> Vec<f64> {
        let df = self.sample_rate_hz / self.frame_len as f64;
        let bins = self.frequencies_hz.len();
        self.amplitude
            .iter()
            .enumerate()
            .map(|(m, row)| {
                let f = order * reference_hz.get(m).copied().unwrap_or(f64::NAN);
                if !(f.is_finite() && f >= 0.0 && f <= 0.5 * self.sample_rate_hz) {
                    return f64::NAN;
                }
                let k = (f / df).round() as usize;
                let (lo, hi) = (k.saturating_sub(1), (k + 1).min(bins - 1));
                row[lo..=hi].iter().fold(0.0f64, |a, &v| a.max(v))
            })
            .collect()
    }
}

/// Short-time Fourier transform of `signal` (see [`Stft`] for the framing and
/// scaling): frames of `frame_len` samples overlapping by `overlap_fraction`,
/// each tapered by `window`.
///
/// # Errors
/// [`SignalError::InvalidSegmentLength`] unless `MIN_SPECTRUM_LEN ≤ frame_len ≤
/// len`, [`SignalError::InvalidOverlap`] unless `overlap_fraction ∈ [0, 1)`,
/// [`SignalError::InvalidSampleRate`], [`SignalError::NonFiniteSample`].
pub fn stft(
    signal: &[f64],
    sample_rate_hz: f64,
    frame_len: usize,
    overlap_fraction: f64,
    window: Window,
    remove_mean: bool,
) -> Result<Stft, SignalError> {
    check_sample_rate(sample_rate_hz)?;
    if frame_len < MIN_SPECTRUM_LEN || frame_len > signal.len() {
        return Err(SignalError::InvalidSegmentLength {
            segment_len: frame_len,
            signal_len: signal.len(),
            min: MIN_SPECTRUM_LEN,
        });
    }
    if !(overlap_fraction.is_finite() && (0.0..1.0).contains(&overlap_fraction)) {
        return Err(SignalError::InvalidOverlap { overlap_fraction });
    }
    check_signal(signal, frame_len)?;
    let hop = ((frame_len as f64 * (1.0 - overlap_fraction)).round() as usize).max(1);
    let frames = 1 + (signal.len() - frame_len) / hop;
    let mut planner = SpectrumPlanner::new();
    let mut scratch = planner.make_scratch(frame_len, window);
    let mut spectrum = Spectrum::default();
    let mut amplitude = Vec::with_capacity(frames);
    for m in 0..frames {
        let start = m * hop;
        planner.amplitude_spectrum_with_scratch(
            &signal[start..start + frame_len],
            sample_rate_hz,
            window,
            remove_mean,
            &mut scratch,
            &mut spectrum,
        )?;
        amplitude.push(spectrum.amplitude.clone());
    }
    Ok(Stft {
        frame_len,
        hop,
        sample_rate_hz,
        times_s: (0..frames)
            .map(|m| (m * hop + frame_len / 2) as f64 / sample_rate_hz)
            .collect(),
        frequencies_hz: spectrum.frequencies_hz,
        amplitude,
    })
}
