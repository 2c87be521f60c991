//! Issue 22's targets for coming to rest, against the numbers: the robot itself within
//! 0.05 m of the lamp, mean |v| ≤ 0.005 m/s and ≤ 0.2 m of path a minute over the last 60 s,
//! at rest within 120 s; a 0.5 m jump of the source re-acquired and rested on; the source
//! inside the estimate's radius; a source that gets away reported lost.

use esc_core::{preset, run, Scenario};

fn summary(s: &Scenario) -> esc_core::Summary {
    run(s, |_| {}).unwrap()
}

fn lamp(preset_name: &str, assignments: &[String]) -> esc_core::Summary {
    summary(
        &preset(preset_name)
            .unwrap()
            .with_assignments(assignments)
            .unwrap(),
    )
}

fn seeded(seed: u64) -> Vec<String> {
    vec![format!("measurement.seed={seed}")]
}

/// The lamp of `burger-lamp`, where every preset puts it.
const LAMP: (f64, f64) = (0.8035, -2.202);

#[test]
fn the_lamp_is_inside_the_estimates_radius_in_95_percent_of_the_seeds() {
    let (mut radii, mut misses) = (Vec::new(), Vec::new());
    for seed in 1..=40 {
        let r = lamp("burger-lamp", &seeded(seed));
        let e = r
            .source_estimate
            .unwrap_or_else(|| panic!("seed {seed}: no estimate at rest: {r:?}"));
        let miss = (e.x - LAMP.0).hypot(e.y - LAMP.1);
        if miss > e.radius {
            misses.push((seed, miss, e.radius));
        }
        radii.push(e.radius);
    }
    // Issue 22's target 4: inside in ≥ 95 % of the seeds (2 of 40 may miss; none of these
    // does), the radius ≤ 0.05 m. Measured over 100 seeds (`examples/rest/targets.py`): 98
    // inside, median 0.021 m, largest 0.027 m.
    assert!(misses.len() <= 2, "{misses:?}");
    radii.sort_by(f64::total_cmp);
    assert!(radii[20] < 0.03 && radii[39] <= 0.05, "{radii:?}");
}

#[test]
fn the_noisy_lamp_robot_rests_within_eight_centimetres() {
    for seed in 1..=8 {
        let r = lamp("burger-lamp-noisy", &seeded(seed));
        assert!(r.time_to_rest.unwrap() <= 300.0, "seed {seed}: {r:?}");
        assert!(r.rest_distance.unwrap() <= 0.08, "seed {seed}: {r:?}");
    }
}

#[test]
fn a_resting_robot_stays_at_rest_for_the_next_five_minutes() {
    for seed in 1..=4 {
        let mut a = seeded(seed);
        a.push("sim.t_end=420".into());
        let r = lamp("burger-lamp", &a);
        let fraction = r.rest_fraction.unwrap();
        assert!(fraction >= 0.95, "seed {seed}: at rest {fraction} of the time");
    }
}

#[test]
fn a_source_that_stops_after_a_ramp_is_rested_on_within_a_minute_of_its_stop() {
    let r = lamp(
        "burger-lamp",
        &[
            "objective.motion=\"ramp\"".into(),
            "objective.motion_start=150".into(),
            "objective.motion_end=210".into(),
            "objective.motion_vx=0.03".into(),
            "sim.t_end=300".into(),
        ],
    );
    assert!(!r.diverged, "{r:?}");
    assert!(r.reacquire_time.unwrap() <= 60.0, "{r:?}");
    assert!(r.rest_distance.unwrap() <= 0.05, "{r:?}");
}

/// Issue 22's target 3, the moving lamp: the orbit centre's largest distance to a lamp moving
/// at 0.03 m/s from 150 s to 210 s, every one of 16 seeds within the target, 0.1 m. Measured:
/// median 0.093 m, largest 0.098 m. It is largest just after the restart: the robot rests
/// 2 s while the readings' mean crosses its bound and falls behind while it turns. Tested
/// only when a τ/2 window completed, and with a dither period's warm-up on restarting, the
/// median was 0.101 m and the largest 0.133 m (7 of 16 within 0.1 m); the design before, ε = 0.5 s,
/// κ = 0.6 ω, Ω = 1 rad/s, fell 0.51 m behind (median) and lost the lamp; without the
/// settling robot's return to seeking when its readings rise, one seed in 16 settled behind
/// the lamp and was 0.40 m away when it restarted.
#[test]
fn a_lamp_moving_at_three_centimetres_a_second_is_followed_a_tenth_of_a_metre_behind() {
    let lags: Vec<f64> = (1..=16)
        .map(|seed| {
            let s = preset("burger-lamp")
                .unwrap()
                .with_assignments(
                    &[
                        seeded(seed),
                        vec![
                            "objective.motion=\"ramp\"".into(),
                            "objective.motion_start=150".into(),
                            "objective.motion_end=210".into(),
                            "objective.motion_vx=0.03".into(),
                            "sim.t_end=240".into(),
                        ],
                    ]
                    .concat(),
                )
                .unwrap();
            let mut lag = 0.0f64;
            let r = run(&s, |row| {
                if (150.0..=210.0).contains(&row.time) {
                    lag = lag.max((row.x_avg - row.source.0).hypot(row.y_avg - row.source.1));
                }
            })
            .unwrap();
            assert_eq!(r.time_lost, None, "seed {seed}: {r:?}");
            lag
        })
        .collect();
    assert!(lags.iter().all(|&lag| lag <= 0.1), "{lags:?}");
}

#[test]
fn a_source_faster_than_the_drift_is_reported_lost() {
    let ramp = |v: f64| {
        lamp(
            "burger-light-gaussian",
            &[
                "law.rest=\"auto\"".into(),
                "objective.motion=\"ramp\"".into(),
                "objective.motion_start=100".into(),
                "objective.motion_end=160".into(),
                format!("objective.motion_vx={v}"),
                "sim.t_end=250".into(),
            ],
        )
    };
    // The law's drift speed κAπ²/16ω is 0.078 m/s.
    let fast = ramp(0.15);
    assert!(
        fast.time_lost.is_some_and(|t| (100.0..130.0).contains(&t)),
        "{fast:?}"
    );
    let slow = ramp(0.02);
    assert_eq!(slow.time_lost, None, "{slow:?}");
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

/// The light of `burger-light-gaussian`.
const LIGHT: (f64, f64) = (0.8035, -2.202);

/// The first output time after which the robot itself stays within `distance` of the light.
fn time_within(s: &Scenario, distance: f64) -> Option<f64> {
    let mut inside = None;
    run(s, |row| {
        let near = (row.x - LIGHT.0).hypot(row.y - LIGHT.1) < distance;
        inside = if near { inside.or(Some(row.time)) } else { None };
    })
    .unwrap();
    inside
}

#[test]
fn the_gaussian_light_robot_rests_within_twice_its_time_to_five_centimetres() {
    let gaussian = |set: &[String]| {
        preset("burger-light-gaussian")
            .unwrap()
            .with_assignments(set)
            .unwrap()
    };
    let dithering = time_within(&gaussian(&["law.rest=off".into()]), 0.05).unwrap();
    for seed in 1..=20 {
        let s = gaussian(&[vec!["law.rest=auto".to_string()], seeded(seed)].concat());
        let r = summary(&s);
        assert!(
            r.time_to_rest.unwrap() <= 2.0 * dithering && r.rest_distance.unwrap() <= 0.03,
            "seed {seed}: {r:?}, without rest within 0.05 m from {dithering} s"
        );
        // No false restart on readings whose only noise is the pose's age.
        assert_eq!(r.rest_fraction, Some(1.0), "seed {seed}: {r:?}");
    }
}

#[test]
fn the_gaussian_light_is_inside_the_estimates_radius_read_with_noise() {
    let mut misses = Vec::new();
    for seed in 1..=20 {
        let mut sets = seeded(seed);
        sets.extend(
            [
                "law.rest=auto",
                "measurement.noise_variance=1",
                "measurement.noise_sample_time=0",
            ]
            .map(String::from),
        );
        let r = lamp("burger-light-gaussian", &sets);
        let e = r
            .source_estimate
            .unwrap_or_else(|| panic!("seed {seed}: no estimate at rest: {r:?}"));
        let miss = (e.x - LIGHT.0).hypot(e.y - LIGHT.1);
        if miss > e.radius || e.radius > 0.02 {
            misses.push((seed, miss, e.radius));
        }
    }
    // σ = 1 count on every sample. The fit of the whole history put the minimum 0.08–0.11 m
    // from the light with radii near 0.011 m (0 of 100 seeds inside); the recent fit joined
    // by the earlier readings within 4 A/ω holds it in 100 of 100 (`examples/rest/targets.py`).
    assert!(misses.len() <= 1, "{misses:?}");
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

/// The paper's third-order law rests too: Table 1's own design, sampled at 100 kHz (a hundred
/// samples a dither period), readings without noise. Measured: at rest at 39.8 s, 2.2 mm
/// from the source, the estimate 0.5 µm from it with a radius of 41 µm; without rest mode it
/// dithers on at a mean 449 m/s.
#[test]
fn the_papers_third_order_law_rests_on_table1_within_a_centimetre() {
    let r = lamp(
        "table1",
        &[
            "control.mode=\"sampled\"".into(),
            "control.rate_hz=100000".into(),
            "law.rest=\"auto\"".into(),
            "sim.t_end=100".into(),
        ],
    );
    assert!(r.time_to_rest.is_some_and(|t| t < 60.0), "{r:?}");
    assert!(r.rest_distance.is_some_and(|d| d <= 0.01), "{r:?}");
    assert_eq!((r.rest_speed, r.path_at_rest), (0.0, 0.0), "{r:?}");
    let e = r.source_estimate.expect("an estimate at rest");
    assert!(
        (e.x - 1.0).hypot(e.y + 2.0) <= e.radius && e.radius < 0.01,
        "{e:?}"
    );
}
