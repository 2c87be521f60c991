//! The run list: the product of every dimension of `esc sweep` (grids, ranges, random draws,
//! seeds, rings of starting points), in a fixed order, so that a run's index fixes its
//! parameters and seed on every machine.

use super::SweepArgs;
use anyhow::{anyhow, bail, Context, Result};
use esc_core::measurement::NoiseSource;
use esc_core::Scenario;

/// One value of a dimension: what the CSV shows and what it sets.
#[derive(Clone)]
pub(super) struct Point {
    pub(super) labels: Vec<String>,
    pub(super) assignments: Vec<(String, toml::Value)>,
}

struct Dimension {
    columns: Vec<String>,
    points: Vec<Point>,
}

/// The runs to do: the product of the dimensions, the last one varying fastest. A run is
/// made from its index when it is due, so the plan's size does not grow with the runs'.
pub(super) struct Plan {
    pub(super) columns: Vec<String>,
    dimensions: Vec<Dimension>,
    runs: usize,
}

impl Plan {
    /// The number of runs.
    pub(super) fn len(&self) -> usize {
        self.runs
    }

    /// Run `index`: each dimension's point, the labels and assignments in dimension order.
    pub(super) fn point(&self, index: usize) -> Point {
        let mut digits = vec![0; self.dimensions.len()];
        let mut rest = index;
        for (d, digit) in self.dimensions.iter().zip(&mut digits).rev() {
            *digit = rest % d.points.len();
            rest /= d.points.len();
        }
        let mut point = Point {
            labels: Vec::new(),
            assignments: Vec::new(),
        };
        for (d, &digit) in self.dimensions.iter().zip(&digits) {
            point.labels.extend(d.points[digit].labels.iter().cloned());
            point
                .assignments
                .extend(d.points[digit].assignments.iter().cloned());
        }
        point
    }
}

pub(super) fn plan(args: &SweepArgs, base: &Scenario) -> Result<Plan> {
    let known = Scenario::known_keys();
    let key_of = |option: &str, text: &str| -> Result<(String, String)> {
        let (key, rest) = text
            .split_once('=')
            .ok_or_else(|| anyhow!("{option} {text}: expected KEY=..., e.g. {}", example(option)))?;
        let key = key.trim().to_string();
        if !known.contains(&key) {
            bail!(
                "{option} {text}: `{key}` is not a scenario key; the sections and keys are listed by \
                 `esc scenario table1`"
            );
        }
        Ok((key, rest.trim().to_string()))
    };
    let mut dimensions = Vec::new();
    for text in &args.grid {
        let (key, values) = key_of("--grid", text)?;
        let points = values
            .split(',')
            .map(str::trim)
            .filter(|v| !v.is_empty())
            .map(|v| Point {
                labels: vec![v.to_string()],
                assignments: vec![(key.clone(), esc_core::scenario::parse_value(v))],
            })
            .collect::<Vec<_>>();
        if points.is_empty() {
            bail!("--grid {text}: no values; list them as {key}=V1,V2,...");
        }
        dimensions.push(Dimension {
            columns: vec![key],
            points,
        });
    }
    for text in &args.range {
        let (key, spec) = key_of("--range", text)?;
        let parts: Vec<&str> = spec.split(':').collect();
        let bad = || {
            anyhow!(
                "--range {text}: expected {key}=START:STOP:N with finite START, STOP and an integer N ≥ 1"
            )
        };
        let [start, stop, n] = parts[..] else {
            return Err(bad());
        };
        let (start, stop) = (number(start).ok_or_else(bad)?, number(stop).ok_or_else(bad)?);
        let n: usize = n.trim().parse().ok().filter(|n| *n >= 1).ok_or_else(bad)?;
        let points = (0..n)
            .map(|i| {
                let v = if n == 1 {
                    start
                } else {
                    start + (stop - start) * i as f64 / (n - 1) as f64
                };
                Point {
                    labels: vec![format!("{v}")],
                    assignments: vec![(key.clone(), value_for(base, &key, v))],
                }
            })
            .collect();
        dimensions.push(Dimension {
            columns: vec![key],
            points,
        });
    }
    if !args.uniform.is_empty() {
        let mut bounds = Vec::new();
        for text in &args.uniform {
            let (key, spec) = key_of("--uniform", text)?;
            let bad = || anyhow!("--uniform {text}: expected {key}=LOW:HIGH with finite LOW ≤ HIGH");
            let (low, high) = spec.split_once(':').ok_or_else(bad)?;
            let (low, high) = (number(low).ok_or_else(bad)?, number(high).ok_or_else(bad)?);
            if low > high {
                return Err(bad());
            }
            bounds.push((key, low, high));
        }
        if args.draws == 0 {
            bail!("--draws 0: must be at least 1");
        }
        let mut rng = NoiseSource::new(args.draw_seed);
        let points = (0..args.draws)
            .map(|_| {
                let values: Vec<(String, f64)> = bounds
                    .iter()
                    .map(|(key, low, high)| (key.clone(), low + (high - low) * rng.uniform()))
                    .collect();
                Point {
                    labels: values.iter().map(|(_, v)| format!("{v}")).collect(),
                    assignments: values
                        .iter()
                        .map(|(k, v)| (k.clone(), value_for(base, k, *v)))
                        .collect(),
                }
            })
            .collect();
        dimensions.push(Dimension {
            columns: bounds.into_iter().map(|b| b.0).collect(),
            points,
        });
    }
    if let Some(n) = args.seeds {
        if n == 0 {
            bail!("--seeds 0: must be at least 1");
        }
        dimensions.push(Dimension {
            columns: vec!["measurement.seed".to_string()],
            points: (1..=n)
                .map(|seed| Point {
                    labels: vec![seed.to_string()],
                    assignments: vec![("measurement.seed".to_string(), toml::Value::Integer(seed as i64))],
                })
                .collect(),
        });
    }
    if !args.ic_ring.is_empty() {
        let mut points = Vec::new();
        for text in &args.ic_ring {
            let (radius, n) = ring(text)?;
            for k in 0..n {
                let angle = 360.0 * k as f64 / n as f64;
                let (sin, cos) = angle.to_radians().sin_cos();
                let (x0, y0) = (base.objective.xd + radius * cos, base.objective.yd + radius * sin);
                points.push(Point {
                    labels: vec![format!("{radius}"), format!("{angle}")],
                    assignments: vec![
                        ("robot.x0".to_string(), toml::Value::Float(x0)),
                        ("robot.y0".to_string(), toml::Value::Float(y0)),
                    ],
                });
            }
        }
        dimensions.push(Dimension {
            columns: vec!["ring_radius".to_string(), "ring_angle_deg".to_string()],
            points,
        });
    }
    if dimensions.is_empty() {
        bail!("nothing to sweep: give --grid, --range, --uniform, --seeds or --ic-ring");
    }
    let runs = dimensions
        .iter()
        .try_fold(1usize, |runs, d| runs.checked_mul(d.points.len()))
        .ok_or_else(|| anyhow!("the sweep's dimensions multiply to more runs than this machine can count"))?;
    let plan = Plan {
        columns: dimensions.iter().flat_map(|d| d.columns.clone()).collect(),
        dimensions,
        runs,
    };
    // Every run's values are checked before any runs, so a bad value is reported at once.
    for i in 0..plan.len() {
        let run = plan.point(i);
        base.with_overrides(run.assignments)
            .with_context(|| format!("in the sweep's values ({})", run.labels.join(", ")))?;
    }
    Ok(plan)
}

fn example(option: &str) -> &'static str {
    match option {
        "--grid" => "--grid law.epsilon=0.001,0.002",
        "--range" => "--range measurement.delay=0:0.25:51",
        _ => "--uniform measurement.delay=0:0.25",
    }
}

fn number(text: &str) -> Option<f64> {
    text.trim().parse::<f64>().ok().filter(|v| v.is_finite())
}

/// An integer key (measurement.seed, law.kappa, objective.power) takes a rounded value.
fn value_for(base: &Scenario, key: &str, v: f64) -> toml::Value {
    let doc = toml::Table::try_from(base).expect("a scenario always serialises");
    let is_integer = key
        .split_once('.')
        .and_then(|(s, k)| doc.get(s)?.get(k).map(|x| x.is_integer()))
        .unwrap_or(false);
    if is_integer {
        toml::Value::Integer(v.round() as i64)
    } else {
        toml::Value::Float(v)
    }
}

fn ring(text: &str) -> Result<(f64, usize)> {
    let bad = |why: &str| anyhow!("--ic-ring {text}: {why}; expected radius=R,n=N, e.g. radius=0.85,n=16");
    let (mut radius, mut n) = (None, None);
    for part in text.split(',') {
        let (k, v) = part
            .split_once('=')
            .ok_or_else(|| bad("each part is name=value"))?;
        match k.trim() {
            "radius" => {
                radius = Some(
                    number(v)
                        .filter(|r| *r > 0.0)
                        .ok_or_else(|| bad("radius must be > 0"))?,
                )
            }
            "n" => {
                n = Some(
                    v.trim()
                        .parse::<usize>()
                        .ok()
                        .filter(|n| *n >= 1)
                        .ok_or_else(|| bad("n must be an integer ≥ 1"))?,
                )
            }
            other => return Err(bad(&format!("unknown part `{other}`"))),
        }
    }
    Ok((
        radius.ok_or_else(|| bad("radius is missing"))?,
        n.ok_or_else(|| bad("n is missing"))?,
    ))
}
