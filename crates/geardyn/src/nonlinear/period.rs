//! Period detection from stroboscopic (Poincaré) samples `P_0 … P_{N−1}`.
//!
//! Distances are measured in the attractor's own scale: with `s_i` the size
//! of the orbit in coordinate `i` (its range over the sampled orbit, or the
//! range of the samples when no scale is given), floored at
//! `1e-9 · max_k |P_k,i|` so that samples that differ only by rounding count
//! as equal,
//! ```text
//! d(p, q) = max_i |p_i − q_i| / s_i          (coordinates with s_i = 0 must agree exactly)
//! D(p, q) = sqrt( Σ_i ((p_i − q_i) / s_i)² )
//! ```
//! 1. **Periodic, period n** (`1 ≤ n ≤ n_max`): the smallest `n` whose
//!    recurrence error `e_n = max_k d(P_{k+n}, P_k)` is at most `ε_r`
//!    (`recurrence_tolerance`, default 1e-3 of the attractor size).
//! 2. **High period**: the same test passes for some `n_max < n ≤ N/3`.
//! 3. Otherwise the samples are not a finite set. The **nearest-neighbour
//!    expansion rate** decides between a closed invariant curve and a
//!    strange attractor:
//!    ```text
//!    μ = mean_k ln( D(P_{k+1}, P_{j(k)+1}) / D(P_k, P_{j(k)}) ),   j(k) = nearest neighbour of P_k
//!    ```
//!    the one-period growth of the distance between neighbouring samples (a
//!    finite-data estimate of the largest Lyapunov exponent per period, after
//!    Wolf et al. 1985 and Rosenstein et al. 1993). On an invariant circle the
//!    map is a circle diffeomorphism with zero Lyapunov exponent, so
//!    neighbours stay neighbours, `μ ≈ 0`: **quasi-periodic** when
//!    `μ ≤ μ_c` (`expansion_threshold`, default 0.05 per period). On a strange
//!    attractor neighbours separate, `μ > μ_c`: **chaotic**. The threshold is
//!    the documented weak point: weak chaos with `μ ≤ μ_c` reads as
//!    quasi-periodic, which is why the bifurcation summary cross-checks every
//!    class against the tangent-vector Lyapunov exponent.
use crate::{Error, Result};

/// Floor of the attractor size relative to the largest sample magnitude: a
/// converged fixed point whose samples differ only by rounding reads as period 1.
const SCALE_FLOOR: f64 = 1e-9;

/// Tolerances of period detection.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PeriodSettings {
    /// Largest period reported as periodic `n_max`, `≥ 1` (default 16); the
    /// samples must number at least `3 n_max`.
    pub max_period: usize,
    /// Recurrence tolerance `ε_r` relative to the attractor size [-], in
    /// `(0, 0.5)` (default 1e-3).
    pub recurrence_tolerance: f64,
    /// Expansion threshold `μ_c` between quasi-periodic and chaotic [1/period],
    /// `≥ 0` (default 0.05).
    pub expansion_threshold: f64,
}

impl Default for PeriodSettings {
    fn default() -> Self {
        PeriodSettings {
            max_period: 16,
            recurrence_tolerance: 1e-3,
            expansion_threshold: 0.05,
        }
    }
}

impl PeriodSettings {
    /// Checks every field; `prefix` is the dotted path of this table.
    pub fn validate(&self, prefix: &str) -> Result<()> {
        let f = |name: &str| format!("{prefix}.{name}");
        crate::check::Checker::new()
            .require(
                self.max_period >= 1,
                &f("max_period"),
                self.max_period as f64,
                "",
                ">= 1",
            )
            .require(
                self.recurrence_tolerance > 0.0 && self.recurrence_tolerance < 0.5,
                &f("recurrence_tolerance"),
                self.recurrence_tolerance,
                "attractor sizes",
                "in (0, 0.5)",
            )
            .non_negative(
                &f("expansion_threshold"),
                self.expansion_threshold,
                "1/period",
            )
            .finish()
    }
}

/// The kind of motion a set of Poincaré samples shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum Motion {
    /// A periodic orbit of `period` forcing periods, `period ≤ n_max`.
    Periodic {
        /// Number of forcing periods `n`.
        period: usize,
    },
    /// A periodic orbit of more than `n_max` forcing periods.
    HighPeriod {
        /// Number of forcing periods `n`.
        period: usize,
    },
    /// Samples on a closed invariant curve (neighbours do not separate).
    QuasiPeriodic,
    /// Neither a finite set nor a curve: neighbours separate.
    Chaotic,
}

impl Motion {
    /// A short label: `period-2`, `period-23`, `quasi-periodic`, `chaotic`.
    pub fn label(&self) -> String {
        match self {
            Motion::Periodic { period } | Motion::HighPeriod { period } => {
                format!("period-{period}")
            }
            Motion::QuasiPeriodic => "quasi-periodic".into(),
            Motion::Chaotic => "chaotic".into(),
        }
    }

    /// The period in forcing periods, for periodic motion.
    pub fn period(&self) -> Option<usize> {
        match self {
            Motion::Periodic { period } | Motion::HighPeriod { period } => Some(*period),
            _ => None,
        }
    }
}

/// The outcome of period detection.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PeriodDetection {
    /// The class.
    pub motion: Motion,
    /// Recurrence error `e_n` of the detected period, or the smallest over
    /// `n ≤ N/3` when none passed [attractor sizes].
    pub recurrence_error: f64,
    /// The `n` of `recurrence_error`.
    pub best_period: usize,
    /// Nearest-neighbour expansion rate `μ` [1/period]; `None` for periodic motion.
    pub expansion_rate: Option<f64>,
    /// Number of samples used `N`.
    pub samples: usize,
}

/// Classifies the row-major samples `samples` (`N` rows of `dimension`)
/// against the per-coordinate attractor size `scale` (`None`: the range of
/// the samples). See the module docs for the definitions and tolerances.
pub fn detect_period(
    samples: &[f64],
    dimension: usize,
    scale: Option<&[f64]>,
    settings: &PeriodSettings,
) -> Result<PeriodDetection> {
    settings.validate("period")?;
    if dimension == 0 || !samples.len().is_multiple_of(dimension) {
        return Err(Error::Dimension {
            what: "Poincaré samples (a whole number of rows)".into(),
            expected: dimension.max(1) * (samples.len() / dimension.max(1)),
            actual: samples.len(),
        });
    }
    let n_samples = samples.len() / dimension;
    if n_samples < 3 * settings.max_period {
        return Err(Error::out_of_range(
            "samples",
            n_samples as f64,
            "",
            &format!(">= 3 max_period = {}", 3 * settings.max_period),
        ));
    }
    if let Some(s) = scale {
        if s.len() != dimension {
            return Err(Error::Dimension {
                what: "attractor scale".into(),
                expected: dimension,
                actual: s.len(),
            });
        }
        if let Some((i, v)) = s.iter().enumerate().find(|(_, v)| !(**v >= 0.0)) {
            return Err(Error::out_of_range(
                &format!("scale[{i}]"),
                *v,
                "state units",
                ">= 0",
            ));
        }
    }
    let s: Vec<f64> = (0..dimension)
        .map(|i| {
            let (lo, hi, big) = samples.iter().skip(i).step_by(dimension).fold(
                (f64::INFINITY, f64::NEG_INFINITY, 0.0_f64),
                |(lo, hi, big), v| (lo.min(*v), hi.max(*v), big.max(v.abs())),
            );
            let size = scale.map_or(hi - lo, |s| s[i]);
            size.max(SCALE_FLOOR * big)
        })
        .collect();
    let row = |k: usize| &samples[k * dimension..(k + 1) * dimension];
    let sup = |p: &[f64], q: &[f64]| -> f64 {
        let mut d: f64 = 0.0;
        for i in 0..dimension {
            let diff = (p[i] - q[i]).abs();
            let r = if s[i] > 0.0 {
                diff / s[i]
            } else if diff == 0.0 {
                0.0
            } else {
                f64::INFINITY
            };
            d = d.max(r);
        }
        d
    };
    let tol = settings.recurrence_tolerance;
    let mut best = (f64::INFINITY, 1usize);
    for n in 1..=n_samples / 3 {
        let mut e: f64 = 0.0;
        for k in 0..n_samples - n {
            e = e.max(sup(row(k + n), row(k)));
            if e > tol && e >= best.0 {
                break;
            }
        }
        if e < best.0 {
            best = (e, n);
        }
        if e <= tol {
            let motion = if n <= settings.max_period {
                Motion::Periodic { period: n }
            } else {
                Motion::HighPeriod { period: n }
            };
            return Ok(PeriodDetection {
                motion,
                recurrence_error: e,
                best_period: n,
                expansion_rate: None,
                samples: n_samples,
            });
        }
    }
    let mu = expansion_rate(samples, dimension, &s);
    let motion = if mu <= settings.expansion_threshold {
        Motion::QuasiPeriodic
    } else {
        Motion::Chaotic
    };
    Ok(PeriodDetection {
        motion,
        recurrence_error: best.0,
        best_period: best.1,
        expansion_rate: Some(mu),
        samples: n_samples,
    })
}

/// The nearest-neighbour expansion rate `μ` of the module docs [1/period].
fn expansion_rate(samples: &[f64], dimension: usize, s: &[f64]) -> f64 {
    let n_samples = samples.len() / dimension;
    let row = |k: usize| &samples[k * dimension..(k + 1) * dimension];
    let dist = |p: &[f64], q: &[f64]| -> f64 {
        let mut d = 0.0;
        for i in 0..dimension {
            if s[i] > 0.0 {
                let r = (p[i] - q[i]) / s[i];
                d += r * r;
            }
        }
        d.sqrt()
    };
    let mut sum = 0.0;
    let mut count = 0usize;
    for k in 0..n_samples - 1 {
        let mut best = (f64::INFINITY, usize::MAX);
        for j in 0..n_samples - 1 {
            if j == k {
                continue;
            }
            let d = dist(row(k), row(j));
            if d > 0.0 && d < best.0 {
                best = (d, j);
            }
        }
        if best.1 == usize::MAX {
            continue;
        }
        let d1 = dist(row(k + 1), row(best.1 + 1));
        if d1 > 0.0 {
            sum += (d1 / best.0).ln();
            count += 1;
        }
    }
    if count == 0 {
        0.0
    } else {
        sum / count as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand_core::{Rng, SeedableRng};

    fn logistic(r: f64, x0: f64, transient: usize, n: usize) -> Vec<f64> {
        let mut x = x0;
        for _ in 0..transient {
            x = r * x * (1.0 - x);
        }
        (0..n)
            .map(|_| {
                x = r * x * (1.0 - x);
                x
            })
            .collect()
    }

    #[test]
    fn a_known_period_three_sequence_with_small_noise_is_period_three() {
        // Oracle: P_k = c_{k mod 3} + noise, |noise| ≤ 1e-5 of the size
        // (below ε_r = 1e-3), noise from a named seed.
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(12);
        let centres = [[0.1, -2.0], [0.7, 1.0], [-0.4, 0.5]];
        let mut samples = Vec::new();
        for k in 0..120 {
            for i in 0..2 {
                let u = rng.next_u64() as f64 / u64::MAX as f64 - 0.5;
                samples.push(centres[k % 3][i] + 2e-5 * u);
            }
        }
        let d = detect_period(&samples, 2, None, &PeriodSettings::default()).unwrap();
        assert_eq!(d.motion, Motion::Periodic { period: 3 }, "{d:?}");
        assert!(d.recurrence_error < 1e-4);
    }

    #[test]
    fn the_logistic_map_cascade_gives_periods_one_two_four_and_three() {
        // Logistic map x ↦ r x (1 − x): stable fixed point for r = 2.8
        // (1 < r < 3), period 2 at r = 3.2, period 4 at r = 3.5 (3.449 < r
        // < 3.544), period 3 in the window that opens at r = 1 + √8 ≈ 3.8284
        // (Strogatz, *Nonlinear Dynamics and Chaos*, §10.2–10.4).
        for (r, period) in [(2.8, 1), (3.2, 2), (3.5, 4), (3.835, 3)] {
            let x = logistic(r, 0.3, 5000, 200);
            let d = detect_period(&x, 1, None, &PeriodSettings::default()).unwrap();
            assert_eq!(d.motion, Motion::Periodic { period }, "r = {r}: {d:?}");
        }
    }

    #[test]
    fn an_irrational_rotation_on_a_circle_is_quasi_periodic() {
        // P_k = (cos 2πkα, sin 2πkα), α = (√5 − 1)/2: never recurs (the
        // closest return for n ≤ 66 is at n = 55, chord 2 sin(π·|55α − 34|)
        // ≈ 0.051, a quarter of the range 2 ≫ ε_r), and a rotation is an isometry, so
        // neighbours keep their distance: μ = 0, up to the slight anisotropy
        // of the per-coordinate scaling (the sampled ranges of cos and sin differ).
        let alpha = (5f64.sqrt() - 1.0) / 2.0;
        let mut samples = Vec::new();
        for k in 0..200 {
            let a = std::f64::consts::TAU * alpha * k as f64;
            samples.extend_from_slice(&[a.cos(), a.sin()]);
        }
        let d = detect_period(&samples, 2, None, &PeriodSettings::default()).unwrap();
        assert_eq!(d.motion, Motion::QuasiPeriodic, "{d:?}");
        assert!(d.expansion_rate.unwrap().abs() < 1e-6, "{d:?}");
    }

    #[test]
    fn the_logistic_map_at_r_4_is_chaotic_with_mu_near_ln_2() {
        // r = 4: fully chaotic, Lyapunov exponent ln 2 per iteration (the map
        // is conjugate to the tent map; Strogatz Ex. 10.5.x). The
        // nearest-neighbour estimate is a finite-sample one: within 0.2 of ln 2.
        let x = logistic(4.0, 0.1234, 100, 1000);
        let d = detect_period(&x, 1, None, &PeriodSettings::default()).unwrap();
        assert_eq!(d.motion, Motion::Chaotic, "{d:?}");
        let mu = d.expansion_rate.unwrap();
        assert!((mu - 2f64.ln()).abs() < 0.2, "μ = {mu}");
    }

    #[test]
    fn a_long_cycle_beyond_n_max_is_high_period() {
        // Period 20 (a rotation by 3/20 of a turn) with n_max = 16.
        let mut samples = Vec::new();
        for k in 0..120 {
            let a = std::f64::consts::TAU * 3.0 * k as f64 / 20.0;
            samples.extend_from_slice(&[a.cos(), a.sin()]);
        }
        let d = detect_period(&samples, 2, None, &PeriodSettings::default()).unwrap();
        assert_eq!(d.motion, Motion::HighPeriod { period: 20 }, "{d:?}");
    }

    #[test]
    fn bad_input_names_the_field() {
        let s = PeriodSettings {
            recurrence_tolerance: 0.0,
            ..PeriodSettings::default()
        };
        let e = detect_period(&[0.0; 60], 1, None, &s).unwrap_err();
        assert!(e.to_string().contains("period.recurrence_tolerance"), "{e}");
        let e = detect_period(&[0.0; 20], 1, None, &PeriodSettings::default()).unwrap_err();
        assert!(e.to_string().contains("samples"), "{e}");
        let e = detect_period(&[0.0; 61], 2, None, &PeriodSettings::default()).unwrap_err();
        assert!(e.to_string().contains("whole number"), "{e}");
    }
}
