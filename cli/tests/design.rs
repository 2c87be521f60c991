//! `esc check`, `esc tune` and `esc sweep` against the paper's numbers and independent formulas.

mod common;

use common::*;
use std::f64::consts::PI;
use std::path::Path;

fn check_json(args: &[&str], dir: &Path) -> (bool, serde_json::Value) {
    let output = esc(&[&["check", "--json"], args].concat(), dir);
    let report =
        serde_json::from_str(&stdout(&output)).unwrap_or_else(|e| panic!("{e}: {}", stdout(&output)));
    (output.status.success(), report)
}

fn condition<'a>(report: &'a serde_json::Value, name: &str) -> &'a serde_json::Value {
    report["conditions"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == name)
        .unwrap_or_else(|| panic!("no condition {name} in {report}"))
}

#[test]
fn check_table1_passes_theorem1_with_bound_c_over_3() {
    let dir = tempfile::tempdir().unwrap();
    let (ok, report) = check_json(&["--preset", "table1"], dir.path());
    assert!(ok, "{report}");
    let t = condition(&report, "theorem1");
    assert_eq!(t["status"], "pass");
    // c1 = c2 = 24 c a³ = 24 · 0.5 · 0.125 = 1.5; for c1 = c2 the bound is c1/3 = 0.5.
    assert_eq!(t["values"]["c1"].as_f64(), Some(1.5));
    assert_eq!(t["values"]["c2"].as_f64(), Some(1.5));
    assert!((t["values"]["omega_bound"].as_f64().unwrap() - 0.5).abs() < 1e-12);
    let text = stdout(&esc(&["check", "--preset", "table1"], dir.path()));
    assert!(text.contains("c1 = 1.5") && text.contains("> 0.5"), "{text}");
}

#[test]
fn check_table2_warns_that_the_j_term_saturates_burger() {
    let dir = tempfile::tempdir().unwrap();
    let (ok, report) = check_json(&["--preset", "table2"], dir.path());
    assert!(ok, "a warning is not a failure: {report}");
    assert_eq!(report["status"], "warn");
    let f = condition(&report, "feedback_speed");
    assert_eq!(f["status"], "warn");
    let expected = 3.0 * 10.0 * 0.2592 * 2.0 * (2.0 * PI / 0.2992).powf(0.75);
    assert!((f["values"]["amplitude"].as_f64().unwrap() - expected).abs() < 1e-6 * expected);
    assert_eq!(f["values"]["v_max"].as_f64(), Some(0.22));
    // The paper's dither: 2 (2π/ε)^(3/4) a = 0.2199 m/s, inside Burger's 0.22.
    let d = condition(&report, "dither_speed");
    assert_eq!(d["status"], "pass");
    assert!((d["values"]["amplitude"].as_f64().unwrap() - 0.2199).abs() < 1e-4);
}

#[test]
fn check_fails_with_non_zero_exit_on_a_half_period_delay_and_a_slow_control_rate() {
    let dir = tempfile::tempdir().unwrap();
    let (ok, report) = check_json(
        &["--preset", "table1", "--set", "measurement.delay=0.0005"],
        dir.path(),
    );
    assert!(!ok);
    assert_eq!(condition(&report, "delay")["status"], "fail");
    // Table 2 at 20 Hz: 0.2992/3 s × 20 Hz ≈ 2 samples per period of 3ω, at Nyquist.
    let (ok, report) = check_json(&["--preset", "table2", "--set", "control.rate_hz=20"], dir.path());
    assert!(!ok);
    assert_eq!(condition(&report, "sampling")["status"], "fail");
    // Theorem 1 for c1 = c2 = 1.5 needs Ω > 0.5.
    let (ok, report) = check_json(&["--preset", "table1", "--set", "law.omega=0.4"], dir.path());
    assert!(!ok);
    assert_eq!(condition(&report, "theorem1")["status"], "fail");
}

/// Tunes table1 for a delay, then runs the written scenario through `esc simulate`.
#[test]
fn check_judges_a_co_simulation_masters_step() {
    let dir = tempfile::tempdir().unwrap();
    let (ok, report) = check_json(&["--preset", "table1", "--master-step", "1e-4"], dir.path());
    assert!(!ok);
    let c = condition(&report, "composed_loop");
    assert_eq!(c["status"], "fail");
    assert_eq!(c["values"]["added_delay"], 2e-4);
    let (ok, report) = check_json(&["--preset", "table1", "--master-step", "2e-5"], dir.path());
    assert!(ok);
    assert_eq!(condition(&report, "composed_loop")["status"], "pass");
    let refused = esc(&["check", "--preset", "table1", "--master-step=0"], dir.path());
    assert!(!refused.status.success());
    assert!(String::from_utf8_lossy(&refused.stderr).contains("`0` is not a positive"));
}

fn tuned_run(delay: f64, dir: &Path) -> serde_json::Value {
    let file = dir.join(format!("tuned-{delay}.toml"));
    let delay_text = delay.to_string();
    let output = esc(
        &[
            "tune",
            "--preset",
            "table1",
            "--law",
            "third",
            "--delay",
            &delay_text,
            "--out",
            file.to_str().unwrap(),
        ],
        dir,
    );
    assert!(
        output.status.success(),
        "tune τ = {delay}: {}{}",
        stdout(&output),
        stderr(&output)
    );
    assert!(stdout(&output).contains("time_to_0.01 = "), "{}", stdout(&output));
    simulate_file(&file, dir, &format!("run-{delay}"))
}

/// `esc simulate --scenario file` into `dir/name`, and its summary.
fn simulate_file(file: &Path, dir: &Path, name: &str) -> serde_json::Value {
    let out = dir.join(name);
    simulate(
        &[
            "--scenario",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        dir,
    );
    summary(&out.join("summary.json"))
}

#[test]
fn tuned_design_converges_where_the_plain_design_diverges() {
    let dir = tempfile::tempdir().unwrap();
    let plain = dir.path().join("plain");
    simulate(
        &[
            "--preset",
            "table1",
            "--set",
            "measurement.delay=0.0005",
            "--set",
            "sim.t_end=40",
            "--out",
            plain.to_str().unwrap(),
        ],
        dir.path(),
    );
    let plain = summary(&plain.join("summary.json"));
    assert_eq!(plain["diverged"], true);
    let tuned = tuned_run(0.0005, dir.path());
    assert_eq!(tuned["diverged"], false);
    assert!(tuned["time_to_0.01"].is_number(), "{tuned}");
}

#[test]
fn tuned_designs_converge_for_three_other_delays() {
    // 0.37 ms (< ε/2: ε = 6τ), 13.7 ms (not a multiple of ε/2), 0.1234 s (a long delay).
    let dir = tempfile::tempdir().unwrap();
    for delay in [0.00037, 0.0137, 0.1234] {
        let s = tuned_run(delay, dir.path());
        assert_eq!(s["diverged"], false, "τ = {delay}: {s}");
        let t = s["time_to_0.01"]
            .as_f64()
            .unwrap_or_else(|| panic!("τ = {delay}: {s}"));
        assert!(t < 40.0, "τ = {delay}: {t}");
    }
}

#[test]
fn tuned_sampled_design_compensates_the_hold_and_closes_in() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("sampled.toml");
    let output = esc(
        &[
            "tune",
            "--preset",
            "table1",
            "--law",
            "third",
            "--rate-hz",
            "10000",
            "--delay",
            "0.0021",
            "--no-verify",
            "--out",
            file.to_str().unwrap(),
        ],
        dir.path(),
    );
    assert!(output.status.success(), "{}{}", stdout(&output), stderr(&output));
    let text = std::fs::read_to_string(&file).unwrap();
    let s: toml::Table = text.parse().unwrap();
    // τ_eff = τ + T/2 = 0.0021 + 0.00005; ε = 2 τ_eff ≥ 30 / 10 kHz.
    let tau_c = s["law"]["delay_compensation"].as_float().unwrap();
    assert!((tau_c - 0.00215).abs() < 1e-12, "{tau_c}");
    assert!((s["law"]["epsilon"].as_float().unwrap() - 0.0043).abs() < 1e-12);
    assert_eq!(s["control"]["mode"].as_str(), Some("sampled"));
    let summary = simulate_file(&file, dir.path(), "run");
    assert_eq!(summary["diverged"], false);
    assert!(number(&summary, "final_distance") < 0.02, "{summary}");
}

/// `esc tune --delay τ --delay-uncertainty 0.2` designs the bounded law from the rules in the
/// README (ω τ_eff · 1.2 = 0.72 rad, Ω = ω/20, A = 0.2 Ω, κ = 0.3ω) and verifies it at 0.8τ, τ
/// and 1.2τ; asked for the third-order law with an uncertainty it says why not.
#[test]
fn tune_designs_the_bounded_law_for_an_uncertain_delay() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("uncertain.toml");
    let args = [
        "tune",
        "--preset",
        "table1",
        "--delay",
        "0.0213",
        "--delay-uncertainty",
        "0.2",
        "--out",
        file.to_str().unwrap(),
    ];
    let output = esc(&args, dir.path());
    assert!(output.status.success(), "{}{}", stdout(&output), stderr(&output));
    assert_eq!(
        stdout(&output).matches("verified (").count(),
        3,
        "{}",
        stdout(&output)
    );
    for delay in ["0.01704", "0.0213", "0.02556"] {
        assert!(
            stdout(&output).contains(&format!("measurement.delay = {delay} s")),
            "{}",
            stdout(&output)
        );
    }
    let s: toml::Table = std::fs::read_to_string(&file).unwrap().parse().unwrap();
    let law = &s["law"];
    assert_eq!(law["order"].as_str(), Some("bounded"));
    // Continuous table1 becomes sampled at 100 samples a period: τ_eff = τ + ε/200, and
    // ω τ · 1.2 + 1.2 π/100 = 0.72.
    let omega = 2.0 * PI / law["epsilon"].as_float().unwrap();
    assert!(
        (omega * 0.0213 * 1.2 + 1.2 * PI / 100.0 - 0.72).abs() < 1e-9,
        "{omega}"
    );
    let turn = law["omega"].as_float().unwrap();
    assert!((turn - omega / 20.0).abs() < 1e-9);
    assert!((law["speed_amplitude"].as_float().unwrap() - 0.2 * turn).abs() < 1e-12);
    assert!((law["phase_gain"].as_float().unwrap() - 0.3 * omega).abs() < 1e-9);
    assert_eq!(law["increment_clip"].as_float(), Some(4.0));
    assert_eq!(s["control"]["mode"].as_str(), Some("sampled"));

    let third = esc(&[&args[..], &["--law", "third"]].concat(), dir.path());
    assert!(!third.status.success());
    assert!(stderr(&third).contains("--law bounded"), "{}", stderr(&third));
}

/// Without `--law`, `esc tune --preset table1` designs the bounded law, and that design
/// converges from starts twice as far as the one it was tuned from (simulated here, 4 of the
/// 8 directions it reports on); `--law third` prints the paper's law's assumptions.
#[test]
fn tune_designs_the_bounded_law_by_default_and_reports_other_starts() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("default.toml");
    let args = ["tune", "--preset", "table1", "--out", file.to_str().unwrap()];
    let output = esc(&args, dir.path());
    assert!(output.status.success(), "{}{}", stdout(&output), stderr(&output));
    assert!(
        stdout(&output).contains("8/8 converged at 0.849 m, 8/8 at 1.697 m"),
        "{}",
        stdout(&output)
    );
    let s: toml::Table = std::fs::read_to_string(&file).unwrap().parse().unwrap();
    assert_eq!(s["law"]["order"].as_str(), Some("bounded"));
    let float = |section: &str, key: &str| s[section][key].as_float().unwrap();
    let (xd, yd) = (float("objective", "xd"), float("objective", "yd"));
    let start = (float("robot", "x0") - xd).hypot(float("robot", "y0") - yd);
    assert!((start - 0.8485).abs() < 1e-3, "{start}");
    let t_end = float("sim", "t_end");
    for (k, (dx, dy)) in [(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0)]
        .into_iter()
        .enumerate()
    {
        let (x0, y0) = (xd + 2.0 * start * dx, yd + 2.0 * start * dy);
        let out = dir.path().join(format!("far-{k}"));
        simulate(
            &[
                "--scenario",
                file.to_str().unwrap(),
                "--set",
                &format!("robot.x0={x0}"),
                "--set",
                &format!("robot.y0={y0}"),
                "--set",
                &format!("sim.t_end={}", 2.0 * t_end),
                "--out",
                out.to_str().unwrap(),
            ],
            dir.path(),
        );
        let summary = summary(&out.join("summary.json"));
        assert!(
            summary["time_to_0.01"].is_number(),
            "from ({x0}, {y0}): {summary}"
        );
    }
    let third = esc(&[&args[..], &["--law", "third"]].concat(), dir.path());
    assert!(third.status.success(), "{}", stderr(&third));
    assert!(
        stdout(&third).contains("the design assumes a quartic J"),
        "{}",
        stdout(&third)
    );
    assert!(stdout(&third).contains("from other starts"), "{}", stdout(&third));
}

/// On a field that is not a quartic `esc tune` designs the bounded law (it used to refuse).
#[test]
fn tune_designs_the_bounded_law_on_a_quadratic() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("quadratic.toml");
    let output = esc(
        &[
            "tune",
            "--preset",
            "table1",
            "--set",
            "objective.kind=quadratic",
            "--out",
            file.to_str().unwrap(),
        ],
        dir.path(),
    );
    assert!(output.status.success(), "{}{}", stdout(&output), stderr(&output));
    let s: toml::Table = std::fs::read_to_string(&file).unwrap().parse().unwrap();
    assert_eq!(s["law"]["order"].as_str(), Some("bounded"));
    let summary = simulate_file(&file, dir.path(), "run");
    assert!(number(&summary, "time_to_0.01") <= 15.0, "{summary}");
}

fn sweep(args: &[&str], dir: &Path) -> std::process::Output {
    esc(&[&["sweep"], args].concat(), dir)
}

#[test]
fn sweep_results_are_identical_on_one_and_two_threads() {
    let dir = tempfile::tempdir().unwrap();
    let common = [
        "--preset",
        "noise-high",
        "--set",
        "sim.t_end=4",
        "--seeds",
        "6",
        "--grid",
        "law.omega=1.4,2",
    ];
    for threads in ["1", "2"] {
        let out = dir.path().join(threads);
        let output = sweep(
            &[
                &common[..],
                &["--threads", threads, "--out", out.to_str().unwrap()],
            ]
            .concat(),
            dir.path(),
        );
        assert!(output.status.success(), "{}", stderr(&output));
        assert!(stdout(&output).contains("runs/s"), "{}", stdout(&output));
    }
    let one = std::fs::read_to_string(dir.path().join("1/sweep.csv")).unwrap();
    let two = std::fs::read_to_string(dir.path().join("2/sweep.csv")).unwrap();
    assert_eq!(one, two);
    assert_eq!(one.lines().count(), 1 + 12);
    // Different seeds see different noise.
    let finals: Vec<&str> = one
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(9).unwrap())
        .collect();
    assert_ne!(finals[0], finals[1]);
    for plot in ["time_to_0.01.svg", "final_distance.svg", "success_rate.svg"] {
        assert!(dir.path().join("2").join(plot).exists(), "{plot}");
    }
}

/// Runs in lanes (16 in lock step on one core) give the same sweep.csv and plots, byte for
/// byte, as each run alone; `--compare-lanes` checks it and prints the speed-up.
#[test]
fn sweep_in_lanes_equals_each_run_alone() {
    let dir = tempfile::tempdir().unwrap();
    let common = [
        "--preset",
        "noise-high",
        "--set",
        "sim.t_end=1.5",
        "--grid",
        "law.c=0.5,0.6",
        "--seeds",
        "10",
        "--threads",
        "2",
    ];
    let run = |extra: &[&str], out: &str| {
        let output = sweep(&[&common[..], extra, &["--out", out]].concat(), dir.path());
        assert!(output.status.success(), "{}", stderr(&output));
        stdout(&output)
    };
    let laned = run(&["--compare-lanes"], "laned");
    assert!(
        laned.contains("16 lanes") && laned.contains("results identical"),
        "{laned}"
    );
    let alone = run(&["--lanes", "1"], "alone");
    assert!(alone.contains("1 lane in"), "{alone}");
    for file in [
        "sweep.csv",
        "time_to_0.01.svg",
        "final_distance.svg",
        "success_rate.svg",
    ] {
        let read = |d: &str| std::fs::read(dir.path().join(d).join(file)).unwrap();
        assert!(read("laned") == read("alone"), "{file} differs");
    }
    let bad = sweep(&[&common[..], &["--lanes", "17"]].concat(), dir.path());
    assert!(
        !bad.status.success() && stderr(&bad).contains("--lanes 17"),
        "{}",
        stderr(&bad)
    );
}

#[test]
fn sweep_compare_threads_prints_the_speed_up() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s");
    let output = sweep(
        &[
            "--preset",
            "table1",
            "--set",
            "sim.t_end=2",
            "--ic-ring",
            "radius=0.85,n=4",
            "--threads",
            "2",
            "--compare-threads",
            "--out",
            out.to_str().unwrap(),
        ],
        dir.path(),
    );
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    assert!(
        text.contains("× the 1-thread throughput") && text.contains("identical"),
        "{text}"
    );
    assert!(out.join("ic_map.svg").exists());
    // Ring starts are 0.85 m from the target (1, −2), the first along +x.
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    let first: Vec<&str> = csv.lines().nth(1).unwrap().split(',').collect();
    assert_eq!(
        (first[3].parse::<f64>().unwrap(), first[4].parse::<f64>().unwrap()),
        (1.85, -2.0)
    );
}

#[test]
fn sweep_names_bad_keys_and_ranges() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&[&str], &str); 6] = [
        (&["--grid", "law.foo=1,2"], "law.foo"),
        (
            &["--range", "measurement.delay=0:0.25"],
            "'measurement.delay=0:0.25' for '--range",
        ),
        (&["--range", "measurement.delay=0:x:5"], "--range"),
        (&["--range", "law.epsilon=-1:1:3"], "law.epsilon"),
        (&["--ic-ring", "radius=0.85"], "--ic-ring"),
        (&["--uniform", "measurement.delay=1:0"], "--uniform"),
    ];
    for (args, named) in cases {
        let output = sweep(&[&["--preset", "table1"], args].concat(), dir.path());
        assert!(!output.status.success(), "{args:?}");
        let err = stderr(&output);
        assert!(
            err.contains(named) && !err.contains("panicked"),
            "{args:?}: {err}"
        );
    }
}

/// `--shard 1/3`, `2/3`, `3/3` and `esc sweep merge` give the unsharded sweep's sweep.csv and
/// plots byte for byte; a shard cut short (its last row lost, a row half written) resumes
/// without redoing the runs it holds.
#[test]
fn sharded_sweep_merges_into_the_unsharded_files_and_resumes() {
    let dir = tempfile::tempdir().unwrap();
    let path = |p: &str| dir.path().join(p).to_str().unwrap().to_string();
    let args = [
        "--preset",
        "table1",
        "--set",
        "sim.t_end=0.5",
        "--grid",
        "law.c=0.5,0.6,0.7",
        "--ic-ring",
        "radius=0.85,n=4",
    ];
    let ok = |output: std::process::Output| {
        assert!(output.status.success(), "{}{}", stdout(&output), stderr(&output));
        stdout(&output)
    };
    ok(sweep(
        &[&args[..], &["--out", &path("full")]].concat(),
        dir.path(),
    ));
    for k in 1..=3 {
        let shard = format!("{k}/3");
        let out = path(&format!("host{k}"));
        ok(sweep(
            &[&args[..], &["--shard", &shard, "--out", &out]].concat(),
            dir.path(),
        ));
    }
    // Shard 2 interrupted: its last row lost and the one before half written.
    let part = dir.path().join("host2/sweep.part-2-of-3.csv");
    let text = std::fs::read_to_string(&part).unwrap();
    let mut lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 1 + 4, "the header and runs 4..8");
    lines.pop();
    let half = lines.pop().unwrap();
    let cut = format!("{}\n{}", lines.join("\n"), &half[..half.len() / 2]);
    std::fs::write(&part, cut).unwrap();
    let resumed = ok(sweep(
        &[&args[..], &["--shard", "2/3", "--out", &path("host2")]].concat(),
        dir.path(),
    ));
    assert!(resumed.contains("2 already done, 2 run"), "{resumed}");
    let merged = esc(
        &[
            "sweep",
            "merge",
            &path("host1"),
            &path("host2"),
            &path("host3"),
            "--out",
            &path("merged"),
        ],
        dir.path(),
    );
    ok(merged);
    for file in [
        "sweep.csv",
        "time_to_0.01.svg",
        "final_distance.svg",
        "success_rate.svg",
        "ic_map.svg",
    ] {
        let (a, b) = (
            dir.path().join("full").join(file),
            dir.path().join("merged").join(file),
        );
        assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap(), "{file}");
    }
    // A missing shard is named, not merged.
    let partial = esc(&["sweep", "merge", &path("host1"), &path("host3")], dir.path());
    assert!(!partial.status.success());
    assert!(
        stderr(&partial).contains("every shard must be there once"),
        "{}",
        stderr(&partial)
    );
}

/// A sweep over two keys draws the second by colour, says so in the title, labels the log
/// axis at decades in plain numbers and keeps the legend outside the data (a panel right of
/// the plot area).
#[test]
fn sweep_plots_show_the_second_key_and_plain_decades() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("two");
    let output = sweep(
        &[
            "--preset",
            "burger-light-gaussian",
            "--set",
            "sim.t_end=30",
            "--grid",
            "measurement.noise_variance=0,9",
            "--grid",
            "measurement.quantum=0,1",
            "--out",
            out.to_str().unwrap(),
        ],
        dir.path(),
    );
    assert!(output.status.success(), "{}", stderr(&output));
    let svg = std::fs::read_to_string(out.join("final_distance.svg")).unwrap();
    assert!(
        svg.contains("final distance (colour: measurement.quantum)"),
        "no colour note"
    );
    for entry in [
        "measurement.quantum = 0",
        "measurement.quantum = 1",
        "not converged",
    ] {
        assert!(svg.contains(entry), "no legend entry `{entry}`");
    }
    assert_ticks_are_plain_decades(&svg);
    assert_legend_is_right_of_the_data(&svg, "measurement.quantum = 0");
}

/// Tick labels are whole decades in plain numbers, none like "1e-2.5".
fn assert_ticks_are_plain_decades(svg: &str) {
    let texts: Vec<&str> = svg
        .split("<text")
        .skip(1)
        .map(|t| {
            t.split('>')
                .nth(1)
                .unwrap_or("")
                .split('<')
                .next()
                .unwrap()
                .trim()
        })
        .collect();
    assert!(
        texts
            .iter()
            .any(|t| ["0.01", "0.001", "0.0001", "0.1"].contains(t)),
        "{texts:?}"
    );
    assert!(
        !texts.iter().any(|t| t.starts_with("1e-") && t.contains('.')),
        "{texts:?}"
    );
}

/// The legend's text (its `entry`) starts right of every data point, and few points lie under
/// the legend.
fn assert_legend_is_right_of_the_data(svg: &str, entry: &str) {
    let x_of = |tag: &str, attr: &str| -> Vec<f64> {
        svg.split(tag)
            .skip(1)
            .filter_map(|t| {
                t.split(&format!("{attr}=\""))
                    .nth(1)?
                    .split('"')
                    .next()?
                    .parse()
                    .ok()
            })
            .collect()
    };
    let legend_x = svg
        .split("<text")
        .filter(|t| t.split('<').next().unwrap().trim_end().ends_with(entry))
        .find_map(|t| t.split("x=\"").nth(1)?.split('"').next()?.parse::<f64>().ok())
        .unwrap();
    let rightmost = x_of("<circle", "cx")
        .into_iter()
        .filter(|&x| x < legend_x - 40.0)
        .fold(0.0, f64::max);
    assert!(
        rightmost > 0.0 && rightmost < legend_x,
        "{rightmost} vs {legend_x}"
    );
    assert!(
        x_of("<circle", "cx")
            .iter()
            .filter(|&&x| x > legend_x - 40.0)
            .count()
            <= 6,
        "data under the legend"
    );
}
