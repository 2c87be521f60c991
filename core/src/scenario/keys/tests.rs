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
