//! Bad numbers are refused before the run: a property test draws real keys across their valid
//! ranges, from 1e-300 to 1e300, and every run is either refused up front (`validate` or
//! `preflight`, by name) or gives finite samples only.

use esc_core::scenario::keys::{KeyType, Range, KEYS};
use esc_core::simulate::preflight;
use esc_core::{preset, run, Scenario, ScenarioError};

/// SplitMix64: the draws are the same on every machine.
struct Draws(u64);

impl Draws {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A magnitude log-uniform in [1e-300, 1e300].
    fn magnitude(&mut self) -> f64 {
        10f64.powf(-300.0 + 600.0 * self.unit())
    }

    /// A value inside `range` (1 + a magnitude above one).
    fn inside(&mut self, range: Range) -> f64 {
        let m = self.magnitude();
        match range {
            Range::AboveOne => 1.0 + m,
            Range::Finite if self.unit() < 0.5 => -m,
            _ => m,
        }
    }
}

/// Runs longer than this many integration steps are skipped (the property is about the
/// numbers, not about patience).
const MOST_STEPS: f64 = 2e5;

fn finite_samples(s: &Scenario) -> Result<(), String> {
    let mut bad = None;
    run(s, |row| {
        let values = [
            row.time,
            row.x,
            row.y,
            row.theta,
            row.j,
            row.j_measured,
            row.v,
            row.h,
            row.x_avg,
            row.y_avg,
        ];
        if bad.is_none() && !values.iter().all(|v| v.is_finite()) {
            bad = Some(format!("{row:?}"));
        }
    })
    .map_err(|e| format!("refused by run after passing preflight: {e}"))?;
    bad.map_or(Ok(()), Err)
}

#[test]
fn every_drawn_run_is_refused_up_front_or_finite() {
    let real_keys: Vec<_> = KEYS
        .iter()
        .filter(|k| k.ty == KeyType::Real && k.range != Range::Any)
        .collect();
    let mut draws = Draws(22);
    let (mut refused, mut ran, mut skipped) = (0, 0, 0);
    for base in ["table1", "burger-light-gaussian", "burger-lamp"] {
        let mut base = preset(base).unwrap();
        base.sim.t_end = 0.5;
        for _ in 0..150 {
            let key = real_keys[(draws.next() % real_keys.len() as u64) as usize];
            let value = draws.inside(key.range);
            let Ok(s) = base.with_overrides(vec![(key.name.to_string(), toml::Value::Float(value))]) else {
                refused += 1;
                continue;
            };
            if s.sim.t_end / s.step() > MOST_STEPS || s.sim.t_end / s.sim.output_interval > MOST_STEPS {
                skipped += 1;
                continue;
            }
            match preflight(&s) {
                Err(ScenarioError::Overflow {
                    key: blamed, largest, ..
                }) => {
                    assert!(largest.is_finite(), "{}: {largest}", key.name);
                    assert!(!blamed.is_empty());
                    refused += 1;
                }
                Err(_) => refused += 1,
                Ok(()) => {
                    finite_samples(&s).unwrap_or_else(|e| panic!("`{}` = {value:e}: {e}", key.name));
                    ran += 1;
                }
            }
        }
    }
    println!("{ran} ran with finite samples, {refused} refused up front, {skipped} too long to run here");
    assert!(ran > 100 && refused > 20, "{ran} ran, {refused} refused");
}

/// `law.c = 1e308` on Table 1 is refused by name with the largest c whose first steps stay
/// finite, and that value runs with finite samples.
#[test]
fn an_overflowing_gain_is_refused_with_the_largest_that_works() {
    let s = preset("table1")
        .unwrap()
        .with_assignments(&["law.c=1e308", "sim.t_end=0.5"])
        .unwrap();
    let Err(ScenarioError::Overflow { key, value, largest }) = preflight(&s) else {
        panic!("law.c = 1e308 was not refused as an overflow");
    };
    assert_eq!((key.as_str(), value), ("law.c", 1e308));
    assert!(largest > 1.5 && largest < 1e308, "{largest}");
    let works = s.with_assignments(&[&format!("law.c={largest:e}")]).unwrap();
    assert_eq!(preflight(&works), Ok(()));
    finite_samples(&works).unwrap();
}
