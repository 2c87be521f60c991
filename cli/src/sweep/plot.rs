//! The plots of `esc sweep`: outcomes against the first varied key, and a map of starting points.

use super::record::Record;
use crate::plot::{log_label, padded};
use anyhow::{Context, Result};
use esc_core::Scenario;
use plotters::prelude::*;
use std::path::Path;

const SIZE: (u32, u32) = (1000, 560);
/// The legend's panel, right of the plot (outside the data).
const LEGEND_WIDTH: u32 = 210;
const FONT: &str = "sans-serif";
const CONVERGED: RGBColor = RGBColor(31, 119, 180);
const NOT_CONVERGED: RGBColor = RGBColor(255, 127, 14);
const DIVERGED: RGBColor = RGBColor(214, 39, 40);
const AVERAGED: RGBColor = RGBColor(44, 160, 44);
const THEOREM: RGBColor = RGBColor(148, 103, 189);
const GREY: RGBColor = RGBColor(90, 90, 90);
const PALETTE: [RGBColor; 5] = [CONVERGED, NOT_CONVERGED, AVERAGED, THEOREM, DIVERGED];
/// A grid with at most this many distinct x values has its groups side by side (dodged).
const DODGE_BELOW: usize = 20;

/// How a series draws its points (and its legend entry).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Marker {
    Filled,
    Hollow,
    Cross,
    Line,
}

struct Series {
    color: RGBColor,
    marker: Marker,
    points: Vec<(f64, f64)>,
}

struct Entry {
    label: String,
    color: RGBColor,
    marker: Marker,
}

/// One plot: its series and the legend beside it.
struct Figure<'a> {
    file: &'a str,
    title: String,
    x_desc: &'a str,
    y_desc: &'a str,
    log_y: bool,
    series: Vec<Series>,
    legend: Vec<Entry>,
}

/// What a series takes from each run.
type Pick<T> = fn(&Record) -> T;

/// The runs drawn in one colour: each ring of `--ic-ring`, or each value of the second varied
/// key, or all of them.
struct Groups {
    /// The key the colours stand for (none: one group).
    key: Option<String>,
    /// Each group's label and the indices of its runs.
    members: Vec<(String, Vec<usize>)>,
}

impl Groups {
    fn of(columns: &[String], records: &[Record], xi: usize, rings: bool) -> Self {
        let second = if rings {
            columns.iter().position(|c| c == "ring_radius")
        } else {
            (0..columns.len()).find(|&i| {
                i != xi
                    && columns[i] != "measurement.seed"
                    && numeric(records, i).is_some()
                    && distinct(records, i).len() > 1
            })
        };
        let Some(gi) = second else {
            return Self {
                key: None,
                members: vec![(String::new(), (0..records.len()).collect())],
            };
        };
        let members = distinct(records, gi)
            .into_iter()
            .map(|value| {
                let runs = (0..records.len())
                    .filter(|&i| records[i].labels[gi] == value)
                    .collect();
                let label = if rings {
                    format!("r = {value} m")
                } else {
                    format!("{} = {value}", columns[gi])
                };
                (label, runs)
            })
            .collect();
        Self {
            key: Some(if rings {
                "ring radius".to_string()
            } else {
                columns[gi].clone()
            }),
            members,
        }
    }

    fn color(&self, g: usize) -> RGBColor {
        PALETTE[g % PALETTE.len()]
    }

    /// The title's note on what the colours are.
    fn note(&self) -> String {
        self.key
            .as_ref()
            .map_or(String::new(), |k| format!(" (colour: {k})"))
    }
}

/// The values of column `i` in first-seen order.
fn distinct(records: &[Record], i: usize) -> Vec<String> {
    let mut values: Vec<String> = Vec::new();
    for r in records {
        if !values.contains(&r.labels[i]) {
            values.push(r.labels[i].clone());
        }
    }
    values
}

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
    let x_column = if rings {
        columns.iter().position(|c| c == "ring_angle_deg")
    } else {
        (0..columns.len()).find(|&i| numeric(records, i).is_some())
    };
    let Some(xi) = x_column else {
        return Ok(Vec::new());
    };
    let x_desc = columns[xi].as_str();
    let groups = Groups::of(columns, records, xi, rings);
    let xs = dodged(&numeric(records, xi).unwrap_or_default(), &groups);
    let data = Data {
        name,
        x_desc,
        records,
        xs,
        groups,
    };
    let mut figures = vec![time_figure(&data), distance_figure(&data), success_figure(&data)];
    if records.iter().any(|r| r.measured_rate.is_some()) {
        figures.push(rate_figure(name, x_desc, records, &data.xs));
    }
    let mut written = Vec::new();
    for figure in &figures {
        draw(dir, figure)?;
        written.push(figure.file.to_string());
    }
    if rings {
        ic_map(dir, name, records, base)?;
        written.push("ic_map.svg".to_string());
    }
    Ok(written)
}

/// x of each run, the groups side by side around their grid value when the grid has few
/// values (random draws keep their x).
fn dodged(xs: &[f64], groups: &Groups) -> Vec<f64> {
    let mut grid: Vec<f64> = xs.to_vec();
    grid.sort_by(f64::total_cmp);
    grid.dedup();
    let n = groups.members.len();
    if n < 2 || grid.len() > DODGE_BELOW || grid.len() < 2 {
        return xs.to_vec();
    }
    let span = grid[grid.len() - 1] - grid[0];
    let mut out = xs.to_vec();
    for (g, (_, members)) in groups.members.iter().enumerate() {
        let offset = (g as f64 - (n as f64 - 1.0) / 2.0) * 0.012 * span;
        for &i in members {
            out[i] = xs[i] + offset;
        }
    }
    out
}

fn group_entries(groups: &Groups, marker: Marker, single: &str, color: RGBColor) -> Vec<Entry> {
    match groups.key {
        None => vec![Entry {
            label: single.to_string(),
            color,
            marker,
        }],
        Some(_) => (0..groups.members.len())
            .map(|g| Entry {
                label: groups.members[g].0.clone(),
                color: groups.color(g),
                marker,
            })
            .collect(),
    }
}

/// What every figure of a sweep draws from.
struct Data<'a> {
    name: &'a str,
    x_desc: &'a str,
    records: &'a [Record],
    /// Each run's x (dodged by group).
    xs: Vec<f64>,
    groups: Groups,
}

/// One series per group, in its colour (the converged colour for a single group).
fn per_group(groups: &Groups, marker: Marker, points: impl Fn(&[usize]) -> Vec<(f64, f64)>) -> Vec<Series> {
    let single = groups.key.is_none();
    (0..groups.members.len())
        .map(|g| Series {
            color: if single { CONVERGED } else { groups.color(g) },
            marker,
            points: points(&groups.members[g].1),
        })
        .collect()
}

fn time_figure<'a>(d: &Data<'a>) -> Figure<'a> {
    let (name, x_desc, records, xs, groups) = (d.name, d.x_desc, d.records, &d.xs[..], &d.groups);
    let series = per_group(groups, Marker::Filled, |members| {
        members
            .iter()
            .filter_map(|&i| records[i].summary.time_to_tolerance.map(|t| (xs[i], t)))
            .collect()
    });
    Figure {
        file: "time_to_0.01.svg",
        title: format!("{name}: time to 0.01 m{}", groups.note()),
        x_desc,
        y_desc: "time_to_0.01 [s]",
        log_y: false,
        series,
        legend: group_entries(groups, Marker::Filled, "time_to_0.01 (converged runs)", CONVERGED),
    }
}

/// The outcomes, by marker: converged (filled), not converged (hollow), diverged (a cross at
/// the last distance); by colour the groups, or the outcomes when there is one group.
fn distance_figure<'a>(d: &Data<'a>) -> Figure<'a> {
    let (name, x_desc, records, xs, groups) = (d.name, d.x_desc, d.records, &d.xs[..], &d.groups);
    let outcomes: [(&str, Marker, RGBColor, Pick<bool>); 3] = [
        ("converged", Marker::Filled, CONVERGED, |r| {
            r.summary.time_to_tolerance.is_some()
        }),
        ("not converged", Marker::Hollow, NOT_CONVERGED, |r| {
            r.summary.time_to_tolerance.is_none() && !r.summary.diverged
        }),
        ("diverged (last distance)", Marker::Cross, DIVERGED, |r| {
            r.summary.diverged
        }),
    ];
    let single = groups.key.is_none();
    let mut series = Vec::new();
    for (g, (_, members)) in groups.members.iter().enumerate() {
        for (_, marker, color, pick) in outcomes {
            series.push(Series {
                color: if single { color } else { groups.color(g) },
                marker,
                points: members
                    .iter()
                    .filter(|&&i| pick(&records[i]))
                    .map(|&i| (xs[i], records[i].summary.final_distance.max(1e-9)))
                    .collect(),
            });
        }
    }
    let mut legend = if single {
        Vec::new()
    } else {
        group_entries(groups, Marker::Filled, "", CONVERGED)
    };
    legend.extend(outcomes.iter().map(|&(label, marker, color, _)| Entry {
        label: label.to_string(),
        color: if single { color } else { GREY },
        marker,
    }));
    Figure {
        file: "final_distance.svg",
        title: format!("{name}: final distance{}", groups.note()),
        x_desc,
        y_desc: "final distance [m] (log)",
        log_y: true,
        series,
        legend,
    }
}

fn success_figure<'a>(d: &Data<'a>) -> Figure<'a> {
    let (name, x_desc, records, xs, groups) = (d.name, d.x_desc, d.records, &d.xs[..], &d.groups);
    let series = per_group(groups, Marker::Line, |members| {
        success_rate(
            members
                .iter()
                .map(|&i| (xs[i], records[i].summary.time_to_tolerance.is_some())),
        )
    });
    Figure {
        file: "success_rate.svg",
        title: format!("{name}: success rate{}", groups.note()),
        x_desc,
        y_desc: "converged fraction",
        log_y: false,
        series,
        legend: group_entries(groups, Marker::Line, "converged fraction", CONVERGED),
    }
}

fn rate_figure<'a>(name: &str, x_desc: &'a str, records: &[Record], xs: &[f64]) -> Figure<'a> {
    let rates: [(&str, RGBColor, Marker, Pick<Option<f64>>); 3] = [
        ("measured (full model)", CONVERGED, Marker::Filled, |r| {
            r.measured_rate
        }),
        ("averaged model (Floquet)", AVERAGED, Marker::Line, |r| {
            r.averaged_rate
        }),
        ("Theorem 1's proof", THEOREM, Marker::Line, |r| r.theorem1_rate),
    ];
    Figure {
        file: "rate.svg",
        title: format!("{name}: exponential rate of the distance"),
        x_desc,
        y_desc: "rate [1/s]",
        log_y: false,
        series: rates
            .iter()
            .map(|&(_, color, marker, pick)| Series {
                color,
                marker,
                points: sorted(
                    (0..records.len())
                        .filter_map(|i| pick(&records[i]).map(|v| (xs[i], v)))
                        .collect(),
                ),
            })
            .collect(),
        legend: rates
            .iter()
            .map(|&(label, color, marker, _)| Entry {
                label: label.to_string(),
                color,
                marker,
            })
            .collect(),
    }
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

fn draw(dir: &Path, figure: &Figure) -> Result<()> {
    let path = dir.join(figure.file);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        root.fill(&WHITE)?;
        let (area, legend_area) = root.split_horizontally(SIZE.0 - LEGEND_WIDTH);
        let log_y = figure.log_y;
        let all = || figure.series.iter().flat_map(|s| s.points.iter());
        let transform = |v: f64| if log_y { v.log10() } else { v };
        let x_range = padded(all().map(|p| p.0));
        let mut y_range = padded(all().map(|p| transform(p.1)));
        if log_y {
            // Whole decades, so that each label is a plain power of ten.
            y_range = y_range.start.floor()..y_range.end.ceil().max(y_range.start.floor() + 1.0);
        } else if y_range.start > 0.0 && y_range.start < 0.3 * y_range.end {
            y_range.start = 0.0;
        }
        let decades = (y_range.end - y_range.start).round() as usize;
        let mut chart = ChartBuilder::on(&area)
            .caption(&figure.title, (FONT, 18))
            .margin(14)
            .x_label_area_size(44)
            .y_label_area_size(70)
            .build_cartesian_2d(x_range, y_range)?;
        let mut mesh = chart.configure_mesh();
        mesh.x_desc(figure.x_desc)
            .y_desc(figure.y_desc)
            .axis_desc_style((FONT, 15))
            .label_style((FONT, 12))
            .light_line_style(WHITE.mix(0.0));
        let log_label = |v: &f64| {
            if (v - v.round()).abs() < 1e-9 {
                log_label(10f64.powf(*v))
            } else {
                String::new()
            }
        };
        let linear_label = |v: &f64| format!("{v:.3}");
        if log_y {
            mesh.y_labels(decades + 1).y_label_formatter(&log_label);
        } else {
            mesh.y_label_formatter(&linear_label);
        }
        mesh.draw()?;
        for s in &figure.series {
            let color = s.color;
            let points: Vec<(f64, f64)> = s.points.iter().map(|&(x, y)| (x, transform(y))).collect();
            if s.marker == Marker::Line {
                chart.draw_series(LineSeries::new(points.clone(), color.stroke_width(2)))?;
            }
            match s.marker {
                Marker::Filled | Marker::Line => {
                    chart.draw_series(points.iter().map(|&p| Circle::new(p, 3, color.filled())))?;
                }
                Marker::Hollow => {
                    chart.draw_series(points.iter().map(|&p| Circle::new(p, 4, color.stroke_width(2))))?;
                }
                Marker::Cross => {
                    chart.draw_series(points.iter().map(|&p| Cross::new(p, 4, color.stroke_width(2))))?;
                }
            }
        }
        for (k, entry) in figure.legend.iter().enumerate() {
            let y = 60 + 22 * k as i32;
            let (at, color) = ((14, y), entry.color);
            match entry.marker {
                Marker::Filled => legend_area.draw(&Circle::new(at, 4, color.filled()))?,
                Marker::Hollow => legend_area.draw(&Circle::new(at, 4, color.stroke_width(2)))?,
                Marker::Cross => legend_area.draw(&Cross::new(at, 4, color.stroke_width(2)))?,
                Marker::Line => {
                    legend_area.draw(&PathElement::new([(4, y), (24, y)], color.stroke_width(2)))?
                }
            }
            legend_area.draw(&Text::new(entry.label.clone(), (32, y - 7), (FONT, 13)))?;
        }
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
