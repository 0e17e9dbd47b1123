//! Issue 14 item 6 beyond the spur pair: streamed time responses keep the
//! recorded path's statistics.
use geardyn::integrate::{Discard, Silent};
use geardyn::model::mechanism::{time, time_streamed, MechanismFile};
use geardyn::signal::series_stats;

/// The streamed run's statistics equal the recorded run's bit for bit
/// (one code path), and agree with the two-pass statistics of the
/// recorded columns (`series_stats`) to rounding; the streamed run
/// keeps no series.
#[test]
fn streamed_statistics_equal_the_recorded_runs() {
    let mut f = MechanismFile::example("gearbox").unwrap();
    let run = f.run.as_mut().unwrap();
    run.duration_s = 0.02;
    run.steady_from_s = 0.01;
    let recorded = time(&f, &Silent).unwrap();
    let streamed = time_streamed(&f, &Silent, &mut Discard).unwrap();
    assert_eq!(streamed.series.rows(), 0);
    assert!(recorded.series.rows() > 100);
    assert_eq!(recorded.steady.len(), streamed.steady.len());
    for (r, s) in recorded.steady.iter().zip(&streamed.steady) {
        assert_eq!(r.name, s.name);
        for (a, b) in [
            (r.stats.mean, s.stats.mean),
            (r.stats.rms_ac, s.stats.rms_ac),
            (r.stats.min, s.stats.min),
            (r.stats.max, s.stats.max),
        ] {
            assert_eq!(a.to_bits(), b.to_bits(), "{}", r.name);
        }
        let t = recorded.series.column("t").unwrap();
        let from = t.iter().position(|x| *x >= 0.01 - 1e-12).unwrap();
        let x = &recorded.series.column(&r.name).unwrap()[from..];
        let two = series_stats(x);
        let scale = two.max.abs().max(two.min.abs()).max(f64::MIN_POSITIVE);
        assert_eq!(two.min, r.stats.min);
        assert_eq!(two.max, r.stats.max);
        assert!(
            (two.mean - r.stats.mean).abs() <= 1e-12 * scale,
            "{}",
            r.name
        );
        assert!(
            (two.rms_ac - r.stats.rms_ac).abs() <= 1e-6 * two.rms_ac + 1e-12 * scale,
            "{}: {} vs {}",
            r.name,
            two.rms_ac,
            r.stats.rms_ac
        );
    }
}
