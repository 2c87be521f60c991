//! `trajectory.svg`: the three panels of the paper's Figure 3, x(t), y(t) and the path, and the
//! orbit centre's distance to the target on a log scale (exponential convergence is a straight
//! line there). Each polyline keeps only the points that move it by a pixel.

use anyhow::{Context, Result};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use std::ops::Range;
use std::path::Path;

/// One law's trajectory as (t, x, y, distance of the orbit centre) points.
pub struct Trace {
    pub label: String,
    pub color: RGBColor,
    pub points: Vec<[f64; 4]>,
}

pub struct Figure<'a> {
    pub title: String,
    pub start: (f64, f64),
    pub target: (f64, f64),
    pub traces: &'a [Trace],
}

pub const THIRD_ORDER_COLOR: RGBColor = RGBColor(31, 119, 180);
pub const FIRST_ORDER_COLOR: RGBColor = RGBColor(214, 39, 40);
pub const BOUNDED_COLOR: RGBColor = RGBColor(148, 103, 189);
const START_COLOR: RGBColor = RGBColor(44, 160, 44);

const SIZE: (u32, u32) = (2000, 540);
const FONT: &str = "sans-serif";

pub fn write_svg(path: &Path, figure: &Figure) -> Result<()> {
    let mut svg = String::new();
    draw(&mut svg, figure).with_context(|| format!("drawing {}", path.display()))?;
    std::fs::write(path, svg).with_context(|| format!("writing {}", path.display()))
}

fn draw(svg: &mut String, figure: &Figure) -> Result<()> {
    let root = SVGBackend::with_string(svg, SIZE).into_drawing_area();
    root.fill(&WHITE)?;
    let body = root.titled(&figure.title, (FONT, 22))?;
    let panels = body.split_evenly((1, 4));
    let t_end = figure
        .traces
        .iter()
        .filter_map(|trace| trace.points.last().map(|p| p[0]))
        .fold(0.0, f64::max);
    time_panel(
        &panels[0],
        figure,
        t_end,
        1,
        "x [m]",
        figure.target.0,
        "target x_d",
    )?;
    time_panel(
        &panels[1],
        figure,
        t_end,
        2,
        "y [m]",
        figure.target.1,
        "target y_d",
    )?;
    path_panel(&panels[2], figure)?;
    distance_panel(&panels[3], figure, t_end)?;
    root.present()?;
    Ok(())
}

/// Coordinate `column` of the traces against time, with the target value dashed.
fn time_panel(
    area: &DrawingArea<SVGBackend, Shift>,
    figure: &Figure,
    t_end: f64,
    column: usize,
    label: &str,
    target: f64,
    target_label: &str,
) -> Result<()> {
    let values = figure
        .traces
        .iter()
        .flat_map(|trace| trace.points.iter().map(move |p| p[column]));
    let range = padded(values.chain([target]));
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..t_end.max(f64::MIN_POSITIVE), range)?;
    chart
        .configure_mesh()
        .x_desc("t [s]")
        .y_desc(label)
        .axis_desc_style((FONT, 16))
        .label_style((FONT, 13))
        .light_line_style(WHITE.mix(0.0))
        .draw()?;
    for trace in figure.traces {
        chart
            .draw_series(LineSeries::new(
                pixel_steps(&chart, trace.points.iter().map(|p| (p[0], p[column]))),
                trace.color.stroke_width(2),
            ))?
            .label(&trace.label)
            .legend(legend_line(trace.color));
    }
    chart
        .draw_series(DashedLineSeries::new(
            [(0.0, target), (t_end, target)],
            8,
            5,
            BLACK.stroke_width(1),
        ))?
        .label(target_label)
        .legend(legend_dashes);
    let points = figure
        .traces
        .iter()
        .flat_map(|trace| trace.points.iter().map(|p| (p[0], p[column])));
    legend(&mut chart, points)
}

/// The planar path y against x, equal scales, with the start and the target marked.
fn path_panel(area: &DrawingArea<SVGBackend, Shift>, figure: &Figure) -> Result<()> {
    let points = || figure.traces.iter().flat_map(|trace| trace.points.iter());
    let x_range = padded(points().map(|p| p[1]).chain([figure.start.0, figure.target.0]));
    let y_range = padded(points().map(|p| p[2]).chain([figure.start.1, figure.target.1]));
    let (x_range, y_range) = equal_spans(x_range, y_range);
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(x_range, y_range)?;
    chart
        .configure_mesh()
        .x_desc("x [m]")
        .y_desc("y [m]")
        .axis_desc_style((FONT, 16))
        .label_style((FONT, 13))
        .light_line_style(WHITE.mix(0.0))
        .draw()?;
    for trace in figure.traces {
        chart
            .draw_series(LineSeries::new(
                pixel_steps(&chart, trace.points.iter().map(|p| (p[1], p[2]))),
                trace.color.stroke_width(1),
            ))?
            .label(&trace.label)
            .legend(legend_line(trace.color));
    }
    chart
        .draw_series([Circle::new(figure.start, 6, START_COLOR.filled())])?
        .label(format!("start ({}, {})", figure.start.0, figure.start.1))
        .legend(|(x, y)| Circle::new((x + 10, y), 5, START_COLOR.filled()));
    chart
        .draw_series([Cross::new(figure.target, 8, BLACK.stroke_width(2))])?
        .label(format!("target ({}, {})", figure.target.0, figure.target.1))
        .legend(|(x, y)| Cross::new((x + 10, y), 5, BLACK.stroke_width(2)));
    let marks = [figure.start, figure.target];
    legend(&mut chart, points().map(|p| (p[1], p[2])).chain(marks))
}

/// A log axis' label in plain numbers: 0.001, 0.02, 1, 100 (two significant digits), or 1e-5
/// beyond four places either way.
pub fn log_label(v: f64) -> String {
    let k = v.log10().floor() as i32;
    let mantissa = (v / 10f64.powi(k) * 10.0).round() / 10.0;
    match k {
        0..=4 => format!("{}", mantissa * 10f64.powi(k)),
        -4..=-1 => format!(
            "{:.*}",
            (-k) as usize + usize::from(mantissa.fract() != 0.0),
            mantissa * 10f64.powi(k)
        ),
        _ if mantissa == 1.0 => format!("1e{k}"),
        _ => format!("{mantissa}e{k}"),
    }
}

/// The orbit centre's distance to the target against time, log scale, with the 0.01 m line.
fn distance_panel(area: &DrawingArea<SVGBackend, Shift>, figure: &Figure, t_end: f64) -> Result<()> {
    let distances = figure.traces.iter().flat_map(|t| t.points.iter().map(|p| p[3]));
    let positive = distances.filter(|d| d.is_finite() && *d > 0.0);
    let (low, high) = positive.fold((TOLERANCE, TOLERANCE), |(lo, hi), d| (lo.min(d), hi.max(d)));
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(
            0.0..t_end.max(f64::MIN_POSITIVE),
            (low.max(1e-12) * 0.5..high * 2.0).log_scale(),
        )?;
    chart
        .configure_mesh()
        .x_desc("t [s]")
        .y_desc("orbit centre to target [m]")
        .axis_desc_style((FONT, 16))
        .label_style((FONT, 13))
        .y_label_formatter(&|v| log_label(*v))
        .light_line_style(WHITE.mix(0.0))
        .draw()?;
    let floor = low.max(1e-12) * 0.5;
    for trace in figure.traces {
        let points = trace.points.iter().map(|p| (p[0], p[3].max(floor)));
        chart.draw_series(LineSeries::new(
            pixel_steps(&chart, points),
            trace.color.stroke_width(2),
        ))?;
    }
    chart.draw_series(DashedLineSeries::new(
        [(0.0, TOLERANCE), (t_end, TOLERANCE)],
        8,
        5,
        BLACK.stroke_width(1),
    ))?;
    Ok(())
}

/// The distance `time_to_0.01` refers to.
const TOLERANCE: f64 = esc_core::simulate::CONVERGENCE_TOLERANCE;

/// The points that land on another pixel of `chart` than the point kept before them, and the
/// last one: what the SVG can show of a polyline (a converged run repeats its pixels for
/// thousands of rows).
fn pixel_steps<X: Ranged<ValueType = f64>, Y: Ranged<ValueType = f64>>(
    chart: &ChartContext<'_, SVGBackend<'_>, Cartesian2d<X, Y>>,
    points: impl Iterator<Item = (f64, f64)>,
) -> Vec<(f64, f64)> {
    let mut kept: Vec<(f64, f64)> = Vec::new();
    let mut last_pixel = None;
    let mut last_point = None;
    for p in points {
        let pixel = chart.backend_coord(&p);
        if last_pixel != Some(pixel) {
            kept.push(p);
            last_pixel = Some(pixel);
            last_point = None;
        } else {
            last_point = Some(p);
        }
    }
    kept.extend(last_point);
    kept
}

fn legend_line(color: RGBColor) -> impl Fn((i32, i32)) -> PathElement<(i32, i32)> {
    move |(x, y)| PathElement::new([(x, y), (x + 20, y)], color.stroke_width(2))
}

fn legend_dashes((x, y): (i32, i32)) -> DashedPathElement<std::array::IntoIter<(i32, i32), 2>, i32> {
    DashedPathElement::new([(x, y), (x + 20, y)], 6, 4, BLACK.stroke_width(1))
}

type Chart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Draws the legend in the corner of the panel with the fewest data points.
fn legend<'a, 'b: 'a>(chart: &mut Chart<'a, 'b>, points: impl Iterator<Item = (f64, f64)>) -> Result<()> {
    let (x, y) = (chart.x_range(), chart.y_range());
    let mut counts = [0usize; 4];
    for (px, py) in points {
        let right = (px - x.start) / (x.end - x.start) > 0.55;
        let top = (py - y.start) / (y.end - y.start) > 0.7;
        let bottom = (py - y.start) / (y.end - y.start) < 0.3;
        let left = (px - x.start) / (x.end - x.start) < 0.45;
        counts[0] += usize::from(top && right);
        counts[1] += usize::from(top && left);
        counts[2] += usize::from(bottom && right);
        counts[3] += usize::from(bottom && left);
    }
    let corners = [
        SeriesLabelPosition::UpperRight,
        SeriesLabelPosition::UpperLeft,
        SeriesLabelPosition::LowerRight,
        SeriesLabelPosition::LowerLeft,
    ];
    let emptiest = (0..4).min_by_key(|&k| counts[k]).unwrap_or(0);
    chart
        .configure_series_labels()
        .position(corners[emptiest].clone())
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.4))
        .label_font((FONT, 13))
        .draw()?;
    Ok(())
}

/// The values' range with 5 % room on each side (and some room for a constant).
pub(crate) fn padded(values: impl Iterator<Item = f64>) -> Range<f64> {
    let (low, high) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if low > high {
        return -1.0..1.0;
    }
    let pad = ((high - low) * 0.05)
        .max(1e-3 * high.abs().max(low.abs()))
        .max(1e-9);
    low - pad..high + pad
}

/// Widens the narrower range so that a metre is as long on both axes of a square panel.
fn equal_spans(x: Range<f64>, y: Range<f64>) -> (Range<f64>, Range<f64>) {
    let span = (x.end - x.start).max(y.end - y.start);
    let centred = |r: Range<f64>| {
        let mid = 0.5 * (r.start + r.end);
        mid - 0.5 * span..mid + 0.5 * span
    };
    (centred(x), centred(y))
}

#[cfg(test)]
mod tests {

    #[test]
    fn log_labels_are_plain_numbers() {
        let labels: Vec<String> = [1e-5, 1e-4, 0.001, 0.002, 0.05, 1.0, 20.0, 1000.0, 1e5]
            .map(super::log_label)
            .into();
        assert_eq!(
            labels,
            ["1e-5", "0.0001", "0.001", "0.002", "0.05", "1", "20", "1000", "1e5"]
        );
    }
    use super::*;

    /// 100 000 rows of a run that converges monotonically: no polyline keeps more points than
    /// its panel has pixels along both axes (a curve that only falls visits at most that many).
    #[test]
    fn polylines_keep_what_the_pixels_show() {
        let points: Vec<[f64; 4]> = (0..100_000)
            .map(|k| {
                let t = 1e-3 * f64::from(k);
                let d = 0.85 * (-0.5 * t).exp();
                [t, 1.0 + d, -2.0 + 0.5 * d, d]
            })
            .collect();
        let traces = [Trace {
            label: "test".into(),
            color: THIRD_ORDER_COLOR,
            points,
        }];
        let figure = Figure {
            title: "test".into(),
            start: (1.85, -2.0),
            target: (1.0, -2.0),
            traces: &traces,
        };
        let mut svg = String::new();
        draw(&mut svg, &figure).unwrap();
        let lengths: Vec<usize> = svg
            .split("<polyline")
            .skip(1)
            .filter_map(|p| p.split("points=\"").nth(1)?.split('"').next())
            .map(|pts| pts.split_whitespace().count())
            .collect();
        let longest = lengths.iter().copied().max().unwrap();
        assert!(longest > 100 && longest <= 1000, "{lengths:?}");
        assert!(svg.len() < 120_000, "{} bytes", svg.len());
    }
}
