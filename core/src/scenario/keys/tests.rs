//! The key table against the scenario's sections and `Scenario::validate`.

use super::*;
use crate::Scenario;

#[test]
fn the_table_has_every_key_a_scenario_has_once() {
    let mut names: Vec<String> = KEYS.iter().map(|k| k.name.to_string()).collect();
    names.sort();
    let mut serialised = Scenario::serialised_keys();
    serialised.sort();
    assert_eq!(names, serialised);
    names.dedup();
    assert_eq!(names.len(), KEYS.len());
}

/// A value outside the key's range, if the range excludes any.
fn outside(range: Range) -> Option<toml::Value> {
    use toml::Value::{Float, Integer};
    match range {
        Range::Positive | Range::Limit => Some(Float(0.0)),
        Range::AboveOne => Some(Float(1.0)),
        Range::NonNegative => Some(Float(-1.0)),
        Range::Fraction => Some(Float(1.0)),
        Range::Finite => Some(Float(f64::NAN)),
        Range::AtLeastOne => Some(Integer(0)),
        Range::EvenPower => Some(Integer(3)),
        Range::Any => None,
    }
}

#[test]
fn validate_refuses_each_value_outside_the_tables_range_by_name() {
    // The contexts in which a conditional range applies (filter.e only with the filter, …).
    let contexts = [
        vec![],
        vec!["filter.enabled=true"],
        vec!["objective.kind=\"light\""],
        vec!["objective.kind=\"power\""],
    ];
    let bases: Vec<Scenario> = contexts
        .iter()
        .map(|c| Scenario::default().with_assignments(c).unwrap())
        .collect();
    for k in KEYS {
        let Some(bad) = outside(k.range) else { continue };
        let named = bases.iter().any(|base| {
            matches!(base.with_overrides(vec![(k.name.to_string(), bad.clone())]),
                Err(crate::ScenarioError::Invalid { ref key, .. }) if key == k.name)
        });
        assert!(named, "`{}` = {bad} ({}) is not refused by name", k.name, k.range);
    }
}

/// Whether `value` lies in `range` as the table states it.
fn in_range(range: Range, value: f64) -> bool {
    match range {
        Range::Positive => value.is_finite() && value > 0.0,
        Range::AboveOne => value.is_finite() && value > 1.0,
        Range::NonNegative => value.is_finite() && value >= 0.0,
        Range::Fraction => (0.0..1.0).contains(&value),
        Range::Finite => value.is_finite(),
        Range::Limit => value > 0.0,
        Range::AtLeastOne => value >= 1.0 && value.fract() == 0.0,
        Range::EvenPower => [2.0, 4.0, 6.0, 8.0].contains(&value),
        Range::Any => true,
    }
}

#[test]
fn validate_accepts_a_value_inside_each_tables_range() {
    let contexts = [
        vec![],
        vec!["filter.enabled=true"],
        vec!["objective.kind=\"light\""],
        vec!["objective.kind=\"power\""],
        vec!["control.mode=\"sampled\""],
    ];
    let bases: Vec<Scenario> = contexts
        .iter()
        .map(|c| Scenario::default().with_assignments(c).unwrap())
        .collect();
    for k in KEYS
        .iter()
        .filter(|k| matches!(k.ty, KeyType::Real | KeyType::Integer))
    {
        let default =
            value_in(&bases[0], k.name).and_then(|v| v.as_float().or(v.as_integer().map(|i| i as f64)));
        let mut candidates = vec![1.0, 2.0, 4.0, 0.5, 1.5];
        if let Some(d) = default {
            candidates.splice(0..0, [d * 1.1, d * 0.9, d + 1.0]);
        }
        let accepted = candidates.iter().filter(|&&v| in_range(k.range, v)).any(|&v| {
            let value = match k.ty {
                KeyType::Integer => toml::Value::Integer(v.round() as i64),
                _ => toml::Value::Float(v),
            };
            bases.iter().any(|base| {
                base.with_overrides(vec![(k.name.to_string(), value.clone())])
                    .is_ok()
            })
        });
        assert!(
            accepted,
            "`{}` ({}): no value inside the stated range is accepted",
            k.name, k.range
        );
    }
}

#[test]
fn choices_number_their_items_from_one() {
    assert_eq!(LAW_ORDER.value_of("third"), Some(2));
    assert_eq!(LAW_ORDER.item(3), Some("bounded"));
    assert_eq!(
        (LAW_ORDER.item(0), LAW_ORDER.item(4), LAW_ORDER.value_of("x")),
        (None, None, None)
    );
}

#[test]
fn the_tunable_keys_are_the_gains() {
    assert_eq!(tunable_keys(), ["law.a", "law.c"]);
    assert!(find("robot.v_max").unwrap().zero_is_unlimited);
    assert_eq!(find("law.a").unwrap().section(), "law");
    let s = crate::preset("table2").unwrap();
    assert_eq!(value_in(&s, "law.a"), Some(toml::Value::Float(s.law.a)));
    assert_eq!(value_in(&s, "law.nothing"), None);
}
