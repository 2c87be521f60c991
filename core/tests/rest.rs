//! Issue 22's targets for coming to rest, against the numbers: the robot itself within
//! 0.05 m of the lamp, mean |v| ≤ 0.005 m/s and ≤ 0.2 m of path a minute over the last 60 s,
//! at rest within 120 s; a 0.5 m jump of the source re-acquired and rested on.

use esc_core::{preset, run, Scenario};

fn summary(s: &Scenario) -> esc_core::Summary {
    run(s, |_| {}).unwrap()
}

#[test]
fn the_lamp_robot_rests_at_the_lamp_for_every_seed() {
    for seed in 1..=8 {
        let s = preset("burger-lamp")
            .unwrap()
            .with_assignments(&[format!("measurement.seed={seed}")])
            .unwrap();
        let r = summary(&s);
        let rest = r
            .time_to_rest
            .unwrap_or_else(|| panic!("seed {seed} never rests: {r:?}"));
        assert!(rest <= 120.0, "seed {seed}: at rest from {rest} s");
        let distance = r.rest_distance.unwrap();
        assert!(distance <= 0.05, "seed {seed}: {distance} m from the lamp");
        assert!(
            r.rest_speed <= 0.005 && r.path_at_rest <= 0.2,
            "seed {seed}: {r:?}"
        );
    }
}

#[test]
fn without_rest_the_same_robot_keeps_driving() {
    let s = preset("burger-lamp")
        .unwrap()
        .with_assignments(&["law.rest=off"])
        .unwrap();
    let r = summary(&s);
    assert_eq!(r.time_to_rest, None);
    // The dither's mean |v| is 2A/π = 0.134 m/s.
    assert!(r.rest_speed > 0.1, "{r:?}");
}

#[test]
fn the_gaussian_light_robot_rests_within_a_centimetre() {
    let s = preset("burger-light-gaussian")
        .unwrap()
        .with_assignments(&["law.rest=auto"])
        .unwrap();
    let r = summary(&s);
    assert!(r.rest_distance.unwrap() <= 0.01 && r.rest_speed == 0.0, "{r:?}");
}

#[test]
fn a_source_that_jumps_half_a_metre_is_found_and_rested_on_again() {
    let s = preset("burger-lamp")
        .unwrap()
        .with_assignments(&[
            "objective.motion=\"step\"",
            "objective.motion_start=150",
            "objective.motion_dx=0.5",
        ])
        .unwrap();
    let r = summary(&s);
    assert!(r.time_to_rest.unwrap() < 150.0, "{r:?}");
    assert!(r.reacquire_time.is_some(), "{r:?}");
    // At rest again, by the moved lamp.
    assert!(r.rest_distance.unwrap() <= 0.05, "{r:?}");
    assert!((r.final_x - (0.8035 + 0.5)).abs() < 0.05, "{r:?}");
}

#[test]
fn the_new_keys_are_refused_outside_the_sampled_mode_by_name() {
    for key in [
        "law.rest=\"auto\"",
        "measurement.lag=0.02",
        "objective.motion=\"step\"",
    ] {
        let e = Scenario::default().with_assignments(&[key]).unwrap_err();
        let name = key.split('=').next().unwrap();
        assert!(
            e.to_string().contains(name) && e.to_string().contains("sampled"),
            "{e}"
        );
    }
}
