//! A finished run and its line of `sweep.csv`.

use anyhow::{anyhow, Result};
use esc_core::simulate::SourceEstimate;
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

/// A column's value in a run's summary.
pub type Column = fn(&Summary) -> Option<f64>;

/// The columns after `time_to_0.01_instantaneous`: coming to rest and the source estimate.
pub const REST_COLUMNS: [(&str, Column); 10] = [
    ("time_to_rest", |s| s.time_to_rest),
    ("rest_distance", |s| s.rest_distance),
    ("rest_speed", |s| Some(s.rest_speed)),
    ("path_at_rest", |s| Some(s.path_at_rest)),
    ("reacquire_time", |s| s.reacquire_time),
    ("source_x", |s| s.source_estimate.map(|e| e.x)),
    ("source_y", |s| s.source_estimate.map(|e| e.y)),
    ("source_radius", |s| s.source_estimate.map(|e| e.radius)),
    ("rest_fraction", |s| s.rest_fraction),
    ("time_lost", |s| s.time_lost),
];

/// The columns before the rest columns.
const FIRST_COLUMNS: usize = 17;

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
         time_to_0.01_instantaneous",
    );
    for (name, _) in REST_COLUMNS {
        text.push(',');
        text.push_str(name);
    }
    text.push('\n');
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
        "{i},{}{},{},{},{reason},{},{},{},{},{},{},{},{},{},{},{},{},{}{}\n",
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
        opt(s.time_to_tolerance_instantaneous),
        REST_COLUMNS
            .iter()
            .map(|(_, value)| format!(",{}", opt(value(s))))
            .collect::<String>()
    )
}

/// A `sweep.csv` row back as the record the plots read (every number round-trips exactly).
pub(super) fn parse_record(line: &str, labels: usize) -> Result<Record> {
    let fields: Vec<&str> = line.split(',').collect();
    let bad = || anyhow!("bad sweep row `{line}`");
    if fields.len() != 1 + labels + FIRST_COLUMNS + REST_COLUMNS.len() {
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
    let rest: Vec<Option<f64>> = f[FIRST_COLUMNS..]
        .iter()
        .map(|s| optional(s))
        .collect::<Result<_>>()?;
    let source_estimate = match (rest[5], rest[6], rest[7]) {
        (Some(x), Some(y), Some(radius)) => Some(SourceEstimate { x, y, radius }),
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
            time_to_rest: rest[0],
            rest_distance: rest[1],
            rest_speed: rest[2].ok_or_else(bad)?,
            path_at_rest: rest[3].ok_or_else(bad)?,
            reacquire_time: rest[4],
            source_estimate,
            rest_fraction: rest[8],
            time_lost: rest[9],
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
                time_to_rest: Some(31.5),
                rest_distance: None,
                rest_speed: 0.125,
                path_at_rest: 1.0 / 3.0,
                reacquire_time: None,
                source_estimate: Some(SourceEstimate {
                    x: 0.8,
                    y: -2.2,
                    radius: 0.01,
                }),
                rest_fraction: Some(0.97),
                time_lost: None,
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
