//! The FMI 2.0 modelDescription.xml.

use super::common::{
    index_of, outputs, type_attributes, type_name, variable_attributes, write_items, write_preamble,
};
use crate::cosimulation::Version;
use crate::model::{EnumType, Initial, ModelInfo};
use std::fmt::Write;

/// The model's modelDescription.xml.
pub fn model_description(info: &ModelInfo) -> String {
    render(info, &info.guid())
}

/// modelDescription.xml with `guid` in its place; with an empty one, the stable serialisation
/// of the model that [`ModelInfo::guid`] hashes.
pub(crate) fn render(info: &ModelInfo, guid: &str) -> String {
    let mut x = String::new();
    write_preamble(&mut x, info, (Version::Fmi2, guid), write_simple_type);
    write_variables(&mut x, info);
    write_structure(&mut x, info);
    writeln!(x, "</fmiModelDescription>").unwrap();
    x
}

fn write_simple_type(w: &mut String, e: &EnumType) {
    writeln!(w, r#"    <SimpleType name="{}">"#, e.name).unwrap();
    writeln!(w, "      <Enumeration>").unwrap();
    write_items(w, e, "        ");
    writeln!(w, "      </Enumeration>").unwrap();
    writeln!(w, "    </SimpleType>").unwrap();
}

fn write_variables(w: &mut String, info: &ModelInfo) {
    writeln!(w, "  <ModelVariables>").unwrap();
    for (i, v) in info.variables.iter().enumerate() {
        writeln!(w, "    <!-- {} -->", i + 1).unwrap();
        writeln!(w, "    <ScalarVariable {}>", variable_attributes(v)).unwrap();
        writeln!(w, "      <{}{}/>", type_name(v.kind), type_attributes(v)).unwrap();
        writeln!(w, "    </ScalarVariable>").unwrap();
    }
    writeln!(w, "  </ModelVariables>").unwrap();
}

/// ModelStructure: each output with the indices of the inputs it depends on, then the outputs
/// computed at initialisation.
fn write_structure(w: &mut String, info: &ModelInfo) {
    let outputs = outputs(info);
    writeln!(w, "  <ModelStructure>").unwrap();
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
}
