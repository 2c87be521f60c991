//! The values of the flags that make a sweep's dimensions, each a type clap parses (`--grid`,
//! `--range`, `--uniform`, `--ic-ring`, and the counts of `--seeds` and `--draws`), so a bad value
//! is refused with its flag and value before anything runs; and the [`Dimension`] each makes
//! over the base scenario.

use super::plan::{Dimension, Point};
use esc_core::measurement::NoiseSource;
use esc_core::Scenario;
use std::fmt;
use std::str::FromStr;

/// Why a dimension flag's value is refused; clap names the flag and the value before it.
#[derive(Debug, Clone, PartialEq)]
pub enum FlagError {
    /// No `KEY=` before the values.
    NoKey { example: &'static str },
    /// The key is not a scenario key.
    UnknownKey { key: String },
    /// `--grid KEY=` without values.
    NoValues { key: String },
    /// The values after `KEY=` are not of the flag's `form`.
    Malformed {
        key: String,
        form: &'static str,
        rule: &'static str,
    },
    /// A part of `--ic-ring radius=R,n=N` is wrong.
    Ring { why: String },
    /// A count that is not a whole number.
    NotACount,
    /// A count of 0.
    Zero,
    /// A count beyond this machine's `usize`.
    TooMany,
}

impl fmt::Display for FlagError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NoKey { example } => write!(f, "expected KEY=..., e.g. {example}"),
            Self::UnknownKey { key } => write!(
                f,
                "`{key}` is not a scenario key; the sections and keys are listed by `esc scenario table1`"
            ),
            Self::NoValues { key } => write!(f, "no values; list them as {key}=V1,V2,..."),
            Self::Malformed { key, form, rule } => write!(f, "expected {key}={form} with {rule}"),
            Self::Ring { why } => write!(f, "{why}; expected radius=R,n=N, e.g. radius=0.85,n=16"),
            Self::NotACount => write!(f, "expected a whole number ≥ 1"),
            Self::Zero => write!(f, "must be at least 1"),
            Self::TooMany => write!(f, "more runs than this machine can count"),
        }
    }
}

impl std::error::Error for FlagError {}

/// `KEY=REST`, the key a scenario key, `example` the flag's example for a value without `=`.
fn key_of(text: &str, example: &'static str) -> Result<(String, String), FlagError> {
    let (key, rest) = text.split_once('=').ok_or(FlagError::NoKey { example })?;
    let key = key.trim().to_string();
    if !Scenario::known_keys().contains(&key) {
        return Err(FlagError::UnknownKey { key });
    }
    Ok((key, rest.trim().to_string()))
}

/// A count of runs ≥ 1 (`--seeds N`, `--draws N`).
pub fn parse_count(text: &str) -> Result<usize, FlagError> {
    let n: u64 = text.trim().parse().map_err(|_| FlagError::NotACount)?;
    if n == 0 {
        return Err(FlagError::Zero);
    }
    usize::try_from(n).map_err(|_| FlagError::TooMany)
}

/// What the numbers after `KEY=` of `--range` or `--uniform` must be.
struct Form {
    example: &'static str,
    form: &'static str,
    rule: &'static str,
}

const RANGE: Form = Form {
    example: "--range measurement.delay=0:0.25:51",
    form: "START:STOP:N",
    rule: "finite START, STOP and an integer N ≥ 1",
};

const UNIFORM: Form = Form {
    example: "--uniform measurement.delay=0:0.25",
    form: "LOW:HIGH",
    rule: "finite LOW ≤ HIGH",
};

/// `KEY=A:B...`, the value of `--range` and `--uniform`: the key and the `:`-separated parts.
struct NumberSpec {
    key: String,
    parts: Vec<String>,
    form: &'static Form,
}

impl NumberSpec {
    fn parse(text: &str, form: &'static Form) -> Result<Self, FlagError> {
        let (key, rest) = key_of(text, form.example)?;
        let parts = rest.split(':').map(|p| p.trim().to_string()).collect();
        Ok(Self { key, parts, form })
    }

    fn malformed(&self) -> FlagError {
        FlagError::Malformed {
            key: self.key.clone(),
            form: self.form.form,
            rule: self.form.rule,
        }
    }

    /// Part `i` as a finite number.
    fn number(&self, i: usize) -> Result<f64, FlagError> {
        self.parts
            .get(i)
            .and_then(|p| number(p))
            .ok_or_else(|| self.malformed())
    }
}

/// `--grid KEY=V1,V2,...`: a key over listed values.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    key: String,
    values: Vec<String>,
}

impl FromStr for Grid {
    type Err = FlagError;

    fn from_str(text: &str) -> Result<Self, FlagError> {
        let (key, values) = key_of(text, "--grid law.epsilon=0.001,0.002")?;
        let values: Vec<String> = values
            .split(',')
            .map(str::trim)
            .filter(|v| !v.is_empty())
            .map(String::from)
            .collect();
        if values.is_empty() {
            return Err(FlagError::NoValues { key });
        }
        Ok(Self { key, values })
    }
}

impl Grid {
    /// One point a listed value, labelled by its text.
    pub(super) fn dimension(&self) -> Dimension {
        let points = self
            .values
            .iter()
            .map(|v| Point {
                labels: vec![v.clone()],
                assignments: vec![(self.key.clone(), esc_core::scenario::parse_value(v))],
            })
            .collect();
        Dimension::listed(vec![self.key.clone()], points)
    }
}

/// `--range KEY=START:STOP:N`: a key over N evenly spaced values, both ends included.
#[derive(Debug, Clone, PartialEq)]
pub struct Range {
    key: String,
    start: f64,
    stop: f64,
    n: usize,
}

impl FromStr for Range {
    type Err = FlagError;

    fn from_str(text: &str) -> Result<Self, FlagError> {
        let spec = NumberSpec::parse(text, &RANGE)?;
        let [_, _, n] = &spec.parts[..] else {
            return Err(spec.malformed());
        };
        let n = n
            .parse()
            .ok()
            .filter(|n| *n >= 1)
            .ok_or_else(|| spec.malformed())?;
        Ok(Self {
            start: spec.number(0)?,
            stop: spec.number(1)?,
            n,
            key: spec.key,
        })
    }
}

impl Range {
    /// The N values, made when due; an integer key takes them rounded.
    pub(super) fn dimension(&self, base: &Scenario) -> Dimension {
        let Self { key, start, stop, n } = self.clone();
        let integer = is_integer(base, &key);
        Dimension {
            columns: vec![key.clone()],
            len: n,
            point: Box::new(move |i| {
                let v = if n == 1 {
                    start
                } else {
                    start + (stop - start) * i as f64 / (n - 1) as f64
                };
                Point {
                    labels: vec![format!("{v}")],
                    assignments: vec![(key.clone(), number_value(integer, v))],
                }
            }),
        }
    }
}

/// `--uniform KEY=LOW:HIGH`: a key drawn uniformly from [LOW, HIGH].
#[derive(Debug, Clone, PartialEq)]
pub struct Uniform {
    key: String,
    low: f64,
    high: f64,
}

impl FromStr for Uniform {
    type Err = FlagError;

    fn from_str(text: &str) -> Result<Self, FlagError> {
        let spec = NumberSpec::parse(text, &UNIFORM)?;
        let (low, high) = (spec.number(0)?, spec.number(1)?);
        if spec.parts.len() != 2 || low > high {
            return Err(spec.malformed());
        }
        Ok(Self {
            key: spec.key,
            low,
            high,
        })
    }
}

/// `draws` draws of every `--uniform` key together, from the seed `seed`. The draws are kept as
/// numbers (8 bytes a key a draw), their points made when due.
pub(super) fn uniform_dimension(uniform: &[Uniform], draws: usize, seed: u64, base: &Scenario) -> Dimension {
    let mut rng = NoiseSource::new(seed);
    let values: Vec<f64> = (0..draws)
        .flat_map(|_| {
            uniform
                .iter()
                .map(|u| u.low + (u.high - u.low) * rng.uniform())
                .collect::<Vec<_>>()
        })
        .collect();
    let keys: Vec<(String, bool)> = uniform
        .iter()
        .map(|u| (u.key.clone(), is_integer(base, &u.key)))
        .collect();
    Dimension {
        columns: keys.iter().map(|(k, _)| k.clone()).collect(),
        len: draws,
        point: Box::new(move |i| {
            let draw = &values[i * keys.len()..(i + 1) * keys.len()];
            Point {
                labels: draw.iter().map(|v| format!("{v}")).collect(),
                assignments: keys
                    .iter()
                    .zip(draw)
                    .map(|((k, integer), &v)| (k.clone(), number_value(*integer, v)))
                    .collect(),
            }
        }),
    }
}

/// `--seeds N`: measurement.seed = 1..N.
pub(super) fn seeds_dimension(n: usize) -> Dimension {
    Dimension {
        columns: vec!["measurement.seed".to_string()],
        len: n,
        point: Box::new(|i| {
            let seed = i as i64 + 1;
            Point {
                labels: vec![seed.to_string()],
                assignments: vec![("measurement.seed".to_string(), toml::Value::Integer(seed))],
            }
        }),
    }
}

/// `--ic-ring radius=R,n=N`: N starting points on a circle of radius R around the target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ring {
    radius: f64,
    n: usize,
}

impl FromStr for Ring {
    type Err = FlagError;

    fn from_str(text: &str) -> Result<Self, FlagError> {
        let bad = |why: &str| FlagError::Ring { why: why.to_string() };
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
        Ok(Self {
            radius: radius.ok_or_else(|| bad("radius is missing"))?,
            n: n.ok_or_else(|| bad("n is missing"))?,
        })
    }
}

/// Every ring's starting points, ring after ring, each from angle 0 (along +x) anticlockwise.
pub(super) fn ring_dimension(rings: &[Ring], base: &Scenario) -> Dimension {
    let mut points = Vec::new();
    for &Ring { radius, n } in rings {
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
    Dimension::listed(
        vec!["ring_radius".to_string(), "ring_angle_deg".to_string()],
        points,
    )
}

fn number(text: &str) -> Option<f64> {
    text.trim().parse::<f64>().ok().filter(|v| v.is_finite())
}

/// Whether the scenario's `key` holds an integer (measurement.seed, law.kappa, objective.power):
/// a value for it is then rounded.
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flag_values_parse_into_their_parts() {
        let grid: Grid = "law.c = 0.5, 2,".parse().unwrap();
        assert_eq!(grid.values, ["0.5", "2"]);
        let range: Range = "measurement.delay=0:0.25:51".parse().unwrap();
        assert_eq!((range.start, range.stop, range.n), (0.0, 0.25, 51));
        let uniform: Uniform = "law.c=5:15".parse().unwrap();
        assert_eq!((uniform.low, uniform.high), (5.0, 15.0));
        let ring: Ring = "n=16,radius=0.85".parse().unwrap();
        assert_eq!((ring.radius, ring.n), (0.85, 16));
        assert_eq!(parse_count("64"), Ok(64));
    }

    #[test]
    fn bad_flag_values_say_what_is_wrong() {
        let unknown = FlagError::UnknownKey {
            key: "law.foo".into(),
        };
        assert_eq!("law.foo=1,2".parse::<Grid>(), Err(unknown));
        assert_eq!(
            "law.c=".parse::<Grid>(),
            Err(FlagError::NoValues { key: "law.c".into() })
        );
        for bad in [
            "law.c",
            "law.c=1:2",
            "law.c=1:x:3",
            "law.c=1:2:0",
            "law.c=1:inf:3",
        ] {
            assert!(bad.parse::<Range>().is_err(), "{bad}");
        }
        for bad in ["law.c=2:1", "law.c=1", "law.c=nan:1"] {
            assert!(bad.parse::<Uniform>().is_err(), "{bad}");
        }
        for bad in ["radius=0.85", "n=3", "radius=0,n=3", "radius=1,n=0", "r=1,n=2"] {
            assert!(bad.parse::<Ring>().is_err(), "{bad}");
        }
        assert_eq!(parse_count("0"), Err(FlagError::Zero));
        assert_eq!(parse_count("-1"), Err(FlagError::NotACount));
        let range = "measurement.delay=0:0.25".parse::<Range>().unwrap_err();
        assert!(
            range.to_string().contains("measurement.delay=START:STOP:N"),
            "{range}"
        );
    }
}
