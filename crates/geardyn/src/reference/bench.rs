//! The benchmark cases: reference problems sized for throughput measurements,
//! shared by the criterion benches (`cargo bench -p geardyn`) and `geardyn
//! bench`. Each case does a fixed amount of work and returns its count (steps,
//! filter updates, solves); the caller times it. Nothing here asserts a time.
use crate::integrate::{integrate, newmark_integrate, Discard, Method, Newmark, Span};
use crate::model::apvsa::identification::{
    identify_apvsa, simulate_experiment, FilterSettings, IdentificationExperiment,
};
use crate::model::apvsa::{Apvsa, ApvsaParams, InputDrive, Load, Sine, SliderSchedule};
use crate::model::planetary::{modal_analysis, run_transient, solver_defaults, PlanetaryTrain};
use crate::model::roller_screw::RollerScrew;
use crate::model::spur_pair::{SpurPair, SpurPairParams};
use crate::reference::OscillatorChain;
use crate::scenario::planetary::PlanetaryFile;
use crate::scenario::roller_screw::RollerScrewScenario;
use crate::scenario::solver::{MethodName, SolverSection};
use crate::system::{FirstOrder, StructuralSystem};

/// One benchmark case.
pub struct BenchCase {
    /// What is measured.
    pub label: String,
    /// Unit of the rate `work / seconds` (`"steps/s"`, `"updates/s"`, `"solves/s"`).
    pub unit: &'static str,
    /// Does the work once and returns its count.
    pub run: Box<dyn Fn() -> u64 + Send + Sync>,
}

fn case(
    label: impl Into<String>,
    unit: &'static str,
    run: impl Fn() -> u64 + Send + Sync + 'static,
) -> BenchCase {
    BenchCase {
        label: label.into(),
        unit,
        run: Box::new(run),
    }
}

fn rk4_steps(sys: &dyn crate::system::OdeSystem, x0: &[f64], step: f64, steps: u64) -> u64 {
    let t = step * steps as f64;
    integrate(
        sys,
        &Method::Rk4 { step },
        x0,
        &Span::new(0.0, t, t),
        &mut Discard,
    )
    .map(|o| o.stats.steps)
    .unwrap_or(0)
}

/// Integrator throughput on the spur pair and on oscillator chains; `scale`
/// multiplies the work of every case (1 for `geardyn bench`).
pub fn core_cases(scale: f64) -> Vec<BenchCase> {
    let n_steps = |n: f64| ((n * scale) as u64).max(100);
    let mut out = vec![];
    let steps = n_steps(2e6);
    out.push(case("RK4 spur pair (1 DOF)", "steps/s", move || {
        let model = SpurPair::new(SpurPairParams::example()).expect("example parameters are valid");
        let q0 = model.static_deflection();
        let sys = FirstOrder::new(model).expect("diagonal mass");
        rk4_steps(&sys, &[q0, 0.0], 1e-7, steps)
    }));
    // The C peer's case (bench/peers/spur_rk4.c): the dimensionless pair,
    // 64 steps per mesh period, static dispatch (two sin_cos per step).
    let steps_peer = n_steps(2e6);
    out.push(case(
        "RK4 dimensionless spur pair (the C peer's case, 64 steps/period)",
        "steps/s",
        move || {
            let model = SpurPair::new(SpurPairParams::example())
                .expect("example parameters are valid")
                .dimensionless();
            let x0 = [model.mean_force + model.backlash.half_clearance, 0.0];
            let h = std::f64::consts::TAU / model.frequency_ratio / 64.0;
            let t = h * steps_peer as f64;
            integrate(
                &model,
                &Method::Rk4 { step: h },
                &x0,
                &Span::new(0.0, t, t),
                &mut Discard,
            )
            .map(|o| o.stats.steps)
            .unwrap_or(0)
        },
    ));
    // The scipy peer's case (bench/peers/spur_scipy.py): DP5 with the contact
    // events at rtol = atol = 1e-8 on the pair at Ω = 0.9, which separates
    // and recontacts every mesh period.
    let periods = (200.0 * scale).max(2.0);
    out.push(case(
        format!("DP5 + events, impacting dimensionless spur pair (Ω = 0.9, rtol 1e-8, {periods} periods)"),
        "steps/s",
        move || {
            let mut model = SpurPair::new(SpurPairParams::example())
                .expect("example parameters are valid")
                .dimensionless();
            model.frequency_ratio = 0.9;
            let x0 = [model.mean_force + model.backlash.half_clearance, 0.0];
            let period = std::f64::consts::TAU / model.frequency_ratio;
            let t = periods * period;
            let m = Method::DormandPrince(crate::integrate::DormandPrince {
                rtol: 1e-8,
                atol: 1e-8,
                max_step: period / 4.0,
                ..Default::default()
            });
            integrate(&model, &m, &x0, &Span::new(0.0, t, t), &mut Discard)
                .map(|o| o.stats.steps)
                .unwrap_or(0)
        },
    ));
    for n in [10usize, 100, 1000] {
        let steps = n_steps((2e7 / n as f64).max(2000.0));
        out.push(case(
            format!("RK4 oscillator chain N = {n}"),
            "steps/s",
            move || {
                let sys = FirstOrder::new(OscillatorChain::new(n)).expect("diagonal mass");
                rk4_steps(&sys, &vec![0.0; 2 * n], 1e-4, steps)
            },
        ));
    }
    let t_end = 0.2 * scale.clamp(0.01, 1.0);
    out.push(case(
        "Newmark chain N = 100 (FD tangent, dense LU)",
        "steps/s",
        move || {
            let chain = OscillatorChain::new(100);
            newmark_integrate(
                &chain,
                &Newmark::average_acceleration(1e-4),
                &[0.0; 100],
                &[0.0; 100],
                &Span::new(0.0, t_end, t_end),
                &mut Discard,
            )
            .map(|o| o.stats.steps)
            .unwrap_or(0)
        },
    ));
    out
}

/// Model throughput: the APVSA, its identification, the reducer and the roller screw.
pub fn model_cases(scale: f64) -> Vec<BenchCase> {
    let mut out = vec![];
    let steps = ((2e5 * scale) as u64).max(100);
    out.push(case(
        "apvsa full model RK4 (2 planets, 10 states)",
        "steps/s",
        move || {
            let drive = InputDrive {
                reference: Sine {
                    amplitude: 0.3,
                    frequency_hz: 5.0,
                    ..Default::default()
                },
                ..Default::default()
            };
            let model = Apvsa::new(
                ApvsaParams::table2(),
                SliderSchedule::Constant(0.08),
                drive,
                Load::default(),
            )
            .expect("Table 2 is valid");
            let n = 2 * model.dofs();
            let sys = FirstOrder::new(model).expect("diagonal mass");
            rk4_steps(&sys, &vec![0.0; n], 5e-5, steps)
        },
    ));
    for kind in crate::scenario::apvsa::FILTERS {
        out.push(case(
            format!("apvsa identify {kind:?} (7 states, 2 measurements, both stages)"),
            "updates/s",
            move || {
                let params = ApvsaParams::table2();
                let exp = IdentificationExperiment::default();
                let Ok(data) = simulate_experiment(&params, &exp) else {
                    return 0;
                };
                match identify_apvsa(
                    &data,
                    &params,
                    Some(&params),
                    kind,
                    &FilterSettings::default(),
                    exp.initial_factor,
                ) {
                    Ok(_) => 2 * data.theta_sun.len() as u64,
                    Err(_) => 0,
                }
            },
        ));
    }
    for stages in [6usize, 56, 167] {
        let train = chained_reducer(stages);
        let n = train.dofs();
        let t2 = train.clone();
        out.push(case(
            format!("planetary eigen solve (generalized_eigen), {n} DOF ({stages} chained stages)"),
            "solves/s",
            move || {
                let lin = train.linearise();
                u64::from(
                    crate::modal::generalized_eigen(&lin.mass.data, &lin.stiffness.data, n).is_ok(),
                )
            },
        ));
        out.push(case(
            format!("planetary modal_analysis (eigen + classification + strain energy), {n} DOF"),
            "solves/s",
            move || u64::from(modal_analysis(&t2).is_ok()),
        ));
    }
    let t_end = 0.05 * scale.clamp(0.01, 1.0);
    for (label, name, step) in [
        ("Newmark h = 2e-5 s", MethodName::Newmark, Some(2e-5)),
        ("DP5 rtol 1e-6", MethodName::Dopri, None),
    ] {
        out.push(case(
            format!("reducer transient (36 DOF), {label}"),
            "steps/s",
            move || {
                let train = chained_reducer(2);
                let mut s = SolverSection::new(name);
                s.step = step;
                let method = s
                    .resolve_with(&solver_defaults(2e-5))
                    .expect("valid settings");
                run_transient(&train, &method, &Span::new(0.0, t_end, 1e-3), &mut Discard)
                    .map(|o| o.stats.steps)
                    .unwrap_or(0)
            },
        ));
    }
    let steps = ((1e5 * scale) as u64).max(100);
    for n in [5usize, 10, 20] {
        out.push(case(
            format!("RK4 roller screw n_r = {n} ({} DOF)", 11 + 4 * n),
            "steps/s",
            move || {
                let mut p = RollerScrewScenario::example()
                    .params()
                    .expect("built-in scenario is valid");
                p.rollers = n;
                let model = RollerScrew::new(p).expect("valid");
                let (q0, v0) = model.initial_state(0.0, true);
                let sys = FirstOrder::new(model).expect("diagonal mass");
                let x0 = sys.state(&q0, &v0);
                rk4_steps(&sys, &x0, 1e-6, steps)
            },
        ));
    }
    out
}

/// The seed reducer with its two stages repeated to `stages` stages.
pub fn chained_reducer(stages: usize) -> PlanetaryTrain {
    let base = PlanetaryFile::reducer()
        .to_params()
        .expect("the built-in reducer is valid");
    let mut p = base.clone();
    p.stages = (0..stages).map(|j| base.stages[j % 2].clone()).collect();
    p.shaft_stiffness = vec![base.shaft_stiffness[0]; stages - 1];
    p.shaft_damping = vec![base.shaft_damping[0]; stages - 1];
    PlanetaryTrain::new(p).expect("a chain of valid stages is valid")
}
