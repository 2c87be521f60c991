//! The FMI 2.0 modelDescription.xml.

use super::common::{
    causality, enumerations, escape, index_of, initial_attribute, start_text, type_name, variability,
    write_experiment, write_items, write_log_categories, write_units,
};
use crate::model::{Causality, Initial, Kind, ModelInfo, Variable};
use std::fmt::Write;

/// The model's modelDescription.xml.
pub fn model_description(info: &ModelInfo) -> String {
    render(info, &info.guid())
}

/// modelDescription.xml with `guid` in its place; with an empty one, the stable serialisation
/// of the model that [`ModelInfo::guid`] hashes.
pub(crate) fn render(info: &ModelInfo, guid: &str) -> String {
    let mut x = String::new();
    let w = &mut x;
    writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#).unwrap();
    writeln!(
        w,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{id}" guid="{guid}" description="{d}" generationTool="esc-fmu" variableNamingConvention="structured" numberOfEventIndicators="0">"#,
        id = info.identifier,
        d = escape(info.description),
    )
    .unwrap();
    writeln!(
        w,
        r#"  <CoSimulation modelIdentifier="{}" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" canNotUseMemoryManagementFunctions="true" canBeInstantiatedOnlyOncePerProcess="false" canInterpolateInputs="false" providesDirectionalDerivative="false"/>"#,
        info.identifier
    )
    .unwrap();
    write_units(w, info);
    let enums = enumerations(info);
    if !enums.is_empty() {
        writeln!(w, "  <TypeDefinitions>").unwrap();
        for e in enums {
            writeln!(w, r#"    <SimpleType name="{}">"#, e.name).unwrap();
            writeln!(w, "      <Enumeration>").unwrap();
            write_items(w, e, "        ");
            writeln!(w, "      </Enumeration>").unwrap();
            writeln!(w, "    </SimpleType>").unwrap();
        }
        writeln!(w, "  </TypeDefinitions>").unwrap();
    }
    write_log_categories(w);
    write_experiment(w, info);
    writeln!(w, "  <ModelVariables>").unwrap();
    for (i, v) in info.variables.iter().enumerate() {
        writeln!(w, "    <!-- {} -->", i + 1).unwrap();
        let initial = initial_attribute(v);
        writeln!(
            w,
            r#"    <ScalarVariable name="{}" valueReference="{}" causality="{}" variability="{}"{initial} description="{}">"#,
            escape(v.name),
            v.value_reference,
            causality(v),
            variability(v),
            escape(&v.description)
        )
        .unwrap();
        let mut attributes = String::new();
        if let Kind::Enumeration(e) = v.kind {
            write!(attributes, r#" declaredType="{}""#, e.name).unwrap();
        }
        if let Some(unit) = v.unit() {
            write!(attributes, r#" unit="{}""#, escape(unit)).unwrap();
        }
        if let Some(start) = v.start {
            write!(attributes, r#" start="{}""#, start_text(start)).unwrap();
        }
        writeln!(w, "      <{}{attributes}/>", type_name(v.kind)).unwrap();
        writeln!(w, "    </ScalarVariable>").unwrap();
    }
    writeln!(w, "  </ModelVariables>").unwrap();
    writeln!(w, "  <ModelStructure>").unwrap();
    let outputs: Vec<(usize, &Variable)> = info
        .variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, v)| (i + 1, v))
        .collect();
    writeln!(w, "    <Outputs>").unwrap();
    for (index, v) in &outputs {
        let deps: Vec<String> = v
            .depends_on
            .iter()
            .map(|n| index_of(info, n).to_string())
            .collect();
        writeln!(
            w,
            r#"      <Unknown index="{index}" dependencies="{}"/>"#,
            deps.join(" ")
        )
        .unwrap();
    }
    writeln!(w, "    </Outputs>").unwrap();
    writeln!(w, "    <InitialUnknowns>").unwrap();
    for (index, v) in &outputs {
        if v.initial == Some(Initial::Calculated) {
            writeln!(w, r#"      <Unknown index="{index}"/>"#).unwrap();
        }
    }
    writeln!(w, "    </InitialUnknowns>").unwrap();
    writeln!(w, "  </ModelStructure>").unwrap();
    writeln!(w, "</fmiModelDescription>").unwrap();
    x
}
