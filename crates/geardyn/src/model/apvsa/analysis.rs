//! The analyses of seed 000 §3.2–§4.3 on the APVSA model: stiffness versus
//! `H`, impact at minimum stiffness, nonlinear effects on the output torque,
//! dynamic stiffness with `H(t)`. Plain data in, plain series out; the CLI
//! writes files and plots.
use super::{Apvsa, ApvsaParams, InputDrive, Load, PulseShape, Sine, SliderSchedule, GRAVITY, SUN};
use crate::integrate::{solve_recorded, Method, Recorder, Span};
use crate::system::{LuWorkspace, StructuralSystem};
use crate::table::{columns, Table, Tables};
use crate::{Error, Result};

/// Static actuator stiffness at slider distance `h` \[m\] with all flanks in
/// contact and mean mesh stiffness (Eqs. 18–19, 26 as rebuilt):
/// ```text
/// K_held = ∂T_hk/∂θ_wk |θ_m held      = K_ww − K_wf K_ff⁻¹ K_fw   (f: ring, planets)
/// K_free = ∂T_hk/∂θ_wk |T_i = const   = same with f: sun, ring, planets, servo off
/// ```
/// Returns `(K_held, K_free)` [N·m/rad]; the housing's own stiffness `K_wk`
/// to ground is not part of the actuator and is left out.
pub fn static_stiffness(params: &ApvsaParams, h: f64) -> Result<(f64, f64)> {
    let mut p = params.clone();
    p.housing_stiffness = 0.0;
    p.drive_stiffness = 0.0;
    let model = Apvsa::at_slider_distance(p, h)?;
    let (k, _) = model.linear_matrices(h);
    let n = model.dofs();
    let w = model.housing();
    let held: Vec<usize> = (1..n).filter(|&i| i != w).collect();
    let free: Vec<usize> = (0..n).filter(|&i| i != w).collect();
    Ok((condense(&k, &held, w)?, condense(&k, &free, w)?))
}

fn condense(k: &crate::system::DenseMatrix, free: &[usize], w: usize) -> Result<f64> {
    let m = free.len();
    // K_ff, column-major like every matrix of the crate.
    let mut a = vec![0.0; m * m];
    let mut b: Vec<f64> = free.iter().map(|&i| -k[(i, w)]).collect();
    for (c, &j) in free.iter().enumerate() {
        for (r, &i) in free.iter().enumerate() {
            a[r + c * m] = k[(i, j)];
        }
    }
    let mut lu = LuWorkspace::new(m);
    if !lu.factor(&a) {
        return Err(Error::Singular {
            what: "APVSA stiffness matrix on the free coordinates".into(),
            hint: "every coordinate but the output needs a path to ground".into(),
        });
    }
    lu.solve_in_place(&mut b);
    Ok(k[(w, w)]
        + free
            .iter()
            .zip(&b)
            .map(|(&j, x)| k[(w, j)] * x)
            .sum::<f64>())
}

/// Settings of the simulated stiffness sweep (seed Figures 9 and 22).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StiffnessSweep {
    /// Slider distances `H` \[m\] (seed: 30 … 110 mm).
    pub slider_distances: Vec<f64>,
    /// Flexible-angle amplitude of the quasi-static load cycle \[rad\].
    pub angle_amplitude: f64,
    /// Load-cycle frequency \[Hz\].
    pub frequency_hz: f64,
    /// Number of load cycles (the first is discarded as transient).
    pub cycles: usize,
    /// Integrator (the seed's Simulink runs are fixed-step; default RK4, 50 µs).
    pub method: Method,
}

impl Default for StiffnessSweep {
    fn default() -> Self {
        StiffnessSweep {
            slider_distances: (0..=8).map(|i| 0.030 + 0.010 * i as f64).collect(),
            angle_amplitude: 0.2,
            frequency_hz: 1.0,
            cycles: 3,
            method: Method::Rk4 { step: 5e-5 },
        }
    }
}

/// One point of the stiffness sweep.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StiffnessPoint {
    /// `H` \[m\].
    pub slider_distance: f64,
    /// Static `K_held` [N·m/rad] (input held).
    pub static_held: f64,
    /// Static `K_free` [N·m/rad] (input torque-controlled).
    pub static_free: f64,
    /// Mean of the instantaneous secant stiffness `T_hk/ρ` over the cycle [N·m/rad].
    pub mean: f64,
    /// Its standard deviation [N·m/rad].
    pub std_dev: f64,
    /// Largest flexible angle of the cycle `max |ρ|` \[rad\].
    pub max_flexible_angle: f64,
    /// Largest output torque `max |T_hk|` [N·m].
    pub max_output_torque: f64,
}

/// The stiffness sweep: one point per slider distance.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StiffnessResult {
    /// The points, in the order of the slider distances.
    pub points: Vec<StiffnessPoint>,
}

impl Tables for StiffnessResult {
    fn tables(&self) -> Vec<(String, Table)> {
        let p = &self.points;
        let c = |f: &dyn Fn(&StiffnessPoint) -> f64| p.iter().map(f).collect::<Vec<f64>>();
        vec![(
            "stiffness".into(),
            columns(vec![
                ("h_mm", c(&|p| p.slider_distance * 1e3)),
                ("stiffness_nm_per_deg", c(&|p| p.mean.to_radians())),
                ("stiffness_std_nm_per_deg", c(&|p| p.std_dev.to_radians())),
                ("static_nm_per_deg", c(&|p| p.static_held.to_radians())),
                (
                    "static_torque_input_nm_per_deg",
                    c(&|p| p.static_free.to_radians()),
                ),
                (
                    "max_flexible_angle_deg",
                    c(&|p| p.max_flexible_angle.to_degrees()),
                ),
                ("max_output_torque", c(&|p| p.max_output_torque)),
            ]),
        )]
    }
}

/// Simulated stiffness versus `H`: the input held by the servo, a quasi-static
/// sinusoidal load on the housing of amplitude `K_held(H) · angle_amplitude`;
/// the instantaneous secant stiffness `K(t) = T_hk(t)/ρ(t)` is averaged over
/// the samples with `|ρ| > 0.3 max|ρ|` (Eq. 19 with the input angle held).
pub fn stiffness_sweep(params: &ApvsaParams, sweep: &StiffnessSweep) -> Result<StiffnessResult> {
    let points = sweep
        .slider_distances
        .iter()
        .map(|&h| {
            let (held, free) = static_stiffness(params, h)?;
            let load = Load {
                torque: Sine {
                    amplitude: held * sweep.angle_amplitude,
                    frequency_hz: sweep.frequency_hz,
                    ..Default::default()
                },
                ..Default::default()
            };
            let model = Apvsa::new(
                params.clone(),
                SliderSchedule::Constant(h),
                InputDrive::default(),
                load,
            )?;
            let t_end = sweep.cycles as f64 / sweep.frequency_hz;
            let rec = run(model.clone(), t_end, &sweep.method, 1e-3)?;
            let t0 = 1.0 / sweep.frequency_hz;
            let rho = col(&rec, "flexible_angle");
            let torque = col(&rec, "output_torque");
            let idx: Vec<usize> = (0..rec.len()).filter(|&k| rec.times[k] >= t0).collect();
            let max_rho = idx.iter().map(|&k| rho[k].abs()).fold(0.0, f64::max);
            let samples: Vec<f64> = idx
                .iter()
                .filter(|&&k| rho[k].abs() > 0.3 * max_rho)
                .map(|&k| -torque[k] / rho[k])
                .collect();
            let (mean, std_dev) = mean_std(&samples);
            Ok(StiffnessPoint {
                slider_distance: h,
                static_held: held,
                static_free: free,
                mean,
                std_dev,
                max_flexible_angle: max_rho,
                max_output_torque: idx.iter().map(|&k| torque[k].abs()).fold(0.0, f64::max),
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(StiffnessResult { points })
}

/// Mean and (population) standard deviation.
pub fn mean_std(x: &[f64]) -> (f64, f64) {
    if x.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    (
        m,
        (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / n).sqrt(),
    )
}

/// Column `name` of a recorder (panics only on a programming error: the name is ours).
pub fn col(rec: &Recorder, name: &str) -> Vec<f64> {
    rec.column(name)
        .unwrap_or_else(|| panic!("output {name} missing"))
}

/// Integrates `model` from rest (`q = 0`) with `method`, sampling every `dt` [s].
/// A run that does not complete is [`Error::Run`].
pub fn run(model: Apvsa, t_end: f64, method: &Method, dt: f64) -> Result<Recorder> {
    run_from(model, None, t_end, method, dt)
}

/// As [`run`] from the given initial coordinates `q0` (velocities zero).
pub fn run_from(
    model: Apvsa,
    q0: Option<Vec<f64>>,
    t_end: f64,
    method: &Method,
    dt: f64,
) -> Result<Recorder> {
    let n = model.dofs();
    let q0 = q0.unwrap_or_else(|| vec![0.0; n]);
    let solution = solve_recorded(
        &model,
        method,
        &q0,
        &vec![0.0; n],
        &Span::new(0.0, t_end, dt),
    )?
    .completed("apvsa run")?;
    Ok(solution.samples)
}

/// Linear static solution `K q = F(0, q)` about `q = 0` with the load and
/// drive at `t = 0` (the gravity torque is evaluated at `θ_wk = angle`) \[rad\].
pub fn static_state(model: &Apvsa, angle: f64) -> Result<Vec<f64>> {
    let (h, _, _) = model.slider.at(0.0);
    let (k, _) = model.linear_matrices(h);
    let n = model.dofs();
    let mut f = vec![0.0; n];
    f[SUN] = model.input_torque(0.0, 0.0, 0.0);
    f[model.housing()] = model.load.torque_at(0.0, angle);
    let mut lu = LuWorkspace::new(n);
    if !lu.factor(&k.data) {
        return Err(Error::Singular {
            what: "APVSA stiffness matrix".into(),
            hint: "drive or housing stiffness must be > 0".into(),
        });
    }
    lu.solve_in_place(&mut f);
    Ok(f)
}

/// How the main motor holds the input shaft during the impact test.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ImpactInput {
    /// Torque-controlled input (`k_d = c_d = 0`, `T_i = 0`): the sun turns
    /// with the gear train and the rack spring (Eq. 1) is the compliance, as
    /// in the seed's test (the default).
    #[default]
    TorqueControlled,
    /// Input held by the position servo `k_d`, `c_d` (the earlier test): the
    /// gear meshes are the compliance.
    Held,
}

/// Settings of the impact test (seed §3.2, Figure 10).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ImpactTest {
    /// `H` \[m\] (seed: 110 mm, minimum stiffness).
    pub slider_distance: f64,
    /// Peak impact torque [N·m] (seed: 26; the sign sets the direction).
    pub peak_torque: f64,
    /// Pulse duration `τ` \[s\] (*chosen*: 0.02; the seed says "instantaneous").
    pub pulse_duration: f64,
    /// Pulse shape (*chosen*: half sine).
    pub pulse_shape: PulseShape,
    /// Residual torque on the housing after the pulse [N·m] (*chosen*: 0, none).
    pub residual_torque: f64,
    /// How the input is held.
    pub input: ImpactInput,
    /// Simulated time \[s\].
    pub duration: f64,
    /// Integrator (the seed's Simulink runs are fixed-step; default RK4, 50 µs).
    pub method: Method,
    /// Settling band as a fraction of the peak (5 %).
    pub settling_fraction: f64,
}

impl Default for ImpactTest {
    fn default() -> Self {
        ImpactTest {
            slider_distance: 0.110,
            peak_torque: -26.0,
            pulse_duration: 0.02,
            pulse_shape: PulseShape::HalfSine,
            residual_torque: 0.0,
            input: ImpactInput::TorqueControlled,
            duration: 4.0,
            method: Method::Rk4 { step: 5e-5 },
            settling_fraction: 0.05,
        }
    }
}

/// Peak, oscillations, decay and steady state of one response `x(t)` to the
/// impact pulse starting at `t_0`:
/// ```text
/// peak      x(t*) with |x(t*)| = max |x|
/// steady    x_ss = mean of the last 10 % of the samples
/// decay     t_d − t_0,  t_d = last sample with |x − x_ss| > f |x(t*)|
/// cycles    ⌈n/2⌉, n = crossings of x_ss between t* and t_d
/// ```
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ResponseMetrics {
    /// Signed value of largest magnitude [unit of x].
    pub peak: f64,
    /// Oscillations `⌈n/2⌉` [-].
    pub oscillations: usize,
    /// Decay time \[s\].
    pub decay_time: f64,
    /// Steady state [unit of x].
    pub steady_state: f64,
}

impl ResponseMetrics {
    /// The metrics of `x` sampled at `times` for a pulse starting at `t0` \[s\]
    /// and a settling band `fraction` of the peak.
    pub fn of(times: &[f64], x: &[f64], t0: f64, fraction: f64) -> Self {
        if x.is_empty() {
            return ResponseMetrics {
                peak: f64::NAN,
                oscillations: 0,
                decay_time: f64::NAN,
                steady_state: f64::NAN,
            };
        }
        let (kmax, _) =
            x.iter().enumerate().fold(
                (0, 0.0),
                |(ib, vb), (i, v)| if v.abs() > vb { (i, v.abs()) } else { (ib, vb) },
            );
        let peak = x[kmax];
        let tail = (x.len() / 10).max(1);
        let steady = x[x.len() - tail..].iter().sum::<f64>() / tail as f64;
        let band = fraction * peak.abs();
        let last_out = (0..x.len())
            .rev()
            .find(|&k| (x[k] - steady).abs() > band)
            .unwrap_or(0);
        let mut crossings: usize = 0;
        let mut prev = x[kmax] - steady;
        for &r in &x[kmax..=last_out.max(kmax)] {
            let d = r - steady;
            if d * prev < 0.0 {
                crossings += 1;
            }
            if d != 0.0 {
                prev = d;
            }
        }
        ResponseMetrics {
            peak,
            oscillations: crossings.div_ceil(2),
            decay_time: (times[last_out] - t0).max(0.0),
            steady_state: steady,
        }
    }
}

/// Result of the impact test.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ImpactResult {
    /// `H` of the test \[m\].
    pub slider_distance: f64,
    /// Peak impact torque [N·m].
    pub peak_torque: f64,
    /// Pulse duration \[s\].
    pub pulse_duration: f64,
    /// Pulse shape.
    pub pulse_shape: PulseShape,
    /// Pulse impulse `∫T_p dt` [N·m·s].
    pub pulse_impulse: f64,
    /// Residual torque after the pulse [N·m].
    pub residual_torque: f64,
    /// How the input was held.
    pub input: ImpactInput,
    /// Static output stiffness of that input condition, `K_free` or `K_held` [N·m/rad].
    pub static_stiffness: f64,
    /// Sample times \[s\].
    #[serde(skip)]
    pub times: Vec<f64>,
    /// Flexible angle `ρ(t) = θ_wk − G θ_m` \[rad\].
    #[serde(skip)]
    pub flexible_angle: Vec<f64>,
    /// Absolute output (housing) angle `θ_wk(t)` \[rad\].
    #[serde(skip)]
    pub output_angle: Vec<f64>,
    /// Output torque `T_hk(t)` [N·m].
    #[serde(skip)]
    pub output_torque: Vec<f64>,
    /// Signed flexible angle of largest magnitude \[rad\].
    pub max_flexible_angle: f64,
    /// Oscillations of the flexible angle (see [`ResponseMetrics`]).
    pub oscillations: usize,
    /// Decay time of the flexible angle \[s\].
    pub decay_time: f64,
    /// Steady-state flexible angle (mean of the last 10 %) \[rad\].
    pub steady_state: f64,
    /// The same metrics of the absolute output angle `θ_wk` \[rad\].
    pub output: ResponseMetrics,
}

/// Impact test: a torque pulse of the given shape on the housing at
/// `t_0 = 0.1 s`, then the residual torque; the input torque-controlled
/// (`T_i = 0`) or held by the servo.
pub fn impact(params: &ApvsaParams, test: &ImpactTest) -> Result<ImpactResult> {
    let t0 = 0.1;
    let load = Load {
        pulse_peak: test.peak_torque,
        pulse_start: t0,
        pulse_duration: test.pulse_duration,
        pulse_shape: test.pulse_shape,
        residual_torque: test.residual_torque,
        ..Default::default()
    };
    let mut p = params.clone();
    if test.input == ImpactInput::TorqueControlled {
        p.drive_stiffness = 0.0;
        p.drive_damping = 0.0;
    }
    let (held, free) = static_stiffness(params, test.slider_distance)?;
    let model = Apvsa::new(
        p,
        SliderSchedule::Constant(test.slider_distance),
        InputDrive::default(),
        load,
    )?;
    let rec = run(model, test.duration, &test.method, 1e-3)?;
    let rho = col(&rec, "flexible_angle");
    let theta = col(&rec, "theta_housing");
    let torque = col(&rec, "output_torque");
    let flex = ResponseMetrics::of(&rec.times, &rho, t0, test.settling_fraction);
    let output = ResponseMetrics::of(&rec.times, &theta, t0, test.settling_fraction);
    Ok(ImpactResult {
        slider_distance: test.slider_distance,
        peak_torque: test.peak_torque,
        pulse_duration: test.pulse_duration,
        pulse_shape: test.pulse_shape,
        pulse_impulse: test.peak_torque * test.pulse_duration * test.pulse_shape.impulse_factor(),
        residual_torque: test.residual_torque,
        input: test.input,
        static_stiffness: match test.input {
            ImpactInput::TorqueControlled => free,
            ImpactInput::Held => held,
        },
        times: rec.times.clone(),
        flexible_angle: rho,
        output_angle: theta,
        output_torque: torque,
        max_flexible_angle: flex.peak,
        oscillations: flex.oscillations,
        decay_time: flex.decay_time,
        steady_state: flex.steady_state,
        output,
    })
}

impl Tables for ImpactResult {
    fn tables(&self) -> Vec<(String, Table)> {
        vec![(
            "impact".into(),
            columns(vec![
                ("t", self.times.clone()),
                (
                    "flexible_angle_deg",
                    self.flexible_angle.iter().map(|x| x.to_degrees()).collect(),
                ),
                (
                    "output_angle_deg",
                    self.output_angle.iter().map(|x| x.to_degrees()).collect(),
                ),
                ("output_torque", self.output_torque.clone()),
            ]),
        )]
    }
}

/// Settings of the nonlinear-effects study (seed §3.3, Figures 13–17).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct NonlinearEffects {
    /// `H` \[m\] (seed: 80 mm).
    pub slider_distance: f64,
    /// Amplitude of the sinusoidal input angle \[rad\] (*chosen*: 0.5).
    pub input_amplitude: f64,
    /// Its frequency \[Hz\] (*chosen*: 1).
    pub frequency_hz: f64,
    /// Stiffness of the environment holding the housing [N·m/rad] (*chosen*: 20).
    pub environment_stiffness: f64,
    /// Simulated time \[s\].
    pub duration: f64,
    /// Integrator (the seed's Simulink runs are fixed-step; default RK4, 50 µs).
    pub method: Method,
    /// The two backlash values compared (seed Figure 13: 0.001 and 0.002 mm) \[m\].
    pub backlash_values: [f64; 2],
}

impl Default for NonlinearEffects {
    fn default() -> Self {
        NonlinearEffects {
            slider_distance: 0.080,
            input_amplitude: 0.5,
            frequency_hz: 1.0,
            environment_stiffness: 20.0,
            duration: 2.0,
            method: Method::Rk4 { step: 5e-5 },
            backlash_values: [1e-6, 2e-6],
        }
    }
}

/// Result of the nonlinear-effects study.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct NonlinearEffectsResult {
    /// `H` of the study \[m\].
    pub slider_distance: f64,
    /// The two backlash values compared \[m\].
    pub backlash_values: [f64; 2],
    /// Sample times \[s\].
    #[serde(skip)]
    pub times: Vec<f64>,
    /// Output torque [N·m] for (linear, backlash only, switching damping only, both).
    #[serde(skip)]
    pub output_torque: [Vec<f64>; 4],
    /// Largest |ΔT_hk| against the linear model caused by backlash, by damping, by both [N·m].
    pub max_difference: [f64; 3],
    /// Largest |T_hk| of the linear model [N·m].
    pub max_output_torque: f64,
    /// Sun–planet backlash function `f(δ_t, b)` of planet 1 for each backlash value \[m\].
    #[serde(skip)]
    pub sun_backlash_fn: [Vec<f64>; 2],
    /// Ring–planet backlash function `f(δ_n, b)` of planet 1 for each backlash value \[m\].
    #[serde(skip)]
    pub ring_backlash_fn: [Vec<f64>; 2],
    /// Fraction of time the sun–planet flanks of planet 1 are separated, per backlash value.
    pub separation_fraction: [f64; 2],
    /// Largest |ΔT_hk| between the two backlash values (both nonlinearities on) [N·m].
    pub backlash_value_difference: f64,
    /// Eq. 17 on the prescribed motion of the linear forward run, for
    /// (linear, backlash only, switching damping only, both) [N·m].
    #[serde(skip)]
    pub prescribed_output_torque: [Vec<f64>; 4],
    /// Largest |ΔT_hk| of Eq. 17 on prescribed motion against its linear
    /// evaluation: by backlash, by damping, by both [N·m].
    pub prescribed_max_difference: [f64; 3],
    /// Closed-form bound of the prescribed backlash effect,
    /// `(a_o/a_p) n_p r_xx K_ty b_xt` (the dead zone removes at most `K b` of
    /// each sun-mesh force) [N·m].
    pub prescribed_backlash_bound: f64,
}

/// A prescribed motion: coordinates `q(t_k)`, speeds `q̇(t_k)` and
/// accelerations `q̈(t_k)` of the APVSA at the sample times (the seed's Adams
/// angles; here a forward run).
#[derive(Debug, Clone, PartialEq)]
pub struct PrescribedMotion {
    /// Sample times `t_k` \[s\], strictly increasing.
    pub times: Vec<f64>,
    /// `q(t_k)`, one row of `n_p + 3` coordinates per sample \[rad\].
    pub q: Vec<Vec<f64>>,
    /// `q̇(t_k)` \[rad/s\].
    pub v: Vec<Vec<f64>>,
    /// `q̈(t_k)` \[rad/s²\].
    pub a: Vec<Vec<f64>>,
}

impl PrescribedMotion {
    /// The coordinates and speeds a run recorded (its first `2n` columns),
    /// with the accelerations by central differences of the speeds
    /// (one-sided at the ends), as a Simulink model differentiates imported
    /// angles: `q̈_k = (q̇_{k+1} − q̇_{k−1})/(t_{k+1} − t_{k−1})`.
    pub fn from_recorder(rec: &Recorder, dofs: usize) -> Self {
        let w = rec.names.len();
        let row = |k: usize, off: usize| rec.values[k * w + off..k * w + off + dofs].to_vec();
        let n = rec.len();
        let v: Vec<Vec<f64>> = (0..n).map(|k| row(k, dofs)).collect();
        let a = (0..n)
            .map(|k| {
                let (lo, hi) = (k.saturating_sub(1), (k + 1).min(n - 1));
                let dt = rec.times[hi] - rec.times[lo];
                v[hi]
                    .iter()
                    .zip(&v[lo])
                    .map(|(x, y)| (x - y) / dt)
                    .collect()
            })
            .collect();
        PrescribedMotion {
            times: rec.times.clone(),
            q: (0..n).map(|k| row(k, 0)).collect(),
            v,
            a,
        }
    }
}

/// Eq. 17 evaluated on a prescribed motion (the seed's Simulink model fed
/// with Adams angles, §3.3): the output torque on the housing
/// ```text
/// T_hk,i = r_xx F_t,i − s (r_xx/r_nn) (T_s − J_nn θ̈_nn)/n_p − J_xx θ̈_xi    (Eq. 15 with Eq. 2, = a_p F_h,i)
/// T_hk   = (a_o/a_p) Σ_i T_hk,i                                            [N·m]
/// ```
/// with `F_t,i` the sun–planet mesh law (Eqs. 9–12) of `model` (its dead zone
/// and damping switch), `T_s` Eq. 1, `s` the ring-mesh sign; the ring load is
/// shared equally by the planets, as the seed's ½ J_nn θ̈_nn says. Nothing is
/// integrated: the nonlinearities act on the given deflections only.
pub fn eq17_output_torque(model: &Apvsa, motion: &PrescribedMotion) -> Vec<f64> {
    let p = &model.params;
    let np = p.planets as f64;
    let s = p.ring_mesh_sign.planet_coefficient();
    let ring_arm = p.planet_radius / p.ring_radius;
    motion
        .times
        .iter()
        .enumerate()
        .map(|(k, &t)| {
            let (q, v, a) = (&motion.q[k], &motion.v[k], &motion.a[k]);
            let (h, _, _) = model.slider.at(t);
            let (ap, ao) = model.lever_arms(h);
            let ring = (model.spring_torque(q, v) - p.ring_inertia * a[super::RING]) / np;
            let planets: f64 = (0..p.planets)
                .map(|i| {
                    let x = super::planet(i);
                    let (_, _, ft) = model.sun_mesh(q, v, q[x], v[x]);
                    p.planet_radius * ft - s * ring_arm * ring - p.planet_inertia * a[x]
                })
                .sum();
            ao / ap * planets
        })
        .collect()
}

/// Output torque with linear and nonlinear backlash and damping.
pub fn nonlinear_effects(
    params: &ApvsaParams,
    study: &NonlinearEffects,
) -> Result<NonlinearEffectsResult> {
    let drive = InputDrive {
        reference: Sine {
            amplitude: study.input_amplitude,
            frequency_hz: study.frequency_hz,
            ..Default::default()
        },
        ..Default::default()
    };
    let simulate_variant = |dead_zone: bool, switching: bool, b: Option<f64>| -> Result<Recorder> {
        let mut p = params.clone();
        p.backlash_dead_zone = dead_zone;
        p.switching_damping = switching;
        p.housing_stiffness = study.environment_stiffness;
        if let Some(b) = b {
            p.sun_backlash = b;
            p.ring_backlash = b;
        }
        let model = Apvsa::new(
            p,
            SliderSchedule::Constant(study.slider_distance),
            drive,
            Load::default(),
        )?;
        run(model, study.duration, &study.method, 1e-3)
    };
    let variants = [(false, false), (true, false), (false, true), (true, true)];
    let recs = variants
        .iter()
        .map(|&(d, s)| simulate_variant(d, s, None))
        .collect::<Result<Vec<_>>>()?;
    let torques: Vec<Vec<f64>> = recs.iter().map(|r| col(r, "output_torque")).collect();
    let maxdiff = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    };
    let b_recs = study
        .backlash_values
        .iter()
        .map(|&b| simulate_variant(true, true, Some(b)))
        .collect::<Result<Vec<_>>>()?;
    let sep = |r: &Recorder, b: f64| {
        let d = col(r, "sun_mesh_deflection_1");
        d.iter().filter(|x| x.abs() <= b).count() as f64 / d.len().max(1) as f64
    };
    let tb: Vec<Vec<f64>> = b_recs.iter().map(|r| col(r, "output_torque")).collect();
    // Prescribed motion: the angles of the linear forward run, fed into Eq. 17
    // with each variant's mesh law (the seed's Adams → Simulink route).
    let motion = PrescribedMotion::from_recorder(&recs[0], params.planets + 3);
    let prescribed = variants
        .iter()
        .map(|&(d, sw)| {
            let mut p = params.clone();
            p.backlash_dead_zone = d;
            p.switching_damping = sw;
            p.housing_stiffness = study.environment_stiffness;
            let model = Apvsa::new(
                p,
                SliderSchedule::Constant(study.slider_distance),
                drive,
                Load::default(),
            )?;
            Ok(eq17_output_torque(&model, &motion))
        })
        .collect::<Result<Vec<_>>>()?;
    let (ap, ao) = (
        0.5 * study.slider_distance,
        params.lever_half_length - 0.5 * study.slider_distance,
    );
    let prescribed_backlash_bound = ao / ap
        * params.planets as f64
        * params.planet_radius
        * params.sun_mesh_stiffness
        * params.sun_backlash;
    Ok(NonlinearEffectsResult {
        prescribed_max_difference: [
            maxdiff(&prescribed[1], &prescribed[0]),
            maxdiff(&prescribed[2], &prescribed[0]),
            maxdiff(&prescribed[3], &prescribed[0]),
        ],
        prescribed_backlash_bound,
        prescribed_output_torque: [
            prescribed[0].clone(),
            prescribed[1].clone(),
            prescribed[2].clone(),
            prescribed[3].clone(),
        ],
        slider_distance: study.slider_distance,
        backlash_values: study.backlash_values,
        max_output_torque: torques[0].iter().fold(0.0f64, |a, b| a.max(b.abs())),
        times: recs[0].times.clone(),
        max_difference: [
            maxdiff(&torques[1], &torques[0]),
            maxdiff(&torques[2], &torques[0]),
            maxdiff(&torques[3], &torques[0]),
        ],
        output_torque: [
            torques[0].clone(),
            torques[1].clone(),
            torques[2].clone(),
            torques[3].clone(),
        ],
        sun_backlash_fn: [
            col(&b_recs[0], "sun_backlash_fn_1"),
            col(&b_recs[1], "sun_backlash_fn_1"),
        ],
        ring_backlash_fn: [
            col(&b_recs[0], "ring_backlash_fn_1"),
            col(&b_recs[1], "ring_backlash_fn_1"),
        ],
        separation_fraction: [
            sep(&b_recs[0], study.backlash_values[0]),
            sep(&b_recs[1], study.backlash_values[1]),
        ],
        backlash_value_difference: maxdiff(&tb[0], &tb[1]),
    })
}

impl Tables for NonlinearEffectsResult {
    fn tables(&self) -> Vec<(String, Table)> {
        let r = self;
        vec![(
            "nonlinear_effects".into(),
            columns(vec![
                ("t", r.times.clone()),
                ("output_torque_linear", r.output_torque[0].clone()),
                ("output_torque_backlash", r.output_torque[1].clone()),
                (
                    "output_torque_switching_damping",
                    r.output_torque[2].clone(),
                ),
                ("output_torque_both", r.output_torque[3].clone()),
                ("sun_backlash_fn_b1", r.sun_backlash_fn[0].clone()),
                ("sun_backlash_fn_b2", r.sun_backlash_fn[1].clone()),
                ("ring_backlash_fn_b1", r.ring_backlash_fn[0].clone()),
                ("ring_backlash_fn_b2", r.ring_backlash_fn[1].clone()),
                (
                    "eq17_prescribed_linear",
                    r.prescribed_output_torque[0].clone(),
                ),
                (
                    "eq17_prescribed_backlash",
                    r.prescribed_output_torque[1].clone(),
                ),
                (
                    "eq17_prescribed_switching_damping",
                    r.prescribed_output_torque[2].clone(),
                ),
                (
                    "eq17_prescribed_both",
                    r.prescribed_output_torque[3].clone(),
                ),
            ]),
        )]
    }
}

/// Settings of the dynamic-stiffness experiment (seed §4.3, Eqs. 50–52, Figure 24).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct DynamicStiffness {
    /// Load mass `m` \[kg\] (seed: 2).
    pub load_mass: f64,
    /// Initial flexible angle under the load \[rad\] (seed: 0.17); sets the load arm.
    pub initial_angle: f64,
    /// `H(0)` \[m\] (seed: 110 mm).
    pub start_distance: f64,
    /// `dH/dt` [m/s] (seed: −4.29 mm/s).
    pub rate: f64,
    /// Smallest `H` \[m\] (seed: 50 mm).
    pub min_distance: f64,
    /// Duration \[s\] (seed: 14).
    pub duration: f64,
    /// Angle sampling interval \[s\] (seed: 0.05).
    pub sample_interval: f64,
    /// Integrator (the seed's Simulink runs are fixed-step; default RK4, 50 µs).
    pub method: Method,
}

impl Default for DynamicStiffness {
    fn default() -> Self {
        DynamicStiffness {
            load_mass: 2.0,
            initial_angle: 0.17,
            start_distance: 0.110,
            rate: -0.00429,
            min_distance: 0.050,
            duration: 14.0,
            sample_interval: 0.05,
            method: Method::Rk4 { step: 5e-5 },
        }
    }
}

/// Result of the dynamic-stiffness experiment (series at the sampling instants).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct DynamicStiffnessResult {
    /// Load mass \[kg\].
    pub load_mass: f64,
    /// Load arm `a` that gives the initial angle at `H(0)` \[m\].
    pub load_arm: f64,
    /// Sample times \[s\].
    #[serde(skip)]
    pub times: Vec<f64>,
    /// `H(t)` \[m\].
    #[serde(skip)]
    pub slider_distance: Vec<f64>,
    /// Magnitude of the output angle `|θ_wk|` \[rad\].
    #[serde(skip)]
    pub angle: Vec<f64>,
    /// Eq. 50 as printed, from consecutive samples: `m g a (cos θ_1 − cos θ_2)/(θ_1 − θ_2)` [N·m/rad].
    #[serde(skip)]
    pub eq50: Vec<f64>,
    /// Secant stiffness from the static balance `m g a cos θ / θ` [N·m/rad].
    #[serde(skip)]
    pub secant: Vec<f64>,
    /// Theory: the static `K_held(H(t))` (our Eq. 52) [N·m/rad].
    #[serde(skip)]
    pub theory: Vec<f64>,
    /// First and last output angle \[rad\].
    pub angle_range: [f64; 2],
    /// Last slider distance \[m\].
    pub final_slider_distance: f64,
    /// Secant stiffness at the start and the end [N·m/rad].
    pub secant_range: [f64; 2],
    /// Theory stiffness at the start and the end [N·m/rad].
    pub theory_range: [f64; 2],
    /// Largest |secant − theory| [N·m/rad].
    pub max_error: f64,
}

/// Dynamic-stiffness experiment: input held, gravity load, `H(t)` ramped.
pub fn dynamic_stiffness(
    params: &ApvsaParams,
    exp: &DynamicStiffness,
) -> Result<DynamicStiffnessResult> {
    let (k0, _) = static_stiffness(params, exp.start_distance)?;
    let th = exp.initial_angle;
    let arm = k0 * th / (exp.load_mass * GRAVITY * th.cos());
    let slider = SliderSchedule::Ramp {
        start: exp.start_distance,
        rate: exp.rate,
        min: exp.min_distance,
        max: exp.start_distance,
    };
    let load = Load {
        mass: exp.load_mass,
        arm,
        ..Default::default()
    };
    let model = Apvsa::new(params.clone(), slider, InputDrive::default(), load)?;
    let q0 = static_state(&model, -th)?;
    let rec = run_from(
        model,
        Some(q0),
        exp.duration,
        &exp.method,
        exp.sample_interval,
    )?;
    let w = rec.index_of("theta_housing").unwrap_or(0);
    let angle: Vec<f64> = rec.column_at(w).iter().map(|v| v.abs()).collect();
    let h = col(&rec, "slider_distance");
    let mga = exp.load_mass * GRAVITY * arm;
    let mut eq50 = vec![f64::NAN; angle.len()];
    for k in 1..angle.len() {
        let (a, b) = (angle[k - 1], angle[k]);
        if (a - b).abs() > 1e-12 {
            eq50[k] = mga * (a.cos() - b.cos()) / (a - b);
        }
    }
    let secant: Vec<f64> = angle.iter().map(|a| mga * a.cos() / a).collect();
    let theory = h
        .iter()
        .map(|&hh| static_stiffness(params, hh).map(|k| k.0))
        .collect::<Result<Vec<_>>>()?;
    let max_error = secant
        .iter()
        .zip(&theory)
        .map(|(s, t)| (s - t).abs())
        .fold(0.0, f64::max);
    let ends = |x: &[f64]| {
        [
            x.first().copied().unwrap_or(f64::NAN),
            x.last().copied().unwrap_or(f64::NAN),
        ]
    };
    Ok(DynamicStiffnessResult {
        load_mass: exp.load_mass,
        angle_range: ends(&angle),
        final_slider_distance: h.last().copied().unwrap_or(f64::NAN),
        secant_range: ends(&secant),
        theory_range: ends(&theory),
        load_arm: arm,
        times: rec.times.clone(),
        slider_distance: h,
        angle,
        eq50,
        secant,
        theory,
        max_error,
    })
}

impl Tables for DynamicStiffnessResult {
    fn tables(&self) -> Vec<(String, Table)> {
        let r = self;
        vec![(
            "dynamic_stiffness".into(),
            columns(vec![
                ("t", r.times.clone()),
                ("h_mm", r.slider_distance.iter().map(|x| x * 1e3).collect()),
                ("angle_rad", r.angle.clone()),
                ("eq50_nm_per_rad", r.eq50.clone()),
                ("secant_nm_per_rad", r.secant.clone()),
                ("theory_nm_per_rad", r.theory.clone()),
            ]),
        )]
    }
}
