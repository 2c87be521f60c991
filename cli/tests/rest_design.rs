//! `esc tune --rest auto`: rest settings from the noise the robot measures standing still.

mod common;
use common::*;

#[test]
fn tune_proposes_the_rest_window_from_the_noise_and_the_lamp_rests() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("lamp.toml");
    let args = [
        "tune",
        "--preset",
        "burger-lamp-noisy",
        "--rest",
        "auto",
        "--stand",
        "60",
    ];
    let output = esc(
        &[&args[..], &["--out", file.to_str().unwrap()]].concat(),
        dir.path(),
    );
    let text = stdout(&output);
    assert!(output.status.success(), "{text}{}", stderr(&output));
    assert!(
        text.contains("stood still 60 s at the start (3000 readings)"),
        "{text}"
    );
    let s: toml::Table = std::fs::read_to_string(&file).unwrap().parse().unwrap();
    let float = |key: &str| s["law"][key].as_float().unwrap();
    assert_eq!(s["law"]["rest"].as_str(), Some("auto"));
    // The lock-in bound σ/(H d √(f τ)) at a sixth of 0.05 m: σ = 30 counts, H = 14 575
    // counts/m² (docs/rest.md), d = A/ω, f = 50 Hz.
    let d = float("speed_amplitude") * float("epsilon") / std::f64::consts::TAU;
    let expected = (30.0 / (14_575.0 * 0.05 / 6.0 * d)).powi(2) / 50.0;
    let window = float("rest_window");
    assert!((window / expected - 1.0).abs() < 0.1, "{window} vs {expected}");
    assert!(text.contains("8/8 converged at 0.850 m"), "{text}");
}

#[test]
fn tune_refuses_rest_on_readings_without_noise() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("g.toml");
    let args = [
        "tune",
        "--preset",
        "burger-light-gaussian",
        "--rest",
        "auto",
        "--out",
        out.to_str().unwrap(),
    ];
    let output = esc(&args, dir.path());
    assert!(!output.status.success());
    assert!(stderr(&output).contains("read no noise"), "{}", stderr(&output));
}
