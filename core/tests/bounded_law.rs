//! The bounded normalised law against the targets of "Beyond the paper": field shape, basin,
//! and a Burger with a jittered odometry delay. Times are of the orbit centre.

use esc_core::law::Order;
use esc_core::tuning::{tune, TuneRequest};
use esc_core::{preset, run, Scenario};

/// The design `esc tune --law bounded` proposes for Table 1's robot with no delay: A = 1 m/s,
/// ε = 1 ms, κ = 0.3ω, T_g = 0.3 s, increments clipped at 4 G Δt, Ω = 5, sampled at 100 samples
/// a dither period. Nothing in it depends on the field.
fn tuned(delay: f64, delay_uncertainty: f64) -> Scenario {
    let request = TuneRequest {
        delay,
        convergence_time: 20.0,
        epsilon_min: 0.001,
        delay_uncertainty,
        law: Some(Order::Bounded),
        rest: None,
    };
    tune(&preset("table1").unwrap(), &request).unwrap().scenario
}

fn with(s: &Scenario, set: &[&str]) -> Scenario {
    s.with_assignments(set).unwrap()
}

/// `f` over `jobs` on two threads, in order.
fn parallel_map<T: Sync, R: Send>(jobs: &[T], f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    std::thread::scope(|scope| {
        let f = &f;
        let handles: Vec<_> = jobs
            .chunks(jobs.len().div_ceil(2).max(1))
            .map(|chunk| scope.spawn(move || chunk.iter().map(f).collect::<Vec<_>>()))
            .collect();
        handles.into_iter().flat_map(|h| h.join().unwrap()).collect()
    })
}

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

/// Target 1's fields and starts, each with the time it must reach 0.01 m by.
fn shape_cases() -> Vec<(&'static str, Vec<String>, f64)> {
    let owned = |set: &[&str]| set.iter().map(|k| k.to_string()).collect::<Vec<_>>();
    let inside = start_at(0.42, 45.0);
    vec![
        ("quartic", vec![], 1.2 * 7.8),
        ("quadratic", owned(&["objective.kind=quadratic"]), 15.0),
        (
            "gaussian from 0.42 m",
            [owned(GAUSSIAN), inside.to_vec()].concat(),
            15.0,
        ),
        ("gaussian from 0.85 m", owned(GAUSSIAN), 60.0),
    ]
}

#[test]
fn one_tuned_design_converges_on_quartic_quadratic_and_gaussian_fields() {
    let design = tuned(0.0, 0.0);
    for (name, set, limit) in shape_cases() {
        let set: Vec<&str> = set.iter().map(String::as_str).collect();
        let s = with(&with(&design, &set), &["sim.t_end=70"]);
        let t = settled_within(&s, 0.01);
        assert!(
            t.is_some_and(|t| t <= limit),
            "{name}: time to 0.01 m {t:?} > {limit} s"
        );
        // The paper's law on the same field and start: only the quartic converges.
        let baseline = scenario("table1", &[&["sim.t_end=25"], &set]);
        let t_paper = settled_within(&baseline, 0.01);
        assert_eq!(
            t_paper.is_some(),
            name == "quartic",
            "{name}: paper law {t_paper:?}"
        );
    }
}

/// Target 5 for target 1: at the paper's three noise levels (variance 1e-2, 1.5e-2, 2e-2 on J,
/// held 0.01 s), every field and start within 0.01 m by its time, and still there a little
/// later, for 99 of 100 seeds.
#[test]
fn the_shape_targets_hold_at_the_papers_noise_levels() {
    let design = tuned(0.0, 0.0);
    let cases = shape_cases();
    let mut jobs = Vec::new();
    for variance in [1e-2, 1.5e-2, 2e-2] {
        for seed in 1..=100u64 {
            for case in 0..cases.len() {
                jobs.push((variance, seed, case));
            }
        }
    }
    let met = parallel_map(&jobs, |&(variance, seed, case)| {
        let (_, set, limit) = &cases[case];
        let set: Vec<&str> = set.iter().map(String::as_str).collect();
        let mut s = with(&design, &set);
        s.measurement.noise_variance = variance;
        s.measurement.noise_sample_time = 0.01;
        s.measurement.seed = seed;
        s.sim.t_end = limit.min(10.0) + 2.0;
        settled_within(&s, 0.01).is_some_and(|t| t <= *limit)
    });
    for variance in [1e-2, 1.5e-2, 2e-2] {
        for (case, (name, _, _)) in cases.iter().enumerate() {
            let reached = jobs
                .iter()
                .zip(&met)
                .filter(|((v, _, c), ok)| *v == variance && *c == case && **ok)
                .count();
            assert!(reached >= 99, "{name}, variance {variance}: {reached}/100");
        }
    }
}

#[test]
fn the_basin_holds_at_three_radii_and_four_headings() {
    let design = tuned(0.0, 0.0);
    let mut jobs = Vec::new();
    for radius in [1.6, 2.4, 3.2] {
        for heading in [0.0f64, 90.0, 180.0, 270.0] {
            for k in 0..16 {
                jobs.push((radius, heading, 22.5 * f64::from(k)));
            }
        }
    }
    let times = parallel_map(&jobs, |&(radius, heading, angle)| {
        let start = start_at(radius, angle);
        let theta = format!("robot.theta0={}", heading.to_radians());
        settled_within(
            &with(&design, &["sim.t_end=30", &start[0], &start[1], &theta]),
            0.01,
        )
    });
    for radius in [1.6, 2.4, 3.2] {
        for heading in [0.0, 90.0, 180.0, 270.0] {
            let reached = jobs
                .iter()
                .zip(&times)
                .filter(|((r, h, _), t)| *r == radius && *h == heading && t.is_some_and(|t| t <= 60.0))
                .count();
            assert!(
                reached >= 15,
                "radius {radius} m, heading {heading}°: {reached}/16"
            );
        }
    }
}

/// Target 3: `esc tune --delay τ --delay-uncertainty 0.2` converges for 100 true delays drawn
/// uniformly from [0.8τ, 1.2τ], at each of four delays up to 2.5 dither periods of Table 1's law.
#[test]
fn tuned_designs_hold_over_a_twenty_percent_delay_uncertainty() {
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut uniform = move || {
        // splitmix64
        state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    for tau in [0.0005, 0.0213, 0.0777, 0.2] {
        let design = tuned(tau, 0.2);
        let delays: Vec<f64> = (0..100).map(|_| tau * (0.8 + 0.4 * uniform())).collect();
        let settled = parallel_map(&delays, |&delay| {
            let mut s = design.clone();
            s.measurement.delay = delay;
            settled_within(&s, 0.01)
        });
        for (delay, t) in delays.iter().zip(&settled) {
            assert!(
                t.is_some(),
                "τ = {tau}: true delay {delay} does not converge in {} s",
                design.sim.t_end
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
