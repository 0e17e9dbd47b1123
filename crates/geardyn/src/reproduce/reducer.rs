//! Seed 001: the two-stage planetary reducer of Table 3.
use super::Section;
use crate::analysis::planetary as an;
use crate::integrate::Monitor;
use crate::modal::{ModeComparison, ModeTable, RelativeTo};
use crate::model::planetary::analysis::{
    CampbellResult, ChannelStats, ModesResult, TransientResult,
};
use crate::model::planetary::{mesh_frequencies_hz, overall_ratio, train_kinematics};
use crate::reference::seed_001 as seed;
use crate::reference::Comparison;
use crate::scenario::planetary::PlanetaryFile;
use crate::Result;

/// The results behind the reducer section.
#[derive(Debug, Clone)]
pub struct ReducerResults {
    /// Table 1 through `modes-compare` (test against FE, as printed).
    pub table_1: ModeComparison,
    /// Modes of the lumped model.
    pub modes: ModesResult,
    /// The transient.
    pub time: TransientResult,
    /// Campbell diagram and run-up.
    pub campbell: CampbellResult,
    /// The finite-element housing: free–free modes, the coupled modes and transient
    /// ([`super::housing`]).
    pub housing: super::HousingResults,
}

fn range(s: Option<&ChannelStats>) -> String {
    s.map_or("—".into(), |s| {
        format!(
            "{:.2} … {:.2} (mean {:.2}) m/s²",
            s.stats.min, s.stats.max, s.stats.mean
        )
    })
}

fn find<'a>(v: &'a [ChannelStats], ch: &str) -> Option<&'a ChannelStats> {
    v.iter().find(|c| c.channel == ch)
}

/// Kinematics, modes, Table 1, the transient and the Campbell diagram of the reducer.
pub fn reducer(monitor: &dyn Monitor) -> Result<(Section, ReducerResults)> {
    let file = PlanetaryFile::reducer();
    let params = file.to_params()?;
    let kin = train_kinematics(&params);
    let mesh = mesh_frequencies_hz(&params, file.speed_rpm);
    let row = |sv: &crate::reference::SeedValue, ours: f64| {
        Comparison::numeric(format!("{} ({})", sv.quantity, sv.source), sv, ours)
    };
    let mut cmp = vec![
        row(&seed::STAGE_1_RATIO, kin[0].ratio),
        row(&seed::STAGE_2_RATIO, kin[1].ratio),
        row(&seed::OUTPUT_SPEED, file.speed_rpm / overall_ratio(&params)),
        row(
            &seed::STAGE_1_CARRIER_SPEED,
            kin[0].carrier * file.speed_rpm * 6.0,
        ),
        row(
            &seed::STAGE_2_CARRIER_SPEED,
            kin[1].carrier * file.speed_rpm * 6.0,
        ),
        Comparison::text(
            "stage-1 mesh frequency, Eq. 2",
            "(formula only)",
            format!("{:.2} Hz", mesh[0]),
            "—",
        ),
        Comparison::text(
            "stage-2 mesh frequency, Eq. 2",
            "(formula only)",
            format!("{:.2} Hz", mesh[1]),
            "—",
        ),
    ];
    let table_1 = an::modes_compare(
        &ModeTable::frequencies(&seed::TABLE_1_TEST_HZ),
        &ModeTable::frequencies(&seed::TABLE_1_FE_HZ),
        RelativeTo::Model,
    )?;
    for (k, r) in table_1.rows.iter().enumerate() {
        cmp.push(Comparison::numbers(
            format!("{} relative error, order {}", seed::TABLE_1_SOURCE, k + 1),
            seed::TABLE_1_ERROR_PERCENT[k],
            100.0 * r.rel_error,
            "%",
        ));
    }
    let modes = an::modes(&file)?;
    let elastic: Vec<_> = modes.modes.iter().filter(|m| m.hz > 0.0).take(6).collect();
    for (k, m) in elastic.iter().enumerate() {
        let fe = seed::TABLE_1_FE_HZ[k];
        cmp.push(Comparison {
            seed_value: Some(fe),
            ours_value: Some(m.hz),
            unit: "Hz".into(),
            relative_difference: Some((m.hz - fe) / fe),
            ..Comparison::text(
                format!("natural frequency {} (Table 1, FE / test)", k + 1),
                format!("{} / {} Hz", fe, seed::TABLE_1_TEST_HZ[k]),
                format!("{:.1} Hz ({}, ×{})", m.hz, m.kind, m.multiplicity),
                format!("{:+.1} % vs FE (lumped gear model without housing/shaft flexibility: not the same modes)", 100.0 * (m.hz - fe) / fe),
            )
        });
    }
    let time = an::time(&file, monitor)?;
    let note = |full: Option<&ChannelStats>, seed_swing: f64| {
        let swing = full.map_or(0.0, |s| s.stats.max - s.stats.min);
        format!(
            "not tuned: about {:.0}× the seed's swing; set by the supports, inertias and 500 N·m load Table 3 lacks (full-rate range {})",
            swing / seed_swing,
            range(full)
        )
    };
    for (j, point, fig, swing, src) in [
        (1, 4, seed::FIG_8A_RANGE, seed::FIG_8A_SWING, "Fig. 8a"),
        (2, 5, seed::FIG_8B_RANGE, seed::FIG_8B_SWING, "Fig. 8b"),
    ] {
        let ch = format!("s{j}_ring_sensor_acc");
        cmp.push(Comparison::text(
            format!("point {point}, stage-{j} housing Y at 512 Hz ({src}, simulation)"),
            fig,
            range(find(&time.sensors, &ch)),
            note(find(&time.steady, &ch), swing),
        ));
    }
    cmp.push(Comparison::text(
        "input (stage-1 sun) acceleration (Fig. 9a)",
        seed::FIG_9A_RANGE,
        range(find(&time.steady, "input_acc")),
        "not tuned: motor coupling and sun support are our choices; our mean is ≈ 0 (no drift term)",
    ));
    cmp.push(Comparison::text(
        "output (stage-2 carrier) acceleration (Fig. 9b)",
        seed::FIG_9B_RANGE,
        range(find(&time.steady, "output_acc")),
        "same order as the seed",
    ));
    cmp.push(Comparison::text(
        "sensor aliasing at 512 Hz (§5.2)",
        "not discussed",
        format!(
            "{} stage(s) above Nyquist (stage-1 mesh {:.1} Hz > 256 Hz)",
            time.alias_warnings.len(),
            mesh[0]
        ),
        "—",
    ));
    let campbell = an::campbell(&file, monitor)?;
    let c = &modes.counts;
    let markdown = format!(
        "Two-stage reducer of seed 001 (Table 3) on the generic planetary model ({} DOF, translational–torsional, carrier frame). \
Kinematics and Eq. 2 are exact; modal verification reproduces Table 1's relative errors through `modes-compare` (the seed divides by the FE frequency). \
Our lumped model has {} rotational modes, {} translational modes (in degenerate pairs) and {} planet modes (N = 3 has none), found from the shapes. \
The seed's Table 1 modes are housing modes of a 168 586-node FE model (axial bending/torsion/compression of the casing), which a lumped gear model does not contain, so those rows compare different things (the finite-element housing rows below give the housing's own modes). \
The housing accelerations depend on inertias, supports and load that Table 3 does not give (choices in docs/models/planetary.md); they are reported, not tuned. \
Stage-1's mesh frequency ({:.1} Hz) is above the 256 Hz Nyquist limit of the seed's 512 Hz bench sampling: the bench signal aliases. Campbell: {} crossings of mesh orders with natural frequencies up to {} rpm.\n",
        modes.dofs, c.rotational, c.translational, c.planet, mesh[0], campbell.crossings.len(), file.campbell.max_speed_rpm
    );
    // The seed's housing side: the FE housing's own modes and sensors (issue 17).
    let housing = super::housing(monitor)?;
    let mut markdown = markdown;
    markdown.push('\n');
    markdown.push_str(&housing.markdown);
    cmp.extend(housing.comparisons);
    Ok((
        Section {
            id: "reducer".into(),
            title: "Two-stage planetary reducer (seed 001)".into(),
            markdown,
            comparisons: cmp,
        },
        ReducerResults {
            table_1,
            modes,
            time,
            campbell,
            housing: housing.results,
        },
    ))
}
