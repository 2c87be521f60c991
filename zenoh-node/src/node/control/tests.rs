use super::*;
use esc_core::preset;

fn burger() -> RobotControl {
    RobotControl::new(&preset("table2").unwrap(), MeasurementSource::Known, 0.5, true)
}

/// The state of the step at `t`, which must command zero velocity.
fn stopped(r: &mut RobotControl, t: f64) -> State {
    let s = r.step(t);
    assert_eq!((s.v, s.omega), (0.0, 0.0), "{:?} at t = {t}", s.state);
    s.state
}

/// A Burger whose first pose arrived at `arrived` and whose step at `t` ran.
fn running(arrived: f64, t: f64) -> RobotControl {
    let mut r = burger();
    r.pose_arrived(at(1.6, -1.4), arrived);
    assert_eq!(r.step(t).state, State::Running);
    r
}

fn at(x: f64, y: f64) -> Pose {
    Pose { x, y, theta: 0.0 }
}

#[test]
fn a_fresh_pose_gives_the_core_command() {
    let mut r = burger();
    assert_eq!(r.step(0.0).state, State::Stale);
    r.pose_arrived(at(1.6, -1.4), 0.0);
    let s = r.step(0.02);
    let mut reference = Controller::from_scenario(&preset("table2").unwrap());
    let j = r.objective.value(1.6, -1.4);
    let expected = reference.update(0.02, j).unwrap();
    assert_eq!(
        (s.state, s.v, s.omega),
        (State::Running, expected.v, expected.omega)
    );
    assert!(s.v != 0.0);
}

#[test]
fn a_second_publisher_faults_once_named_or_only_warns() {
    let mut r = burger();
    r.pose_arrived(at(1.6, -1.4), 0.0);
    assert_eq!(r.source_seen(Input::Pose, [1; 16]), None);
    assert_eq!(r.source_seen(Input::Pose, [1; 16]), None);
    assert_eq!(r.source_seen(Input::Measurement, [2; 16]), None);
    assert_eq!(r.step(0.02).state, State::Running);
    let line = r.source_seen(Input::Pose, [3; 16]).expect("a conflict");
    assert!(
        line.contains(&"03".repeat(16)) && line.contains(&"01".repeat(16)),
        "{line}"
    );
    assert_eq!(
        r.source_seen(Input::Pose, [4; 16]),
        None,
        "one line, not one per sample"
    );
    r.pose_arrived(at(1.6, -1.4), 0.03);
    assert_eq!(stopped(&mut r, 0.04), State::Fault);
    let mut w = burger();
    w.second_source = SecondSource::Warn;
    w.pose_arrived(at(1.6, -1.4), 0.0);
    w.source_seen(Input::Pose, [1; 16]);
    assert!(w.source_seen(Input::Pose, [3; 16]).unwrap().contains("warn"));
    assert_eq!(w.step(0.02).state, State::Running);
}

#[test]
fn a_second_clock_publisher_faults_like_a_second_pose() {
    let mut r = burger();
    r.pose_arrived(at(1.6, -1.4), 0.0);
    assert_eq!(r.source_seen(Input::Clock, [1; 16]), None);
    assert_eq!(r.step(0.02).state, State::Running);
    let line = r.source_seen(Input::Clock, [9; 16]).expect("a conflict");
    assert!(
        line.contains("clock input") && line.contains(&"09".repeat(16)),
        "{line}"
    );
    r.pose_arrived(at(1.6, -1.4), 0.03);
    assert_eq!(stopped(&mut r, 0.04), State::Fault);
}

#[test]
fn stale_nan_and_disabled_give_zero() {
    let mut r = running(0.0, 0.5);
    assert_eq!(stopped(&mut r, 0.52), State::Stale);
    r.pose_arrived(at(f64::NAN, -1.4), 0.6);
    assert_eq!(stopped(&mut r, 0.62), State::Fault);
    assert_eq!(r.counters.rejected, 1);
    r.pose_arrived(at(1.6, -1.4), 0.7);
    r.enabled = false;
    assert_eq!(stopped(&mut r, 0.72), State::Disabled);
}

#[test]
fn a_clock_restart_resumes_control() {
    let mut r = running(100.0, 100.02);
    let s = r.step(0.0);
    assert_eq!(s.state, State::Stale);
    r.pose_arrived(at(1.6, -1.4), 0.01);
    assert_eq!(r.step(0.02).state, State::Running);
}

#[test]
fn pose_ages_give_quantiles_and_the_window_rejects_old_and_future_stamps() {
    let mut r = burger();
    for k in 1..=100 {
        r.stamped_pose_arrived(at(1.6, -1.4), 1.0, 0.001 * f64::from(k));
    }
    assert_eq!(r.pose_ages.quantile(0.5), Some(0.05));
    assert_eq!(r.pose_ages.quantile(0.99), Some(0.099));
    // Refreshed at the first age and every 25 after: the last refresh saw ages 1..=76 ms.
    assert_eq!(r.pose_ages.summary(), Some((0.038, 0.076)));
    r.stamp_window = Some((0.5, 0.05));
    let before = r.counters;
    for age in [0.6, -0.1, f64::NAN, 2f64.powi(31)] {
        r.stamped_pose_arrived(at(9.0, 9.0), 2.0, age);
    }
    assert_eq!(r.counters.stamp_rejected, 4);
    assert_eq!(r.counters.rejected, before.rejected + 4);
    assert_eq!(r.pose.unwrap().value.x, 1.6, "a rejected pose is not taken");
    r.stamped_pose_arrived(at(1.5, -1.4), 2.0, 0.02);
    assert_eq!(r.pose.unwrap().value.x, 1.5);
}

#[test]
fn a_measured_delay_becomes_the_laws_compensation() {
    let scenario = preset("table2").unwrap();
    let mut r = RobotControl::new(&scenario, MeasurementSource::Known, 0.5, true);
    r.measured_delay = Some(MeasuredDelay::new(50.0, 0.0));
    // Poses 15 ms old on arrival, used 5 ms later: 20 ms at use, + 10 ms of hold.
    let mut reference = Controller::from_scenario(&scenario);
    reference.law = reference.law.with_delay_compensation(0.030);
    for k in 0..100 {
        let t = 0.02 * f64::from(k);
        r.stamped_pose_arrived(at(1.6, -1.4), t - 0.005, 0.015);
        let s = r.step(t);
        let expected = reference.update(t, r.objective.value(1.6, -1.4)).unwrap();
        assert_eq!((s.state, s.v), (State::Running, expected.v), "step {k}");
    }
    assert!((r.controller.law.delay_compensation - 0.030).abs() < 1e-12);
    // An unstamped pose carries no age: τc stays.
    r.pose_arrived(at(1.6, -1.4), 2.0);
    r.step(2.01);
    assert!((r.controller.law.delay_compensation - 0.030).abs() < 1e-12);
}

#[test]
fn a_measurement_topic_feeds_j() {
    let mut r = RobotControl::new(&preset("table2").unwrap(), MeasurementSource::Float64, 0.5, true);
    r.pose_arrived(at(1.6, -1.4), 0.0);
    assert_eq!(r.step(0.0).state, State::Stale);
    r.measurement_arrived(f64::INFINITY, 0.0);
    assert_eq!(r.step(0.01).state, State::Fault);
    r.measurement_arrived(0.3, 0.02);
    let s = r.step(0.02);
    assert_eq!((s.state, s.j), (State::Running, 0.3));
}
