//! The FMI 3.0 modelDescription.xml and terminalsAndIcons.xml.

use super::common::{
    causality, enumerations, escape, index_of, initial_attribute, start_text, variability, write_experiment,
    write_items, write_log_categories, write_units,
};
use crate::model::{Causality, Initial, Kind, ModelInfo, Variable};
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

/// FMI 3.0's name of a variable's type.
fn fmi3_type_name(kind: Kind) -> &'static str {
    match kind {
        Kind::Real { .. } => "Float64",
        Kind::Integer => "Int32",
        Kind::Boolean => "Boolean",
        Kind::Enumeration(_) => "Enumeration",
    }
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
    let w = &mut x;
    writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#).unwrap();
    writeln!(
        w,
        r#"<fmiModelDescription fmiVersion="3.0" modelName="{id}" instantiationToken="{token}" description="{d}" generationTool="esc-fmu" variableNamingConvention="structured">"#,
        id = info.identifier,
        d = escape(info.description),
    )
    .unwrap();
    writeln!(
        w,
        r#"  <CoSimulation modelIdentifier="{}" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" canBeInstantiatedOnlyOncePerProcess="false" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" hasEventMode="true" mightReturnEarlyFromDoStep="true" canReturnEarlyAfterIntermediateUpdate="false" providesIntermediateUpdate="false"/>"#,
        info.identifier
    )
    .unwrap();
    write_units(w, info);
    let enums = enumerations(info);
    if !enums.is_empty() {
        writeln!(w, "  <TypeDefinitions>").unwrap();
        for e in enums {
            writeln!(w, r#"    <EnumerationType name="{}">"#, e.name).unwrap();
            write_items(w, e, "      ");
            writeln!(w, "    </EnumerationType>").unwrap();
        }
        writeln!(w, "  </TypeDefinitions>").unwrap();
    }
    write_log_categories(w);
    write_experiment(w, info);
    writeln!(w, "  <ModelVariables>").unwrap();
    for v in &info.variables {
        let mut attributes = format!(
            r#"name="{}" valueReference="{}" causality="{}" variability="{}""#,
            escape(v.name),
            v.value_reference,
            causality(v),
            variability(v)
        );
        attributes += initial_attribute(v);
        write!(attributes, r#" description="{}""#, escape(&v.description)).unwrap();
        if let Kind::Enumeration(e) = v.kind {
            write!(attributes, r#" declaredType="{}""#, e.name).unwrap();
        }
        if let Some(unit) = v.unit() {
            write!(attributes, r#" unit="{}""#, escape(unit)).unwrap();
        }
        if let Some(start) = v.start {
            write!(attributes, r#" start="{}""#, start_text(start)).unwrap();
        }
        if let Some(clock) = info.clock.as_ref().filter(|c| c.clocked.contains(&v.name)) {
            write!(attributes, r#" clocks="{}""#, clock.value_reference).unwrap();
        }
        writeln!(w, "    <{} {attributes}/>", fmi3_type_name(v.kind)).unwrap();
    }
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
    writeln!(w, "  </ModelVariables>").unwrap();
    writeln!(w, "  <ModelStructure>").unwrap();
    let outputs: Vec<&Variable> = info
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .collect();
    for v in &outputs {
        let mut deps: Vec<String> = v
            .depends_on
            .iter()
            .map(|n| info.variables[index_of(info, n) - 1].value_reference.to_string())
            .collect();
        if let Some(clock) = info.clock.as_ref().filter(|c| c.clocked.contains(&v.name)) {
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
    let clocked = |v: &Variable| info.clock.as_ref().is_some_and(|c| c.clocked.contains(&v.name));
    for v in &outputs {
        // Clocked outputs are computed at ticks, not at initialisation.
        if v.initial == Some(Initial::Calculated) && !clocked(v) {
            writeln!(
                w,
                r#"    <InitialUnknown valueReference="{}"/>"#,
                v.value_reference
            )
            .unwrap();
        }
    }
    for a in &info.arrays {
        writeln!(
            w,
            r#"    <InitialUnknown valueReference="{}"/>"#,
            a.value_reference
        )
        .unwrap();
    }
    writeln!(w, "  </ModelStructure>").unwrap();
    writeln!(w, "</fmiModelDescription>").unwrap();
    x
}
