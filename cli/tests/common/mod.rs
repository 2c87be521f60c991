//! Running the `esc` binary and reading what it wrote.

#![allow(dead_code)]

use std::path::Path;
use std::process::{Command, Output};

pub const HEADER: &str = "time,x,y,theta,J,J_measured,v,h,x_avg,y_avg";

pub fn esc(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_esc"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("the esc binary runs")
}

pub fn stdout(output: &Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

pub fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// Runs `esc simulate` and requires exit status 0.
pub fn simulate(args: &[&str], cwd: &Path) -> Output {
    let output = esc(&[&["simulate"], args].concat(), cwd);
    assert!(
        output.status.success(),
        "esc simulate {args:?} failed:\n{}",
        stderr(&output)
    );
    output
}

/// A trajectory CSV: its header line and every row parsed as finite numbers.
pub struct Trajectory {
    pub header: String,
    pub rows: Vec<[f64; 10]>,
}

pub const TIME: usize = 0;
pub const X: usize = 1;
pub const Y: usize = 2;
pub const V: usize = 6;
pub const X_AVG: usize = 8;
pub const Y_AVG: usize = 9;

impl Trajectory {
    pub fn read(path: &Path) -> Self {
        let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let mut lines = text.lines();
        let header = lines.next().expect("a header line").to_string();
        let rows = lines
            .enumerate()
            .map(|(n, line)| {
                let fields: Vec<f64> = line
                    .split(',')
                    .map(|f| f.parse::<f64>().unwrap_or_else(|e| panic!("row {n}: {f:?}: {e}")))
                    .collect();
                assert_eq!(fields.len(), 10, "row {n}: {line}");
                assert!(fields.iter().all(|f| f.is_finite()), "row {n} not finite: {line}");
                fields.try_into().unwrap()
            })
            .collect();
        Self { header, rows }
    }

    pub fn first(&self) -> &[f64; 10] {
        self.rows.first().expect("at least one row")
    }

    pub fn last(&self) -> &[f64; 10] {
        self.rows.last().expect("at least one row")
    }
}

pub fn summary(path: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

pub fn number(summary: &serde_json::Value, key: &str) -> f64 {
    summary[key]
        .as_f64()
        .unwrap_or_else(|| panic!("`{key}` is not a number in {summary}"))
}
