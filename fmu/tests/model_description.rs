//! The checked-in modelDescription/<Model>.xml files are what the variable tables generate, and
//! the tables obey the rules importers rely on.

use esc_fmu::model::{Causality, Kind};
use esc_fmu::models;
use esc_fmu::package::{description_of, description_path, Version};
use std::collections::HashSet;
use std::path::PathBuf;

fn checked_in_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../modelDescription")
}

#[test]
fn checked_in_descriptions_match_the_generator() {
    for (info, version) in [Version::Fmi2, Version::Fmi3]
        .into_iter()
        .flat_map(|version| models::all().into_iter().map(move |info| (info, version)))
    {
        let path = description_path(&checked_in_dir(), info.identifier, version);
        let on_disk = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            on_disk == description_of(&info, version),
            "{} differs from the variable table of {}; regenerate with \
             `cargo run --release -p esc-fmu --bin esc-fmu-build -- --descriptions modelDescription`",
            path.display(),
            info.identifier
        );
    }
}

/// FMI 2.0 needs them unique per base type; FMI 3.0, which uses the same numbers, over all.
#[test]
fn value_references_are_unique_over_all_types_and_guids_differ() {
    let mut guids = HashSet::new();
    for info in models::all() {
        let mut seen = HashSet::new();
        for v in &info.variables {
            assert!(
                seen.insert(v.value_reference),
                "{}: value reference {} twice",
                info.identifier,
                v.value_reference
            );
        }
        assert!(guids.insert(info.guid()), "{}: GUID shared", info.identifier);
        assert!(
            guids.insert(info.instantiation_token()),
            "{}: token shared",
            info.identifier
        );
    }
}

#[test]
fn tables_follow_the_fmi_rules() {
    for info in models::all() {
        let independent: Vec<_> = info
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Independent)
            .collect();
        assert_eq!(independent.len(), 1, "{}", info.identifier);
        assert!(independent[0].start.is_none() && matches!(independent[0].kind, Kind::Real { .. }));
        for v in &info.variables {
            match v.causality {
                Causality::Output => assert!(v.start.is_none(), "{}", v.name),
                Causality::Input | Causality::Parameter => assert!(v.start.is_some(), "{}", v.name),
                Causality::Independent => {}
            }
            for input in v.depends_on {
                assert!(
                    info.variables
                        .iter()
                        .any(|i| i.name == *input && i.causality == Causality::Input),
                    "{}: {} depends on {input}, which is not an input",
                    info.identifier,
                    v.name
                );
            }
        }
    }
}

#[test]
fn the_closed_loop_has_every_scenario_key_but_the_run_length() {
    let loop_model = models::esc_unicycle::info();
    for key in esc_core::Scenario::known_keys() {
        if key == "sim.t_end" || key == "sim.output_interval" {
            continue;
        }
        assert!(
            loop_model.variables.iter().any(|v| v.name == key),
            "EscUnicycle has no parameter for scenario key `{key}`"
        );
    }
}

#[test]
fn the_readme_tables_are_the_variable_tables() {
    let path = checked_in_dir().join("../docs/fmu.md");
    let readme = std::fs::read_to_string(&path).unwrap();
    assert_eq!(readme.matches("<!-- fmu-table:").count(), models::all().len());
    assert!(
        esc_fmu::description::readme_tables(&readme).unwrap() == readme,
        "docs/fmu.md's FMU tables differ from the variable tables; regenerate with \
         `cargo run --release -p esc-fmu --bin esc-fmu-build -- --readme docs/fmu.md`"
    );
}

#[test]
fn a_stale_or_broken_readme_table_is_found() {
    let stale = "x\n<!-- fmu-table:Objective -->\n| old |\n<!-- /fmu-table -->\ny";
    let fixed = esc_fmu::description::readme_tables(stale).unwrap();
    assert!(
        fixed.contains("| `objective.kind` |") && !fixed.contains("| old |"),
        "{fixed}"
    );
    assert!(
        fixed.starts_with("x\n<!-- fmu-table:Objective -->\n| name |")
            && fixed.ends_with("<!-- /fmu-table -->\ny")
    );
    assert!(esc_fmu::description::readme_tables("<!-- fmu-table:Nope -->\n<!-- /fmu-table -->").is_err());
    assert!(esc_fmu::description::readme_tables("<!-- fmu-table:Objective -->\n| a |").is_err());
}

/// Every FMU parameter named as a scenario key takes its kind, unit, description and
/// tunability from the core's key table: adding or changing a key there changes them here.
#[test]
fn scenario_parameters_follow_the_core_key_table() {
    use esc_core::scenario::keys::{self, KeyType};
    use esc_fmu::model::Variability;
    let mut seen = 0;
    for info in models::all() {
        for v in info
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Parameter)
        {
            let Some(key) = keys::find(v.name) else { continue };
            seen += 1;
            let kind = match key.ty {
                KeyType::Real => Kind::Real { unit: key.unit },
                KeyType::Integer => Kind::Integer,
                KeyType::Boolean => Kind::Boolean,
                KeyType::Choice(c) => Kind::Enumeration(c),
            };
            assert_eq!(v.kind, kind, "{} of {}", v.name, info.identifier);
            assert_eq!(
                v.description, key.description,
                "{} of {}",
                v.name, info.identifier
            );
            assert_eq!(
                v.variability == Variability::Tunable,
                key.tunable,
                "{} of {}",
                v.name,
                info.identifier
            );
        }
    }
    assert!(seen > 60, "{seen} scenario parameters");
}
