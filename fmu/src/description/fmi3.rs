//! The FMI 3.0 modelDescription.xml and terminalsAndIcons.xml.

use super::common::{
    escape, index_of, outputs, type_attributes, variable_attributes, write_items, write_preamble,
};
use crate::cosimulation::Version;
use crate::model::{Causality, ClockInfo, EnumType, Fmi3Type, Initial, ModelInfo, Variable};
use std::fmt::Write;

/// The terminals of FMI 3.0's terminalsAndIcons.xml: `(name, kind, description, members)`.
/// A model has a terminal when it has every member, all inputs or all outputs; members match
/// by name ("plug"), so a controller's `command` plugs into a robot's.
const TERMINALS: &[(&str, &str, &str, &[&str])] = &[
    (
        "pose",
        "esc.Pose",
        "The robot's pose: position and heading",
        &["x", "y", "theta"],
    ),
    (
        "position",
        "esc.Position",
        "The point where the field is measured",
        &["x", "y"],
    ),
    (
        "command",
        "esc.Command",
        "Speed and turn-rate command",
        &["v", "omega"],
    ),
    (
        "measurement",
        "esc.Measurement",
        "The measured objective J",
        &["J"],
    ),
];

/// FMI 3.0's `terminalsAndIcons/terminalsAndIcons.xml`: the robot's signals grouped.
pub fn terminals_and_icons(info: &ModelInfo) -> String {
    let mut x = String::new();
    let w = &mut x;
    writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#).unwrap();
    writeln!(w, r#"<fmiTerminalsAndIcons fmiVersion="3.0">"#).unwrap();
    writeln!(w, "  <Terminals>").unwrap();
    for (name, kind, description, members) in TERMINALS {
        let found: Vec<&Variable> = members
            .iter()
            .filter_map(|m| info.variables.iter().find(|v| v.name == *m))
            .collect();
        let one_direction = found.iter().all(|v| v.causality == Causality::Input)
            || found.iter().all(|v| v.causality == Causality::Output);
        if found.len() != members.len() || !one_direction {
            continue;
        }
        writeln!(
            w,
            r#"    <Terminal name="{name}" terminalKind="{kind}" matchingRule="plug" description="{}">"#,
            escape(description)
        )
        .unwrap();
        for v in found {
            writeln!(
                w,
                r#"      <TerminalMemberVariable variableName="{}" memberName="{}" variableKind="signal"/>"#,
                v.name, v.name
            )
            .unwrap();
        }
        writeln!(w, "    </Terminal>").unwrap();
    }
    writeln!(w, "  </Terminals>").unwrap();
    writeln!(w, "</fmiTerminalsAndIcons>").unwrap();
    x
}

/// The model's FMI 3.0 modelDescription.xml.
pub fn model_description3(info: &ModelInfo) -> String {
    render3(info, &info.instantiation_token())
}

/// FMI 3.0 modelDescription.xml with `token` as the instantiation token (empty: what
/// [`ModelInfo::instantiation_token`] hashes). Value references are those of FMI 2.0: every
/// table numbers them uniquely over all types, as FMI 3.0 requires.
pub(crate) fn render3(info: &ModelInfo, token: &str) -> String {
    let mut x = String::new();
    write_preamble(&mut x, info, (Version::Fmi3, token), write_enumeration_type);
    writeln!(x, "  <ModelVariables>").unwrap();
    write_scalars(&mut x, info);
    write_clock_and_arrays(&mut x, info);
    writeln!(x, "  </ModelVariables>").unwrap();
    writeln!(x, "  <ModelStructure>").unwrap();
    write_outputs(&mut x, info);
    write_initial_unknowns(&mut x, info);
    writeln!(x, "  </ModelStructure>").unwrap();
    writeln!(x, "</fmiModelDescription>").unwrap();
    x
}

fn write_enumeration_type(w: &mut String, e: &EnumType) {
    writeln!(w, r#"    <EnumerationType name="{}">"#, e.name).unwrap();
    write_items(w, e, "      ");
    writeln!(w, "    </EnumerationType>").unwrap();
}

/// The clock that ticks `v`, if `v` is a clocked output.
fn clock_of<'a>(info: &'a ModelInfo, v: &Variable) -> Option<&'a ClockInfo> {
    info.clock.as_ref().filter(|c| c.clocked.contains(&v.name))
}

fn write_scalars(w: &mut String, info: &ModelInfo) {
    for v in &info.variables {
        let mut attributes = variable_attributes(v) + &type_attributes(v);
        if let Some(clock) = clock_of(info, v) {
            write!(attributes, r#" clocks="{}""#, clock.value_reference).unwrap();
        }
        writeln!(w, "    <{} {attributes}/>", Fmi3Type::of(v.kind)).unwrap();
    }
}

fn write_clock_and_arrays(w: &mut String, info: &ModelInfo) {
    if let Some(clock) = &info.clock {
        writeln!(
            w,
            r#"    <Clock name="{}" valueReference="{}" causality="input" variability="discrete" intervalVariability="fixed" description="{}"/>"#,
            escape(clock.name),
            clock.value_reference,
            escape(clock.description)
        )
        .unwrap();
    }
    for a in &info.arrays {
        writeln!(
            w,
            r#"    <Float64 name="{}" valueReference="{}" causality="output" variability="continuous" initial="calculated" description="{}">"#,
            escape(a.name),
            a.value_reference,
            escape(a.description)
        )
        .unwrap();
        writeln!(w, r#"      <Dimension start="{}"/>"#, a.elements.len()).unwrap();
        writeln!(w, "    </Float64>").unwrap();
    }
}

/// Each output with the value references of the inputs (and the clock) it depends on; the
/// arrays last, with none.
fn write_outputs(w: &mut String, info: &ModelInfo) {
    for (_, v) in outputs(info) {
        let mut deps: Vec<String> = v
            .depends_on
            .iter()
            .map(|n| info.variables[index_of(info, n) - 1].value_reference.to_string())
            .collect();
        if let Some(clock) = clock_of(info, v) {
            deps.push(clock.value_reference.to_string());
        }
        writeln!(
            w,
            r#"    <Output valueReference="{}" dependencies="{}"/>"#,
            v.value_reference,
            deps.join(" ")
        )
        .unwrap();
    }
    for a in &info.arrays {
        // The elements are the robot's state, which no input changes at the same instant.
        assert!(
            a.elements
                .iter()
                .all(|e| info.variables[index_of(info, e) - 1].depends_on.is_empty()),
            "`{}`: an array over outputs with direct feedthrough",
            a.name
        );
        writeln!(
            w,
            r#"    <Output valueReference="{}" dependencies=""/>"#,
            a.value_reference
        )
        .unwrap();
    }
}

fn write_initial_unknowns(w: &mut String, info: &ModelInfo) {
    let initial_outputs = outputs(info)
        .into_iter()
        .map(|(_, v)| v)
        // Clocked outputs are computed at ticks, not at initialisation.
        .filter(|v| v.initial == Some(Initial::Calculated) && clock_of(info, v).is_none())
        .map(|v| v.value_reference);
    for vr in initial_outputs.chain(info.arrays.iter().map(|a| a.value_reference)) {
        writeln!(w, r#"    <InitialUnknown valueReference="{vr}"/>"#).unwrap();
    }
}
