//! Table 2's a, ε, Ω, e on a TurtleBot3 Burger (0.22 m/s, 2.84 rad/s, commands truncated to
//! 0.01): the J-term near the target is far below 0.01 m/s, so truncating the commands loses
//! it, and error feedback (each sample sends the nearest multiple of 0.01 to the command plus
//! what earlier samples left unsent) passes it on average.

use esc_core::{preset, run};

fn final_distance(set: &[&str]) -> f64 {
    let burger = [
        "robot.v_quantum=0.01",
        "robot.omega_quantum=0.01",
        "sim.t_end=900",
    ];
    let s = preset("table2")
        .unwrap()
        .with_assignments(&[&burger[..], set].concat())
        .unwrap();
    let summary = run(&s, |_| {}).unwrap();
    assert!(!summary.diverged, "{set:?}");
    summary.final_distance
}

#[test]
fn error_feedback_reaches_5_cm_where_truncation_stalls() {
    let tuned = ["control.rate_hz=200", "sim.step=0.005", "law.c=55"];
    let truncated = final_distance(&tuned);
    let fed_back = final_distance(&[&tuned[..], &["control.quantisation=error-feedback"]].concat());
    assert!(truncated > 0.07, "truncation: {truncated}");
    assert!(fed_back < 0.05, "error feedback: {fed_back}");
    // Without quanta at all the loop ends where error feedback puts it.
    let s = preset("table2")
        .unwrap()
        .with_assignments(&[
            "sim.t_end=900",
            "control.rate_hz=200",
            "sim.step=0.005",
            "law.c=55",
        ])
        .unwrap();
    let exact = run(&s, |_| {}).unwrap().final_distance;
    assert!((exact - fed_back).abs() < 0.01, "{exact} vs {fed_back}");
}

#[test]
fn the_burger_preset_is_the_tuned_design() {
    let tuned = preset("table2-burger").unwrap();
    let by_hand = preset("table2")
        .unwrap()
        .with_assignments(&[
            "robot.v_quantum=0.01",
            "robot.omega_quantum=0.01",
            "sim.t_end=900",
            "control.rate_hz=200",
            "sim.step=0.005",
            "law.c=55",
            "control.quantisation=error-feedback",
        ])
        .unwrap();
    assert_eq!(tuned, by_hand);
    let d = run(&tuned, |_| {}).unwrap().final_distance;
    assert!(d < 0.05, "{d}");
}

#[test]
fn the_papers_gain_stalls_a_decimetre_out() {
    // Table 2's c = 10 at 100 Hz under truncation: about 0.19 m from (1, -2) after 900 s.
    let d = final_distance(&[]);
    assert!((0.15..0.25).contains(&d), "{d}");
}
