//! modelDescription.xml and documentation/index.html, generated from a model's variable table.

use crate::model::{Causality, EnumType, Initial, Kind, ModelInfo, Value, Variability, Variable};
use std::fmt::Write;

/// The log categories every model offers, with what they carry: the one table the model
/// description and the logger (which indexes it by [`crate::cosimulation`]'s `Category`) read.
pub const LOG_CATEGORIES: [(&std::ffi::CStr, &str); 4] = [
    (c"logEvents", "Calls that change the instance's state"),
    (
        c"logStatusWarning",
        "Calls that returned fmi2Warning or fmi2Discard",
    ),
    (
        c"logStatusError",
        "Calls that returned fmi2Error, with the reason",
    ),
    (c"logAll", "Every message"),
];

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

fn start_text(value: Value) -> String {
    match value {
        Value::Real(x) => number(x),
        Value::Integer(i) => i.to_string(),
        Value::Boolean(b) => b.to_string(),
    }
}

fn causality(v: &Variable) -> &'static str {
    match v.causality {
        Causality::Parameter => "parameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Independent => "independent",
    }
}

fn variability(v: &Variable) -> &'static str {
    match v.variability {
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

fn type_name(kind: Kind) -> &'static str {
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

fn index_of(info: &ModelInfo, name: &str) -> usize {
    1 + info
        .variables
        .iter()
        .position(|v| v.name == name)
        .unwrap_or_else(|| panic!("{}: no variable `{name}`", info.identifier))
}

fn write_units(w: &mut String, info: &ModelInfo) {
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
fn enumerations(info: &ModelInfo) -> Vec<&'static EnumType> {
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

fn write_items(w: &mut String, e: &EnumType, indent: &str) {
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

fn write_log_categories(w: &mut String) {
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

fn write_experiment(w: &mut String, info: &ModelInfo) {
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

fn initial_attribute(v: &Variable) -> &'static str {
    match v.initial {
        Some(Initial::Exact) => r#" initial="exact""#,
        Some(Initial::Calculated) => r#" initial="calculated""#,
        None => "",
    }
}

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

fn start_cell(v: &Variable) -> String {
    match (v.kind, v.start) {
        (Kind::Enumeration(e), Some(Value::Integer(i))) => e.item(i).unwrap_or("?").to_string(),
        (_, Some(start)) => start_text(start),
        (_, None) => String::new(),
    }
}

/// The variable table as Markdown rows (for the README).
pub fn markdown_table(info: &ModelInfo) -> String {
    let mut out = String::from(
        "| name | vr | type | causality | variability | unit | start | description |\n|---|---|---|---|---|---|---|---|\n",
    );
    for v in &info.variables {
        writeln!(
            out,
            "| `{}` | {} | {} | {} | {} | {} | {} | {} |",
            v.name,
            v.value_reference,
            type_name(v.kind),
            causality(v),
            variability(v),
            v.unit().unwrap_or(""),
            start_cell(v),
            v.description.replace('|', "\\|")
        )
        .unwrap();
    }
    if let Some(clock) = &info.clock {
        writeln!(
            out,
            "| `{}` | {} | Clock (FMI 3.0 only) | input | discrete |  |  | {} (interval fixed at initialisation from `{}`) |",
            clock.name, clock.value_reference, clock.description, clock.rate
        )
        .unwrap();
    }
    for a in &info.arrays {
        writeln!(
            out,
            "| `{}` | {} | Float64[{}] (FMI 3.0 only) | output | continuous |  |  | {} |",
            a.name,
            a.value_reference,
            a.elements.len(),
            a.description
        )
        .unwrap();
    }
    out
}

const TABLE_END: &str = "<!-- /fmu-table -->";

/// `readme` with the text between each `<!-- fmu-table:<Model> -->` marker and the next
/// `<!-- /fmu-table -->` replaced by that model's [`markdown_table`]; an error names a marker
/// of no model or one without its end.
pub fn readme_tables(readme: &str) -> Result<String, String> {
    let mut out = String::new();
    let mut rest = readme;
    while let Some(start) = rest.find("<!-- fmu-table:") {
        let open_end = rest[start..].find("-->").ok_or("an unclosed fmu-table marker")? + start + 3;
        let name = rest[start + 15..open_end - 3].trim();
        let info = crate::models::all()
            .into_iter()
            .find(|m| m.identifier == name)
            .ok_or_else(|| format!("`<!-- fmu-table:{name} -->` names no model"))?;
        let end = rest[open_end..]
            .find(TABLE_END)
            .ok_or_else(|| format!("`<!-- fmu-table:{name} -->` has no `{TABLE_END}`"))?
            + open_end;
        out.push_str(&rest[..open_end]);
        out.push('\n');
        out.push_str(&markdown_table(&info));
        rest = &rest[end..];
    }
    out.push_str(rest);
    Ok(out)
}

/// documentation/index.html: what the model is and every variable.
pub fn documentation(info: &ModelInfo, version: crate::cosimulation::Version) -> String {
    let identity = match version {
        crate::cosimulation::Version::Fmi2 => {
            format!("FMI 2.0 co-simulation, GUID <code>{}</code>", info.guid())
        }
        crate::cosimulation::Version::Fmi3 => format!(
            "FMI 3.0 co-simulation (event mode, early return), instantiation token <code>{}</code>",
            info.instantiation_token()
        ),
    };
    let mut rows = String::new();
    for v in &info.variables {
        writeln!(
            rows,
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            escape(v.name),
            v.value_reference,
            type_name(v.kind),
            causality(v),
            variability(v),
            escape(v.unit().unwrap_or("")),
            escape(&start_cell(v)),
            escape(&v.description)
        )
        .unwrap();
    }
    let mut enums = String::new();
    for v in &info.variables {
        if let Kind::Enumeration(e) = v.kind {
            let items: Vec<String> = e
                .items
                .iter()
                .enumerate()
                .map(|(i, (n, d))| format!("{} = <code>{}</code> ({})", i + 1, escape(n), escape(d)))
                .collect();
            writeln!(
                enums,
                "<li><code>{}</code>: {}</li>",
                escape(v.name),
                items.join("; ")
            )
            .unwrap();
        }
    }
    let e = info.experiment;
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head><meta charset=\"utf-8\"><title>{id}</title>\n\
<style>body{{font-family:sans-serif;max-width:70em;margin:auto}}td,th{{border:1px solid #ccc;padding:2px 6px}}table{{border-collapse:collapse}}</style></head>\n\
<body>\n<h1>{id}</h1>\n<p>{description}</p>\n{documentation}\n\
<p>{identity}. Default experiment: {start} s to {stop} s, communication step {step} s. \
Variable communication steps, FMU state get/set and serialisation, and any number of instances per process are supported. \
Log categories: logEvents, logStatusWarning, logStatusError, logAll.</p>\n\
<h2>Variables</h2>\n<table>\n<tr><th>name</th><th>value reference</th><th>type</th><th>causality</th><th>variability</th><th>unit</th><th>start</th><th>description</th></tr>\n{rows}</table>\n\
<h2>Enumerations</h2>\n<ul>\n{enums}</ul>\n</body>\n</html>\n",
        id = info.identifier,
        description = escape(info.description),
        documentation = info.documentation,
        start = number(e.start),
        stop = number(e.stop),
        step = number(e.step),
    )
}
