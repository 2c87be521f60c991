//! `<ns>/esc/params`: a queryable that answers the robot's parameters (json) and accepts
//! validated updates of the tunable ones, `law.a` and `law.c`, as selector parameters
//! (`tb3_0/esc/params?law.c=20;law.a=0.01`); any other key is refused with the reason.
//!
//! A tunable gain stays within its safe range: a tenth to ten times the configured value, and
//! no condition of `esc check` may fail that passes at the configured gains (for the quartic,
//! Theorem 1's Ω bound grows with c a³). A refusal names the range.

use crate::node::control::RobotControl;
use crate::sync::lock;
use crate::transport::session::{declare_error, SessionError};
use esc_core::scenario::keys::{self, Key, KeyType};
use esc_core::Scenario;
use serde::ser::{Serialize, SerializeMap, Serializer};
use std::sync::LazyLock;
use std::sync::{Arc, Mutex};
use zenoh::query::Queryable;
use zenoh::Wait;

/// The keys that may change while the robot runs: the core key table's tunable ones.
pub static TUNABLE: LazyLock<Vec<&'static str>> = LazyLock::new(keys::tunable_keys);

/// How far a tunable gain may move from its configured value, either way.
pub const SAFE_FACTOR: f64 = 10.0;

/// A parameter's value, as both interfaces give it (json, ROS 2 ParameterValue).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    /// A boolean (`filter.enabled`).
    Bool(bool),
    /// An integer.
    Integer(i64),
    /// A number (NaN where the scenario has no value).
    Double(f64),
    /// The item of a choice (`law.order`).
    Text(&'static str),
}

/// The scenario keys the node exposes, in the order `<ns>/esc/params` lists them.
const EXPOSED: &[&str] = &[
    "law.order",
    "law.a",
    "law.c",
    "law.epsilon",
    "law.omega",
    "law.kappa",
    "filter.enabled",
    "filter.e",
    "control.rate_hz",
];

/// One parameter the node exposes: a scenario key of the core's table.
pub struct Entry {
    /// The scenario key, `law.a`.
    pub name: &'static str,
    key: &'static Key,
}

impl Entry {
    /// Its value in scenario `s`.
    pub fn value(&self, s: &Scenario) -> Value {
        let v = keys::value_in(s, self.name);
        match (self.key.ty, v) {
            (KeyType::Boolean, Some(toml::Value::Boolean(b))) => Value::Bool(b),
            (KeyType::Integer, Some(toml::Value::Integer(i))) => Value::Integer(i),
            (KeyType::Choice(c), Some(toml::Value::String(item))) => {
                Value::Text(c.items.iter().find(|(n, _)| *n == item).map_or("", |(n, _)| n))
            }
            (_, Some(toml::Value::Float(x))) => Value::Double(x),
            (_, Some(toml::Value::Integer(i))) => Value::Double(i as f64),
            _ => Value::Double(f64::NAN),
        }
    }

    /// What it is (the key table's description).
    pub fn description(&self) -> &'static str {
        self.key.description
    }
}

/// Every parameter the node exposes, in the order `<ns>/esc/params` lists them.
pub static ENTRIES: LazyLock<Vec<Entry>> = LazyLock::new(|| {
    EXPOSED
        .iter()
        .map(|name| Entry {
            name,
            key: keys::find(name).expect("the node exposes scenario keys"),
        })
        .collect()
});

/// The exposed parameter `name`, if the node exposes it.
pub fn entry(name: &str) -> Option<&'static Entry> {
    ENTRIES.iter().find(|e| e.name == name)
}

fn gain(s: &Scenario, key: &str) -> f64 {
    keys::value_in(s, key)
        .and_then(|v| v.as_float())
        .unwrap_or(f64::NAN)
}

/// The range a tunable gain may take: a tenth to ten times its configured value (None for a
/// key that is not tunable).
pub fn safe_range(configured: &Scenario, key: &str) -> Option<(f64, f64)> {
    TUNABLE.contains(&key).then(|| {
        let base = gain(configured, key);
        (base / SAFE_FACTOR, base * SAFE_FACTOR)
    })
}

/// The names of `esc check`'s failing conditions.
fn failing(s: &Scenario) -> Vec<&'static str> {
    esc_core::tuning::check(s)
        .conditions
        .iter()
        .filter(|c| c.status == esc_core::tuning::Status::Fail)
        .map(|c| c.name)
        .collect()
}

/// `next` if its gains are within [`SAFE_FACTOR`] of `configured`'s and it fails no condition
/// of `esc check` that `configured` passes.
fn within_safe_range(configured: &Scenario, next: Scenario) -> Result<Scenario, String> {
    for key in TUNABLE.iter() {
        let (base, value) = (gain(configured, key), gain(&next, key));
        let (low, high) = safe_range(configured, key).expect("a tunable key");
        if !(low..=high).contains(&value) {
            return Err(format!(
                "`{key}` = {value}: outside its safe range [{low}, {high}] (a tenth to ten times \
                 the configured {base})"
            ));
        }
    }
    let before = failing(configured);
    let new: Vec<&str> = failing(&next)
        .into_iter()
        .filter(|c| !before.contains(c))
        .collect();
    if new.is_empty() {
        Ok(next)
    } else {
        Err(format!(
            "law.a = {}, law.c = {}: `esc check` fails {} with these gains",
            next.law.a,
            next.law.c,
            new.join(", ")
        ))
    }
}

/// Applies `law.a=…;law.c=…` to `scenario` if every key is tunable and the result validates
/// and stays within the safe range around `configured`.
pub fn update_within(
    configured: &Scenario,
    scenario: &Scenario,
    assignments: &[(String, String)],
) -> Result<Scenario, String> {
    within_safe_range(configured, update(scenario, assignments)?)
}

/// Applies `law.a=…;law.c=…` to `scenario` if every key is tunable and the result validates.
pub fn update(scenario: &Scenario, assignments: &[(String, String)]) -> Result<Scenario, String> {
    let mut overrides = Vec::new();
    for (key, raw) in assignments {
        if !TUNABLE.contains(&key.as_str()) {
            return Err(format!(
                "`{key}` = {raw}: not tunable while running (tunable: {})",
                TUNABLE.join(", ")
            ));
        }
        let value: f64 = raw
            .parse()
            .map_err(|_| format!("`{key}` = {raw}: not a number"))?;
        overrides.push((key.clone(), toml::Value::Float(value)));
    }
    scenario.with_overrides(overrides).map_err(|e| e.to_string())
}

impl Serialize for Value {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match *self {
            Value::Bool(b) => s.serialize_bool(b),
            Value::Integer(i) => s.serialize_i64(i),
            // An integral double as an integer (`"law.c":10`), as the queryable has always
            // written it.
            Value::Double(x) if x.fract() == 0.0 && x.abs() < 9e15 => s.serialize_i64(x as i64),
            Value::Double(x) => s.serialize_f64(x),
            Value::Text(t) => s.serialize_str(t),
        }
    }
}

/// The exposed parameters of a scenario and the enable switch, in [`ENTRIES`]' order.
struct Described<'a> {
    scenario: &'a Scenario,
    enabled: bool,
}

impl Serialize for Described<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(ENTRIES.len() + 1))?;
        for e in ENTRIES.iter() {
            map.serialize_entry(e.name, &e.value(self.scenario))?;
        }
        map.serialize_entry("enabled", &self.enabled)?;
        map.end()
    }
}

/// The parameters as a json object (a value the scenario lacks is `null`).
pub fn describe(scenario: &Scenario, enabled: bool) -> String {
    serde_json::to_string(&Described { scenario, enabled }).expect("parameters always encode")
}

/// The gains the robot runs with: the configured scenario, the current one, and the control
/// loop they reach. Both parameter interfaces (this queryable and the ROS 2 services) change
/// them through [`Tuning::apply`], so one safe range holds for both.
pub struct Tuning {
    /// The scenario as configured: the centre of the safe ranges.
    pub configured: Scenario,
    current: Mutex<Scenario>,
    control: Arc<Mutex<RobotControl>>,
}

impl Tuning {
    /// The tuning of `control`, configured with `scenario`.
    pub fn new(scenario: Scenario, control: Arc<Mutex<RobotControl>>) -> Arc<Self> {
        Arc::new(Self {
            configured: scenario.clone(),
            current: Mutex::new(scenario),
            control,
        })
    }

    /// The scenario with the gains in use.
    pub fn current(&self) -> Scenario {
        lock(&self.current).clone()
    }

    /// Whether the robot's controller is switched on.
    pub fn enabled(&self) -> bool {
        lock(&self.control).enabled
    }

    /// Applies `assignments` within the safe range; the next command uses the new gains.
    pub fn apply(&self, assignments: &[(String, String)]) -> Result<Scenario, String> {
        let mut current = lock(&self.current);
        let next = update_within(&self.configured, &current, assignments)?;
        lock(&self.control).retune(&next);
        *current = next.clone();
        Ok(next)
    }
}

/// The queryable on `key` (`<ns>/esc/params`): a query without parameters gets the current
/// parameters, one with assignments applies them and gets the result or the refusal.
pub async fn declare(
    session: &zenoh::Session,
    key: String,
    tuning: Arc<Tuning>,
) -> Result<Queryable<()>, SessionError> {
    session
        .declare_queryable(key.clone())
        .callback(move |query| {
            let assignments: Vec<(String, String)> = query
                .parameters()
                .iter()
                .map(|(k, v)| (k.to_string(), v.to_string()))
                .collect();
            let answer = if assignments.is_empty() {
                Ok(tuning.current())
            } else {
                tuning.apply(&assignments)
            };
            let sent = match answer {
                Ok(next) => {
                    let text = describe(&next, tuning.enabled());
                    query.reply(query.key_expr().clone(), text).wait()
                }
                Err(reason) => query.reply_err(reason).wait(),
            };
            if let Err(e) = sent {
                tracing::warn!("params reply failed: {e}");
            }
        })
        .await
        .map_err(|e| declare_error(&key, e))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::MeasurementSource;
    use esc_core::{preset, Controller};

    /// A reading at `t` and the step on it.
    fn step_at(control: &Mutex<RobotControl>, t: f64) -> crate::node::control::Step {
        let mut c = lock(control);
        c.measurement_arrived(reading(t), t);
        c.step(t)
    }

    fn reading(t: f64) -> f64 {
        0.26 - 0.5 * t
    }

    #[test]
    fn every_tunable_key_reaches_the_running_controller() {
        // Table 1's robot has no limits and sends the law's value: a controller built afresh
        // from the tuned scenario, fed the same readings, gives the same command. The times
        // are off the grid of ε/6 (ε = 1 ms) where the feedback harmonic sin(6πt/ε) is zero.
        let s = preset("table1").unwrap();
        for key in keys::tunable_keys() {
            let control = Arc::new(Mutex::new(RobotControl::new(
                &s,
                MeasurementSource::Float64,
                1.0,
                true,
            )));
            let tuning = Tuning::new(s.clone(), control.clone());
            let mut untuned = Controller::from_scenario(&s);
            for t in [0.0, 0.0101] {
                step_at(&control, t);
                untuned.update(t, reading(t)).unwrap();
            }
            let value = gain(&s, key) / 2.0;
            let tuned = tuning.apply(&[(key.to_string(), value.to_string())]).unwrap();
            assert_eq!((gain(&tuned, key), gain(&tuning.current(), key)), (value, value));
            let mut reference = Controller::from_scenario(&tuned);
            for t in [0.0, 0.0101] {
                reference.update(t, reading(t)).unwrap();
            }
            let step = step_at(&control, 0.02043);
            let expected = reference.update(0.02043, reading(0.02043)).unwrap();
            assert_eq!((step.v, step.omega), (expected.v, expected.omega), "{key}");
            let before = untuned.update(0.02043, reading(0.02043)).unwrap();
            assert!(
                (step.v - before.v).abs() > 1e-6,
                "{key} leaves Table 1's command at {}: test it on a scenario where it acts",
                before.v
            );
        }
    }

    #[test]
    fn only_gains_change_and_are_validated() {
        let s = preset("table2").unwrap();
        let up = update(&s, &[("law.c".into(), "25".into())]).unwrap();
        assert_eq!(up.law.c, 25.0);
        let e = update(&s, &[("law.epsilon".into(), "0.1".into())]).unwrap_err();
        assert!(e.contains("law.epsilon") && e.contains("not tunable"), "{e}");
        let e = update(&s, &[("law.a".into(), "-1".into())]).unwrap_err();
        assert!(e.contains("law.a") && e.contains("-1"), "{e}");
        assert!(update(&s, &[("law.c".into(), "x".into())])
            .unwrap_err()
            .contains("not a number"));
        assert!(describe(&s, true).contains("\"law.c\":10"));
        let mut unset = s.clone();
        unset.law.omega = f64::NAN;
        assert!(
            describe(&unset, true).contains("\"law.omega\":null"),
            "{}",
            describe(&unset, true)
        );
    }

    #[test]
    fn the_json_keeps_its_keys_order_and_number_format() {
        for name in ["table1", "table2", "burger-light-flat"] {
            let s = preset(name).unwrap();
            let expected = format!(
                "{{\"law.order\":\"{}\",\"law.a\":{},\"law.c\":{},\"law.epsilon\":{},\"law.omega\":{},\
                 \"law.kappa\":{},\"filter.enabled\":{},\"filter.e\":{},\"control.rate_hz\":{},\"enabled\":false}}",
                s.law.order.name(),
                s.law.a,
                s.law.c,
                s.law.epsilon,
                s.law.omega,
                s.law.kappa,
                s.filter.enabled,
                s.filter.e,
                s.control.rate_hz
            );
            assert_eq!(describe(&s, false), expected);
        }
    }

    #[test]
    fn gains_outside_the_safe_range_are_refused_with_the_range() {
        let s = preset("table2").unwrap();
        let set = |k: &str, v: &str| update_within(&s, &s, &[(k.into(), v.into())]);
        assert_eq!(set("law.c", "100").unwrap().law.c, 100.0);
        assert_eq!(set("law.a", "0.001121").unwrap().law.a, 0.001121);
        let e = set("law.c", "1e308").unwrap_err();
        assert!(e.contains("law.c") && e.contains("[1, 100]"), "{e}");
        let e = set("law.a", "0.2").unwrap_err();
        assert!(e.contains("law.a") && e.contains("safe range"), "{e}");
        // Within the factor, but the dither alone would exceed the Burger's 0.22 m/s.
        let e = set("law.a", "0.1").unwrap_err();
        assert!(e.contains("dither_speed"), "{e}");
    }
}
