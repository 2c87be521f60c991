//! FMU parameters named and typed as the scenario's keys (`law.epsilon`, ...), with start values
//! taken from a scenario, and the way back: a scenario from an instance's values.
//!
//! FMI forbids INF in modelDescription.xml, so a limit of 0 stands for "no limit" (the scenario's
//! `inf`), and `sim.step = 0` for the scenario's automatic step.

use crate::model::{EnumType, Kind, ModelError, Value, Values, Variable};
use esc_core::Scenario;

pub static LAW_ORDER: EnumType = EnumType {
    name: "LawOrder",
    items: &[
        ("first", "first order, condition C1 (Dürr et al. 2013)"),
        ("third", "third order, condition C3 (exponentially convergent)"),
        (
            "bounded",
            "bounded normalised first order: v = A sin(omega t + phi), dphi = kappa dJ / G (sampled mode)",
        ),
    ],
};

pub static OBJECTIVE_KIND: EnumType = EnumType {
    name: "ObjectiveKind",
    items: &[
        ("quartic", "C1 (x-xd)^4 + C2 (y-yd)^4"),
        ("quadratic", "C1 (x-xd)^2 + C2 (y-yd)^2"),
        ("power", "C1 (x-xd)^m + C2 (y-yd)^m, m = objective.power"),
        ("light", "ambient - peak exp(-shape(r^2/(2 width^2)))"),
    ],
};

pub static LIGHT_PROFILE: EnumType = EnumType {
    name: "LightProfile",
    items: &[
        ("flat-top", "quartic near the lamp: the third-order law converges"),
        ("gaussian", "quadratic near the lamp: use the first-order law"),
    ],
};

pub static CONTROL_MODE: EnumType = EnumType {
    name: "ControlMode",
    items: &[
        ("continuous", "the law evaluated inside the integrator"),
        ("sampled", "the law evaluated at control.rate_hz, commands held"),
    ],
};

pub static QUANTISATION: EnumType = EnumType {
    name: "Quantisation",
    items: &[
        (
            "truncate",
            "send the command truncated toward zero, as the robot executes it",
        ),
        (
            "error-feedback",
            "send the nearest multiple of the quantum, carrying the remainder to the next sample",
        ),
    ],
};

const REAL: Kind = Kind::Real { unit: None };

const fn real(unit: &'static str) -> Kind {
    Kind::Real { unit: Some(unit) }
}

/// Keys whose 0 means the scenario's `inf` (no limit).
const LIMITS: &[&str] = &["robot.v_max", "robot.omega_max"];

fn describe(key: &str) -> (Kind, &'static str) {
    match key {
        "law.order" => (
            Kind::Enumeration(&LAW_ORDER),
            "Velocity law: first or third order, or the bounded normalised law",
        ),
        "law.a" => (REAL, "Dither gain a (g2 = a)"),
        "law.c" => (REAL, "Feedback gain c (g1 = c J~)"),
        "law.epsilon" => (
            real("s"),
            "Dither period epsilon (dither frequency 2 pi kappa / epsilon)",
        ),
        "law.omega" => (real("rad/s"), "Constant turn rate Omega of the unicycle"),
        "law.kappa" => (Kind::Integer, "Integer frequency multiplier kappa (>= 1)"),
        "law.delay_compensation" => (
            real("s"),
            "Delay compensation: the feedback harmonic is evaluated at t - tau_c (0: none)",
        ),
        "law.speed_amplitude" => (real("m/s"), "bounded: speed amplitude A (|v| <= A)"),
        "law.phase_gain" => (
            REAL,
            "bounded: phase gain kappa, rad per normalised change of J (0: 0.3 omega)",
        ),
        "law.gradient_time" => (
            real("s"),
            "bounded: time constant T_g of the running mean G of |dJ/dt|",
        ),
        "law.gradient_floor" => (REAL, "bounded: floor G_min of G, J/s (0: none)"),
        "law.increment_clip" => (
            REAL,
            "bounded: each change of J clipped to +-(this G dt) before it enters G and phi (0: none)",
        ),
        "filter.enabled" => (Kind::Boolean, "High-pass filter J~ = J - e h, dh/dt = J - e h"),
        "filter.e" => (real("rad/s"), "High-pass filter constant e"),
        "filter.h0" => (REAL, "Initial filter state h(0)"),
        "objective.kind" => (Kind::Enumeration(&OBJECTIVE_KIND), "Objective field J(x, y)"),
        "objective.c1" => (REAL, "Coefficient C1 of the x term"),
        "objective.c2" => (REAL, "Coefficient C2 of the y term"),
        "objective.xd" => (real("m"), "x of the minimiser (the lamp for light)"),
        "objective.yd" => (real("m"), "y of the minimiser (the lamp for light)"),
        "objective.power" => (Kind::Integer, "Even power m of kind = power (2, 4, 6 or 8)"),
        "objective.offset" => (REAL, "Constant added to J (a sensor's constant reading)"),
        "objective.ambient" => (REAL, "light: the reading far from the lamp"),
        "objective.peak" => (REAL, "light: how far the reading falls at the lamp"),
        "objective.width" => (real("m"), "light: radius scale sigma of the lit spot"),
        "objective.profile" => (
            Kind::Enumeration(&LIGHT_PROFILE),
            "light: local shape of the peak",
        ),
        "measurement.noise_variance" => (REAL, "Variance of the zero-mean Gaussian noise on J"),
        "measurement.noise_sample_time" => (real("s"), "Each noise draw is held this long"),
        "measurement.seed" => (Kind::Integer, "Seed of the noise (>= 0)"),
        "measurement.delay" => (real("s"), "Transport delay on J (J(0) is seen before it)"),
        "measurement.quantum" => (REAL, "J is rounded to a multiple of this (0: off)"),
        "measurement.sample_rate_hz" => (
            real("Hz"),
            "The sensor's own rate (0: J seen continuously); each sample is held",
        ),
        "measurement.delay_jitter" => (
            real("s"),
            "With sample_rate_hz: each sample is delay + U(0, delay_jitter) old",
        ),
        "robot.x0" => (real("m"), "Initial x"),
        "robot.y0" => (real("m"), "Initial y"),
        "robot.theta0" => (real("rad"), "Initial heading"),
        "robot.v_max" => (real("m/s"), "Speed limit (0: none)"),
        "robot.omega_max" => (real("rad/s"), "Turn-rate limit (0: none)"),
        "robot.v_quantum" => (
            real("m/s"),
            "Speed commands truncated to multiples of this (0: off)",
        ),
        "robot.omega_quantum" => (
            real("rad/s"),
            "Turn-rate commands truncated to multiples of this (0: off)",
        ),
        "control.mode" => (Kind::Enumeration(&CONTROL_MODE), "How the law reaches the robot"),
        "control.rate_hz" => (real("Hz"), "Control rate of the sampled mode"),
        "control.quantisation" => (
            Kind::Enumeration(&QUANTISATION),
            "How sampled commands meet the robot's quanta",
        ),
        "sim.step" => (
            real("s"),
            "Internal step (0: epsilon/100 continuous, a tenth of the control period sampled)",
        ),
        "sim.divergence_distance" => (
            real("m"),
            "A run farther than this from the target stops as diverged",
        ),
        "sim.divergence_factor" => (
            REAL,
            "... or farther than this many times the initial distance (never less than 0.5 m)",
        ),
        other => panic!("no FMU parameter for scenario key `{other}`"),
    }
}

fn scenario_value(doc: &toml::Table, key: &str) -> Option<toml::Value> {
    let (section, field) = key.split_once('.')?;
    doc.get(section)?.as_table()?.get(field).cloned()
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

/// For masters that ignore FMI 2.0 Enumeration variables (libcosim): an Integer parameter per
/// enumeration key with its item number; 0 (the start) leaves the Enumeration in charge.
pub const ITEM_ALIASES: &[(&str, &str)] = &[
    ("law.order", "law.order_item"),
    ("objective.kind", "objective.kind_item"),
    ("objective.profile", "objective.profile_item"),
    ("control.mode", "control.mode_item"),
    ("control.quantisation", "control.quantisation_item"),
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
    let (kind, description) = describe(key);
    let value = scenario_value(doc, key);
    let start = match (kind, value) {
        (Kind::Real { .. }, None) => Value::Real(0.0),
        (Kind::Real { .. }, Some(v)) => {
            let x = v
                .as_float()
                .or(v.as_integer().map(|i| i as f64))
                .expect("a number");
            Value::Real(if x.is_infinite() && LIMITS.contains(&key) {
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
    let p = Variable::parameter(key, vr, kind, start, description);
    if matches!(key, "law.a" | "law.c") {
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
            (Kind::Real { .. }, Value::Real(x)) if x == 0.0 && LIMITS.contains(&variable.name) => {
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

/// The tunable gains `law.a`, `law.c` of `values`, checked as the scenario checks them.
pub fn gains(values: &Values) -> Result<(f64, f64), ModelError> {
    let (a, c) = (values.real("law.a"), values.real("law.c"));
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
