//! The bounded normalised law against the targets of "Beyond the paper": field shape, basin,
//! and a Burger with a jittered odometry delay. Times are of the orbit centre.

use esc_core::{preset, run, Scenario};

/// The shape design: A = 1 m/s, ε = 0.628 ms, κ = 0.3ω, T_g = 0.3 s, G_min = 3.9e-5, Ω = 5,
/// sampled at 100 samples per dither period.
const SHAPE: &[&str] = &[
    "law.order=bounded",
    "law.epsilon=0.000628",
    "law.speed_amplitude=1",
    "law.phase_gain=3001.6",
    "law.gradient_time=0.3",
    "law.gradient_floor=3.9e-5",
    "law.omega=5",
    "control.mode=sampled",
    "control.rate_hz=159235.67",
    "sim.step=6.28e-6",
];

/// The unit Gaussian dip 1 − exp(−r²/(2σ²)), σ = 0.5 m, around the table1 target.
const GAUSSIAN: &[&str] = &[
    "objective.kind=light",
    "objective.ambient=1",
    "objective.peak=1",
    "objective.profile=gaussian",
    "objective.xd=1",
    "objective.yd=-2",
];

fn scenario(name: &str, sets: &[&[&str]]) -> Scenario {
    let set: Vec<&str> = sets.concat();
    preset(name).unwrap().with_assignments(&set).unwrap()
}

/// The time after which the orbit centre stays within `tolerance` of the target (None: it
/// never settles, or the run diverged).
fn settled_within(s: &Scenario, tolerance: f64) -> Option<f64> {
    let (xd, yd) = (s.objective.xd, s.objective.yd);
    let mut since = None;
    let summary = run(s, |row| {
        if (row.x_avg - xd).hypot(row.y_avg - yd) < tolerance {
            since.get_or_insert(row.time);
        } else {
            since = None;
        }
    })
    .unwrap();
    since.filter(|_| !summary.diverged)
}

fn start_at(radius: f64, angle_deg: f64) -> [String; 2] {
    let a = angle_deg.to_radians();
    [
        format!("robot.x0={}", 1.0 + radius * a.cos()),
        format!("robot.y0={}", -2.0 + radius * a.sin()),
    ]
}

#[test]
fn one_design_converges_on_quartic_quadratic_and_gaussian_fields() {
    let inside = start_at(0.42, 45.0);
    let inside: Vec<&str> = inside.iter().map(String::as_str).collect();
    let cases: [(&str, Vec<&str>, f64); 4] = [
        ("quartic", vec!["sim.t_end=20"], 1.2 * 7.8),
        (
            "quadratic",
            vec!["sim.t_end=25", "objective.kind=quadratic"],
            15.0,
        ),
        (
            "gaussian from 0.42 m",
            [&["sim.t_end=25"], GAUSSIAN, &inside[..]].concat(),
            15.0,
        ),
        (
            "gaussian from 0.85 m",
            [&["sim.t_end=70"], GAUSSIAN].concat(),
            60.0,
        ),
    ];
    for (name, set, limit) in cases {
        let s = scenario("table1", &[SHAPE, &set]);
        let t = settled_within(&s, 0.01);
        assert!(
            t.is_some_and(|t| t <= limit),
            "{name}: time to 0.01 m {t:?} > {limit} s"
        );
        // The paper's law on the same field and start: only the quartic converges.
        let paper: Vec<&str> = set.iter().copied().filter(|k| !k.starts_with("sim.")).collect();
        let baseline = scenario("table1", &[&["sim.t_end=25"], &paper]);
        let t_paper = settled_within(&baseline, 0.01);
        assert_eq!(
            t_paper.is_some(),
            name == "quartic",
            "{name}: paper law {t_paper:?}"
        );
    }
}

#[test]
fn the_basin_holds_at_three_radii_and_four_headings() {
    let mut jobs = Vec::new();
    for radius in [1.6, 2.4, 3.2] {
        for heading in [0.0f64, 90.0, 180.0, 270.0] {
            for k in 0..16 {
                jobs.push((radius, heading, 22.5 * f64::from(k)));
            }
        }
    }
    let results: Vec<(f64, f64, Option<f64>)> = std::thread::scope(|scope| {
        let chunks: Vec<_> = jobs
            .chunks(jobs.len().div_ceil(2))
            .map(|chunk| {
                scope.spawn(move || {
                    chunk
                        .iter()
                        .map(|&(radius, heading, angle)| {
                            let start = start_at(radius, angle);
                            let theta = format!("robot.theta0={}", heading.to_radians());
                            let s = scenario(
                                "table1",
                                &[SHAPE, &["sim.t_end=40", &start[0], &start[1], &theta]],
                            );
                            (radius, heading, settled_within(&s, 0.01))
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        chunks.into_iter().flat_map(|c| c.join().unwrap()).collect()
    });
    for radius in [1.6, 2.4, 3.2] {
        for heading in [0.0, 90.0, 180.0, 270.0] {
            let reached = results
                .iter()
                .filter(|r| r.0 == radius && r.1 == heading && r.2.is_some_and(|t| t <= 40.0))
                .count();
            assert!(
                reached >= 15,
                "radius {radius} m, heading {heading}°: {reached}/16"
            );
        }
    }
}

/// Burger limits, error-feedback commands at 50 Hz, odometry at 50 Hz aged U(5, 25) ms, from
/// 0.85 m: within 0.05 m in 300 s, for 99 of 100 seeds at each of the paper's noise levels.
#[test]
fn a_burger_with_jittered_odometry_reaches_both_lights() {
    for name in ["burger-light-flat", "burger-light-gaussian"] {
        let base = preset(name).unwrap();
        let quiet = settled_within(&base, 0.05);
        assert!(quiet.is_some_and(|t| t <= 60.0), "{name}: {quiet:?}");
        for variance in [1e-2, 1.5e-2, 2e-2] {
            let reached = (1..=100u64)
                .filter(|&seed| {
                    let mut s = base.clone();
                    s.measurement.noise_variance = variance;
                    s.measurement.seed = seed;
                    settled_within(&s, 0.05).is_some_and(|t| t <= 300.0)
                })
                .count();
            assert!(reached >= 99, "{name}, variance {variance}: {reached}/100");
        }
    }
}

/// The same robot with the paper's law at Table 4's gains (third order, HPF e = 6): the
/// baseline the new law beats, at least threefold, on both lights.
#[test]
fn the_bounded_law_reaches_the_lights_far_sooner_than_the_papers_law() {
    for name in ["burger-light-flat", "burger-light-gaussian"] {
        let bounded = preset(name).unwrap();
        let mut paper = bounded.clone();
        let tuned = preset("table4-light").unwrap();
        paper.law = tuned.law;
        paper.filter = tuned.filter;
        let t_new = settled_within(&bounded, 0.05).expect("the bounded law settles");
        let t_paper = settled_within(&paper, 0.05).unwrap_or(f64::INFINITY);
        assert!(
            3.0 * t_new < t_paper,
            "{name}: bounded {t_new} s, paper {t_paper} s"
        );
    }
}
