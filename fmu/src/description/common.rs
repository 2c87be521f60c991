//! What the FMI 2.0 and FMI 3.0 descriptions and the tables share: the log categories, units,
//! escaping, numbers, attribute names and the common XML sections.

use crate::cosimulation::{Version, LOG_CATEGORIES};
use crate::model::{Causality, EnumType, Initial, Kind, ModelInfo, Value, Variability, Variable};
use std::fmt::Write;

/// `(name, base units as (SI exponent name, exponent))`.
const UNITS: &[(&str, &[(&str, i32)])] = &[
    ("m", &[("m", 1)]),
    ("s", &[("s", 1)]),
    ("rad", &[("rad", 1)]),
    ("m/s", &[("m", 1), ("s", -1)]),
    ("rad/s", &[("s", -1), ("rad", 1)]),
    ("Hz", &[("s", -1)]),
];

/// `text` for an XML attribute or element.
pub(crate) fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Shortest text that reads back as the same f64 (never INF or NaN: tables hold finite numbers).
pub(crate) fn number(x: f64) -> String {
    assert!(x.is_finite(), "an FMI or SSP file cannot hold {x}");
    format!("{x:?}")
}

pub(super) fn start_text(value: Value) -> String {
    match value {
        Value::Real(x) => number(x),
        Value::Integer(i) => i.to_string(),
        Value::Boolean(b) => b.to_string(),
    }
}

pub(super) fn causality(v: &Variable) -> &'static str {
    match v.causality {
        Causality::Parameter => "parameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Independent => "independent",
    }
}

pub(super) fn variability(v: &Variable) -> &'static str {
    match v.variability {
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

pub(super) fn type_name(kind: Kind) -> &'static str {
    match kind {
        Kind::Real { .. } => "Real",
        Kind::Integer => "Integer",
        Kind::Boolean => "Boolean",
        Kind::Enumeration(_) => "Enumeration",
    }
}

fn used_units(info: &ModelInfo) -> Vec<&'static (&'static str, &'static [(&'static str, i32)])> {
    UNITS
        .iter()
        .filter(|(name, _)| info.variables.iter().any(|v| v.unit() == Some(name)))
        .collect()
}

pub(super) fn index_of(info: &ModelInfo, name: &str) -> usize {
    1 + info
        .variables
        .iter()
        .position(|v| v.name == name)
        .unwrap_or_else(|| panic!("{}: no variable `{name}`", info.identifier))
}

pub(super) fn write_units(w: &mut String, info: &ModelInfo) {
    let units = used_units(info);
    if units.is_empty() {
        return;
    }
    writeln!(w, "  <UnitDefinitions>").unwrap();
    for (name, base) in units {
        let exponents: String = base.iter().map(|(si, e)| format!(r#" {si}="{e}""#)).collect();
        writeln!(
            w,
            r#"    <Unit name="{}"><BaseUnit{exponents}/></Unit>"#,
            escape(name)
        )
        .unwrap();
    }
    writeln!(w, "  </UnitDefinitions>").unwrap();
}

/// The enumeration types the variables use, each once, in order of first use.
pub(super) fn enumerations(info: &ModelInfo) -> Vec<&'static EnumType> {
    let mut enums: Vec<&'static EnumType> = Vec::new();
    for v in &info.variables {
        if let Kind::Enumeration(e) = v.kind {
            if !enums.iter().any(|known| known.name == e.name) {
                enums.push(e);
            }
        }
    }
    enums
}

pub(super) fn write_items(w: &mut String, e: &EnumType, indent: &str) {
    for (i, (item, description)) in e.items.iter().enumerate() {
        writeln!(
            w,
            r#"{indent}<Item name="{}" value="{}" description="{}"/>"#,
            escape(item),
            i + 1,
            escape(description)
        )
        .unwrap();
    }
}

pub(super) fn write_log_categories(w: &mut String) {
    writeln!(w, "  <LogCategories>").unwrap();
    for (name, description) in LOG_CATEGORIES {
        let name = name.to_str().expect("ASCII category names");
        writeln!(
            w,
            r#"    <Category name="{name}" description="{}"/>"#,
            escape(description)
        )
        .unwrap();
    }
    writeln!(w, "  </LogCategories>").unwrap();
}

pub(super) fn write_experiment(w: &mut String, info: &ModelInfo) {
    let e = info.experiment;
    writeln!(
        w,
        r#"  <DefaultExperiment startTime="{}" stopTime="{}" stepSize="{}"/>"#,
        number(e.start),
        number(e.stop),
        number(e.step)
    )
    .unwrap();
}

pub(super) fn initial_attribute(v: &Variable) -> &'static str {
    match v.initial {
        Some(Initial::Exact) => r#" initial="exact""#,
        Some(Initial::Calculated) => r#" initial="calculated""#,
        None => "",
    }
}

const FMI2_CAPABILITIES: &str = r#"canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" canNotUseMemoryManagementFunctions="true" canBeInstantiatedOnlyOncePerProcess="false" canInterpolateInputs="false" providesDirectionalDerivative="false""#;

const FMI3_CAPABILITIES: &str = r#"canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" canBeInstantiatedOnlyOncePerProcess="false" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" hasEventMode="true" mightReturnEarlyFromDoStep="true" canReturnEarlyAfterIntermediateUpdate="false" providesIntermediateUpdate="false""#;

/// What the opening of `version`'s modelDescription.xml says of it: `fmiVersion`, the name of
/// the identity attribute, the attributes after `variableNamingConvention` and the
/// `CoSimulation` element's capability flags.
fn header(version: Version) -> (&'static str, &'static str, &'static str, &'static str) {
    match version {
        Version::Fmi2 => (
            "2.0",
            "guid",
            r#" numberOfEventIndicators="0""#,
            FMI2_CAPABILITIES,
        ),
        Version::Fmi3 => ("3.0", "instantiationToken", "", FMI3_CAPABILITIES),
    }
}

/// Everything before ModelVariables: the root and CoSimulation elements, the units, the
/// enumeration types (each written by `enumeration`), the log categories and the experiment.
pub(super) fn write_preamble(
    w: &mut String,
    info: &ModelInfo,
    (version, identity): (Version, &str),
    enumeration: impl Fn(&mut String, &EnumType),
) {
    let (fmi_version, identity_name, more, capabilities) = header(version);
    writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#).unwrap();
    writeln!(
        w,
        r#"<fmiModelDescription fmiVersion="{fmi_version}" modelName="{id}" {identity_name}="{identity}" description="{d}" generationTool="esc-fmu" variableNamingConvention="structured"{more}>"#,
        id = info.identifier,
        d = escape(info.description),
    )
    .unwrap();
    writeln!(
        w,
        r#"  <CoSimulation modelIdentifier="{}" {capabilities}/>"#,
        info.identifier
    )
    .unwrap();
    write_units(w, info);
    let enums = enumerations(info);
    if !enums.is_empty() {
        writeln!(w, "  <TypeDefinitions>").unwrap();
        for e in enums {
            enumeration(w, e);
        }
        writeln!(w, "  </TypeDefinitions>").unwrap();
    }
    write_log_categories(w);
    write_experiment(w, info);
}

/// The attributes that name a variable and say what it is, as both versions order them:
/// name, valueReference, causality, variability, initial, description.
pub(super) fn variable_attributes(v: &Variable) -> String {
    format!(
        r#"name="{}" valueReference="{}" causality="{}" variability="{}"{} description="{}""#,
        escape(v.name),
        v.value_reference,
        causality(v),
        variability(v),
        initial_attribute(v),
        escape(&v.description)
    )
}

/// The attributes of a variable's type, each with its leading space: declaredType, unit, start.
pub(super) fn type_attributes(v: &Variable) -> String {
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
    attributes
}

/// The outputs of the table, with their 1-based indices.
pub(super) fn outputs(info: &ModelInfo) -> Vec<(usize, &Variable)> {
    info.variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, v)| (i + 1, v))
        .collect()
}
