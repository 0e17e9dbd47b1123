use crate::{Error, Result};
use std::f64::consts::TAU;

/// Time-varying mesh stiffness as a function of the mesh phase
/// `ψ = ω_m t + φ` [rad] (one mesh cycle = 2π).
///
/// ```text
/// Constant:     k(ψ) = k_m
/// Harmonic:     k(ψ) = k_m + k_a cos ψ                          (seed 001 Eq. 1)
/// Rectangular:  u = frac(ψ / 2π);  k = k_double for u < ε − 1,  k_single otherwise
///               (ε = contact ratio, 1 ≤ ε < 2: two pairs in contact for a
///               fraction ε − 1 of each mesh cycle)
/// Tabulated:    periodic linear interpolation of samples k_j at ψ_j = 2π j / n
/// ```
/// Units: stiffness [N/m] (or N·m/rad for a torsional mesh), phase [rad].
#[derive(Debug, Clone, PartialEq)]
pub enum MeshStiffness {
    /// Constant `k_m`.
    Constant {
        /// `k_m` [N/m].
        mean: f64,
    },
    /// `k_m + k_a cos ψ`.
    Harmonic {
        /// Mean `k_m` [N/m], `> 0`.
        mean: f64,
        /// Variation `k_a` [N/m], `0 ≤ k_a ≤ k_m`.
        amplitude: f64,
    },
    /// Rectangular wave between single- and double-tooth contact.
    Rectangular {
        /// Single-pair stiffness [N/m], `> 0`.
        single: f64,
        /// Double-pair stiffness [N/m], `≥ single`.
        double: f64,
        /// Contact ratio `ε`, in `[1, 2)`.
        contact_ratio: f64,
    },
    /// Samples over one mesh cycle, equally spaced in phase.
    Tabulated {
        /// `k_j` [N/m] at `ψ_j = 2π j / n`, `n ≥ 2`, all `> 0`.
        values: Vec<f64>,
    },
}

impl MeshStiffness {
    /// Validated harmonic stiffness.
    pub fn harmonic(mean: f64, amplitude: f64) -> Result<Self> {
        if !(mean > 0.0) || !mean.is_finite() {
            return Err(Error::out_of_range(
                "mesh_stiffness_mean",
                mean,
                "N/m",
                "finite and > 0",
            ));
        }
        if !(amplitude >= 0.0 && amplitude <= mean) {
            return Err(Error::out_of_range(
                "mesh_stiffness_amplitude",
                amplitude,
                "N/m",
                &format!("in [0, mean = {}]", crate::error::show(mean)),
            ));
        }
        Ok(MeshStiffness::Harmonic { mean, amplitude })
    }

    /// Validated rectangular-wave stiffness.
    pub fn rectangular(single: f64, double: f64, contact_ratio: f64) -> Result<Self> {
        if !(single > 0.0) || !single.is_finite() {
            return Err(Error::out_of_range(
                "single_pair_stiffness",
                single,
                "N/m",
                "finite and > 0",
            ));
        }
        if !(double >= single) || !double.is_finite() {
            return Err(Error::out_of_range(
                "double_pair_stiffness",
                double,
                "N/m",
                &format!(">= single = {single}"),
            ));
        }
        if !(1.0..2.0).contains(&contact_ratio) {
            return Err(Error::out_of_range(
                "contact_ratio",
                contact_ratio,
                "",
                "in [1, 2)",
            ));
        }
        Ok(MeshStiffness::Rectangular {
            single,
            double,
            contact_ratio,
        })
    }

    /// Validated table over one mesh cycle.
    pub fn tabulated(values: Vec<f64>) -> Result<Self> {
        if values.len() < 2 {
            return Err(Error::Dimension {
                what: "tabulated mesh stiffness samples (at least)".into(),
                expected: 2,
                actual: values.len(),
            });
        }
        if let Some((i, v)) = values
            .iter()
            .enumerate()
            .find(|(_, v)| !(**v > 0.0) || !v.is_finite())
        {
            return Err(Error::out_of_range(
                &format!("mesh_stiffness[{i}]"),
                *v,
                "N/m",
                "finite and > 0",
            ));
        }
        Ok(MeshStiffness::Tabulated { values })
    }

    /// Table from stiffness versus pinion rotation angle over one mesh period
    /// `2π / z` [rad] (as the potential-energy calculator produces it),
    /// resampled to `n` equally spaced phases.
    pub fn from_rotation(angles: &[f64], values: &[f64], teeth: f64, n: usize) -> Result<Self> {
        if angles.len() != values.len() || angles.len() < 2 {
            return Err(Error::Dimension {
                what: "mesh stiffness angles vs values".into(),
                expected: angles.len(),
                actual: values.len(),
            });
        }
        let period = TAU / teeth;
        let a0 = angles[0];
        let mut out = Vec::with_capacity(n);
        for j in 0..n {
            let a = a0 + period * j as f64 / n as f64;
            let idx = angles
                .partition_point(|x| *x <= a)
                .clamp(1, angles.len() - 1);
            let (x0, x1) = (angles[idx - 1], angles[idx]);
            let w = if x1 > x0 {
                ((a - x0) / (x1 - x0)).clamp(0.0, 1.0)
            } else {
                0.0
            };
            out.push(values[idx - 1] * (1.0 - w) + values[idx] * w);
        }
        Self::tabulated(out)
    }

    /// `k(ψ)` [N/m].
    #[inline]
    pub fn at_phase(&self, phase: f64) -> f64 {
        match self {
            MeshStiffness::Constant { mean } => *mean,
            MeshStiffness::Harmonic { mean, amplitude } => mean + amplitude * phase.cos(),
            MeshStiffness::Rectangular {
                single,
                double,
                contact_ratio,
            } => {
                let u = (phase / TAU).rem_euclid(1.0);
                if u < contact_ratio - 1.0 {
                    *double
                } else {
                    *single
                }
            }
            MeshStiffness::Tabulated { values } => {
                let n = values.len();
                let s = (phase / TAU).rem_euclid(1.0) * n as f64;
                let j = (s.floor() as usize).min(n - 1);
                let w = s - j as f64;
                values[j] * (1.0 - w) + values[(j + 1) % n] * w
            }
        }
    }

    /// `k(ψ)` [N/m] when `cos ψ` is already known (one `sin_cos` of the mesh
    /// phase shared by every element of a right-hand side): equal to
    /// [`at_phase`](Self::at_phase) for every law.
    #[inline]
    pub fn at_phase_cos(&self, phase: f64, cos_phase: f64) -> f64 {
        match self {
            MeshStiffness::Harmonic { mean, amplitude } => mean + amplitude * cos_phase,
            _ => self.at_phase(phase),
        }
    }

    /// Mean over one mesh cycle [N/m] (used for linearisation and modal analysis).
    pub fn mean(&self) -> f64 {
        match self {
            MeshStiffness::Constant { mean } | MeshStiffness::Harmonic { mean, .. } => *mean,
            MeshStiffness::Rectangular {
                single,
                double,
                contact_ratio,
            } => double * (contact_ratio - 1.0) + single * (2.0 - contact_ratio),
            MeshStiffness::Tabulated { values } => values.iter().sum::<f64>() / values.len() as f64,
        }
    }

    /// Phase derivative check helper: the values at the switching edges, for tests and plots.
    pub fn range(&self) -> (f64, f64) {
        match self {
            MeshStiffness::Constant { mean } => (*mean, *mean),
            MeshStiffness::Harmonic { mean, amplitude } => (mean - amplitude, mean + amplitude),
            MeshStiffness::Rectangular { single, double, .. } => (*single, *double),
            MeshStiffness::Tabulated { values } => (
                values.iter().cloned().fold(f64::INFINITY, f64::min),
                values.iter().cloned().fold(0.0, f64::max),
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cycle_average(k: &MeshStiffness) -> f64 {
        let n = 100_000;
        (0..n)
            .map(|j| k.at_phase(TAU * (j as f64 + 0.5) / n as f64))
            .sum::<f64>()
            / n as f64
    }

    #[test]
    fn means_match_cycle_averages() {
        // The closed-form means equal the numerical average over one cycle.
        for k in [
            MeshStiffness::harmonic(0.823e9, 0.2e9).unwrap(),
            MeshStiffness::rectangular(1.0e9, 1.6e9, 1.6).unwrap(),
            MeshStiffness::tabulated(vec![1.0, 2.0, 3.0, 2.0]).unwrap(),
        ] {
            assert!(
                (cycle_average(&k) - k.mean()).abs() < 1e-4 * k.mean(),
                "{k:?}"
            );
        }
    }

    #[test]
    fn rectangular_wave_spends_epsilon_minus_one_in_double_contact() {
        let k = MeshStiffness::rectangular(1.0, 2.0, 1.35).unwrap();
        let n = 10_000;
        let double = (0..n)
            .filter(|j| k.at_phase(TAU * (*j as f64 + 0.5) / n as f64) == 2.0)
            .count();
        assert!((double as f64 / n as f64 - 0.35).abs() < 1e-3);
        assert!(MeshStiffness::rectangular(1.0, 2.0, 2.5).is_err());
    }

    #[test]
    fn tabulated_is_periodic_and_interpolates() {
        let k = MeshStiffness::tabulated(vec![1.0, 3.0]).unwrap();
        assert!((k.at_phase(0.0) - 1.0).abs() < 1e-15);
        assert!((k.at_phase(TAU * 0.25) - 2.0).abs() < 1e-12);
        assert!((k.at_phase(TAU * 1.5) - 3.0).abs() < 1e-12);
        assert!((k.at_phase(-TAU * 0.75) - 2.0).abs() < 1e-12);
    }

    #[test]
    fn from_rotation_resamples_one_mesh_period() {
        // A linear ramp over one period 2π/z resamples to the same ramp.
        let z = 20.0;
        let period = TAU / z;
        let angles: Vec<f64> = (0..=100).map(|j| period * j as f64 / 100.0).collect();
        let values: Vec<f64> = angles.iter().map(|a| 1.0 + a / period).collect();
        let k = MeshStiffness::from_rotation(&angles, &values, z, 10).unwrap();
        if let MeshStiffness::Tabulated { values } = &k {
            assert!((values[5] - 1.5).abs() < 1e-12);
        } else {
            unreachable!()
        }
    }
}
