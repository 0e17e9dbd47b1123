//! Seed 000: the APVSA on Table 2.
use super::{sig3, Section};

/// Label of Table 2 read as printed: N/m, ring-mesh sign as first reconstructed.
pub const AS_PRINTED: &str = "as printed: N/m, same-sense ring";
/// Label of the default reading: N/m as printed, Willis ring-mesh sign.
pub const DEFAULT: &str = "default: N/m, Willis";
/// Label of the N/mm reading (mesh damping ratios 0.027/0.039), Willis sign.
pub const CONSISTENT: &str = "N/mm, Willis";
/// Label of Table A1's unit: N·m/° at the central gear's radius, Willis sign.
pub const TABLE_A1: &str = "Table A1: N·m/° at r_ty, r_nn, Willis";
use crate::analysis::apvsa::{self as an, CompareResult, IdentifyResult};
use crate::model::apvsa::analysis::static_stiffness;
use crate::model::apvsa::analysis::{
    DynamicStiffnessResult, ImpactResult, NonlinearEffectsResult, StiffnessResult,
};
use crate::reference::seed_000 as seed;
use crate::reference::Comparison;
use crate::scenario::apvsa::{ApvsaScenario, RingMeshSignFile, StiffnessUnitFile, FILTERS};
use crate::Result;

/// The results behind the APVSA section.
#[derive(Debug, Clone, PartialEq)]
pub struct ApvsaResults {
    /// Stiffness versus slider distance.
    pub stiffness: StiffnessResult,
    /// Impact test.
    pub impact: ImpactResult,
    /// Nonlinear effects on the output torque.
    pub nonlinear_effects: NonlinearEffectsResult,
    /// Dynamic-stiffness experiment.
    pub dynamic_stiffness: DynamicStiffnessResult,
    /// Identification with both filters.
    pub identify: IdentifyResult,
    /// Table 1 with the APVSA row.
    pub compare: CompareResult,
    /// The impact test and the torque effects under the other readings of
    /// Table 2 (issue 13): as printed, and Table A1's N·m/°.
    pub readings: Vec<ReadingResults>,
}

/// The results of one reading of Table 2 (mesh-stiffness unit and ring-mesh sign).
#[derive(Debug, Clone, PartialEq)]
pub struct ReadingResults {
    /// Label of the reading (`"as printed"`, `"consistent"`, `"N·m/°"`).
    pub label: String,
    /// Mesh damping ratios `(ζ_t, ζ_n)` [-].
    pub damping_ratios: (f64, f64),
    /// Static torque-input output stiffness at the impact's `H` [N·m/rad].
    pub torque_input_stiffness: f64,
    /// Impact test.
    pub impact: ImpactResult,
    /// Nonlinear effects, forward and prescribed.
    pub nonlinear_effects: NonlinearEffectsResult,
}

/// The scenario `s` with Table 2 read as `unit` with ring-mesh sign `sign`.
fn with_reading(
    s: &ApvsaScenario,
    unit: StiffnessUnitFile,
    sign: RingMeshSignFile,
) -> ApvsaScenario {
    let mut s = s.clone();
    s.mesh.stiffness_unit = unit;
    s.mesh.ring_mesh_sign = sign;
    s
}

fn reading_results(label: &str, s: &ApvsaScenario) -> Result<ReadingResults> {
    let p = s.params()?;
    let test = s.impact_test()?;
    Ok(ReadingResults {
        label: label.into(),
        damping_ratios: p.mesh_damping_ratios(),
        torque_input_stiffness: static_stiffness(&p, test.slider_distance)?.1,
        impact: an::impact(s)?,
        nonlinear_effects: an::nonlinear_effects(s)?,
    })
}

/// Every APVSA analysis on the defaults, with the seed's numbers beside ours.
pub fn apvsa() -> Result<(Section, ApvsaResults)> {
    let s = ApvsaScenario::example();
    let consistent = reading_results(DEFAULT, &s)?;
    let readings = vec![
        reading_results(
            AS_PRINTED,
            &with_reading(&s, StiffnessUnitFile::NPerM, RingMeshSignFile::AsPrinted),
        )?,
        consistent.clone(),
        reading_results(
            CONSISTENT,
            &with_reading(&s, StiffnessUnitFile::NPerMm, RingMeshSignFile::Willis),
        )?,
        reading_results(
            TABLE_A1,
            &with_reading(&s, StiffnessUnitFile::NmPerDeg, RingMeshSignFile::Willis),
        )?,
    ];
    let r = ApvsaResults {
        readings,
        stiffness: an::stiffness(&s)?,
        impact: consistent.impact,
        nonlinear_effects: consistent.nonlinear_effects,
        dynamic_stiffness: an::dynamic_stiffness(&s)?,
        identify: an::identify(&s, None, &FILTERS)?,
        compare: an::compare(&s)?,
    };
    let mut c = Vec::new();
    for (h_mm, sv) in seed::STIFFNESS_POINTS_MM {
        if let Some(p) = r
            .stiffness
            .points
            .iter()
            .find(|p| (p.slider_distance * 1e3 - h_mm).abs() < 1e-6)
        {
            c.push(Comparison::numeric(
                format!("{} ({}), simulated", sv.quantity, sv.source),
                &sv,
                p.mean.to_radians(),
            ));
            c.push(Comparison::numeric(
                format!("static stiffness at H = {h_mm} mm (input held)"),
                &sv,
                p.static_held.to_radians(),
            ));
        }
    }
    let stds: Vec<f64> = r
        .stiffness
        .points
        .iter()
        .map(|p| p.std_dev.to_radians())
        .collect();
    let row = |sv: &crate::reference::SeedValue, ours: f64| {
        Comparison::numeric(format!("{} ({})", sv.quantity, sv.source), sv, ours)
    };
    c.push(row(
        &seed::STIFFNESS_STD_MAX,
        stds.iter().cloned().fold(0.0, f64::max),
    ));
    c.push(row(
        &seed::STIFFNESS_STD_MIN,
        stds.iter().cloned().fold(f64::INFINITY, f64::min),
    ));
    for rd in &r.readings {
        let (zt, zn) = rd.damping_ratios;
        c.push(
            Comparison::text(
                "mesh damping ratios ζ_t / ζ_n (Table 2's C at its K)",
                "— (gear meshes: 0.02–0.1)",
                format!("{} / {}", sig3(zt), sig3(zn)),
                "ζ = c/(2√(k m_e)), 1/m_e = r²/J + r_xx²/J_xx",
            )
            .reading(rd.label.clone()),
        );
    }
    for rd in &r.readings {
        let imp = &rd.impact;
        let o = &imp.output;
        let rl = |c: Comparison| c.reading(rd.label.clone());
        c.push(rl(Comparison::numeric(
            format!(
                "{}: absolute output angle θ_wk ({})",
                seed::IMPACT_MAX_FLEXIBLE_ANGLE.quantity,
                seed::IMPACT_MAX_FLEXIBLE_ANGLE.source
            ),
            &seed::IMPACT_MAX_FLEXIBLE_ANGLE,
            o.peak.to_degrees(),
        )));
        c.push(rl(Comparison::numeric(
            format!(
                "{}: flexible angle ρ = θ_wk − G θ_m",
                seed::IMPACT_MAX_FLEXIBLE_ANGLE.quantity
            ),
            &seed::IMPACT_MAX_FLEXIBLE_ANGLE,
            imp.max_flexible_angle.to_degrees(),
        )));
        c.push(rl(row(&seed::IMPACT_OSCILLATIONS, o.oscillations as f64)));
        c.push(rl(row(&seed::IMPACT_DECAY_TIME, o.decay_time)));
        c.push(rl(row(
            &seed::IMPACT_STEADY_STATE,
            o.steady_state.to_degrees(),
        )
        .note(format!(
            "residual torque {} N·m assumed; {} N·m (= K_free · 3.66°, opposite to the pulse) would hold 3.66°",
            imp.residual_torque,
            sig3(rd.torque_input_stiffness * seed::IMPACT_STEADY_STATE.value.to_radians())
        ))));
    }
    for rd in &r.readings {
        let nl = &rd.nonlinear_effects;
        let rl = |c: Comparison| c.reading(rd.label.clone());
        for (k, sv) in [
            &seed::TORQUE_CHANGE_BACKLASH,
            &seed::TORQUE_CHANGE_DAMPING,
            &seed::TORQUE_CHANGE_BOTH,
        ]
        .into_iter()
        .enumerate()
        {
            c.push(rl(Comparison::numeric(
                format!("{} ({}), forward simulation", sv.quantity, sv.source),
                sv,
                nl.max_difference[k],
            )));
            c.push(rl(Comparison::numeric(
                format!(
                    "{} ({}), Eq. 17 on prescribed motion",
                    sv.quantity, sv.source
                ),
                sv,
                nl.prescribed_max_difference[k],
            )));
        }
    }
    c.push(row(
        &seed::DYNAMIC_STIFFNESS_MAX_ERROR,
        r.dynamic_stiffness.max_error,
    ));
    c.push(row(
        &seed::IDENTIFICATION_TARGET,
        r.identify.max_rel_error.unwrap_or(f64::NAN),
    ));
    let a = &r.compare.apvsa;
    let (lo, hi) = seed::STIFFNESS_RANGE_NM_PER_RAD;
    c.push(Comparison::text(
        "Table 1 row: APVSA stiffness range [N·m/rad] (seed from Fig. 9b)",
        format!("{lo}–{hi} (0.065–3.27 N·m/°)"),
        format!(
            "{:.2}–{:.1}",
            a.stiffness_min_nm_per_rad, a.stiffness_max_nm_per_rad
        ),
        "see stiffness rows",
    ));
    let mut md = String::new();
    md.push_str("APVSA of seed 000 on Table 2 (equations and choices: `docs/models/apvsa.md`). Stiffness is the output-side stiffness with the input held by the main-motor servo; the seed's Adams/Simulink inputs are replaced by the model's own simulation.\n\n");
    md.push_str("Identified parameters (true, estimated, relative error):\n\n| filter | parameter | true | estimated | rel. error |\n|---|---|---|---|---|\n");
    for run in &r.identify.runs {
        for e in run
            .ring_planet
            .estimates
            .iter()
            .chain(&run.sun_planet.estimates)
        {
            md.push_str(&format!(
                "| {:?} | {} | {:.5e} | {:.5e} | {:.4} |\n",
                run.filter, e.name, e.truth, e.estimated, e.rel_error
            ));
        }
    }
    md.push_str("\nThe backlash (1–2 µm) and transmission error (10 µm) are tiny against the mesh deflections that Table 2's soft mesh stiffnesses (1.6–1.8 kN/m) give under load (millimetres), so their effect on the output torque is far below the seed's 4.8 and 3.2 N·m; the seed's Simulink numbers cannot follow from Table 2 in a consistent model.\n");
    Ok((
        Section {
            id: "apvsa".into(),
            title: "APVSA (seed 000)".into(),
            markdown: md,
            comparisons: c,
        },
        r,
    ))
}
