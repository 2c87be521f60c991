//! A transport delay of half a dither period reverses the averaged drift; evaluating the
//! feedback harmonic τ earlier restores it (SPEC §1, "Measurement delay").

use esc_core::{preset, run};

fn outcome(set: &[&str]) -> (bool, Option<f64>) {
    let s = preset("table1").unwrap().with_assignments(set).unwrap();
    let summary = run(&s, |_| {}).unwrap();
    (summary.diverged, summary.time_to_tolerance)
}

#[test]
fn half_period_delay_diverges_without_compensation_and_converges_with_it() {
    let (diverged, _) = outcome(&["measurement.delay=0.0005", "sim.t_end=40"]);
    assert!(diverged);
    let (diverged, time) = outcome(&[
        "measurement.delay=0.0005",
        "law.delay_compensation=0.0005",
        "sim.t_end=40",
    ]);
    assert!(!diverged && time.is_some_and(|t| t < 20.0), "{time:?}");
}

#[test]
fn whole_period_delays_need_no_compensation() {
    for tau in ["0.001", "0.037"] {
        let (diverged, time) = outcome(&[&format!("measurement.delay={tau}"), "sim.t_end=40"]);
        assert!(!diverged && time.is_some(), "τ = {tau}");
    }
}
