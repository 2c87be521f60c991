//! The plots of `esc sweep`: outcomes against the first varied key, and a map of starting points.

use super::record::Record;
use crate::plot::padded;
use anyhow::{Context, Result};
use esc_core::Scenario;
use plotters::prelude::*;
use std::path::Path;

const SIZE: (u32, u32) = (900, 560);
const FONT: &str = "sans-serif";
const CONVERGED: RGBColor = RGBColor(31, 119, 180);
const NOT_CONVERGED: RGBColor = RGBColor(255, 127, 14);
const DIVERGED: RGBColor = RGBColor(214, 39, 40);
const AVERAGED: RGBColor = RGBColor(44, 160, 44);
const THEOREM: RGBColor = RGBColor(148, 103, 189);

struct Series {
    label: String,
    color: RGBColor,
    points: Vec<(f64, f64)>,
    line: bool,
}

/// The points of one group of runs (their indices).
type GroupPoints<'a> = dyn Fn(&[usize]) -> Vec<(f64, f64)> + 'a;

/// The runs a sweep's plots show: every one of a sweep of up to this many, else every k-th.
pub const PLOTTED: usize = 5000;

/// k for a sweep of `runs`: the plots show runs 0, k, 2k, … (`⌈runs / PLOTTED⌉`), so that a
/// sweep of any size is plotted from a bounded number of records.
pub fn stride(runs: usize) -> usize {
    runs.div_ceil(PLOTTED).max(1)
}

/// Writes every plot that has data and returns their file names.
pub fn write_all(
    dir: &Path,
    name: &str,
    columns: &[String],
    records: &[Record],
    rings: bool,
    base: &Scenario,
) -> Result<Vec<String>> {
    let mut written = Vec::new();
    let x_column = if rings {
        columns.iter().position(|c| c == "ring_angle_deg")
    } else {
        (0..columns.len()).find(|&i| numeric(records, i).is_some())
    };
    let Some(xi) = x_column else {
        return Ok(written);
    };
    let x_desc = columns[xi].as_str();
    let xs = numeric(records, xi).unwrap_or_default();
    // Rings are told apart by their radius; other sweeps are one series.
    let groups: Vec<(String, Vec<usize>)> = if rings {
        let ri = columns.iter().position(|c| c == "ring_radius").unwrap_or(0);
        let mut radii: Vec<String> = Vec::new();
        for r in records {
            if !radii.contains(&r.labels[ri]) {
                radii.push(r.labels[ri].clone());
            }
        }
        radii
            .into_iter()
            .map(|radius| {
                let members = (0..records.len())
                    .filter(|&i| records[i].labels[ri] == radius)
                    .collect();
                (format!("r = {radius} m"), members)
            })
            .collect()
    } else {
        vec![(String::new(), (0..records.len()).collect())]
    };
    let palette = [CONVERGED, NOT_CONVERGED, AVERAGED, THEOREM, DIVERGED];

    // One series per group (ring), named by it, or by `single` when there is one group.
    let per_group = |single: &str, line: bool, points: &GroupPoints| -> Vec<Series> {
        groups
            .iter()
            .enumerate()
            .map(|(g, (label, members))| Series {
                label: if label.is_empty() {
                    single.to_string()
                } else {
                    label.clone()
                },
                color: palette[g % palette.len()],
                points: points(members),
                line,
            })
            .collect()
    };
    let time_series = per_group("time_to_0.01 (converged runs)", false, &|members| {
        members
            .iter()
            .filter_map(|&i| records[i].summary.time_to_tolerance.map(|t| (xs[i], t)))
            .collect()
    });
    plot(
        dir,
        "time_to_0.01.svg",
        &format!("{name}: time to 0.01 m"),
        x_desc,
        "time_to_0.01 [s]",
        &time_series,
        false,
    )?;
    written.push("time_to_0.01.svg".to_string());

    let outcome_series = |pick: fn(&Record) -> bool, label: &str, color: RGBColor| Series {
        label: label.to_string(),
        color,
        points: (0..records.len())
            .filter(|&i| pick(&records[i]))
            .map(|i| (xs[i], records[i].summary.final_distance.max(1e-9)))
            .collect(),
        line: false,
    };
    let distance = [
        outcome_series(|r| r.summary.time_to_tolerance.is_some(), "converged", CONVERGED),
        outcome_series(
            |r| r.summary.time_to_tolerance.is_none() && !r.summary.diverged,
            "not converged",
            NOT_CONVERGED,
        ),
        outcome_series(|r| r.summary.diverged, "diverged (last distance)", DIVERGED),
    ];
    plot(
        dir,
        "final_distance.svg",
        &format!("{name}: final distance"),
        x_desc,
        "final distance [m] (log)",
        &distance,
        true,
    )?;
    written.push("final_distance.svg".to_string());

    let success = per_group("converged fraction", true, &|members| {
        success_rate(
            members
                .iter()
                .map(|&i| (xs[i], records[i].summary.time_to_tolerance.is_some())),
        )
    });
    plot(
        dir,
        "success_rate.svg",
        &format!("{name}: success rate"),
        x_desc,
        "converged fraction",
        &success,
        false,
    )?;
    written.push("success_rate.svg".to_string());

    if records.iter().any(|r| r.measured_rate.is_some()) {
        let rate = |label: &str, color, line, pick: fn(&Record) -> Option<f64>| Series {
            label: label.to_string(),
            color,
            points: sorted(
                (0..records.len())
                    .filter_map(|i| pick(&records[i]).map(|v| (xs[i], v)))
                    .collect(),
            ),
            line,
        };
        let rates = [
            rate("measured (full model)", CONVERGED, false, |r| r.measured_rate),
            rate("averaged model (Floquet)", AVERAGED, true, |r| r.averaged_rate),
            rate("Theorem 1's proof", THEOREM, true, |r| r.theorem1_rate),
        ];
        plot(
            dir,
            "rate.svg",
            &format!("{name}: exponential rate of the distance"),
            x_desc,
            "rate [1/s]",
            &rates,
            false,
        )?;
        written.push("rate.svg".to_string());
    }
    if rings {
        ic_map(dir, name, records, base)?;
        written.push("ic_map.svg".to_string());
    }
    Ok(written)
}

/// The column's values as numbers, if all of them are.
fn numeric(records: &[Record], column: usize) -> Option<Vec<f64>> {
    records
        .iter()
        .map(|r| r.labels.get(column)?.parse::<f64>().ok())
        .collect()
}

fn sorted(mut points: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    points
}

/// Converged fraction per distinct x, or over 20 bins when most x are distinct (random draws).
fn success_rate(points: impl Iterator<Item = (f64, bool)>) -> Vec<(f64, f64)> {
    let points: Vec<(f64, bool)> = points.collect();
    let mut distinct: Vec<f64> = points.iter().map(|p| p.0).collect();
    distinct.sort_by(f64::total_cmp);
    distinct.dedup();
    let key: Box<dyn Fn(f64) -> f64> = if distinct.len() <= 60 {
        Box::new(|x| x)
    } else {
        let (lo, hi) = (distinct[0], distinct[distinct.len() - 1]);
        let width = (hi - lo) / 20.0;
        Box::new(move |x| lo + width * (((x - lo) / width).floor().min(19.0) + 0.5))
    };
    let mut bins: Vec<(f64, usize, usize)> = Vec::new();
    for (x, ok) in points {
        let k = key(x);
        match bins.iter_mut().find(|b| b.0 == k) {
            Some(b) => {
                b.1 += usize::from(ok);
                b.2 += 1;
            }
            None => bins.push((k, usize::from(ok), 1)),
        }
    }
    sorted(
        bins.into_iter()
            .map(|(x, ok, n)| (x, ok as f64 / n as f64))
            .collect(),
    )
}

fn plot(
    dir: &Path,
    file: &str,
    title: &str,
    x_desc: &str,
    y_desc: &str,
    series: &[Series],
    log_y: bool,
) -> Result<()> {
    let path = dir.join(file);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        root.fill(&WHITE)?;
        let all = || series.iter().flat_map(|s| s.points.iter());
        let x_range = padded(all().map(|p| p.0));
        let transform = |v: f64| if log_y { v.log10() } else { v };
        let mut y_range = padded(all().map(|p| transform(p.1)));
        if !log_y && y_range.start > 0.0 && y_range.start < 0.3 * y_range.end {
            y_range.start = 0.0;
        }
        let mut chart = ChartBuilder::on(&root)
            .caption(title, (FONT, 20))
            .margin(14)
            .x_label_area_size(44)
            .y_label_area_size(70)
            .build_cartesian_2d(x_range, y_range)?;
        chart
            .configure_mesh()
            .x_desc(x_desc)
            .y_desc(y_desc)
            .axis_desc_style((FONT, 15))
            .label_style((FONT, 12))
            .y_label_formatter(&|v| {
                if log_y {
                    format!("1e{v:.1}")
                } else {
                    format!("{v:.3}")
                }
            })
            .light_line_style(WHITE.mix(0.0))
            .draw()?;
        for s in series {
            let color = s.color;
            let points: Vec<(f64, f64)> = s.points.iter().map(|&(x, y)| (x, transform(y))).collect();
            if s.line {
                chart
                    .draw_series(LineSeries::new(points.clone(), color.stroke_width(2)))?
                    .label(&s.label)
                    .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], color.stroke_width(2)));
                chart.draw_series(points.iter().map(|&p| Circle::new(p, 3, color.filled())))?;
            } else {
                chart
                    .draw_series(points.iter().map(|&p| Circle::new(p, 3, color.filled())))?
                    .label(&s.label)
                    .legend(move |(x, y)| Circle::new((x + 10, y), 4, color.filled()));
            }
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.4))
            .label_font((FONT, 13))
            .draw()?;
        root.present()?;
    }
    std::fs::write(&path, svg).with_context(|| format!("writing {}", path.display()))
}

/// Which starting points converge: a dot per start, coloured by outcome, around the target.
fn ic_map(dir: &Path, name: &str, records: &[Record], base: &Scenario) -> Result<()> {
    let path = dir.join("ic_map.svg");
    let target = (base.objective.xd, base.objective.yd);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (700, 700)).into_drawing_area();
        root.fill(&WHITE)?;
        let reach = records
            .iter()
            .map(|r| (r.x0 - target.0).hypot(r.y0 - target.1))
            .fold(0.1, f64::max)
            * 1.15;
        let mut chart = ChartBuilder::on(&root)
            .caption(format!("{name}: which starting points converge"), (FONT, 20))
            .margin(14)
            .x_label_area_size(44)
            .y_label_area_size(60)
            .build_cartesian_2d(
                target.0 - reach..target.0 + reach,
                target.1 - reach..target.1 + reach,
            )?;
        chart
            .configure_mesh()
            .x_desc("x0 [m]")
            .y_desc("y0 [m]")
            .axis_desc_style((FONT, 15))
            .label_style((FONT, 12))
            .light_line_style(WHITE.mix(0.0))
            .draw()?;
        let class = [
            ("converged", CONVERGED, 0),
            ("not converged", NOT_CONVERGED, 1),
            ("diverged", DIVERGED, 2),
        ];
        for (label, color, code) in class {
            let outcome = |r: &Record| {
                if r.summary.diverged {
                    2
                } else if r.summary.time_to_tolerance.is_some() {
                    0
                } else {
                    1
                }
            };
            chart
                .draw_series(
                    records
                        .iter()
                        .filter(|r| outcome(r) == code)
                        .map(|r| Circle::new((r.x0, r.y0), 6, color.filled())),
                )?
                .label(label)
                .legend(move |(x, y)| Circle::new((x + 10, y), 5, color.filled()));
        }
        chart
            .draw_series([Cross::new(target, 9, BLACK.stroke_width(2))])?
            .label(format!("target ({}, {})", target.0, target.1))
            .legend(|(x, y)| Cross::new((x + 10, y), 5, BLACK.stroke_width(2)));
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.4))
            .label_font((FONT, 13))
            .draw()?;
        root.present()?;
    }
    std::fs::write(&path, svg).with_context(|| format!("writing {}", path.display()))
}
