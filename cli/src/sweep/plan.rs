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

/// One dimension: its columns and its points, made from their index when due (a dimension of
/// 10⁵ seeds or range values holds none of them).
struct Dimension {
    columns: Vec<String>,
    len: usize,
    point: Box<dyn Fn(usize) -> Point + Send + Sync>,
}

impl Dimension {
    fn listed(columns: Vec<String>, points: Vec<Point>) -> Self {
        Self {
            columns,
            len: points.len(),
            point: Box::new(move |i| points[i].clone()),
        }
    }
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
            *digit = rest % d.len;
            rest /= d.len;
        }
        let mut point = Point {
            labels: Vec::new(),
            assignments: Vec::new(),
        };
        for (d, &digit) in self.dimensions.iter().zip(&digits) {
            let p = (d.point)(digit);
            point.labels.extend(p.labels);
            point.assignments.extend(p.assignments);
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
        dimensions.push(Dimension::listed(vec![key], points));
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
        let integer = is_integer(base, &key);
        let name = key.clone();
        dimensions.push(Dimension {
            columns: vec![key],
            len: n,
            point: Box::new(move |i| {
                let v = if n == 1 {
                    start
                } else {
                    start + (stop - start) * i as f64 / (n - 1) as f64
                };
                Point {
                    labels: vec![format!("{v}")],
                    assignments: vec![(name.clone(), number_value(integer, v))],
                }
            }),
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
        // The draws are kept as numbers (8 bytes a key a draw), their points made when due.
        let mut rng = NoiseSource::new(args.draw_seed);
        let draws: Vec<f64> = (0..args.draws)
            .flat_map(|_| {
                bounds
                    .iter()
                    .map(|(_, low, high)| low + (high - low) * rng.uniform())
                    .collect::<Vec<_>>()
            })
            .collect();
        let keys: Vec<(String, bool)> = bounds
            .iter()
            .map(|(k, _, _)| (k.clone(), is_integer(base, k)))
            .collect();
        let columns = keys.iter().map(|(k, _)| k.clone()).collect();
        dimensions.push(Dimension {
            columns,
            len: args.draws,
            point: Box::new(move |i| {
                let values = &draws[i * keys.len()..(i + 1) * keys.len()];
                Point {
                    labels: values.iter().map(|v| format!("{v}")).collect(),
                    assignments: keys
                        .iter()
                        .zip(values)
                        .map(|((k, integer), &v)| (k.clone(), number_value(*integer, v)))
                        .collect(),
                }
            }),
        });
    }
    if let Some(n) = args.seeds {
        if n == 0 {
            bail!("--seeds 0: must be at least 1");
        }
        let len =
            usize::try_from(n).map_err(|_| anyhow!("--seeds {n}: more runs than this machine can count"))?;
        dimensions.push(Dimension {
            columns: vec!["measurement.seed".to_string()],
            len,
            point: Box::new(|i| {
                let seed = i as i64 + 1;
                Point {
                    labels: vec![seed.to_string()],
                    assignments: vec![("measurement.seed".to_string(), toml::Value::Integer(seed))],
                }
            }),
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
        dimensions.push(Dimension::listed(
            vec!["ring_radius".to_string(), "ring_angle_deg".to_string()],
            points,
        ));
    }
    if dimensions.is_empty() {
        bail!("nothing to sweep: give --grid, --range, --uniform, --seeds or --ic-ring");
    }
    let runs = dimensions
        .iter()
        .try_fold(1usize, |runs, d| runs.checked_mul(d.len))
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
/// Whether the scenario's `key` holds an integer (a value for it is then rounded).
fn is_integer(base: &Scenario, key: &str) -> bool {
    let doc = toml::Table::try_from(base).expect("a scenario always serialises");
    key.split_once('.')
        .and_then(|(s, k)| doc.get(s)?.get(k).map(|x| x.is_integer()))
        .unwrap_or(false)
}

fn number_value(integer: bool, v: f64) -> toml::Value {
    if integer {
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
