//! Refusing a scenario whose numbers overflow before it runs: its first sample and first
//! steps must be finite, and when they are not, the key to blame and the largest value of it
//! that works are named.

use super::{DivergenceReason, Simulation};
use crate::scenario::keys::{KeyType, KEYS};
use crate::scenario::{Scenario, ScenarioError};

/// Integration steps the check takes after the first sample.
const STEPS: f64 = 100.0;
/// Halvings of the exponent's interval when searching the largest value that works.
const BISECTIONS: usize = 60;

/// Refuses `s` when its first sample or first steps are not finite
/// ([`ScenarioError::Overflow`]), naming the key whose default value avoids it and the largest
/// value of that key that keeps the numbers finite; other errors are [`Scenario::validate`]'s.
pub fn preflight(s: &Scenario) -> Result<(), ScenarioError> {
    if !overflows(s)? {
        return Ok(());
    }
    let defaults = Scenario::default();
    for key in KEYS.iter().filter(|k| k.ty == KeyType::Real) {
        let (Some(value), Some(default)) = (real(s, key.name), real(&defaults, key.name)) else {
            continue;
        };
        if value == default || !works(&with(s, key.name, default)) {
            continue;
        }
        return Err(ScenarioError::Overflow {
            key: key.name.to_string(),
            value,
            largest: largest_working(s, key.name, default, value),
        });
    }
    Err(ScenarioError::OverflowUnattributed)
}

/// Whether the first sample, or a state within the first steps, is not finite.
fn overflows(s: &Scenario) -> Result<bool, ScenarioError> {
    let mut sim = Simulation::new(s)?;
    let first = sim.sample();
    let values = [
        first.x,
        first.y,
        first.theta,
        first.j,
        first.j_measured,
        first.v,
        first.h,
    ];
    if !values.iter().all(|v| v.is_finite()) {
        return Ok(true);
    }
    sim.advance_to((STEPS * s.step()).min(s.sim.t_end));
    Ok(sim
        .divergence()
        .is_some_and(|d| d.reason == DivergenceReason::NonFinite))
}

/// Whether `s` is valid and its first steps finite.
fn works(s: &Option<Scenario>) -> bool {
    s.as_ref().is_some_and(|s| overflows(s) == Ok(false))
}

/// The value of `default` between it and `value` (on a log scale when both have one sign)
/// farthest from `default` for which the numbers stay finite.
fn largest_working(s: &Scenario, key: &str, default: f64, value: f64) -> f64 {
    let log_scale = default != 0.0 && default.signum() == value.signum();
    let at = |x: f64| if log_scale { default.signum() * x.exp() } else { x };
    let (mut good, mut bad) = match log_scale {
        true => (default.abs().ln(), value.abs().ln()),
        false => (default, value),
    };
    for _ in 0..BISECTIONS {
        let mid = 0.5 * (good + bad);
        if works(&with(s, key, at(mid))) {
            good = mid;
        } else {
            bad = mid;
        }
    }
    at(good)
}

fn with(s: &Scenario, key: &str, value: f64) -> Option<Scenario> {
    s.with_overrides(vec![(key.to_string(), toml::Value::Float(value))])
        .ok()
}

fn real(s: &Scenario, key: &str) -> Option<f64> {
    crate::scenario::keys::value_in(s, key)?.as_float()
}
