//! `esc check`: every condition of the paper, pass/warn/fail with the numbers.

use crate::source::ScenarioSource;
use anyhow::{bail, Result};
use esc_core::tuning::{self, CheckReport, Status};
use std::io::Write;

/// Check a scenario against every condition the paper states or implies.
///
/// Theorem 1 (case, Ω bound, c1, c2); the dither's speed amplitude 2 ω^(3/4) a against
/// robot.v_max; the J-term at the initial J against robot.v_max (saturation); samples per
/// period of the fastest harmonic (3ω) against the control rate; the speed quantum against the
/// dither amplitude; the executed turn rate; the delay as a fraction of the dither period and
/// the phase error it leaves; the filter's corner against ω; the averaged model's exponential
/// rate and the time it predicts. The exit status is 1 when a condition fails.
#[derive(clap::Args)]
#[command(verbatim_doc_comment)]
pub struct CheckArgs {
    #[command(flatten)]
    pub source: ScenarioSource,

    /// Judge the loop composed of FMUs by a fixed-step master at this communication step (s):
    /// the master delays it by up to two steps (condition `composed_loop`)
    #[arg(long, value_name = "SECONDS", value_parser = positive_seconds)]
    pub master_step: Option<f64>,

    /// Print the report as JSON: {"status", "conditions": [{"name", "status", "message", "values"}]}
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: CheckArgs) -> Result<()> {
    let (name, scenario) = args.source.resolve()?;
    let report = tuning::check_composed(&scenario, args.master_step);
    let text = if args.json {
        serde_json::to_string_pretty(&report)? + "\n"
    } else {
        format_report(&name, &report)
    };
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())?;
    out.flush()?;
    let failed: Vec<&str> = report
        .conditions
        .iter()
        .filter(|c| c.status == Status::Fail)
        .map(|c| c.name)
        .collect();
    if !failed.is_empty() {
        bail!("{name}: {} failed: {}", plural(failed.len()), failed.join(", "));
    }
    Ok(())
}

pub fn format_report(name: &str, report: &CheckReport) -> String {
    let mut text = format!("{name}: {}\n", status_word(report.status));
    for c in &report.conditions {
        text.push_str(&format!(
            "  {:<4} {:<16} {}\n",
            status_word(c.status),
            c.name,
            c.message
        ));
    }
    text
}

pub fn status_word(status: Status) -> &'static str {
    match status {
        Status::Pass => "pass",
        Status::Warn => "warn",
        Status::Fail => "FAIL",
    }
}

fn positive_seconds(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(step) if step.is_finite() && step > 0.0 => Ok(step),
        _ => Err(format!("`{text}` is not a positive, finite number of seconds")),
    }
}

fn plural(n: usize) -> String {
    if n == 1 {
        "1 condition".to_string()
    } else {
        format!("{n} conditions")
    }
}
