//! The paper's numbers, reproduced through `esc simulate`.

mod common;

use common::*;
use std::path::Path;

/// The time "within 0.01 m from …" that docs/simulation.md's preset table gives for `preset`
/// (a row such as "`ic-a`, `ic-b`, `ic-c`" lists one time per preset, in order), as printed.
fn documented_time(preset: &str) -> String {
    let docs =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/simulation.md")).unwrap();
    let cells = docs
        .lines()
        .filter(|l| l.starts_with("| `"))
        .map(|l| l.split('|').map(str::trim).collect::<Vec<_>>())
        .find(|cells| cells[1].split(", ").any(|name| name == format!("`{preset}`")))
        .unwrap_or_else(|| panic!("docs/simulation.md has no row for `{preset}`"));
    let index = cells[1]
        .split(", ")
        .position(|name| name == format!("`{preset}`"))
        .unwrap();
    let times = cells[3]
        .split("0.01 m from ")
        .nth(1)
        .and_then(|after| after.split(" s").next())
        .unwrap_or_else(|| panic!("`{preset}`'s row gives no time to 0.01 m: {}", cells[3]));
    let times: Vec<&str> = times.split(", ").collect();
    times[index.min(times.len() - 1)].to_string()
}

/// A run's `time_to_0.01` equals the docs' figure for it to the digits the docs print (half
/// of the last one, and the 0.01 s output grid).
fn assert_documented(preset: &str, summary: &serde_json::Value) {
    let text = documented_time(preset);
    let documented: f64 = text.parse().unwrap();
    let decimals = text.split('.').nth(1).map_or(0, str::len) as i32;
    let tolerance = 0.5 * 10f64.powi(-decimals) + 0.01;
    let measured = number(summary, "time_to_0.01");
    assert!(
        (measured - documented).abs() <= tolerance,
        "{preset}: time_to_0.01 = {measured} s, docs/simulation.md says {documented} s (± {tolerance})"
    );
}

/// Runs a preset into `dir/out` and reads back its trajectory and summary.
fn run_preset(preset: &str, extra: &[&str], dir: &Path) -> (Trajectory, serde_json::Value) {
    let out = dir.join("out");
    let out_arg = out.to_str().unwrap();
    simulate(&[&["--preset", preset, "--out", out_arg], extra].concat(), dir);
    (
        Trajectory::read(&out.join("trajectory.csv")),
        summary(&out.join("summary.json")),
    )
}

#[test]
fn table1_starts_at_the_papers_speed_and_converges_within_20_s() {
    let dir = tempfile::tempdir().unwrap();
    let (csv, summary) = run_preset("table1", &[], dir.path());
    assert_eq!(csv.header, HEADER);
    assert_eq!(
        csv.rows.len(),
        10001,
        "one row per 0.01 s over 100 s, both ends included"
    );
    let first = csv.first();
    assert_eq!((first[TIME], first[X], first[Y]), (0.0, 1.6, -1.4));
    assert!((first[V] - 705.724).abs() <= 1e-3, "v(0) = {}", first[V]);
    assert_eq!(csv.last()[TIME], 100.0);
    let time_to = number(&summary, "time_to_0.01");
    assert!(time_to <= 20.0, "time_to_0.01 = {time_to}");
    assert_documented("table1", &summary);
    assert_eq!(summary["diverged"], false);
    assert_eq!(summary["preset"], "table1");
    assert_eq!(summary["steps"], 10_000_000, "ε/100 = 1e-5 s steps over 100 s");
    assert!(number(&summary, "final_distance") < 0.01);
    for key in ["final_x", "final_y", "max_abs_v", "wall_seconds"] {
        number(&summary, key);
    }
}

#[test]
fn table1_first_order_has_not_converged_at_100_s() {
    let dir = tempfile::tempdir().unwrap();
    let (csv, summary) = run_preset("table1-first-order", &[], dir.path());
    assert_eq!(csv.last()[TIME], 100.0);
    let distance = number(&summary, "final_distance");
    assert!(distance > 0.05, "final_distance = {distance}");
    assert_eq!(summary["law_order"], "first");
}

#[test]
fn table2_starts_at_the_papers_speed() {
    let dir = tempfile::tempdir().unwrap();
    let (csv, _) = run_preset("table2", &["--set", "sim.t_end=1"], dir.path());
    let v0 = csv.first()[V];
    assert!((v0 - 0.2199).abs() <= 1e-4, "v(0) = {v0}");
}

#[test]
fn table3_starts_at_the_papers_speed() {
    let dir = tempfile::tempdir().unwrap();
    let (csv, _) = run_preset("table3", &["--set", "sim.t_end=1"], dir.path());
    let v0 = csv.first()[V];
    assert!((v0 - 5.5382).abs() <= 1e-4, "v(0) = {v0}");
}

/// Every initial condition, noise level and delay of the paper's Table 1 variants converges.
fn converges(preset: &str) {
    let dir = tempfile::tempdir().unwrap();
    let (csv, summary) = run_preset(preset, &[], dir.path());
    let t_end = csv.last()[TIME];
    assert!(t_end >= 40.0, "{preset}: ran to t = {t_end} only");
    assert!(
        summary["time_to_0.01"].is_number(),
        "{preset}: never stayed within 0.01 m of the target: {summary}"
    );
    assert_documented(preset, &summary);
}

#[test]
fn ic_a_converges() {
    converges("ic-a");
}

#[test]
fn ic_b_converges() {
    converges("ic-b");
}

#[test]
fn ic_c_converges() {
    converges("ic-c");
}

#[test]
fn far_ic_converges() {
    converges("far-ic");
}

/// With noise the robot converges to a neighbourhood whose size the noise sets: a draw n held
/// from a dither period's start adds `3 c n · 2ω^(3/4) sin 3ωt` to v, an orbit of its own whose
/// centre lies `2 c n ω^(−1/4)` from the robot's position at phase 0 (1.1–1.6 cm for σ = 0.1–0.14).
/// The rows at whole periods (phase 0) stay within 0.01 m, as the paper reports; the orbit centre
/// stays within that neighbourhood.
fn converges_to_the_noise_orbit(preset: &str, variance: f64) {
    let dir = tempfile::tempdir().unwrap();
    let (csv, summary) = run_preset(preset, &[], dir.path());
    assert!(csv.last()[TIME] >= 40.0, "{preset}: {summary}");
    assert!(
        summary["time_to_0.01_instantaneous"].is_number(),
        "{preset}: the phase-0 rows never stayed within 0.01 m: {summary}"
    );
    let omega = 2.0 * std::f64::consts::PI / 0.001;
    let orbit = 2.0 * 0.5 * variance.sqrt() * omega.powf(-0.25);
    let late: Vec<f64> = csv
        .rows
        .iter()
        .filter(|r| r[TIME] >= 20.0)
        .map(|r| (r[X_AVG] - 1.0).hypot(r[Y_AVG] + 2.0))
        .collect();
    let rms = (late.iter().map(|d| d * d).sum::<f64>() / late.len() as f64).sqrt();
    assert!(
        rms > 0.3 * orbit && rms < 1.5 * orbit,
        "{preset}: rms orbit-centre distance {rms} against the noise orbit {orbit}"
    );
}

#[test]
fn noise_low_converges() {
    converges_to_the_noise_orbit("noise-low", 1e-2);
}

#[test]
fn noise_medium_converges() {
    converges_to_the_noise_orbit("noise-medium", 1.5e-2);
}

#[test]
fn noise_high_converges() {
    converges_to_the_noise_orbit("noise-high", 2e-2);
}

#[test]
fn delay_0_05_converges() {
    converges("delay-0.05");
}

#[test]
fn delay_0_1_converges() {
    converges("delay-0.1");
}

#[test]
fn delay_0_2_converges() {
    converges("delay-0.2");
}

#[test]
fn a_diverging_run_is_a_result_with_finite_rows() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let output = simulate(
        &[
            "--preset",
            "table1",
            "--set",
            "measurement.delay=0.0005",
            "--out",
            out.to_str().unwrap(),
        ],
        dir.path(),
    );
    let summary = summary(&out.join("summary.json"));
    assert_eq!(summary["diverged"], true, "{summary}");
    assert!(summary["time_to_0.01"].is_null());
    // Trajectory::read checks every field is a finite number.
    let csv = Trajectory::read(&out.join("trajectory.csv"));
    assert!(csv.last()[TIME] < 100.0, "a diverged run stops early");
    assert!(
        stdout(&output).contains("diverged at t = "),
        "{}",
        stdout(&output)
    );
    assert!(out.join("trajectory.svg").exists());
}

#[test]
fn compare_runs_both_laws_and_the_third_order_ends_closer() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("cmp");
    simulate(
        &[
            "--preset",
            "table1",
            "--set",
            "sim.t_end=20",
            "--compare",
            "--out",
            out.to_str().unwrap(),
        ],
        dir.path(),
    );
    let distance = |law: &str| {
        let s = summary(&out.join(law).join("summary.json"));
        assert_eq!(s["law_order"], law);
        let csv = Trajectory::read(&out.join(law).join("trajectory.csv"));
        assert_eq!(csv.rows.len(), 2001, "{law}");
        assert_eq!(csv.last()[TIME], 20.0, "{law}");
        number(&s, "final_distance")
    };
    let (third, first) = (distance("third"), distance("first"));
    assert!(third < first, "third order {third} m, first order {first} m");
    assert!(
        third < 0.01 && first > 0.05,
        "third order {third} m, first order {first} m"
    );
    // The top level holds the scenario's own law (table1: third order).
    let own = summary(&out.join("summary.json"));
    assert_eq!(own["law_order"], "third");
    assert_eq!(number(&own, "final_distance"), third);
    assert_eq!(Trajectory::read(&out.join("trajectory.csv")).rows.len(), 2001);
    let svg = std::fs::read_to_string(out.join("trajectory.svg")).unwrap();
    assert!(svg.contains("third-order") && svg.contains("first-order"));
}

#[test]
fn the_plot_is_a_real_svg() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    simulate(
        &["--set", "sim.t_end=10", "--out", out.to_str().unwrap()],
        dir.path(),
    );
    let svg = std::fs::read_to_string(out.join("trajectory.svg")).unwrap();
    assert!(svg.len() > 5_000, "only {} bytes", svg.len());
    assert!(svg.contains("<svg"));
    for label in ["t [s]", "x [m]", "y [m]", "table1"] {
        assert!(svg.contains(label), "no `{label}` in the SVG");
    }
}

#[test]
fn the_burger_light_presets_reach_the_source_when_the_docs_say() {
    for preset in ["burger-light-flat", "burger-light-gaussian"] {
        let dir = tempfile::tempdir().unwrap();
        let (_, summary) = run_preset(preset, &[], dir.path());
        assert_documented(preset, &summary);
    }
}
