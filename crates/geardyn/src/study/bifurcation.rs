//! Nonlinear-dynamics studies with a scenario in and a typed result out:
//! the spur pair's bifurcation diagram from its `[bifurcation]` table, and
//! the bifurcation diagram of any mechanism file over its reference speed.
//!
//! Both stand on [`crate::nonlinear::bifurcation_diagram`] (stroboscopic
//! samples at the mesh period, up and down continuation, period detection,
//! Lyapunov exponents; docs/nonlinear.md).
//!
//! **Mechanism files.** The parameter is the reference speed `n` [rpm]; at
//! each grid value the mechanism is rebuilt at that speed
//! ([`MechanismFile::build_with`], as `mechanism sweep` does) and sampled at
//! the period `T = 1/f_m` [s] of the chosen mesh, `f_m = ρ n 2π/60 / 2π`. The
//! section is a true Poincaré section when every excitation is periodic with
//! `T` (one mesh, or meshes whose frequencies are integer multiples of
//! `f_m`). The Jacobian is a central difference ([`NumericalJacobian`]),
//! which near a contact surface mixes the two regions' Jacobians, so the
//! exponent is off by default. The mesh deflection `δ` is not a state
//! coordinate of a mechanism, so its impact regime is measured by a second
//! pass at each completed point: from the point's first section sample,
//! `impact_periods` periods with RK4 at `h = min(T/256, 1/(16 f_max))`
//! (`f_max` the highest linear natural frequency), `δ` sampled every step
//! and each sample put in a region of the dead zone `|δ| ≤ b`, the
//! loaded flank being the one loaded at the static equilibrium.
use crate::integrate::{integrate, Method, Observer, Span};
use crate::model::mechanism::MechanismFile;
use crate::nonlinear::{
    bifurcation_diagram, BifurcationDiagram, BifurcationSettings, Branch, ImpactClass,
    ImpactSummary, Motion, NumericalJacobian, PointSummary,
};
use crate::scenario::spur_pair::{BifurcationModel, SpurPairScenario};
use crate::system::assembly::{Assembly, OperatingPoint, OutputSpec};
use crate::system::{FirstOrder, OdeSystem};
use crate::table::{columns, Table, Tables};
use crate::{Error, Result};

/// The spur pair's diagram of `[bifurcation]` (times in `τ = ω_n t`,
/// displacements over the half backlash).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SpurPairBifurcation {
    /// `dimensionless` or `scenario`.
    pub model: String,
    /// `ζ` [-].
    pub damping_ratio: f64,
    /// `F̄_m` [-].
    pub mean_force: f64,
    /// `ē` [-].
    pub error_amplitude: f64,
    /// Grid value of the Poincaré-map plot (nearest to `poincare_at`).
    pub poincare_parameter: f64,
    /// Codes of the `points` table (`period`, `impact_class`).
    pub codes: Codes,
    /// The diagram: samples and per-point summaries (serialised without the
    /// samples, which are the `samples` table).
    #[serde(serialize_with = "without_samples")]
    pub diagram: BifurcationDiagram,
}

/// A diagram's parameter, state names and point summaries (not its samples).
fn without_samples<S: serde::Serializer>(
    d: &BifurcationDiagram,
    serializer: S,
) -> std::result::Result<S::Ok, S::Error> {
    use serde::ser::SerializeStruct;
    let mut st = serializer.serialize_struct("BifurcationDiagram", 4)?;
    st.serialize_field("parameter", &d.parameter)?;
    st.serialize_field("state_names", &d.state_names)?;
    st.serialize_field("samples", &d.samples.len())?;
    st.serialize_field("points", &d.points)?;
    st.end()
}

/// The numeric codes of the per-point CSV (labels are in `summary.json`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Codes {
    /// `period`: n for period-n, 0 quasi-periodic, −1 chaotic, NaN failed.
    pub period: &'static str,
    /// `impact_class`: 0 no impact, 1 single-sided, 2 double-sided, 3 no contact, NaN failed.
    pub impact_class: &'static str,
    /// `branch`: +1 up, −1 down.
    pub branch: &'static str,
}

const CODES: Codes = Codes {
    period: "n for period-n, 0 quasi-periodic, -1 chaotic, NaN failed",
    impact_class: "0 no impact, 1 single-sided, 2 double-sided, 3 no contact, NaN failed",
    branch: "+1 up, -1 down",
};

/// The motion as a number (see [`Codes`]).
pub fn period_code(m: Option<Motion>) -> f64 {
    match m {
        Some(Motion::Periodic { period }) | Some(Motion::HighPeriod { period }) => period as f64,
        Some(Motion::QuasiPeriodic) => 0.0,
        Some(Motion::Chaotic) => -1.0,
        None => f64::NAN,
    }
}

/// The impact class as a number (see [`Codes`]).
pub fn impact_code(c: Option<ImpactClass>) -> f64 {
    match c {
        Some(ImpactClass::NoImpact) => 0.0,
        Some(ImpactClass::SingleSided) => 1.0,
        Some(ImpactClass::DoubleSided) => 2.0,
        Some(ImpactClass::NoContact) => 3.0,
        None => f64::NAN,
    }
}

fn branch_code(b: Branch) -> f64 {
    if b == Branch::Up {
        1.0
    } else {
        -1.0
    }
}

/// The `samples` table (branch, point, parameter, sample, time, states) of a diagram.
fn samples_table(d: &BifurcationDiagram) -> Table {
    let mut c: Vec<(String, Vec<f64>)> = vec![
        (
            "branch".into(),
            d.samples.iter().map(|s| branch_code(s.branch)).collect(),
        ),
        (
            "point".into(),
            d.samples.iter().map(|s| s.point as f64).collect(),
        ),
        (
            "parameter".into(),
            d.samples.iter().map(|s| s.parameter).collect(),
        ),
        (
            "sample".into(),
            d.samples.iter().map(|s| s.sample as f64).collect(),
        ),
        ("time".into(), d.samples.iter().map(|s| s.time).collect()),
    ];
    for (i, n) in d.state_names.iter().enumerate() {
        c.push((n.clone(), d.samples.iter().map(|s| s.state[i]).collect()));
    }
    columns(c)
}

/// The `points` table of per-point summaries, with `impact` overriding the
/// diagram's own impact summaries when given (mechanisms).
fn points_table(points: &[PointSummary], impact: Option<&[Option<ImpactSummary>]>) -> Table {
    let col = |f: &dyn Fn(&PointSummary) -> f64| points.iter().map(f).collect::<Vec<f64>>();
    let imp = |i: usize| match impact {
        Some(v) => v[i],
        None => points[i].impact,
    };
    let icol = |f: &dyn Fn(&ImpactSummary) -> f64| {
        (0..points.len())
            .map(|i| imp(i).map_or(f64::NAN, |s| f(&s)))
            .collect::<Vec<f64>>()
    };
    columns(vec![
        ("branch", col(&|p| branch_code(p.branch))),
        ("point", col(&|p| p.point as f64)),
        ("parameter", col(&|p| p.parameter)),
        ("forcing_period", col(&|p| p.forcing_period)),
        ("period", col(&|p| period_code(p.motion))),
        ("recurrence_error", col(&|p| p.recurrence_error)),
        (
            "expansion_rate",
            col(&|p| p.expansion_rate.unwrap_or(f64::NAN)),
        ),
        (
            "lyapunov_per_period",
            col(&|p| p.lyapunov.map_or(f64::NAN, |l| l.per_period)),
        ),
        (
            "impact_class",
            (0..points.len())
                .map(|i| impact_code(imp(i).map(|s| s.class)))
                .collect(),
        ),
        (
            "upper_contact_fraction",
            icol(&|s| s.upper_contact_fraction),
        ),
        ("gap_fraction", icol(&|s| s.gap_fraction)),
        (
            "lower_contact_fraction",
            icol(&|s| s.lower_contact_fraction),
        ),
        (
            "upper_impacts_per_period",
            icol(&|s| s.upper_impacts_per_period),
        ),
        (
            "lower_impacts_per_period",
            icol(&|s| s.lower_impacts_per_period),
        ),
        ("steps", col(&|p| p.stats.steps as f64)),
    ])
}

impl Tables for SpurPairBifurcation {
    fn tables(&self) -> Vec<(String, Table)> {
        vec![
            ("samples".into(), samples_table(&self.diagram)),
            ("points".into(), points_table(&self.diagram.points, None)),
        ]
    }
}

/// The nearest grid value to `at`.
fn nearest(grid: &[f64], at: f64) -> f64 {
    grid.iter()
        .copied()
        .min_by(|a, b| (a - at).abs().total_cmp(&(b - at).abs()))
        .unwrap_or(at)
}

/// The spur pair's bifurcation diagram of the scenario's `[bifurcation]`
/// table (the pair it names, the grid, the settings).
pub fn spur_pair_bifurcation(s: &SpurPairScenario) -> Result<SpurPairBifurcation> {
    let b = &s.bifurcation;
    let settings = b.settings()?;
    let pair = match b.model {
        BifurcationModel::Dimensionless => b.pair()?,
        BifurcationModel::Scenario => {
            let m = s.model()?.dimensionless();
            if m.fluctuating_force != 0.0 {
                return Err(Error::out_of_range(
                    "load.fluctuating_torque",
                    s.load.fluctuating_torque,
                    "N·m",
                    "0 with bifurcation.model = \"scenario\" (its own frequency makes the forcing aperiodic at the mesh period)",
                ));
            }
            m
        }
    };
    let diagram = crate::nonlinear::spur_pair_bifurcation(&pair, &settings)
        .map_err(|e| e.in_section("bifurcation"))?;
    Ok(SpurPairBifurcation {
        model: match b.model {
            BifurcationModel::Dimensionless => "dimensionless",
            BifurcationModel::Scenario => "scenario",
        }
        .into(),
        damping_ratio: pair.damping_ratio,
        mean_force: pair.mean_force,
        error_amplitude: pair.error_amplitude,
        poincare_parameter: nearest(&settings.grid(), b.poincare_at),
        codes: CODES,
        diagram,
    })
}

/// One point of a mechanism's diagram: speed, mesh frequency and the mesh's
/// impact regime from the second pass.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MechanismPoint {
    /// Branch.
    pub branch: Branch,
    /// Reference speed [rpm].
    pub speed_rpm: f64,
    /// Mesh frequency of the chosen mesh [Hz].
    pub mesh_frequency_hz: f64,
    /// Impact regime of the mesh deflection (completed points).
    pub impact: Option<ImpactSummary>,
    /// Smallest mesh deflection over the impact pass [m].
    pub deflection_min: f64,
    /// Largest mesh deflection over the impact pass [m].
    pub deflection_max: f64,
}

/// A mechanism's bifurcation diagram over its reference speed.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MechanismBifurcation {
    /// Mechanism name.
    pub name: String,
    /// The mesh whose period is the section period.
    pub mesh: String,
    /// Its half backlash `b` [m].
    pub half_backlash: f64,
    /// `+1` when the loaded flank is `δ > b` at the static equilibrium, `−1` otherwise.
    pub loaded_flank: f64,
    /// Mesh periods of each point's impact pass.
    pub impact_periods: usize,
    /// Per point (same order as `diagram.points`).
    pub points: Vec<MechanismPoint>,
    /// Codes of the `points` table.
    pub codes: Codes,
    /// The mesh deflection `δ` [m] at each section sample (same order as
    /// `diagram.samples`).
    #[serde(skip)]
    pub sample_deflection: Vec<f64>,
    /// The diagram (parameter `speed_rpm`, times in s, states in the
    /// mechanism's coordinates: positions then velocities; serialised
    /// without the samples, which are the `samples` table).
    #[serde(serialize_with = "without_samples")]
    pub diagram: BifurcationDiagram,
}

impl Tables for MechanismBifurcation {
    fn tables(&self) -> Vec<(String, Table)> {
        let impact: Vec<Option<ImpactSummary>> = self.points.iter().map(|p| p.impact).collect();
        let mut points = points_table(&self.diagram.points, Some(&impact));
        let _ = points.push(
            "mesh_frequency_hz",
            self.points.iter().map(|p| p.mesh_frequency_hz).collect(),
        );
        let _ = points.push(
            "deflection_min",
            self.points.iter().map(|p| p.deflection_min).collect(),
        );
        let _ = points.push(
            "deflection_max",
            self.points.iter().map(|p| p.deflection_max).collect(),
        );
        let mut samples = samples_table(&self.diagram);
        let _ = samples.push("deflection", self.sample_deflection.clone());
        vec![("samples".into(), samples), ("points".into(), points)]
    }
}

/// The mesh deflection as the only output of a mechanism's first-order system.
struct Deflection {
    sys: FirstOrder<Assembly>,
    spec: OutputSpec,
}

impl OdeSystem for Deflection {
    fn dimension(&self) -> usize {
        self.sys.dimension()
    }
    fn rhs(&self, t: f64, x: &[f64], dxdt: &mut [f64]) {
        self.sys.rhs(t, x, dxdt)
    }
    fn output_names(&self) -> Vec<String> {
        vec!["deflection".into()]
    }
    fn outputs(&self, t: f64, x: &[f64], dxdt: &[f64], out: &mut [f64]) {
        let n = x.len() / 2;
        out[0] = self
            .sys
            .system
            .output_value(&self.spec, t, &x[..n], &x[n..], &dxdt[n..]);
    }
}

/// Region times and impacts of sampled deflections (equal sample spacing).
struct Regions {
    b: f64,
    sign: f64,
    counts: [u64; 3],
    impacts: [u64; 2],
    last: Option<usize>,
    min: f64,
    max: f64,
}

impl Observer for Regions {
    fn observe(&mut self, _t: f64, out: &[f64]) {
        let d = out[0];
        self.min = self.min.min(d);
        self.max = self.max.max(d);
        let x = self.sign * d;
        let r = if x > self.b {
            0
        } else if x < -self.b {
            2
        } else {
            1
        };
        self.counts[r] += 1;
        if self.last == Some(1) && r != 1 {
            self.impacts[r / 2] += 1;
        }
        self.last = Some(r);
    }
}

/// The diagram of `file` over the reference speed `settings.start … end`
/// [rpm] (`settings.parameter` is ignored; the result names it `speed_rpm`),
/// sampled at the period of mesh `mesh`, from the static equilibrium at
/// rest; each completed point's impact regime of `mesh` over
/// `impact_periods` periods (module docs).
pub fn mechanism_bifurcation(
    file: &MechanismFile,
    mesh: &str,
    settings: &BifurcationSettings,
    impact_periods: usize,
) -> Result<MechanismBifurcation> {
    let mut settings = settings.clone();
    settings.parameter = "speed_rpm".into();
    settings
        .validate()
        .map_err(|e| e.in_section("bifurcation"))?;
    crate::check::Checker::new()
        .positive("bifurcation.start", settings.start, "rpm")
        .require(
            (1..=100_000).contains(&impact_periods),
            "bifurcation.impact_periods",
            impact_periods as f64,
            "periods",
            "in [1, 100000]",
        )
        .finish()?;
    let base = file.build()?;
    let a = &base.assembly;
    let record = base
        .meshes
        .iter()
        .find(|m| m.name == mesh)
        .cloned()
        .ok_or_else(|| {
            Error::mechanism(format!(
                "bifurcation mesh {mesh:?}: no such gear mesh or rack-pinion (meshes: {})",
                base.meshes
                    .iter()
                    .map(|m| m.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            ))
        })?;
    let id = a
        .element_id(mesh)
        .ok_or_else(|| Error::mechanism(format!("bifurcation mesh {mesh:?}: no such element")))?;
    let channel = a
        .element(id)
        .output_names()
        .iter()
        .position(|c| *c == "deflection")
        .ok_or_else(|| {
            Error::mechanism(format!(
                "bifurcation mesh {mesh:?}: it has no deflection output"
            ))
        })?;
    let spec = OutputSpec::Element {
        element: id,
        channel,
    };
    let n = a.free_dofs();
    let q_static = a.static_equilibrium(0.0, None)?.0;
    let zero = vec![0.0; n];
    let force = OutputSpec::Element {
        element: id,
        channel: 0,
    };
    let loaded_flank = if a.output_value(&force, 0.0, &q_static, &zero, &zero) < 0.0 {
        -1.0
    } else {
        1.0
    };
    let lin = a
        .linearise_at(&OperatingPoint::Reference { t: 0.0 })?
        .linearisation;
    let f_max = crate::modal::generalized_eigen(&lin.mass.data, &lin.stiffness.data, n)
        .map(|e| e.frequencies_hz.iter().fold(0.0_f64, |x, y| x.max(*y)))
        .map_err(|e| Error::mechanism(format!("bifurcation: eigen solve: {e}")))?;
    let x0: Vec<f64> = q_static
        .iter()
        .copied()
        .chain(zero.iter().copied())
        .collect();
    let period_at = |rpm: f64| -> Result<f64> {
        let f = record.phase_rate * rpm / 60.0;
        if !(f > 0.0) {
            return Err(Error::out_of_range(
                "bifurcation.start",
                rpm,
                "rpm",
                &format!(
                    "a speed with a positive mesh frequency of {mesh} (phase rate {})",
                    record.phase_rate
                ),
            ));
        }
        Ok(1.0 / f)
    };
    let build = |rpm: f64| -> Result<(NumericalJacobian<FirstOrder<Assembly>>, f64)> {
        let m = file.build_with(rpm, None)?;
        Ok((
            NumericalJacobian(FirstOrder::new(m.assembly)?),
            period_at(rpm)?,
        ))
    };
    let diagram = bifurcation_diagram(build, &x0, None, &settings)?;
    let mut points = Vec::with_capacity(diagram.points.len());
    let mut sample_deflection = vec![f64::NAN; diagram.samples.len()];
    for p in &diagram.points {
        let rpm = p.parameter;
        let period = p.forcing_period;
        let first = diagram
            .samples
            .iter()
            .find(|s| s.branch == p.branch && s.point == p.point && s.sample == 0);
        let mut regions = Regions {
            b: record.half_backlash,
            sign: loaded_flank,
            counts: [0; 3],
            impacts: [0; 2],
            last: None,
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
        };
        let mut impact = None;
        let m = file.build_with(rpm, None)?;
        for (d, smp) in sample_deflection.iter_mut().zip(&diagram.samples) {
            if smp.branch == p.branch && smp.point == p.point {
                let (q, v) = smp.state.split_at(n);
                *d = m.assembly.output_value(&spec, smp.time, q, v, &zero);
            }
        }
        if let (true, Some(first)) = (p.status.is_completed(), first) {
            let sys = Deflection {
                sys: FirstOrder::new(m.assembly)?,
                spec,
            };
            let step = (period / 256.0).min(1.0 / (16.0 * f_max.max(1e-9)));
            let t_end = period * impact_periods as f64;
            let out = integrate(
                &sys,
                &Method::Rk4 { step },
                &first.state,
                &Span::new(0.0, t_end, step),
                &mut regions,
            )?;
            if out.status.is_completed() {
                let total = regions.counts.iter().sum::<u64>().max(1) as f64;
                let [upper, gap, lower] = regions.counts.map(|c| c as f64 / total);
                let class = match (upper > 0.0, gap > 0.0, lower > 0.0) {
                    (_, _, true) if upper > 0.0 => ImpactClass::DoubleSided,
                    (false, _, false) => ImpactClass::NoContact,
                    (_, false, _) => ImpactClass::NoImpact,
                    _ => ImpactClass::SingleSided,
                };
                impact = Some(ImpactSummary {
                    class,
                    upper_contact_fraction: upper,
                    gap_fraction: gap,
                    lower_contact_fraction: lower,
                    upper_impacts_per_period: regions.impacts[0] as f64 / impact_periods as f64,
                    lower_impacts_per_period: regions.impacts[1] as f64 / impact_periods as f64,
                    periods: impact_periods as f64,
                });
            }
        }
        points.push(MechanismPoint {
            branch: p.branch,
            speed_rpm: rpm,
            mesh_frequency_hz: 1.0 / period,
            impact,
            deflection_min: regions.min,
            deflection_max: regions.max,
        });
    }
    Ok(MechanismBifurcation {
        name: base.name.clone(),
        mesh: mesh.to_string(),
        half_backlash: record.half_backlash,
        loaded_flank,
        impact_periods,
        points,
        codes: CODES,
        sample_deflection,
        diagram,
    })
}
