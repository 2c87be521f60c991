//! The files of a run directory: `trajectory.csv`, `summary.json`, `scenario.toml`.

use anyhow::{bail, Context, Result};
use esc_core::law::Order;
use esc_core::{Sample, Scenario, Summary};
use serde::Serialize;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

pub const TRAJECTORY_CSV: &str = "trajectory.csv";
pub const SUMMARY_JSON: &str = "summary.json";
pub const SCENARIO_TOML: &str = "scenario.toml";
pub const TRAJECTORY_SVG: &str = "trajectory.svg";

pub const CSV_HEADER: &str = "time,x,y,theta,J,J_measured,v,h,x_avg,y_avg";

/// `trajectory.csv`, one output row at a time.
pub struct TrajectoryCsv {
    path: PathBuf,
    out: BufWriter<File>,
}

impl TrajectoryCsv {
    pub fn create(path: &Path) -> Result<Self> {
        let file = File::create(path).with_context(|| format!("creating {}", path.display()))?;
        let mut this = Self {
            path: path.to_path_buf(),
            out: BufWriter::with_capacity(1 << 20, file),
        };
        writeln!(this.out, "{CSV_HEADER}").with_context(|| this.write_context())?;
        Ok(this)
    }

    pub fn write(&mut self, s: &Sample) -> Result<()> {
        let fields = [
            s.time,
            s.x,
            s.y,
            s.theta,
            s.j,
            s.j_measured,
            s.v,
            s.h,
            s.x_avg,
            s.y_avg,
        ];
        if !fields.iter().all(|f| f.is_finite()) {
            bail!(
                "the simulation produced a non-finite sample at t = {} ({s:?}); esc-core promises \
                 finite samples, so this is a bug to report with the scenario",
                s.time
            );
        }
        // `{}` of an f64 is the shortest text that reads back to the same number.
        writeln!(
            self.out,
            "{},{},{},{},{},{},{},{},{},{}",
            s.time, s.x, s.y, s.theta, s.j, s.j_measured, s.v, s.h, s.x_avg, s.y_avg
        )
        .with_context(|| self.write_context())
    }

    pub fn finish(mut self) -> Result<()> {
        self.out.flush().with_context(|| self.write_context())
    }

    fn write_context(&self) -> String {
        format!("writing {}", self.path.display())
    }
}

/// `summary.json`: the core's [`Summary`] and what identifies the run.
#[derive(Serialize)]
pub struct RunSummary<'a> {
    /// The preset's name, or the scenario file's stem when no preset was given.
    pub preset: &'a str,
    /// The scenario file, if any.
    pub scenario: Option<&'a Path>,
    /// The `--set` assignments, in order.
    pub set: &'a [String],
    pub law_order: Order,
    #[serde(flatten)]
    pub summary: &'a Summary,
    /// Wall time of the simulation loop (integration and row output), s.
    pub wall_seconds: f64,
}

pub fn write_summary(path: &Path, summary: &RunSummary) -> Result<()> {
    let mut text = serde_json::to_string_pretty(summary).context("serialising the summary")?;
    text.push('\n');
    std::fs::write(path, text).with_context(|| format!("writing {}", path.display()))
}

/// The resolved scenario, so that `esc simulate --scenario DIR/scenario.toml` repeats the run.
pub fn write_scenario(path: &Path, scenario: &Scenario) -> Result<()> {
    std::fs::write(path, scenario.to_toml()).with_context(|| format!("writing {}", path.display()))
}
