//! Library-level checks of the analyses' typed results (the functions the
//! CLI, the Python package and the study runner call), each against a
//! physical property or a closed form.
use geardyn::analysis::registry::{scalar, Scenario};
use geardyn::analysis::{apvsa, planetary};
use geardyn::integrate::Silent;
use geardyn::model::planetary::overall_ratio;
use geardyn::scenario::apvsa::ApvsaScenario;
use geardyn::scenario::load::from_document;
use geardyn::scenario::planetary::PlanetaryFile;

fn short_reducer(t_end: f64, steady: f64) -> PlanetaryFile {
    let mut s = Scenario::example("planetary").unwrap();
    s.set("time.t_end_s", toml::Value::Float(t_end)).unwrap();
    s.set("time.steady_after_s", toml::Value::Float(steady))
        .unwrap();
    from_document(s.document, "test").unwrap()
}

#[test]
fn planetary_time_shares_the_load_equally_and_flags_the_aliased_sensor() {
    // Errors and stiffness variation off: every stage-1 sun mesh carries
    // T_sun / (N r_b,s) with T_sun = T_out / ratio (static load sharing,
    // closed form; T_out = 500 N·m, r_b,s = 47.5 mm · cos 20°, N = 3).
    let mut f = short_reducer(0.02, 0.01);
    f.factors.composite_error = false;
    f.factors.mesh_stiffness_variation = false;
    let r = planetary::time(&f, &Silent).unwrap();
    let ratio = overall_ratio(&f.to_params().unwrap());
    let share = 500.0 / ratio / (3.0 * 0.0475 * 20f64.to_radians().cos());
    for m in r
        .mesh_forces
        .iter()
        .filter(|m| m.channel.starts_with("s1_") && m.channel.contains("_sun_"))
    {
        assert!(
            (m.stats.mean - share).abs() < 1e-6 * share,
            "{}: {} vs {share}",
            m.channel,
            m.stats.mean
        );
        assert!(m.stats.rms_ac < 1e-6 * share, "{}", m.stats.rms_ac);
    }
    // Table 3: 1470 rpm in, 64.52 rpm out.
    assert_eq!(format!("{:.2}", r.output_speed_rpm), "64.52");
    // The 512 Hz bench sensor cannot resolve stage 1's 385.78 Hz mesh (seed 001
    // Eq. 2): it shows at |385.78 − 512| Hz (sampling theorem).
    let w = r
        .alias_warnings
        .iter()
        .find(|w| w.stage == 0)
        .expect("stage 1 aliases");
    assert!(
        (w.alias_hz - (512.0 - r.mesh_hz[0])).abs() < 1e-9,
        "{}",
        w.alias_hz
    );
    assert!(
        r.alias_warnings.iter().all(|w| w.stage != 1),
        "stage 2's 62 Hz is below Nyquist"
    );
    // Point sampling at 512 Hz keeps one record sample in 64 (32768 / 512).
    let n_record = r.record.rows() as f64 * (0.02 - 0.01) / 0.02;
    let n_sensor = r.sensor_series.rows() as f64;
    assert!(
        (n_sensor - n_record / 64.0).abs() <= 2.0,
        "{n_sensor} vs {}",
        n_record / 64.0
    );
}

#[test]
fn campbell_crossings_lie_on_their_mesh_orders() {
    // A crossing is k f_m(n) = f_i with f_m(n) = n · (ω_m/Ω_in)/60: every
    // reported (n, f_i) must satisfy it, below the diagram's top speed.
    let mut s = Scenario::example("planetary").unwrap();
    s.set("campbell.runup_duration_s", toml::Value::Float(0.1))
        .unwrap();
    s.set("campbell.runup_from_rpm", toml::Value::Float(1000.0))
        .unwrap();
    s.set("campbell.runup_to_rpm", toml::Value::Float(1200.0))
        .unwrap();
    let f: PlanetaryFile = from_document(s.document, "test").unwrap();
    let r = planetary::campbell(&f, &Silent).unwrap();
    assert!(!r.crossings.is_empty());
    for c in &r.crossings {
        let per_rpm = r.mesh_orders_hz_per_rpm[c.stage - 1];
        let f = c.harmonic as f64 * per_rpm * c.speed_rpm;
        assert!(
            (f - c.mode_hz).abs() < 1e-9 * c.mode_hz,
            "{f} vs {}",
            c.mode_hz
        );
        assert!(c.speed_rpm <= r.max_speed_rpm);
        assert!(r.natural.iter().any(|n| n.hz == c.mode_hz));
    }
    // The run-up envelope spans the ramp's speeds, in order.
    let speed = r.envelope.column("speed_rpm").unwrap();
    assert!(speed.windows(2).all(|w| w[1] > w[0]));
    assert!(speed[0] >= 1000.0 && *speed.last().unwrap() <= 1200.0);
}

#[test]
fn apvsa_compare_row_spans_the_static_stiffness_of_the_sweep() {
    // The APVSA's stiffness falls with the slider distance (seed 000 Fig. 9b:
    // 3.27 N·m/° at H = 30 mm, 0.065 at 110 mm), so the row's maximum is the
    // static stiffness at the smallest H and its minimum at the largest.
    let s = ApvsaScenario::example();
    let r = apvsa::compare(&s).unwrap();
    let p = s.params().unwrap();
    let k = |h: f64| {
        geardyn::model::apvsa::analysis::static_stiffness(&p, h)
            .unwrap()
            .0
    };
    assert_eq!(r.apvsa.stiffness_max_nm_per_rad, k(0.030));
    assert_eq!(r.apvsa.stiffness_min_nm_per_rad, k(0.110));
    assert!(k(0.030) > 10.0 * k(0.110));
    assert_eq!(r.peers.len(), 12);
    assert!(r.apvsa.max_flexible_angle_deg > 0.0);
}

#[test]
fn summaries_expose_scalars_by_path() {
    let r = Scenario::example("roller-screw")
        .unwrap()
        .run("mesh-stiffness", &Silent)
        .unwrap();
    let s = r.summary();
    // Mean between min and max of the meshing stiffness over a cycle.
    let (lo, mean, hi) = (
        scalar(&s, "mesh_stiffness_min").unwrap(),
        scalar(&s, "mesh_stiffness_mean").unwrap(),
        scalar(&s, "mesh_stiffness_max").unwrap(),
    );
    assert!(lo < mean && mean < hi);
    assert!(scalar(&s, "screw_roller_thread.pair").is_some());
    assert!(scalar(&s, "no.such.path").is_none());
}

#[test]
fn runup_order_one_track_peaks_where_the_mesh_frequency_crosses_a_natural_frequency() {
    // Physics: a mesh order excites a mode most where its frequency
    // h·f_m(n) equals the natural frequency (the Campbell crossing); with a
    // linear ramp the response peaks there, late by the sweep's lag.
    // The ramp 1300 → 2300 rpm in 1 s brackets the stage-1 first-order
    // crossings at 1585, 1668 and 1761 rpm (translational modes 416, 438,
    // 462 Hz) and no other below 2424 rpm; measured (this scenario): the
    // track peaks at 1784 rpm (468 Hz), 74 m/s² against 1.7 m/s² in the
    // first frame at 1300 rpm.
    let mut s = Scenario::example("planetary").unwrap();
    s.set("campbell.runup_from_rpm", toml::Value::Float(1300.0))
        .unwrap();
    s.set("campbell.runup_to_rpm", toml::Value::Float(2300.0))
        .unwrap();
    let f: PlanetaryFile = from_document(s.document, "test").unwrap();
    let r = planetary::campbell(&f, &Silent).unwrap();
    let w = &r.waterfalls[0];
    assert_eq!(w.channel, "s1_ring_sensor_acc");
    // Frames are centred at (m·hop + N/2)/fs and their speeds follow the ramp.
    assert!(w.speed_rpm.windows(2).all(|p| p[1] > p[0]));
    let t = w
        .tracks
        .iter()
        .find(|t| t.stage == 1 && t.harmonic == 1)
        .unwrap();
    let crossings: Vec<f64> = r
        .crossings
        .iter()
        .filter(|c| c.stage == 1 && c.harmonic == 1)
        .map(|c| c.speed_rpm)
        .collect();
    let nearest = crossings
        .iter()
        .copied()
        .min_by(|a, b| {
            (a - t.peak_speed_rpm)
                .abs()
                .total_cmp(&(b - t.peak_speed_rpm).abs())
        })
        .unwrap();
    eprintln!(
        "order-1 track peak {} m/s² at {} rpm ({} Hz); nearest crossing {} rpm; crossings {:?}",
        t.peak_amplitude, t.peak_speed_rpm, t.peak_hz, nearest, crossings
    );
    // Speed moved per frame: (to − from)/duration · N/fs.
    let frame_rpm = (r.runup.to_rpm - r.runup.from_rpm) / r.runup.duration_s * w.frame_len as f64
        / f.time.output_rate_hz;
    assert!(
        (t.peak_speed_rpm - nearest).abs() <= frame_rpm,
        "peak at {} rpm, crossing at {nearest} rpm, one frame spans {frame_rpm} rpm",
        t.peak_speed_rpm
    );
    // A resonance, not the background: far above the track off resonance.
    assert!(
        t.peak_amplitude > 10.0 * t.amplitude[0],
        "{} vs {}",
        t.peak_amplitude,
        t.amplitude[0]
    );
}

#[test]
fn mode_drawing_geometry_puts_planets_on_the_carrier_circle_and_rotates_their_frames() {
    // Geometry: planet n sits at r_c (cos ψ_n, sin ψ_n); in a rotational
    // mode (Lin & Parker 1999: identical planet motion in the carrier frame,
    // no central translation) the fixed-frame planet translations are one
    // vector rotated by ψ_n.
    let f = short_reducer(0.02, 0.01);
    let r = planetary::modes(&f).unwrap();
    let p = f.to_params().unwrap();
    let rc = p.stages[0].carrier.radius;
    let j = r
        .modes
        .iter()
        .position(|m| m.kind == "rotational" && m.hz > 0.0)
        .unwrap();
    let shapes = r.body_shapes(j);
    let planets: Vec<_> = shapes
        .iter()
        .filter(|b| b.body.stage == 1 && b.body.name.starts_with('p'))
        .collect();
    assert_eq!(planets.len(), p.stages[0].planet_angles.len());
    let peak = shapes
        .iter()
        .map(|b| b.translation.0.hypot(b.translation.1).max(b.rotation.abs()))
        .fold(0.0, f64::max);
    for b in &shapes {
        if !b.body.name.starts_with('p') {
            assert!(
                b.translation.0.hypot(b.translation.1) < 1e-6 * peak,
                "{b:?}"
            );
        }
    }
    let first = planets[0];
    let psi0 = first.body.frame_angle;
    for (b, psi) in planets.iter().zip(&p.stages[0].planet_angles) {
        let (x, y) = b.body.centre;
        assert!((x - rc * psi.cos()).abs() < 1e-12 && (y - rc * psi.sin()).abs() < 1e-12);
        let (s, c) = (psi - psi0).sin_cos();
        let (tx, ty) = first.translation;
        let expected = (tx * c - ty * s, tx * s + ty * c);
        assert!(
            (b.translation.0 - expected.0).abs() < 1e-6 * peak
                && (b.translation.1 - expected.1).abs() < 1e-6 * peak,
            "{:?} vs {expected:?}",
            b.translation
        );
        assert!((b.rotation - first.rotation).abs() < 1e-6 * peak);
    }
}
