//! TOML parsing, `section.key=value` overrides and `--set` values.

use super::error::{invalid, ScenarioError};
use super::keys;
use super::sections::Scenario;

impl Scenario {
    /// Parses a TOML document over `base`: keys it leaves out keep the base's values.
    pub fn from_toml_over(base: &Scenario, text: &str) -> Result<Scenario, ScenarioError> {
        let table: toml::Table = text
            .parse()
            .map_err(|e: toml::de::Error| ScenarioError::Syntax(e.message().to_string()))?;
        let mut overrides = Vec::new();
        for (section, body) in table {
            match body {
                toml::Value::Table(keys) => {
                    overrides.extend(keys.into_iter().map(|(k, v)| (format!("{section}.{k}"), v)));
                }
                other => {
                    return Err(ScenarioError::UnknownKey {
                        key: section,
                        value: other.to_string(),
                    })
                }
            }
        }
        base.with_overrides(overrides)
    }

    /// Parses a TOML document over the defaults (Table 1).
    pub fn from_toml(text: &str) -> Result<Scenario, ScenarioError> {
        Self::from_toml_over(&Scenario::default(), text)
    }

    /// The scenario as a TOML document.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a scenario always serialises")
    }

    /// Applies `section.key=value` assignments (the CLI's `--set`). The value is read as a TOML
    /// value (`0.002`, `true`, `"light"`), or as a bare string when it is not one (`light`).
    pub fn with_assignments<S: AsRef<str>>(&self, assignments: &[S]) -> Result<Scenario, ScenarioError> {
        let mut overrides = Vec::new();
        for a in assignments {
            let a = a.as_ref();
            let (key, raw) = a
                .split_once('=')
                .ok_or_else(|| invalid(a, "(none)", "expected section.key=value, e.g. law.epsilon=0.002"))?;
            overrides.push((key.trim().to_string(), parse_value(raw.trim())));
        }
        self.with_overrides(overrides)
    }

    /// Sets each `(section.key, value)` and validates the result, naming the first bad key.
    pub fn with_overrides(&self, overrides: Vec<(String, toml::Value)>) -> Result<Scenario, ScenarioError> {
        let mut doc = toml::Table::try_from(self).expect("a scenario always serialises");
        let known = Self::known_keys();
        for (key, value) in overrides {
            if !known.contains(&key) {
                return Err(ScenarioError::UnknownKey {
                    key,
                    value: value.to_string(),
                });
            }
            let (section, field) = key.split_once('.').expect("known keys have a section");
            let mut trial = doc.clone();
            section_of(&mut trial, section).insert(field.to_string(), value.clone());
            if let Err(e) = trial.clone().try_into::<Scenario>() {
                return Err(invalid(&key, &value, e.message().trim()));
            }
            doc = trial;
        }
        let scenario: Scenario = doc
            .try_into()
            .map_err(|e: toml::de::Error| ScenarioError::Syntax(e.message().to_string()))?;
        scenario.validate()?;
        Ok(scenario)
    }

    /// Every `section.key` a scenario has, from the key table.
    pub fn known_keys() -> Vec<String> {
        keys::KEYS.iter().map(|k| k.name.to_string()).collect()
    }

    /// Every `section.key` a scenario serialises (the key table's test compares).
    #[cfg(test)]
    pub(super) fn serialised_keys() -> Vec<String> {
        let mut full = Scenario::default();
        full.sim.step = Some(1.0);
        let doc = toml::Table::try_from(&full).expect("a scenario always serialises");
        doc.iter()
            .flat_map(|(s, body)| {
                body.as_table()
                    .into_iter()
                    .flat_map(move |t| t.keys().map(move |k| format!("{s}.{k}")))
            })
            .collect()
    }
}

fn section_of<'a>(doc: &'a mut toml::Table, section: &str) -> &'a mut toml::Table {
    doc.entry(section.to_string())
        .or_insert_with(|| toml::Value::Table(toml::Table::new()))
        .as_table_mut()
        .expect("scenario sections are tables")
}

/// A `--set` value as TOML: a number, boolean, quoted string or array, else the bare text as a
/// string (`law.order=third`).
pub fn parse_value(raw: &str) -> toml::Value {
    format!("v = {raw}")
        .parse::<toml::Table>()
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(raw.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::ObjectiveKind;

    #[test]
    fn defaults_are_table_1_and_round_trip() {
        let s = Scenario::default();
        assert_eq!(
            (s.law.a, s.law.c, s.law.epsilon, s.law.omega),
            (0.5, 0.5, 0.001, 1.4)
        );
        let back = Scenario::from_toml(&s.to_toml()).unwrap();
        assert_eq!(back, s);
    }

    #[test]
    fn assignments_set_keys_and_read_bare_strings() {
        let s = Scenario::default()
            .with_assignments(&[
                "law.epsilon=0.002",
                "objective.kind=light",
                "filter.enabled=true",
                "robot.v_max=0.22",
            ])
            .unwrap();
        assert_eq!(s.law.epsilon, 0.002);
        assert_eq!(s.objective.kind, ObjectiveKind::Light);
        assert!(s.filter.enabled);
        assert_eq!(s.robot.v_max, 0.22);
    }

    #[test]
    fn errors_name_the_key_and_the_value() {
        let e = Scenario::default()
            .with_assignments(&["law.epsilon=-1"])
            .unwrap_err();
        assert_eq!(e, invalid("law.epsilon", -1, "must be a finite number > 0"));
        let e = Scenario::from_toml("[law]\nepsilon = 0.001\nfoo = 3\n").unwrap_err();
        assert!(
            matches!(&e, ScenarioError::UnknownKey { key, value } if key == "law.foo" && value == "3"),
            "{e}"
        );
        let e = Scenario::from_toml("[law]\na = \"big\"\n").unwrap_err();
        assert!(
            matches!(&e, ScenarioError::Invalid { key, value, .. } if key == "law.a" && value == "\"big\""),
            "{e}"
        );
        let e = Scenario::from_toml("[lawz]\na = 1\n").unwrap_err();
        assert!(e.to_string().contains("lawz.a"), "{e}");
        let e = Scenario::from_toml("[control]\nmode = \"warp\"\n").unwrap_err();
        assert!(
            e.to_string().contains("control.mode") && e.to_string().contains("warp"),
            "{e}"
        );
        let e = Scenario::from_toml("[objective]\nkind = \"power\"\npower = 3\n").unwrap_err();
        assert!(e.to_string().contains("objective.power"), "{e}");
        assert!(matches!(
            Scenario::from_toml("[law\n"),
            Err(ScenarioError::Syntax(_))
        ));
        assert!(Scenario::default().with_assignments(&["law.a"]).is_err());
    }

    #[test]
    fn known_keys_cover_the_issue_list() {
        let keys = Scenario::known_keys();
        for k in [
            "law.order",
            "law.a",
            "law.c",
            "law.epsilon",
            "law.omega",
            "law.kappa",
            "filter.enabled",
            "filter.e",
            "filter.h0",
            "objective.kind",
            "objective.c1",
            "objective.c2",
            "objective.xd",
            "objective.yd",
            "objective.power",
            "objective.offset",
            "measurement.noise_variance",
            "measurement.noise_sample_time",
            "measurement.seed",
            "measurement.delay",
            "measurement.quantum",
            "robot.x0",
            "robot.y0",
            "robot.theta0",
            "robot.v_max",
            "robot.omega_max",
            "robot.v_quantum",
            "control.mode",
            "control.rate_hz",
            "control.quantisation",
            "sim.t_end",
            "sim.step",
            "sim.output_interval",
        ] {
            assert!(keys.iter().any(|x| x == k), "{k}");
        }
    }
}
