//! Signal processing for gear-dynamics results and measurements: windows, amplitude
//! spectra, Welch power spectral density, spectral peaks and sidebands, band RMS and
//! time-domain condition-monitoring features.
//!
//! # Conventions
//!
//! * **Input.** Real, uniformly sampled signals as `&[f64]` with sample rate `fs` \[Hz\].
//!   Every sample must be finite; NaN or ±inf is reported as
//!   [`SignalError::NonFiniteSample`] with its index. Nothing in this module panics on
//!   bad input.
//! * **One-sided spectra, bin order.** Spectra and PSDs hold bins `k = 0 … ⌊N/2⌋` in
//!   ascending frequency `f_k = k·fs/N` \[Hz\], DC first; for even `N` the last bin is
//!   Nyquist `fs/2`.
//! * **Amplitude scaling.** [`Spectrum::amplitude`] is a peak amplitude [signal units]:
//!   `a[k] = c_k·|X_w[k]| / Σ_n w[n]` with `c_k = 2` except `c_0 = 1` and, for even `N`,
//!   `c_{N/2} = 1` (DC and Nyquist are not doubled). Dividing by `Σ w = N·CG` is the
//!   window **coherent-gain correction**: a sinusoid `A·cos(2π f t + φ)` exactly on a bin
//!   reads `A` whatever the window (off-bin it reads less — scalloping — which
//!   [`dominant_peak`] largely recovers).
//! * **Windows** are periodic (DFT-even) cosine sums, see [`Window`].
//! * **PSD units.** [`Psd::density`] is one-sided in [signal units²/Hz]:
//!   `P[k] = c_k·⟨|X_w[k]|²⟩ / (fs·Σ w²)`, so that `Σ_k P[k]·Δf` with `Δf = fs/L` equals the
//!   mean square of the signal (Parseval; exact for the rectangular window with tiling
//!   segments, unbiased otherwise). No detrending: the mean's power is in the DC bin.
//! * **Peak interpolation.** Quadratic interpolation of the natural log of the
//!   amplitude over the three bins around the maximum (see [`dominant_peak`]).
//! * **Moments.** [`Features`] uses population (divide-by-`N`) moments; kurtosis is the
//!   non-excess `m4/m2²` (Gaussian = 3, sinusoid = 1.5); crest factor = peak/rms.
//!
//! ```text
//! amplitude[k] = c_k · |Σ_n x[n] w[n] e^{-2πikn/N}| / Σ_n w[n]          [signal units]
//! density[k]   = c_k · mean_m |X_m[k]|² / (fs · Σ_n w[n]²)              [signal units²/Hz]
//! Σ_k density[k] · fs/L = mean(x²)                                      [signal units²]
//! ```

mod band;
mod decimate;
mod dft;
mod error;
mod features;
mod peaks;
mod spectrum;
mod stats;
mod stft;
mod welch;
mod window;

pub use self::band::{band_rms, spectral_centroid};
pub use self::decimate::{decimate, decimation_taps, usable_band_hz, PASSBAND_FRACTION};
pub use self::dft::dft_naive;
pub use self::error::SignalError;
pub use self::features::{features, mean_crossing_frequency, Features, MIN_FEATURES_LEN};
pub use self::peaks::{dominant_peak, find_peaks, sideband_amplitudes, Peak, Sidebands};
pub use self::spectrum::{
    amplitude_spectrum, Spectrum, SpectrumPlanner, SpectrumScratch, MIN_SPECTRUM_LEN,
};
pub use self::stats::{
    last_window, order_table, point_sample, rms_envelope, series_stats, to_db, OrderPeak,
    SeriesStats, SteadyWindow,
};
pub use self::stft::{stft, Stft};
pub use self::welch::{welch_psd, Psd, MIN_SEGMENT_LEN};
pub use self::window::Window;
