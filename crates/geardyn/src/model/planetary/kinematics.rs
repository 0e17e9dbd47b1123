//! Rigid-body kinematics of a chain of planetary stages (Willis equation).
use super::params::{Member, PlanetaryParams, StageParams};

/// Speeds of one stage per unit input speed, and its mesh rate.
///
/// ```text
/// Willis:  z_s ω_s + z_r ω_r = (z_s + z_r) ω_c,   ω_held = 0
/// mesh:    ω_m = z_s |ω_s − ω_c| = z_r |ω_r − ω_c|
/// ring held, sun in:  ω_m = ω_s z_s z_r / (z_s + z_r)        (seed 001 Eq. 2)
///                     ω_s / ω_c = 1 + z_r / z_s                (stage ratio)
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StageKinematics {
    /// `ω_s / Ω_in` [-] (Ω_in: the train's input speed).
    pub sun: f64,
    /// `ω_r / Ω_in` [-].
    pub ring: f64,
    /// `ω_c / Ω_in` [-].
    pub carrier: f64,
    /// Stage ratio `ω_stage-input / ω_stage-output` [-].
    pub ratio: f64,
    /// Mesh rate per unit input speed `ω_m / Ω_in = z_s |ω_s − ω_c| / Ω_in` [-].
    pub mesh: f64,
}

impl StageKinematics {
    /// Speed factor of a member.
    pub fn of(&self, m: Member) -> f64 {
        match m {
            Member::Sun => self.sun,
            Member::Ring => self.ring,
            Member::Carrier => self.carrier,
        }
    }
}

/// Speeds of a stage whose `input` turns at `w_in` (per unit train input).
pub fn stage_kinematics(stage: &StageParams, input: Member, w_in: f64) -> StageKinematics {
    let zs = stage.sun_teeth as f64;
    let zr = stage.ring_teeth as f64;
    // Unknowns: the member neither held nor input.
    let (mut s, mut r, mut c) = (0.0, 0.0, 0.0);
    let set = |m: Member, v: f64, s: &mut f64, r: &mut f64, c: &mut f64| match m {
        Member::Sun => *s = v,
        Member::Ring => *r = v,
        Member::Carrier => *c = v,
    };
    set(input, w_in, &mut s, &mut r, &mut c);
    set(stage.held, 0.0, &mut s, &mut r, &mut c);
    let free = [Member::Sun, Member::Ring, Member::Carrier]
        .into_iter()
        .find(|m| *m != input && *m != stage.held)
        .unwrap_or(Member::Carrier);
    match free {
        Member::Sun => s = ((zs + zr) * c - zr * r) / zs,
        Member::Ring => r = ((zs + zr) * c - zs * s) / zr,
        Member::Carrier => c = (zs * s + zr * r) / (zs + zr),
    }
    let out = match free {
        Member::Sun => s,
        Member::Ring => r,
        Member::Carrier => c,
    };
    StageKinematics {
        sun: s,
        ring: r,
        carrier: c,
        ratio: w_in / out,
        mesh: zs * (s - c).abs(),
    }
}

/// Kinematics of every stage for a unit input speed; stage `j + 1`'s sun turns
/// with stage `j`'s carrier.
pub fn train_kinematics(params: &PlanetaryParams) -> Vec<StageKinematics> {
    let mut w = 1.0;
    let mut out = Vec::with_capacity(params.stages.len());
    for (j, stage) in params.stages.iter().enumerate() {
        let k = stage_kinematics(stage, params.stage_input(j), w);
        w = k.of(params.stage_output(j));
        out.push(k);
    }
    out
}

/// Overall ratio `Ω_in / Ω_out` [-].
pub fn overall_ratio(params: &PlanetaryParams) -> f64 {
    let k = train_kinematics(params);
    match k.last() {
        Some(last) => 1.0 / last.of(params.stage_output(params.stages.len() - 1)),
        None => 1.0,
    }
}

/// Mesh frequencies of every stage [Hz] at input speed `speed_rpm` [rpm].
pub fn mesh_frequencies_hz(params: &PlanetaryParams, speed_rpm: f64) -> Vec<f64> {
    train_kinematics(params)
        .iter()
        .map(|k| k.mesh * speed_rpm / 60.0)
        .collect()
}

/// Characteristic frequencies of local tooth faults in one stage [Hz]
/// (Feng & Zuo, "Vibration signal models for fault diagnosis of planetary
/// gearboxes", J. Sound Vib. 331 (2012) 4919–4939, Eqs. 3, 18, 26): a damaged
/// tooth meets a mating tooth once per revolution *relative to the carrier*,
/// and `f_m = z_s |f_s − f_c| = z_r |f_r − f_c| = z_p |f_p − f_c|`:
/// ```text
/// sun      f_sf = N f_m / z_s      (each of the N planets passes the tooth)
/// planet   f_pf =   f_m / z_p      (one flank: against the sun or the ring)
///          2 f_pf                  (a fault that meets both the sun and the ring)
/// ring     f_rf = N f_m / z_r
/// ```
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct FaultFrequencies {
    /// Mesh frequency `f_m` [Hz].
    pub mesh_hz: f64,
    /// Carrier rotation frequency `|f_c|` [Hz].
    pub carrier_hz: f64,
    /// Sun fault `N f_m / z_s` [Hz].
    pub sun_fault_hz: f64,
    /// Planet fault on one flank `f_m / z_p` [Hz].
    pub planet_fault_hz: f64,
    /// Planet fault meeting sun and ring `2 f_m / z_p` [Hz].
    pub planet_fault_both_flanks_hz: f64,
    /// Ring fault `N f_m / z_r` [Hz].
    pub ring_fault_hz: f64,
}

/// The [`FaultFrequencies`] of every stage at input speed `speed_rpm` [rpm].
pub fn fault_frequencies_hz(params: &PlanetaryParams, speed_rpm: f64) -> Vec<FaultFrequencies> {
    let f_in = speed_rpm / 60.0;
    train_kinematics(params)
        .iter()
        .zip(&params.stages)
        .map(|(k, st)| {
            let fm = k.mesh * f_in;
            let n = st.planet_angles.len() as f64;
            FaultFrequencies {
                mesh_hz: fm,
                carrier_hz: (k.carrier * f_in).abs(),
                sun_fault_hz: n * fm / st.sun_teeth as f64,
                planet_fault_hz: fm / st.planet_teeth as f64,
                planet_fault_both_flanks_hz: 2.0 * fm / st.planet_teeth as f64,
                ring_fault_hz: n * fm / st.ring_teeth as f64,
            }
        })
        .collect()
}

/// Seed 001 Eq. 2 as printed: `ω = ω_s z_s z_r / (z_s + z_r)` (any unit of `ω_s`).
pub fn seed_mesh_frequency(sun_speed: f64, sun_teeth: u32, ring_teeth: u32) -> f64 {
    let (zs, zr) = (sun_teeth as f64, ring_teeth as f64);
    sun_speed * zs * zr / (zs + zr)
}
