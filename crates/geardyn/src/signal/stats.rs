//! Steady-state statistics, point sampling, moving-RMS envelopes and order
//! tables: the small post-processing steps every time-domain analysis shares.

use super::peaks::Peak;

/// Range, mean and RMS about the mean of a (steady-state) window.
///
/// ```text
/// min = min x[n],  max = max x[n],  mean μ = (1/N) Σ x[n],
/// rms_ac = sqrt((1/N) Σ (x[n] − μ)²)                  [signal units]
/// ```
/// An empty window gives NaN everywhere.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SeriesStats {
    /// Smallest sample [signal units].
    pub min: f64,
    /// Largest sample [signal units].
    pub max: f64,
    /// Mean [signal units].
    pub mean: f64,
    /// Population standard deviation (RMS of `x − μ`) [signal units].
    pub rms_ac: f64,
}

/// [`SeriesStats`] of `x` (two passes: mean, then the deviation).
pub fn series_stats(x: &[f64]) -> SeriesStats {
    if x.is_empty() {
        return SeriesStats {
            min: f64::NAN,
            max: f64::NAN,
            mean: f64::NAN,
            rms_ac: f64::NAN,
        };
    }
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let rms_ac = (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt();
    SeriesStats {
        min: x.iter().cloned().fold(f64::INFINITY, f64::min),
        max: x.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
        mean,
        rms_ac,
    }
}

/// Point samples of `x` (recorded at `rate_in` [Hz]) at `rate_out` [Hz], the
/// nearest recorded sample to each output instant, without an anti-alias
/// filter — as an unfiltered data-acquisition channel samples:
/// ```text
/// y[k] = x[round(k · rate_in / rate_out)],   k = 0 … ⌊(N − 1) rate_out / rate_in⌋
/// ```
/// Content above `rate_out / 2` aliases (use [`super::decimate`] to filter).
/// Empty for an empty `x` or a non-positive rate.
pub fn point_sample(x: &[f64], rate_in: f64, rate_out: f64) -> Vec<f64> {
    if x.is_empty() || !(rate_in > 0.0) || !(rate_out > 0.0) {
        return Vec::new();
    }
    let n_out = ((x.len() as f64 - 1.0) * rate_out / rate_in).floor() as usize + 1;
    (0..n_out)
        .map(|k| x[((k as f64 * rate_in / rate_out).round() as usize).min(x.len() - 1)])
        .collect()
}

/// Moving RMS about the window mean over windows of `window` samples
/// advanced by `hop` samples, starting at sample `start`:
/// ```text
/// e[j] = sqrt((1/W) Σ_{n=s_j}^{s_j+W−1} (x[n] − μ_j)²),   s_j = start + j · hop
/// ```
/// Returns `(centre index s_j, e[j])` for every full window (none when `window`
/// or `hop` is 0).
pub fn rms_envelope(x: &[f64], window: usize, hop: usize, start: usize) -> Vec<(usize, f64)> {
    if window == 0 || hop == 0 {
        return Vec::new();
    }
    let mut out = Vec::new();
    let mut k = start;
    while k + window <= x.len() {
        let w = &x[k..k + window];
        let m = w.iter().sum::<f64>() / window as f64;
        out.push((
            k,
            (w.iter().map(|v| (v - m).powi(2)).sum::<f64>() / window as f64).sqrt(),
        ));
        k += hop;
    }
    out
}

/// A spectral peak with its order relative to a reference frequency.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct OrderPeak {
    /// Peak frequency [Hz].
    pub frequency_hz: f64,
    /// Peak amplitude [signal units].
    pub amplitude: f64,
    /// `frequency_hz / reference_hz` [-] (mesh order when the reference is the mesh frequency).
    pub order: f64,
}

/// The peaks as orders of `reference_hz` (NaN orders for a zero reference).
pub fn order_table(peaks: &[Peak], reference_hz: f64) -> Vec<OrderPeak> {
    peaks
        .iter()
        .map(|p| OrderPeak {
            frequency_hz: p.frequency_hz,
            amplitude: p.amplitude,
            order: if reference_hz != 0.0 {
                p.frequency_hz / reference_hz
            } else {
                f64::NAN
            },
        })
        .collect()
}

/// Amplitudes in decibels re `reference`: `20 log10(a / reference)` [dB],
/// floored at 120 dB below the largest value (zeros and the noise floor of a
/// clean simulation would otherwise run to −∞).
pub fn to_db(a: &[f64], reference: f64) -> Vec<f64> {
    let peak = a
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max);
    let floor = (peak * 1e-6).max(f64::MIN_POSITIVE);
    a.iter()
        .map(|v| 20.0 * (v.abs().max(floor) / reference).log10())
        .collect()
}

/// Index of the first sample of the window `[x_end - width, x_end]` of an
/// increasing abscissa `x` (a zoom on the last cycles of a run).
pub fn last_window(x: &[f64], width: f64) -> usize {
    match x.last() {
        Some(end) => x.partition_point(|v| *v < end - width),
        None => 0,
    }
}

/// Steady-window statistics of chosen columns of a sample stream,
/// accumulated sample by sample so that a streamed run holds no series
/// (issue 14 item 6):
/// ```text
/// mean_j = Σ x_kj / n,   rms_ac_j = √( Σ (x_kj − K_j)² / n − (Σ (x_kj − K_j) / n)² )
/// ```
/// over the samples with `t_k ≥ from`, with the shift `K_j` the window's
/// first sample of column `j` (so that the one-pass variance does not
/// cancel: `|mean − K|` is of the order of the AC amplitude, not of the
/// mean), and the range `min_j`, `max_j`. Sized once; [`SteadyWindow::add`]
/// allocates nothing.
#[derive(Debug, Clone)]
pub struct SteadyWindow {
    from: f64,
    columns: Vec<usize>,
    n: usize,
    shift: Vec<f64>,
    sum: Vec<f64>,
    shifted: Vec<f64>,
    shifted_sq: Vec<f64>,
    min: Vec<f64>,
    max: Vec<f64>,
}

impl SteadyWindow {
    /// Statistics of the sample columns `columns` (indices into the slice
    /// given to [`SteadyWindow::add`]) over `t ≥ from` [s].
    pub fn over(columns: Vec<usize>, from: f64) -> Self {
        let w = columns.len();
        SteadyWindow {
            from,
            columns,
            n: 0,
            shift: vec![0.0; w],
            sum: vec![0.0; w],
            shifted: vec![0.0; w],
            shifted_sq: vec![0.0; w],
            min: vec![f64::INFINITY; w],
            max: vec![f64::NEG_INFINITY; w],
        }
    }

    /// Statistics of the first `width` columns over `t ≥ from` [s].
    pub fn new(width: usize, from: f64) -> Self {
        Self::over((0..width).collect(), from)
    }

    /// Adds the sample `outputs` at time `t` [s] (ignored before the window).
    #[inline]
    pub fn add(&mut self, t: f64, outputs: &[f64]) {
        if t < self.from {
            return;
        }
        let first = self.n == 0;
        self.n += 1;
        for (j, &c) in self.columns.iter().enumerate() {
            let x = outputs[c];
            if first {
                self.shift[j] = x;
            }
            let y = x - self.shift[j];
            self.sum[j] += x;
            self.shifted[j] += y;
            self.shifted_sq[j] += y * y;
            self.min[j] = self.min[j].min(x);
            self.max[j] = self.max[j].max(x);
        }
    }

    /// Samples in the window so far.
    pub fn count(&self) -> usize {
        self.n
    }

    /// Column `j`'s statistics (`j` indexes the chosen columns); NaN for an
    /// empty window.
    pub fn stats(&self, j: usize) -> SeriesStats {
        if self.n == 0 {
            return series_stats(&[]);
        }
        let n = self.n as f64;
        let m = self.shifted[j] / n;
        SeriesStats {
            min: self.min[j],
            max: self.max[j],
            mean: self.sum[j] / n,
            rms_ac: (self.shifted_sq[j] / n - m * m).max(0.0).sqrt(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stats_of_a_sine_match_the_closed_form() {
        // x = 1 + 2 sin(2π n/100) over whole periods: mean 1, rms_ac 2/sqrt(2).
        let x: Vec<f64> = (0..1000)
            .map(|n| 1.0 + 2.0 * (std::f64::consts::TAU * n as f64 / 100.0).sin())
            .collect();
        let s = series_stats(&x);
        assert!((s.mean - 1.0).abs() < 1e-12);
        assert!((s.rms_ac - 2.0 / 2f64.sqrt()).abs() < 1e-12);
        assert!((s.max - 3.0).abs() < 1e-12 && (s.min + 1.0).abs() < 1e-12);
        assert!(series_stats(&[]).mean.is_nan());
    }

    #[test]
    fn point_sampling_aliases_a_tone_above_nyquist() {
        // A 300 Hz tone recorded at 10 kHz, point-sampled at 512 Hz, reads as
        // |300 − 512| = 212 Hz: sample k equals cos(2π·212 k/512) (closed form).
        let fs = 10_240.0;
        let x: Vec<f64> = (0..10_240)
            .map(|n| (std::f64::consts::TAU * 300.0 * n as f64 / fs).cos())
            .collect();
        let y = point_sample(&x, fs, 512.0);
        assert_eq!(y.len(), 512);
        for (k, v) in y.iter().enumerate() {
            let expect = (std::f64::consts::TAU * 212.0 * k as f64 / 512.0).cos();
            assert!((v - expect).abs() < 1e-9, "{k}: {v} vs {expect}");
        }
    }

    #[test]
    fn envelope_of_a_steady_sine_is_flat() {
        let x: Vec<f64> = (0..2000)
            .map(|n| 3.0 * (std::f64::consts::TAU * n as f64 / 50.0).sin())
            .collect();
        let e = rms_envelope(&x, 200, 100, 0);
        assert_eq!(e.len(), 19);
        for (_, v) in e {
            assert!((v - 3.0 / 2f64.sqrt()).abs() < 1e-9);
        }
    }

    #[test]
    fn decibels_and_floor() {
        // 20 log10(10 / 1) = 20 dB; 20 log10(0.1) = −20 dB; zero → the floor 120 dB below the peak.
        let db = to_db(&[10.0, 0.1, 0.0], 1.0);
        assert!((db[0] - 20.0).abs() < 1e-12);
        assert!((db[1] + 20.0).abs() < 1e-12);
        assert!((db[2] - (20.0 - 120.0)).abs() < 1e-9);
    }

    #[test]
    fn last_window_starts_at_end_minus_width() {
        let t: Vec<f64> = (0..=10).map(|i| i as f64).collect();
        assert_eq!(last_window(&t, 3.0), 7);
        assert_eq!(last_window(&t, 100.0), 0);
        assert_eq!(last_window(&[], 1.0), 0);
    }
}
