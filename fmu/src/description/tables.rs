//! The variable table as Markdown (the README's tables) and as documentation/index.html.

use super::common::{causality, escape, number, start_text, type_name, variability};
use crate::model::{Kind, ModelInfo, Value, Variable};
use std::fmt::Write;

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
