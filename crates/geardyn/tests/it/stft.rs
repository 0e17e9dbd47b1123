//! Short-time Fourier transform (`signal::stft`): scaling and ridge.
use geardyn::signal::{stft, SignalError, Window};
use std::f64::consts::PI;

#[test]
fn stationary_sine_on_a_bin_reads_its_amplitude_in_every_frame() {
    // Reference: coherent-gain scaling of `Spectrum` (module docs) — a sine on
    // bin k reads its amplitude A exactly; 1024 Hz = bin 32 of N = 256 at 8192 Hz
    // (bins of 8192/256 = 32 Hz).
    let (fs, a) = (8192.0, 2.5);
    let x: Vec<f64> = (0..4096)
        .map(|n| a * (2.0 * PI * 1024.0 * n as f64 / fs + 0.3).cos())
        .collect();
    let s = stft(&x, fs, 256, 0.5, Window::Hann, true).unwrap();
    assert_eq!(s.hop, 128);
    assert_eq!(s.amplitude.len(), 1 + (4096 - 256) / 128);
    for row in &s.amplitude {
        assert!((row[32] - a).abs() < 1e-9 * a, "{}", row[32]);
    }
    // Frame centre of frame 3: (3·128 + 128)/fs.
    assert!((s.times_s[3] - 512.0 / fs).abs() < 1e-15);
}

#[test]
fn chirp_ridge_follows_its_instantaneous_frequency() {
    // Reference: linear chirp x = cos(2π(f0 t + ½ r t²)), instantaneous
    // frequency f(t) = f0 + r t (the derivative of the phase over 2π).
    let (fs, f0, r) = (8192.0, 200.0, 1000.0);
    let x: Vec<f64> = (0..8192)
        .map(|n| {
            let t = n as f64 / fs;
            (2.0 * PI * (f0 * t + 0.5 * r * t * t)).cos()
        })
        .collect();
    let s = stft(&x, fs, 512, 0.75, Window::Hann, true).unwrap();
    let df = fs / 512.0;
    for (m, row) in s.amplitude.iter().enumerate() {
        let k = (0..row.len())
            .max_by(|&i, &j| row[i].total_cmp(&row[j]))
            .unwrap();
        let f = f0 + r * s.times_s[m];
        assert!(
            (s.frequencies_hz[k] - f).abs() <= df,
            "frame {m}: ridge {} Hz, f(t) {f} Hz",
            s.frequencies_hz[k]
        );
    }
    // The order track of order 1 on f(t) reads the chirp below its amplitude 1
    // (the sweep moves r·N/fs = 62.5 Hz ≈ 3.9 bins within one 512-sample
    // frame, spreading the line) but far above the empty bins.
    let reference: Vec<f64> = s.times_s.iter().map(|t| f0 + r * t).collect();
    let track = s.order_track(&reference, 1.0);
    let (lo, hi) = track
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(*v), b.max(*v)));
    eprintln!("chirp order-1 track: {lo} … {hi}");
    assert!(lo > 0.3 && hi <= 1.0 + 1e-9, "{track:?}");
    // Order 2 is not in the signal.
    let off = s.order_track(&reference, 2.0);
    assert!(off.iter().filter(|a| a.is_finite()).all(|a| *a < 0.05));
}

#[test]
fn bad_frames_and_overlap_are_errors() {
    let x = vec![0.0; 100];
    assert!(matches!(
        stft(&x, 100.0, 101, 0.5, Window::Hann, true),
        Err(SignalError::InvalidSegmentLength { .. })
    ));
    assert!(matches!(
        stft(&x, 100.0, 50, 1.0, Window::Hann, true),
        Err(SignalError::InvalidOverlap { .. })
    ));
    assert!(matches!(
        stft(&x, 0.0, 50, 0.5, Window::Hann, true),
        Err(SignalError::InvalidSampleRate { .. })
    ));
}
