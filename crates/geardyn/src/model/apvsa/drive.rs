//! Time-varying inputs of the APVSA: slider distance `H(t)`, main-motor drive, output load.
use std::f64::consts::TAU;

/// A sinusoid with offset, `s(t) = s_0 + A sin(2π f t + φ)` [unit of the quantity].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sine {
    /// Offset `s_0`.
    pub offset: f64,
    /// Amplitude `A`.
    pub amplitude: f64,
    /// Frequency `f` \[Hz\].
    pub frequency_hz: f64,
    /// Phase `φ` \[rad\].
    pub phase: f64,
}

impl Sine {
    /// A constant `s_0`.
    pub fn constant(offset: f64) -> Self {
        Sine {
            offset,
            ..Default::default()
        }
    }

    /// `s(t)`.
    #[inline]
    pub fn value(&self, t: f64) -> f64 {
        self.offset + self.amplitude * (TAU * self.frequency_hz * t + self.phase).sin()
    }

    /// `ds/dt = 2π f A cos(2π f t + φ)` [unit/s].
    #[inline]
    pub fn rate(&self, t: f64) -> f64 {
        let w = TAU * self.frequency_hz;
        self.amplitude * w * (w * t + self.phase).cos()
    }
}

/// The slider distance `H(t)` \[m\] set by the ball-screw stiffness motor (the
/// model's stiffness input).
///
/// ```text
/// Constant:  H(t) = H_0
/// Ramp:      H(t) = clamp(H_0 + v t, H_min, H_max)      (seed Eq. 51: H = 110 − 4.29 t mm)
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SliderSchedule {
    /// Fixed `H_0` \[m\].
    Constant(f64),
    /// Linear in time, clamped.
    Ramp {
        /// `H_0` \[m\].
        start: f64,
        /// `v = dH/dt` [m/s].
        rate: f64,
        /// Lower clamp `H_min` \[m\].
        min: f64,
        /// Upper clamp `H_max` \[m\].
        max: f64,
    },
}

impl SliderSchedule {
    /// `(H, dH/dt, d²H/dt²)` at `t` [m, m/s, m/s²].
    #[inline]
    pub fn at(&self, t: f64) -> (f64, f64, f64) {
        match *self {
            SliderSchedule::Constant(h) => (h, 0.0, 0.0),
            SliderSchedule::Ramp {
                start,
                rate,
                min,
                max,
            } => {
                let h = start + rate * t;
                if h < min {
                    (min, 0.0, 0.0)
                } else if h > max {
                    (max, 0.0, 0.0)
                } else {
                    (h, rate, 0.0)
                }
            }
        }
    }

    /// The smallest and largest `H` the schedule reaches \[m\].
    pub fn bounds(&self) -> (f64, f64) {
        match *self {
            SliderSchedule::Constant(h) => (h, h),
            SliderSchedule::Ramp {
                start, min, max, ..
            } => (min.min(start), max.max(start)),
        }
    }
}

/// The main motor on the input shaft: a PD position servo plus a feed-forward torque.
///
/// ```text
/// T_i(t) = k_d (θ_ref(t) − θ_m) + c_d (θ̇_ref(t) − θ̇_m) + T_ff(t)     [N·m]
/// ```
/// `k_d`, `c_d` are [`ApvsaParams::drive_stiffness`](super::ApvsaParams::drive_stiffness)
/// and `drive_damping`; with `k_d = c_d = 0` the input is the torque `T_ff`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct InputDrive {
    /// Reference angle `θ_ref(t)` \[rad\].
    pub reference: Sine,
    /// Feed-forward torque `T_ff(t)` [N·m].
    pub torque: Sine,
}

/// Shape `s(u)` of the impact pulse over its duration, `u = (t − t_0)/τ ∈ [0, 1]`:
/// ```text
/// HalfSine   s = sin(π u)              impulse ∫T_p dt = (2/π) T_peak τ
/// Rectangle  s = 1                     impulse T_peak τ
/// Triangle   s = 1 − |2u − 1|          impulse T_peak τ / 2
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum PulseShape {
    /// Half sine (the default).
    #[default]
    HalfSine,
    /// Constant over the duration.
    Rectangle,
    /// Symmetric triangle, peak at mid-duration.
    Triangle,
}

impl PulseShape {
    /// `s(u)` for `u ∈ [0, 1]` [-].
    #[inline]
    pub fn value(self, u: f64) -> f64 {
        match self {
            PulseShape::HalfSine => (std::f64::consts::PI * u).sin(),
            PulseShape::Rectangle => 1.0,
            PulseShape::Triangle => 1.0 - (2.0 * u - 1.0).abs(),
        }
    }

    /// Impulse of a pulse of unit peak and unit duration, `∫₀¹ s(u) du` [-].
    pub fn impulse_factor(self) -> f64 {
        match self {
            PulseShape::HalfSine => 2.0 / std::f64::consts::PI,
            PulseShape::Rectangle => 1.0,
            PulseShape::Triangle => 0.5,
        }
    }
}

/// The load on the output housing (the `f(θ_m)` of Eq. 20, taken as a torque on the housing).
///
/// ```text
/// T_load(t, θ_wk) = T_ext(t) + T_p(t) + T_r(t) − m g a cos θ_wk                [N·m]
/// T_p(t) = T_peak s((t − t_0)/τ)  for t_0 ≤ t ≤ t_0 + τ, else 0   (impact pulse, shape s)
/// T_r(t) = T_res                  for t > t_0 + τ, else 0         (residual load after the impact)
/// ```
/// `m g a cos θ_wk` is a point mass `m` on an arm `a` that is horizontal at
/// `θ_wk = 0` (the dynamic-stiffness rig of seed §4.3, Eq. 50).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Load {
    /// `T_ext(t)` [N·m].
    pub torque: Sine,
    /// `T_peak` [N·m].
    pub pulse_peak: f64,
    /// `t_0` \[s\].
    pub pulse_start: f64,
    /// `τ` \[s\] (0: no pulse).
    pub pulse_duration: f64,
    /// Pulse shape `s`.
    pub pulse_shape: PulseShape,
    /// `T_res` [N·m], applied after the pulse ends (only with a pulse).
    pub residual_torque: f64,
    /// `m` \[kg\].
    pub mass: f64,
    /// `a` \[m\].
    pub arm: f64,
}

/// Standard gravity [m/s²].
pub const GRAVITY: f64 = 9.80665;

impl Load {
    /// `T_load(t, θ_wk)` [N·m].
    #[inline]
    pub fn torque_at(&self, t: f64, housing_angle: f64) -> f64 {
        let mut torque =
            self.torque.value(t) - self.mass * GRAVITY * self.arm * housing_angle.cos();
        if self.pulse_duration > 0.0 && t >= self.pulse_start {
            let u = (t - self.pulse_start) / self.pulse_duration;
            if u <= 1.0 {
                torque += self.pulse_peak * self.pulse_shape.value(u);
            } else {
                torque += self.residual_torque;
            }
        }
        torque
    }
}
