//! How the scenario is put together, and what bad input gets.

mod common;

use common::*;
use esc_core::scenario::presets::PRESETS;
use esc_core::{preset, Scenario};
use std::path::Path;
use std::process::Output;

fn fails(output: &Output) -> String {
    let err = stderr(output);
    assert!(!output.status.success(), "expected a failure, stderr: {err}");
    assert!(!err.contains("panicked"), "{err}");
    err
}

#[test]
fn an_unknown_key_in_a_file_is_named() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("bad.toml"), "[law]\nfoo = 3\n").unwrap();
    let err = fails(&esc(&["simulate", "--scenario", "bad.toml"], dir.path()));
    assert!(err.contains("law.foo"), "{err}");
    assert!(err.contains("bad.toml"), "{err}");
}

#[test]
fn a_bad_value_is_named_with_its_key() {
    let dir = tempfile::tempdir().unwrap();
    let err = fails(&esc(&["simulate", "--set", "law.epsilon=-1"], dir.path()));
    assert!(err.contains("law.epsilon") && err.contains("-1"), "{err}");
    let err = fails(&esc(&["simulate", "--set", "law.epsilon"], dir.path()));
    assert!(err.contains("law.epsilon"), "{err}");
    assert!(
        !dir.path().join("runs").exists(),
        "nothing is written for a bad scenario"
    );
}

#[test]
fn an_unknown_preset_points_to_the_list() {
    let dir = tempfile::tempdir().unwrap();
    let err = fails(&esc(&["simulate", "--preset", "nope"], dir.path()));
    assert!(err.contains("nope") && err.contains("esc presets"), "{err}");
    let err = fails(&esc(&["scenario", "nope"], dir.path()));
    assert!(err.contains("esc presets"), "{err}");
}

#[test]
fn a_missing_file_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let err = fails(&esc(
        &["simulate", "--scenario", "no/such/scenario.toml"],
        dir.path(),
    ));
    assert!(err.contains("no/such/scenario.toml"), "{err}");
}

#[test]
fn presets_lists_all_twenty_one() {
    let dir = tempfile::tempdir().unwrap();
    let output = esc(&["presets"], dir.path());
    assert!(output.status.success());
    let names: Vec<String> = stdout(&output)
        .lines()
        .map(|line| line.split_whitespace().next().unwrap().to_string())
        .collect();
    assert_eq!(names.len(), 21, "{names:?}");
    for name in [
        "table1",
        "table1-first-order",
        "table2",
        "table2-burger",
        "table2-first-order",
        "table3",
        "table4-light",
        "burger-light-flat",
        "burger-light-gaussian",
        "burger-lamp",
        "burger-lamp-noisy",
        "ic-a",
        "ic-b",
        "ic-c",
        "far-ic",
        "noise-low",
        "noise-medium",
        "noise-high",
        "delay-0.05",
        "delay-0.1",
        "delay-0.2",
    ] {
        assert!(names.iter().any(|n| n == name), "{name} not listed");
    }
}

fn printed_scenario(name: &str, dir: &Path) -> String {
    let output = esc(&["scenario", name], dir);
    assert!(output.status.success(), "{}", stderr(&output));
    stdout(&output)
}

#[test]
fn printed_scenarios_parse_back_to_their_presets() {
    let dir = tempfile::tempdir().unwrap();
    let text = printed_scenario("table2", dir.path());
    assert!(text.starts_with('#'));
    assert!(text.contains("esc simulate --scenario"));
    assert!(text.contains("sim.step"));
    assert_eq!(Scenario::from_toml(&text).unwrap(), preset("table2").unwrap());
    for (name, _) in PRESETS {
        let text = printed_scenario(name, dir.path());
        assert_eq!(
            Scenario::from_toml(&text).unwrap(),
            preset(name).unwrap(),
            "{name}"
        );
    }
}

#[test]
fn file_keys_override_the_preset_and_set_overrides_both() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("short.toml"),
        "[sim]\nt_end = 2\noutput_interval = 0.5\n",
    )
    .unwrap();
    simulate(
        &["--preset", "table3", "--scenario", "short.toml", "--out", "a"],
        dir.path(),
    );
    let csv = Trajectory::read(&dir.path().join("a/trajectory.csv"));
    let times: Vec<f64> = csv.rows.iter().map(|r| r[TIME]).collect();
    assert_eq!(times, [0.0, 0.5, 1.0, 1.5, 2.0]);
    assert!((csv.first()[V] - 5.5382).abs() <= 1e-4, "table3's law is kept");
    let s = summary(&dir.path().join("a/summary.json"));
    assert_eq!(s["preset"], "table3");

    simulate(
        &[
            "--preset",
            "table3",
            "--scenario",
            "short.toml",
            "--set",
            "sim.t_end=1",
            "--set",
            "sim.t_end=0.75",
            "--out",
            "b",
        ],
        dir.path(),
    );
    let csv = Trajectory::read(&dir.path().join("b/trajectory.csv"));
    let times: Vec<f64> = csv.rows.iter().map(|r| r[TIME]).collect();
    assert_eq!(
        times,
        [0.0, 0.5, 0.75],
        "the last --set wins; t_end off the grid adds a row"
    );
}

#[test]
fn the_default_directory_is_named_after_the_preset_or_the_file() {
    let dir = tempfile::tempdir().unwrap();
    simulate(&["--set", "sim.t_end=0.1"], dir.path());
    let s = summary(&dir.path().join("runs/table1/summary.json"));
    assert_eq!(s["preset"], "table1");

    std::fs::write(dir.path().join("my-run.toml"), "[sim]\nt_end = 0.1\n").unwrap();
    simulate(&["--scenario", "my-run.toml"], dir.path());
    let s = summary(&dir.path().join("runs/my-run/summary.json"));
    assert_eq!(s["preset"], "my-run");
    assert_eq!(s["scenario"], "my-run.toml");
    // The written scenario repeats the run.
    let written = std::fs::read_to_string(dir.path().join("runs/my-run/scenario.toml")).unwrap();
    let mut expected = preset("table1").unwrap();
    expected.sim.t_end = 0.1;
    assert_eq!(Scenario::from_toml(&written).unwrap(), expected);
}
