//! Seed 002: the planetary roller screw on its five-start geometry.
use super::{sig3, Section};
use crate::analysis::roller_screw::{
    self as an, AxialReadingsResult, ClearanceSweepResult, FaultResult, MeshStiffnessResult,
};
use crate::model::roller_screw::analysis::{
    ClearanceCase, KinematicsResult, ScrewModes, VibrationResult,
};
use crate::reference::seed_002 as seed;
use crate::reference::Comparison;
use crate::scenario::roller_screw::{
    PayloadReading, RollerScrewScenario, ThreadLinearisationChoice, ThreadStiffnessModel,
};
use crate::Result;

/// The consistent reading of the nut's axial dynamics (issue 13 item 5,
/// `docs/models/roller-screw.md`): the 100 N is the weight of the payload the
/// nut lifts (`m_L = |F_a|/g`), and each roller's thread stiffness is the
/// tangent stiffness of the bar–spring load distribution at that load.
pub fn consistent_axial_reading(s: &RollerScrewScenario) -> RollerScrewScenario {
    an::with_reading(
        s,
        PayloadReading::Weight,
        ThreadStiffnessModel::LoadDistribution,
        ThreadLinearisationChoice::Tangent,
    )
}

/// The results behind the roller-screw section.
#[derive(Debug, Clone, PartialEq)]
pub struct RollerScrewResults {
    /// Mesh and thread stiffness.
    pub mesh_stiffness: MeshStiffnessResult,
    /// Velocity ratio.
    pub kinematics: KinematicsResult,
    /// Nut vibration.
    pub vibration: VibrationResult,
    /// Clearance sweep, steady and reversing load.
    pub clearance_sweep: ClearanceSweepResult,
    /// Fault signatures.
    pub fault: FaultResult,
    /// Modes of the loaded screw.
    pub modes: ScrewModes,
    /// Axial modes under every payload and thread-stiffness reading (item 5).
    pub axial_readings: AxialReadingsResult,
    /// Clearance sweep under `consistent_axial_reading`.
    pub clearance_sweep_consistent: ClearanceSweepResult,
}

/// Every roller-screw analysis on the defaults, with the seed's numbers beside ours.
pub fn roller_screw() -> Result<(Section, RollerScrewResults)> {
    let s = RollerScrewScenario::example();
    let r = RollerScrewResults {
        mesh_stiffness: an::mesh_stiffness(&s)?,
        kinematics: an::kinematics(&s)?,
        vibration: an::vibration(&s)?,
        clearance_sweep: an::clearance_sweep(&s)?,
        fault: an::fault(&s)?,
        modes: an::modes(&s)?,
        axial_readings: an::axial_readings(&s)?,
        clearance_sweep_consistent: an::clearance_sweep(&consistent_axial_reading(&s))?,
    };
    let (ms, k, v, c, mo) = (
        &r.mesh_stiffness,
        &r.kinematics,
        &r.vibration,
        &r.clearance_sweep,
        &r.modes,
    );
    let row = |sv: &crate::reference::SeedValue, ours: f64| {
        Comparison::numeric(format!("{} ({})", sv.quantity, sv.source), sv, ours)
    };
    let dominant_k = v.dominant_mesh_harmonic.map_or(f64::NAN, |k| k as f64);
    let mut comparisons = vec![
        row(&seed::CARRIER_FREQUENCY, v.carrier_frequency_hz),
        row(&seed::MESH_FREQUENCY, v.mesh_frequency_hz),
        Comparison::text(
            "dominant circumferential line (§5.2)",
            format!("f_m ≈ {} Hz", seed::MESH_FREQUENCY.value),
            format!(
                "{} f_m = {:.1} Hz; f_m line {:.2e} m/s²",
                dominant_k,
                dominant_k * v.mesh_frequency_hz,
                v.mesh_harmonics.first().copied().unwrap_or(f64::NAN)
            ),
            "different harmonic (see text)",
        ),
        Comparison {
            seed_value: None,
            ours_value: Some(k.velocity_ratio),
            unit: String::new(),
            relative_difference: Some(k.velocity_ratio / k.geometric_ratio - 1.0),
            ..Comparison::text(
                "velocity ratio at 1 rad/s, 100 N (§5.1)",
                "steady, set by the geometric lead",
                format!(
                    "{:.5} (rigid body {:.5})",
                    k.velocity_ratio, k.geometric_ratio
                ),
                format!(
                    "{:+.3} %",
                    100.0 * (k.velocity_ratio / k.geometric_ratio - 1.0)
                ),
            )
        },
        Comparison::text(
            "settling time vs c_sc = 10/15/20/25 N·s/m (§5.1)",
            "≈ 0.05 ms; shorter with more friction",
            k.cases
                .iter()
                .map(|c| format!("{:.3} ms", 1e3 * c.settling_time))
                .collect::<Vec<_>>()
                .join(" / "),
            "trend compared",
        ),
    ];
    let range = |lo: f64, hi: f64| format!("{} … {} m/s²", sig3(lo), sig3(hi));
    let band = seed::CLEARANCE_TABLE
        .iter()
        .map(|r| r.dominant_axial_hz)
        .collect::<Vec<_>>();
    let (band_lo, band_hi) = (
        band.iter().cloned().fold(f64::INFINITY, f64::min),
        band.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
    );
    for a in &r.axial_readings.readings {
        comparisons.push(
            Comparison::text(
                format!("lowest axial mode, reading {} (§5.3, issue 13 item 5)", a.name),
                format!("{band_lo} … {band_hi} Hz (the table's dominant axial lines)"),
                format!(
                    "{:.0} Hz (nut {:.0} Hz, screw {:.0} Hz; m_L = {:.3} kg, K_sca {:.3e}, K_Nca {:.3e} N/m per roller)",
                    a.lowest_axial_mode_hz,
                    a.nut_axial_mode_hz,
                    a.screw_axial_mode_hz,
                    a.payload_mass,
                    a.screw_thread_stiffness,
                    a.nut_thread_stiffness
                ),
                if a.lowest_axial_mode_hz >= 0.9 * band_lo && a.lowest_axial_mode_hz <= 1.1 * band_hi {
                    "in the band (±10 %)".to_string()
                } else {
                    format!("{:.2}× the band centre", a.lowest_axial_mode_hz / (0.5 * (band_lo + band_hi)))
                },
            )
            .reading(a.name.clone()),
        );
    }
    let consistent = "payload = weight, thread stiffness = load-distribution tangent";
    for (regime, cases) in [
        ("steady 100 N", &r.clearance_sweep_consistent.steady.cases),
        (
            "reversing 0 ± 100 N, 20 Hz",
            &r.clearance_sweep_consistent.reversing.cases,
        ),
    ] {
        for case in cases.iter() {
            let b = case.half_clearance_um;
            let Some(seed_row) = seed::CLEARANCE_TABLE
                .iter()
                .find(|row| (row.half_clearance_um - b).abs() < 1e-9)
            else {
                continue;
            };
            comparisons.push(
                Comparison::numbers(
                    format!("dominant axial frequency, b = {b} µm, {regime}, payload and load distribution (§5.3)"),
                    seed_row.dominant_axial_hz,
                    case.dominant_axial_hz,
                    "Hz",
                )
                .reading(consistent),
            );
            if regime.starts_with("reversing") {
                comparisons.push(
                    Comparison::numbers(
                        format!("apparent (mean-crossing) axial frequency, b = {b} µm, {regime}, payload and load distribution (§5.3)"),
                        seed_row.dominant_axial_hz,
                        case.apparent_axial_hz,
                        "Hz",
                    )
                    .reading(consistent),
                );
            }
        }
    }
    for (cases, regime) in [
        (&c.steady.cases, "steady 100 N"),
        (&c.reversing.cases, "reversing 0 ± 100 N, 20 Hz"),
    ] {
        let steady = regime.starts_with("steady");
        for case in cases.iter() {
            let b = case.half_clearance_um;
            let Some(seed_row) = seed::CLEARANCE_TABLE
                .iter()
                .find(|row| (row.half_clearance_um - b).abs() < 1e-9)
            else {
                continue;
            };
            comparisons.push(Comparison::numbers(
                format!("dominant axial frequency, b = {b} µm, {regime} (§5.3)"),
                seed_row.dominant_axial_hz,
                case.dominant_axial_hz,
                "Hz",
            ));
            if !steady {
                comparisons.push(Comparison::numbers(
                    format!(
                        "apparent (mean-crossing) axial frequency, b = {b} µm, {regime} (§5.3)"
                    ),
                    seed_row.dominant_axial_hz,
                    case.apparent_axial_hz,
                    "Hz",
                ));
            }
            let (seed_text, reading) = if steady {
                (
                    range(
                        seed_row.accel_min_as_printed * 1e-3,
                        seed_row.accel_max_as_printed * 1e-3,
                    ) + " (table unit mm/s²)",
                    "as printed",
                )
            } else {
                (
                    range(seed_row.accel_min_as_printed, seed_row.accel_max_as_printed)
                        + " (table numbers read as m/s²)",
                    "mm/s² read as m/s²",
                )
            };
            comparisons.push(
                Comparison::text(
                    format!("axial acceleration range, b = {b} µm, {regime} (§5.3)"),
                    seed_text,
                    range(case.accel_min, case.accel_max),
                    format!(
                        "{:.1} % of thread pairs open",
                        100.0 * case.open_thread_fraction
                    ),
                )
                .reading(reading),
            );
        }
    }
    let mut md = String::new();
    md.push_str("Planetary roller screw of seed 002 on the built-in five-start geometry (`geardyn example roller-screw`), RK4. ");
    md.push_str("Equations and every choice: `docs/models/roller-screw.md`.\n\n");
    md.push_str(&format!(
        "Mesh stiffness (potential energy, roller Z_c/ring Z_N): contact ratio {:.3}, {:.3e} … {:.3e} N/m, mean {:.3e} N/m.\n\n",
        ms.contact_ratio, ms.mesh_stiffness_min, ms.mesh_stiffness_max, ms.mesh_stiffness_mean
    ));
    let mode_of = |coord: &str| {
        mo.damped
            .iter()
            .find(|m| m.dominant_coordinate == coord)
            .map_or(f64::NAN, |m| m.damped_frequency_hz)
    };
    md.push_str(&format!(
        "Modes of the loaded screw (`geardyn roller-screw modes`, every flank in contact): screw axial {:.0} Hz, nut axial {:.0} Hz, \
         nut torsional {:.0} Hz (damped). The axial modes do not depend on the clearance.\n\n",
        mode_of("z_s"),
        mode_of("z_N"),
        mode_of("theta_N")
    ));
    let line = |rows: &[ClearanceCase]| {
        rows.iter()
            .map(|r| {
                format!(
                    "b = {} µm: {:.1} Hz (apparent {:.0} Hz), {} … {} m/s², {:.1} % open",
                    r.half_clearance_um,
                    r.dominant_axial_hz,
                    r.apparent_axial_hz,
                    sig3(r.accel_min),
                    sig3(r.accel_max),
                    100.0 * r.open_thread_fraction
                )
            })
            .collect::<Vec<_>>()
            .join("; ")
    };
    md.push_str(&format!(
        "Clearance sweep, steady {} N load (the seed's condition): {}. No loaded flank separates, so the clearance only shifts the \
         static position; the dominant axial line is the mesh harmonic nearest the nut axial mode and does not move.\n\n",
        c.steady.mean,
        line(&c.steady.cases)
    ));
    let ratios: Vec<f64> = c
        .reversing
        .cases
        .iter()
        .filter_map(|r| {
            seed::CLEARANCE_TABLE
                .iter()
                .find(|row| (row.half_clearance_um - r.half_clearance_um).abs() < 1e-9)
                .map(|row| r.apparent_axial_hz / row.dominant_axial_hz)
        })
        .collect();
    md.push_str(&format!(
        "Clearance sweep, reversing load {} ± {} N at {} Hz (the seed's mechanism, \"impacts when the load reverses direction\"): {}. \
         The flanks now separate, longer with more clearance, and the acceleration range grows with the clearance as in the seed's table \
         (whose numbers match ours in size if its unit mm/s² is read as m/s²); the dominant line is the screw axial mode and does not fall \
         as the seed's 590 → 538 → 507 Hz do. What falls is the apparent frequency, the mean-crossing rate a time trace shows: \
         larger impacts put more of the energy into the lower modes (the seed's \"exciting lower structural modes\"), at {:.1}–{:.1} \
         times the seed's frequencies.\n\n",
        c.reversing.mean,
        c.reversing.amplitude,
        c.reversing.frequency_hz,
        line(&c.reversing.cases),
        ratios.iter().cloned().fold(f64::INFINITY, f64::min),
        ratios.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
    ));
    md.push_str(&format!(
        "Vibration: the mesh frequency follows f_p Z_N exactly ({:.2} Hz). The circumferential spectrum (anti-alias filtered) holds the \
         mesh harmonics k f_m; the largest is k = {} at {:.0} Hz, next to the nut torsional mode. The f_m line itself is {:.2e} m/s² \
         against {:.2e} m/s² at k = {}: in acceleration the harmonics grow as k² below the resonance, and the gear of a free-carrier \
         roller screw carries only the nut-thread helix force (≈ 1 N per roller here), so f_m is not the dominant line the seed shows.\n\n",
        v.mesh_frequency_hz,
        dominant_k,
        dominant_k * v.mesh_frequency_hz,
        v.mesh_harmonics.first().copied().unwrap_or(f64::NAN),
        v.mesh_harmonics.iter().cloned().fold(0.0, f64::max),
        dominant_k
    ));
    md.push_str("| condition | circumferential RMS [m/s²] | kurtosis | f_m line [m/s²] | largest mesh harmonic | fault frequency [Hz] | sidebands f_m ± 1, 2 × fault [m/s²] |\n|---|---|---|---|---|---|---|\n");
    for cnd in &r.fault.conditions {
        let h = &cnd.vibration.mesh_harmonics;
        let sb = |side: &[Option<crate::signal::Peak>], k: usize| {
            side.get(k)
                .copied()
                .flatten()
                .map_or(f64::NAN, |p| p.amplitude)
        };
        let f = cnd.circumferential_features;
        md.push_str(&format!(
            "| {} | {:.4} | {:.3} | {:.2e} | k = {} ({:.2e}) | {:.2} | {:.1e} / {:.1e}, {:.1e} / {:.1e} |\n",
            cnd.condition,
            f.map_or(f64::NAN, |f| f.rms),
            f.map_or(f64::NAN, |f| f.kurtosis),
            h.first().copied().unwrap_or(f64::NAN),
            cnd.vibration.dominant_mesh_harmonic.map_or(f64::NAN, |k| k as f64),
            h.iter().cloned().fold(0.0, f64::max),
            cnd.fault_frequency_hz,
            sb(&cnd.sidebands.lower, 0),
            sb(&cnd.sidebands.upper, 0),
            sb(&cnd.sidebands.lower, 1),
            sb(&cnd.sidebands.upper, 1)
        ));
    }
    Ok((
        Section {
            id: "roller-screw".into(),
            title: "Planetary roller screw (seed 002)".into(),
            markdown: md,
            comparisons,
        },
        r,
    ))
}
