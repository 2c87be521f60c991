//! A finished run and its line of `sweep.csv`.

use anyhow::{anyhow, Result};
use esc_core::simulate::{Divergence, DivergenceReason};
use esc_core::Summary;

/// One finished run.
#[derive(Clone, PartialEq)]
pub struct Record {
    pub labels: Vec<String>,
    pub x0: f64,
    pub y0: f64,
    pub summary: Summary,
    pub measured_rate: Option<f64>,
    pub averaged_rate: Option<f64>,
    pub theorem1_rate: Option<f64>,
}

pub const SWEEP_CSV: &str = "sweep.csv";

/// The first line of `sweep.csv`.
pub fn csv_header(columns: &[String]) -> String {
    let mut text = String::from("run,");
    for c in columns {
        text.push_str(c);
        text.push(',');
    }
    text.push_str(
        "robot.x0,robot.y0,diverged,divergence_reason,divergence_time,final_time,final_x,final_y,final_distance,\
         time_to_0.01,max_abs_v,steps,measured_rate,averaged_rate,theorem1_rate,final_distance_instantaneous,\
         time_to_0.01_instantaneous\n",
    );
    text
}

/// Run `i`'s line of `sweep.csv`, newline included.
pub fn csv_row(i: usize, r: &Record) -> String {
    let opt = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v}"));
    let s = &r.summary;
    let reason = s.divergence.map_or("", |d| match d.reason {
        DivergenceReason::NonFinite => "non_finite",
        DivergenceReason::TooFar => "too_far",
    });
    format!(
        "{i},{}{},{},{},{reason},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
        r.labels.iter().map(|l| format!("{l},")).collect::<String>(),
        r.x0,
        r.y0,
        s.diverged,
        opt(s.divergence.map(|d| d.time)),
        s.final_time,
        s.final_x,
        s.final_y,
        s.final_distance,
        opt(s.time_to_tolerance),
        s.max_abs_v,
        s.steps,
        opt(r.measured_rate),
        opt(r.averaged_rate),
        opt(r.theorem1_rate),
        s.final_distance_instantaneous,
        opt(s.time_to_tolerance_instantaneous)
    )
}

/// A `sweep.csv` row back as the record the plots read (every number round-trips exactly).
pub(super) fn parse_record(line: &str, labels: usize) -> Result<Record> {
    let fields: Vec<&str> = line.split(',').collect();
    let bad = || anyhow!("bad sweep row `{line}`");
    if fields.len() != 1 + labels + 17 {
        return Err(bad());
    }
    let f = &fields[1 + labels..];
    let number = |s: &str| s.parse::<f64>().map_err(|_| bad());
    let optional = |s: &str| {
        if s.is_empty() {
            Ok(None)
        } else {
            number(s).map(Some)
        }
    };
    let reason = match f[3] {
        "" => None,
        "non_finite" => Some(DivergenceReason::NonFinite),
        "too_far" => Some(DivergenceReason::TooFar),
        _ => return Err(bad()),
    };
    let divergence = match (reason, optional(f[4])?) {
        (Some(reason), Some(time)) => Some(Divergence { time, reason }),
        _ => None,
    };
    Ok(Record {
        labels: fields[1..1 + labels].iter().map(|s| s.to_string()).collect(),
        x0: number(f[0])?,
        y0: number(f[1])?,
        summary: Summary {
            diverged: f[2].parse().map_err(|_| bad())?,
            divergence,
            final_time: number(f[5])?,
            final_x: number(f[6])?,
            final_y: number(f[7])?,
            // Not in sweep.csv, and no plot reads them.
            final_x_avg: f64::NAN,
            final_y_avg: f64::NAN,
            final_distance: number(f[8])?,
            time_to_tolerance: optional(f[9])?,
            max_abs_v: number(f[10])?,
            steps: f[11].parse().map_err(|_| bad())?,
            final_distance_instantaneous: number(f[15])?,
            time_to_tolerance_instantaneous: optional(f[16])?,
        },
        measured_rate: optional(f[12])?,
        averaged_rate: optional(f[13])?,
        theorem1_rate: optional(f[14])?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What merge reads back writes the same row: every number round-trips.
    #[test]
    fn a_row_reads_back_to_the_same_row() {
        let record = Record {
            labels: vec!["0.1".into(), "quadratic".into()],
            x0: 1.6,
            y0: -1.4000000000000001,
            summary: Summary {
                diverged: true,
                divergence: Some(Divergence {
                    time: 0.19,
                    reason: DivergenceReason::TooFar,
                }),
                final_time: 0.19,
                final_x: 2.0 / 3.0,
                final_y: -1e-300,
                final_x_avg: 0.5,
                final_y_avg: 0.5,
                final_distance: 0.123456789,
                time_to_tolerance: None,
                final_distance_instantaneous: 1e-17,
                time_to_tolerance_instantaneous: Some(7.71),
                max_abs_v: 705.724,
                steps: 12345,
            },
            measured_rate: Some(0.5),
            averaged_rate: None,
            theorem1_rate: Some(f64::MIN_POSITIVE),
        };
        let row = csv_row(7, &record);
        let back = parse_record(row.trim_end(), 2).unwrap();
        assert_eq!(csv_row(7, &back), row);
        assert_eq!(back.summary.final_x, 2.0 / 3.0);
    }
}
