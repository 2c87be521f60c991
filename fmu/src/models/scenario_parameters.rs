//! FMU parameters named and typed as the scenario's keys (`law.epsilon`, ...), with start values
//! taken from a scenario, and the way back: a scenario from an instance's values.
//!
//! FMI forbids INF in modelDescription.xml, so a limit of 0 stands for "no limit" (the scenario's
//! `inf`), and `sim.step = 0` for the scenario's automatic step.

use crate::model::{EnumType, Kind, ModelError, RealVar, Value, Values, Variable};
use esc_core::scenario::keys::{self, Key, KeyType};
use esc_core::{Controller, Scenario};

pub use esc_core::scenario::keys::{CONTROL_MODE, LAW_ORDER, LIGHT_PROFILE, OBJECTIVE_KIND, QUANTISATION};

/// The FMU variable kind and description of scenario key `key`, from the core's key table.
fn describe(key: &str) -> (Kind, &'static Key) {
    let k = keys::find(key).unwrap_or_else(|| panic!("no scenario key `{key}`"));
    let kind = match k.ty {
        KeyType::Real => Kind::Real { unit: k.unit },
        KeyType::Integer => Kind::Integer,
        KeyType::Boolean => Kind::Boolean,
        KeyType::Choice(c) => Kind::Enumeration(c),
    };
    (kind, k)
}

/// Whether 0 stands for the scenario's `inf` for variable `name`.
fn zero_is_unlimited(name: &str) -> bool {
    keys::find(name).is_some_and(|k| k.zero_is_unlimited)
}

fn scenario_value(doc: &toml::Table, key: &str) -> Option<toml::Value> {
    let (section, field) = key.split_once('.')?;
    doc.get(section)?.as_table()?.get(field).cloned()
}

/// The law's and the filter's keys, first in both controller FMUs.
pub const LAW_AND_FILTER_KEYS: &[&str] = &[
    "law.order",
    "law.a",
    "law.c",
    "law.epsilon",
    "law.omega",
    "law.kappa",
    "law.delay_compensation",
    "filter.enabled",
    "filter.e",
    "filter.h0",
];

/// The objective's keys: the `Objective` FMU's, and `EscUnicycle`'s after the law's.
pub const OBJECTIVE_KEYS: &[&str] = &[
    "objective.kind",
    "objective.c1",
    "objective.c2",
    "objective.xd",
    "objective.yd",
    "objective.power",
    "objective.offset",
    "objective.ambient",
    "objective.peak",
    "objective.width",
    "objective.profile",
];

/// The robot's start pose.
pub const ROBOT_START_KEYS: &[&str] = &["robot.x0", "robot.y0", "robot.theta0"];

/// The robot's limits, which the controllers apply to their commands and the robot to its
/// inputs.
pub const ROBOT_LIMIT_KEYS: &[&str] = &[
    "robot.v_max",
    "robot.omega_max",
    "robot.v_quantum",
    "robot.omega_quantum",
];

/// A table's start: the independent time, then the parameters for `keys` from value reference 1.
pub fn table_with(defaults: &Scenario, keys: &[&'static str]) -> Vec<Variable> {
    let mut variables = vec![Variable::independent_time()];
    variables.extend(parameters(defaults, keys, 1));
    variables
}

/// The start both controller FMUs share: the independent time, the parameters for `keys`, the
/// model's own inputs and outputs (`own`, given the next value reference), the parameters of
/// the keys added later (`later`, group after group), then the item aliases of `keys`.
pub fn controller_table<Own: IntoIterator<Item = Variable>>(
    defaults: &Scenario,
    keys: &[&'static str],
    own: impl FnOnce(u32) -> Own,
    later: &[&[&'static str]],
) -> Vec<Variable> {
    let mut variables = table_with(defaults, keys);
    let next = variables.len() as u32;
    variables.extend(own(next));
    for group in later {
        extend_with_parameters(&mut variables, defaults, group);
    }
    extend_with_aliases(&mut variables, keys);
    variables
}

/// Appends the parameters for `keys`, numbered on from the table's length.
pub fn extend_with_parameters(variables: &mut Vec<Variable>, defaults: &Scenario, keys: &[&'static str]) {
    let next = variables.len() as u32;
    variables.extend(parameters(defaults, keys, next));
}

/// Appends the item-number aliases of `keys`, numbered on from the table's length.
pub fn extend_with_aliases(variables: &mut Vec<Variable>, keys: &[&str]) {
    let next = variables.len() as u32;
    variables.extend(item_aliases(keys, next));
}

/// The value reference after the table's highest (after an FMI 3.0 array or clock, which
/// the table does not hold, it is not the table's length).
pub fn after_last(variables: &[Variable]) -> u32 {
    variables.iter().map(|v| v.value_reference).max().unwrap_or(0) + 1
}

/// The bounded law's keys, after every other variable so that earlier value references stay.
pub const BOUNDED_LAW_KEYS: &[&str] = &[
    "law.speed_amplitude",
    "law.phase_gain",
    "law.gradient_time",
    "law.gradient_floor",
];

/// Keys added after the bounded law's and the sensor's: last in every FMU.
pub const LATER_LAW_KEYS: &[&str] = &["law.increment_clip"];

/// The rest supervisor's keys added after the rest outputs and the item aliases: last in both
/// controller FMUs.
pub const LATEST_REST_KEYS: &[&str] = &["law.rest_resolution"];

/// Appends the parameters of `keys` after the table's highest value reference.
pub fn extend_after_last(variables: &mut Vec<Variable>, defaults: &Scenario, keys: &[&'static str]) {
    let next = after_last(variables);
    variables.extend(parameters(defaults, keys, next));
}

/// For masters that ignore FMI 2.0 Enumeration variables (libcosim): an Integer parameter per
/// enumeration key with its item number; 0 (the start) leaves the Enumeration in charge.
pub const ITEM_ALIASES: &[(&str, &str)] = &[
    ("law.order", "law.order_item"),
    ("objective.kind", "objective.kind_item"),
    ("objective.profile", "objective.profile_item"),
    ("control.mode", "control.mode_item"),
    ("control.quantisation", "control.quantisation_item"),
    ("law.rest", "law.rest_item"),
    ("objective.motion", "objective.motion_item"),
];

/// The enumeration type of scenario key `key`.
pub fn enumeration_of(key: &str) -> Option<&'static EnumType> {
    match describe(key).0 {
        Kind::Enumeration(e) => Some(e),
        _ => None,
    }
}

/// The item-number aliases of those of `keys` that are enumerations, numbered from `first_vr`.
pub fn item_aliases(keys: &[&str], first_vr: u32) -> Vec<Variable> {
    ITEM_ALIASES
        .iter()
        .filter(|(key, _)| keys.contains(key))
        .zip(first_vr..)
        .map(|(&(key, alias), vr)| {
            let e = enumeration_of(key).expect("an alias names an enumeration key");
            let items: Vec<String> = e
                .items
                .iter()
                .enumerate()
                .map(|(i, (name, _))| format!("{} = {name}", i + 1))
                .collect();
            Variable::parameter(
                alias,
                vr,
                Kind::Integer,
                Value::Integer(0),
                &format!(
                    "Item number of {key} ({}) for masters that ignore Enumeration variables; 0: {key} decides",
                    items.join(", ")
                ),
            )
        })
        .collect()
}

/// The parameters for scenario keys `keys`, numbered from `first_vr`, starting at the values of `s`.
pub fn parameters(s: &Scenario, keys: &[&'static str], first_vr: u32) -> Vec<Variable> {
    let doc = toml::Table::try_from(s).expect("a scenario always serialises");
    keys.iter()
        .zip(first_vr..)
        .map(|(key, vr)| parameter(&doc, key, vr))
        .collect()
}

fn parameter(doc: &toml::Table, key: &'static str, vr: u32) -> Variable {
    let (kind, spec) = describe(key);
    let value = scenario_value(doc, key);
    let start = match (kind, value) {
        (Kind::Real { .. }, None) => Value::Real(0.0),
        (Kind::Real { .. }, Some(v)) => {
            let x = v
                .as_float()
                .or(v.as_integer().map(|i| i as f64))
                .expect("a number");
            Value::Real(if x.is_infinite() && spec.zero_is_unlimited {
                0.0
            } else {
                x
            })
        }
        (Kind::Integer, Some(v)) => {
            let i = v.as_integer().expect("an integer");
            // An FMI Integer is 32 bits: a start beyond it is a table error, never a wrap.
            Value::Integer(
                i32::try_from(i)
                    .unwrap_or_else(|_| panic!("the start of `{key}`, {i}, does not fit an FMI Integer")),
            )
        }
        (Kind::Boolean, Some(v)) => Value::Boolean(v.as_bool().expect("a boolean")),
        (Kind::Enumeration(e), Some(v)) => {
            Value::Integer(e.value_of(v.as_str().expect("a string")).expect("a listed item"))
        }
        (_, None) => panic!("scenario key `{key}` has no value"),
    };
    let p = Variable::parameter(key, vr, kind, start, spec.description);
    if spec.tunable {
        p.tunable()
    } else {
        p
    }
}

/// `base` with every scenario-key parameter of `values` over it, validated; the error names the
/// key and the value.
pub fn scenario(base: &Scenario, values: &Values) -> Result<Scenario, ModelError> {
    let known = Scenario::known_keys();
    let mut overrides = Vec::new();
    for (variable, value) in values.variables.iter().zip(values.data.iter()) {
        if !known.iter().any(|k| k == variable.name) {
            continue;
        }
        let toml_value = match (variable.kind, *value) {
            (Kind::Real { .. }, Value::Real(x)) if x == 0.0 && zero_is_unlimited(variable.name) => {
                toml::Value::Float(f64::INFINITY)
            }
            (Kind::Real { .. }, Value::Real(x)) if x == 0.0 && variable.name == "sim.step" => continue,
            (Kind::Real { .. }, Value::Real(x)) => toml::Value::Float(x),
            (Kind::Enumeration(e), Value::Integer(i)) => match e.item(i) {
                Some(item) => toml::Value::String(item.to_string()),
                None => {
                    return Err(ModelError::Parameter {
                        key: variable.name.to_string(),
                        value: i.to_string(),
                        reason: format!("not an item of {}", e.name),
                    })
                }
            },
            (_, Value::Integer(i)) => toml::Value::Integer(i64::from(i)),
            (_, Value::Boolean(b)) => toml::Value::Boolean(b),
            (_, Value::Real(x)) => toml::Value::Float(x),
        };
        overrides.push((variable.name.to_string(), toml_value));
    }
    for (variable, value) in values.variables.iter().zip(values.data.iter()) {
        let Some(&(key, _)) = ITEM_ALIASES.iter().find(|(_, alias)| *alias == variable.name) else {
            continue;
        };
        let (Value::Integer(i), Some(e)) = (*value, enumeration_of(key)) else {
            continue;
        };
        if i == 0 {
            continue;
        }
        let item = e.item(i).ok_or_else(|| ModelError::Parameter {
            key: variable.name.to_string(),
            value: i.to_string(),
            reason: format!("not an item number of {} (1 to {})", e.name, e.items.len()),
        })?;
        overrides.retain(|(k, _)| k != key);
        overrides.push((key.to_string(), toml::Value::String(item.to_string())));
    }
    // One deserialisation when the values are right; `with_overrides` names the first bad key.
    let mut doc = toml::Table::try_from(base).expect("a scenario always serialises");
    for (key, value) in &overrides {
        let (section, field) = key.split_once('.').expect("scenario keys have a section");
        if let Some(table) = doc.get_mut(section).and_then(|t| t.as_table_mut()) {
            table.insert(field.to_string(), value.clone());
        }
    }
    match doc.try_into::<Scenario>() {
        Ok(s) if s.validate().is_ok() => Ok(s),
        _ => Ok(base.with_overrides(overrides)?),
    }
}

/// The tunable gains `law.a` and `law.c`, resolved to table indices once when a model is built
/// (a name missing from the table fails the model's build test, never a step).
#[derive(Debug, Clone, Copy)]
pub struct Gains {
    a: RealVar,
    c: RealVar,
}

impl Gains {
    /// The gains of `values`' table.
    pub fn resolve(values: &Values) -> Self {
        Self {
            a: values.real_var("law.a"),
            c: values.real_var("law.c"),
        }
    }

    /// `(a, c)` of `values`, checked as the scenario checks them.
    pub fn read(&self, values: &Values) -> Result<(f64, f64), ModelError> {
        let (a, c) = (values.get(self.a), values.get(self.c));
        for (key, x) in [("law.a", a), ("law.c", c)] {
            if !(x.is_finite() && x > 0.0) {
                return Err(ModelError::Parameter {
                    key: key.to_string(),
                    value: x.to_string(),
                    reason: "must be a finite number > 0".to_string(),
                });
            }
        }
        Ok((a, c))
    }

    /// Tunes `controller`'s law to the gains of `values` (unchanged when they are refused).
    pub fn tune(&self, values: &Values, controller: &mut Controller) -> Result<(), ModelError> {
        let (a, c) = self.read(values)?;
        controller.law.a = a;
        controller.law.c = c;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::start_values;
    use esc_core::unicycle::Quantisation;

    /// `control.quantisation_item = 2` selects error-feedback whatever the Enumeration says
    /// (libcosim sets only the alias); 0 leaves the Enumeration in charge; 3 is refused.
    #[test]
    fn an_item_alias_overrides_its_enumeration() {
        let info = crate::models::esc_controller::info();
        let alias = info
            .variables
            .iter()
            .position(|v| v.name == "control.quantisation_item")
            .unwrap();
        let run = |item: i32| {
            let mut data = start_values(&info.variables);
            data[alias] = Value::Integer(item);
            let values = Values {
                variables: &info.variables,
                data: &mut data,
            };
            scenario(&preset_table2(), &values)
        };
        assert_eq!(run(0).unwrap().control.quantisation, Quantisation::Truncate);
        assert_eq!(run(2).unwrap().control.quantisation, Quantisation::ErrorFeedback);
        let e = run(3).unwrap_err().to_string();
        assert!(e.contains("control.quantisation_item") && e.contains("3"), "{e}");
    }

    fn preset_table2() -> Scenario {
        esc_core::preset("table2").unwrap()
    }
}
