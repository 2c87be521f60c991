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
    // σ = 30 counts, d = A/ω, f = 50 Hz. The lock-in bound σ/(H d √(f τ)) at a sixth of
    // 0.05 m (H = 14 575 counts/m², docs/rest.md) needs τ = 2.1 s; seeing the gradient at
    // 1.7 m (twice the start's distance) 25 times above the noise, z = |∇J|² d² f τ/σ², needs
    // more: the lamp's reading N·R/(R + ρ), R = ((h² + r²)/h²)^((m+3)γ/2), differenced there.
    let d = float("speed_amplitude") * float("epsilon") / std::f64::consts::TAU;
    let near = (30.0 / (14_575.0 * 0.05 / 6.0 * d)).powi(2) / 50.0;
    let lamp = &s["objective"];
    let key = |k: &str| lamp[k].as_float().unwrap();
    let (h2, exponent) = (
        key("lamp_height").powi(2),
        0.5 * (key("lambertian_order") + 3.0) * key("photo_gamma"),
    );
    let reading = |r: f64| {
        let resistance = ((h2 + r * r) / h2).powf(exponent);
        4095.0 * resistance / (resistance + key("divider_ratio"))
    };
    let gradient = (reading(1.701) - reading(1.699)) / 0.002;
    let far = 25.0 * (30.0 / (gradient * d)).powi(2) / 50.0;
    let window = float("rest_window");
    assert!(far > 2.0 * near, "{far} vs {near}");
    assert!((window / far - 1.0).abs() < 0.1, "{window} vs {far}");
    assert!(
        text.contains("8/8 converged at 0.850 m, 8/8 at 1.700 m"),
        "{text}"
    );
}

/// The first row after which the robot itself stays within `distance` of Table 1's source (1, −2).
fn time_within(trajectory: &Trajectory, distance: f64) -> Option<f64> {
    let mut inside = None;
    for row in &trajectory.rows {
        let near = (row[X] - 1.0).hypot(row[Y] + 2.0) < distance;
        inside = if near { inside.or(Some(row[TIME])) } else { None };
    }
    inside
}

/// Issue target 1 for Table 1's robot: the tuned bounded design on readings without noise
/// rests within 0.01 m of the quartic's minimum, still (mean speed ≤ 1 % of its dither
/// amplitude, ≤ 0.2 m/min), within twice the time the same design without rest takes to stay
/// within 0.05 m.
#[test]
fn table1_tuned_with_rest_comes_to_rest_within_a_centimetre() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("t1.toml");
    let file = file.to_str().unwrap();
    let output = esc(
        &["tune", "--preset", "table1", "--rest", "auto", "--out", file],
        dir.path(),
    );
    let text = stdout(&output);
    assert!(output.status.success(), "{text}{}", stderr(&output));
    let s: toml::Table = std::fs::read_to_string(file).unwrap().parse().unwrap();
    let float = |key: &str| s["law"][key].as_float().unwrap();
    // No noise to average: τ = T_d = 0.05 m over the drift speed κAπ²/(16ω), ω = 2π/ε.
    let amplitude = float("speed_amplitude");
    let drift = float("phase_gain") * amplitude * std::f64::consts::PI.powi(2)
        / (16.0 * std::f64::consts::TAU / float("epsilon"));
    assert!((float("rest_window") - 0.05 / drift).abs() < 1e-9, "{text}");
    assert_eq!(float("rest_decay"), float("rest_window"));

    let run = |name: &str, rest: &str, until: &str, rows: &str| {
        let out = dir.path().join(name);
        let (rest, until, rows) = (
            format!("law.rest={rest}"),
            format!("sim.t_end={until}"),
            format!("sim.output_interval={rows}"),
        );
        let args = [
            "--scenario",
            file,
            "--set",
            &rest,
            "--set",
            &until,
            "--set",
            &rows,
        ];
        simulate(
            &[&args[..], &["--out", out.to_str().unwrap()]].concat(),
            dir.path(),
        );
        (
            summary(&out.join("summary.json")),
            Trajectory::read(&out.join("trajectory.csv")),
        )
    };
    let (_, path) = run("off", "off", "100", "0.01");
    let within = time_within(&path, 0.05).expect("the design converges");
    // The mean speed is measured on the integrator's grid: rows 10 ms apart see nothing of a
    // 1 ms dither, rows at every control sample see it all.
    let (dithering, _) = run("coarse", "off", "1", "0.01");
    let (_, fine) = run("fine", "off", "1", "0.00001");
    let speed = number(&dithering, "rest_speed");
    let rows_speed = fine.rows.iter().map(|r| r[V].abs()).sum::<f64>() / fine.rows.len() as f64;
    assert!(
        (speed / rows_speed - 1.0).abs() < 0.01,
        "{speed} vs the rows' mean |v| {rows_speed}"
    );
    assert!((number(&dithering, "path_at_rest") - 60.0 * speed).abs() < 1e-9);

    let (resting, _) = run("on", "auto", "100", "0.01");
    assert!(
        number(&resting, "time_to_rest") <= 2.0 * within,
        "{resting}, within 0.05 m from {within} s"
    );
    assert!(number(&resting, "rest_distance") <= 0.01, "{resting}");
    assert!(number(&resting, "rest_speed") <= 0.01 * amplitude, "{resting}");
    assert!(number(&resting, "path_at_rest") <= 0.2, "{resting}");
}
