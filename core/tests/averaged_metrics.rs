//! Divergence, `final_distance` and `time_to_0.01` are judged on the centre of the dither orbit
//! (the position averaged over one dither period), not on a state inside one period.

use esc_core::law::Order;
use esc_core::simulate::{output_times, Simulation};
use esc_core::tuning::{tune, TuneRequest};
use esc_core::{preset, run, Scenario};

fn table1(set: &[&str]) -> Scenario {
    preset("table1").unwrap().with_assignments(set).unwrap()
}

/// The starts (1, −0.4) and (1, −3.6), 1.6 m above and below the target, swing more than twice
/// their initial distance within a period (J-term ∝ J) but their orbit centres converge.
#[test]
fn far_starts_whose_orbit_swings_wide_are_not_diverged() {
    for y0 in ["-0.4", "-3.6"] {
        let s = table1(&["sim.t_end=20", "robot.x0=1", &format!("robot.y0={y0}")]);
        let summary = run(&s, |_| {}).unwrap();
        assert!(!summary.diverged, "y0 = {y0}: {summary:?}");
        let t = summary.time_to_tolerance.expect("converged");
        assert!((8.0..12.0).contains(&t), "y0 = {y0}: time_to_0.01 = {t}");
        // The same start with the bound checked on the robot itself would have stopped: its
        // instantaneous distance exceeds 2 × 1.6 m early on.
        let mut sim = Simulation::new(&s).unwrap();
        let mut widest: f64 = 0.0;
        for k in 1..=40_000 {
            sim.advance_to(k as f64 * 1e-5);
            let p = sim.sample();
            widest = widest.max((p.x - 1.0).hypot(p.y + 2.0));
        }
        assert!(widest > 3.2, "y0 = {y0}: widest swing {widest}");
    }
}

/// A start that escapes in finite time is still divergence, as is a run driven away.
#[test]
fn escapes_and_runs_driven_away_are_still_divergence() {
    let escape = run(&table1(&["sim.t_end=1", "robot.x0=2.6", "robot.y0=-2"]), |_| {}).unwrap();
    assert!(escape.diverged, "{escape:?}");
    let reversed = run(&table1(&["sim.t_end=40", "measurement.delay=0.0005"]), |_| {}).unwrap();
    assert!(
        reversed.diverged && reversed.time_to_tolerance.is_none(),
        "{reversed:?}"
    );
}

/// `esc tune --preset table1 --delay 0.0777`'s design: its orbit centre, as the summary reports
/// it, equals the mean of the robot's positions over the last dither period computed here from
/// a dense trajectory, whatever `t_end` and the output grid are.
#[test]
fn final_distance_is_that_of_the_period_average_at_any_t_end() {
    let request = TuneRequest {
        delay: 0.0777,
        convergence_time: 20.0,
        epsilon_min: 0.001,
        delay_uncertainty: 0.0,
        law: Some(Order::Third),
        rest: None,
    };
    let tuned = tune(&table1(&[]), &request).unwrap().scenario;
    let epsilon = tuned.law.epsilon;
    for (t_end, interval) in [(30.0, 0.01), (30.0, 0.0123), (40.003, 0.01)] {
        let mut s = tuned.clone();
        s.sim.t_end = t_end;
        s.sim.output_interval = interval;
        let summary = run(&s, |_| {}).unwrap();
        let mut sim = Simulation::new(&s).unwrap();
        let start = t_end - epsilon;
        sim.advance_to(start);
        let (mut sx, mut sy) = (0.0, 0.0);
        for k in 1..=100 {
            sim.advance_to(start + k as f64 * epsilon / 100.0);
            let p = sim.sample();
            sx += p.x;
            sy += p.y;
        }
        let expected = (sx / 100.0 - 1.0).hypot(sy / 100.0 + 2.0);
        assert!(
            (summary.final_distance - expected).abs() < 1e-4,
            "t_end = {t_end}: {} against {expected}",
            summary.final_distance
        );
        assert!(summary.final_distance < 0.01, "t_end = {t_end}: {summary:?}");
        assert!(summary.time_to_tolerance.is_some(), "{summary:?}");
    }
    // At t_end = 30 the robot itself is the dither's amplitude away (0.109 m).
    let mut s = tuned;
    s.sim.t_end = 30.0;
    let summary = run(&s, |_| {}).unwrap();
    assert!(summary.final_distance_instantaneous > 0.05, "{summary:?}");
}

#[test]
fn time_to_tolerance_does_not_depend_on_the_output_interval() {
    let mut times = Vec::new();
    for interval in [0.01, 0.0123, 0.00437] {
        let mut s = table1(&["sim.t_end=12"]);
        s.sim.output_interval = interval;
        let summary = run(&s, |_| {}).unwrap();
        times.push(summary.time_to_tolerance.expect("converged"));
    }
    for t in &times {
        assert!((t - times[0]).abs() < 0.013, "{times:?}");
    }
    let rows: Vec<f64> = output_times(1.0, 0.0123).collect();
    assert_eq!(rows.last(), Some(&1.0));
}
