//! Answering one parameter service request from the node's tuning.

use super::messages::{Parameter, ParameterValue};
use super::service::Service;
use crate::cdr::{CdrError, Reader, Writer};
use crate::ros_graph::params::{self, Tuning, TUNABLE};
use esc_core::Scenario;

impl From<params::Value> for ParameterValue {
    fn from(v: params::Value) -> Self {
        match v {
            params::Value::Bool(b) => ParameterValue::Bool(b),
            params::Value::Integer(i) => ParameterValue::Integer(i),
            params::Value::Double(x) => ParameterValue::Double(x),
            params::Value::Text(t) => ParameterValue::String(t.to_string()),
        }
    }
}

fn value_of(name: &str, s: &Scenario) -> ParameterValue {
    params::entry(name).map_or(ParameterValue::NotSet, |e| e.value(s).into())
}

fn strings(r: &mut Reader<'_>, field: &'static str) -> Result<Vec<String>, CdrError> {
    r.sequence(field, |r| r.string(field))
}

/// Decodes a request of `service`, answers it from `tuning` (changing it for a set) and
/// encodes the response; the parameters a set changed come back for `/parameter_events`.
pub fn answer(
    service: Service,
    tuning: &Tuning,
    request: &[u8],
) -> Result<(Vec<u8>, Vec<Parameter>), CdrError> {
    if request.len() > crate::cdr::MAX_SAMPLE_BYTES {
        return Err(CdrError::TooLarge { len: request.len() });
    }
    let mut r = Reader::new(request)?;
    let mut w = Writer::with_capacity(256);
    let mut changed = Vec::new();
    let s = tuning.current();
    match service {
        Service::GetParameters => {
            let names = strings(&mut r, "names")?;
            r.finish()?;
            let values: Vec<ParameterValue> = names.iter().map(|n| value_of(n, &s)).collect();
            w.sequence(&values, |w, v| v.write(w));
        }
        Service::GetParameterTypes => {
            let names = strings(&mut r, "names")?;
            r.finish()?;
            let types: Vec<u8> = names.iter().map(|n| value_of(n, &s).type_id()).collect();
            w.sequence(&types, |w, t| w.u8(*t));
        }
        Service::ListParameters => {
            let prefixes = strings(&mut r, "prefixes")?;
            let _depth = r.u64("depth")?;
            r.finish()?;
            let names: Vec<&str> = params::ENTRIES
                .iter()
                .map(|e| e.name)
                .filter(|n| prefixes.is_empty() || prefixes.iter().any(|p| n.starts_with(&format!("{p}."))))
                .collect();
            let mut groups: Vec<&str> = names
                .iter()
                .filter_map(|n| n.split_once('.').map(|(g, _)| g))
                .collect();
            groups.dedup();
            w.sequence(&names, |w, n| w.string(n));
            w.sequence(&groups, |w, g| w.string(g));
        }
        Service::DescribeParameters => {
            let names = strings(&mut r, "names")?;
            r.finish()?;
            w.u32(names.len() as u32);
            for n in &names {
                describe(&mut w, n, &s, &tuning.configured);
            }
        }
        Service::SetParameters => {
            let parameters = r.sequence("parameters", Parameter::read)?;
            r.finish()?;
            w.u32(parameters.len() as u32);
            for p in parameters {
                let result = set(tuning, &p);
                write_result(&mut w, result.as_ref().map(|_| ()));
                if let Ok(value) = result {
                    changed.push(Parameter {
                        name: p.name,
                        value: ParameterValue::Double(value),
                    });
                }
            }
        }
        Service::SetParametersAtomically => {
            let parameters = r.sequence("parameters", Parameter::read)?;
            r.finish()?;
            let result = set_all(tuning, &parameters);
            write_result(&mut w, result.as_ref().map(|_| ()));
            changed = result.unwrap_or_default();
        }
    }
    Ok((w.finish(), changed))
}

/// One rcl_interfaces/msg/ParameterDescriptor: a tunable gain carries its safe range.
fn describe(w: &mut Writer, name: &str, s: &Scenario, configured: &Scenario) {
    let known = params::entry(name);
    let range = params::safe_range(configured, name);
    w.string(name);
    w.u8(value_of(name, s).type_id());
    w.string(known.map_or("", |e| e.description()));
    w.string(if range.is_some() {
        "within a tenth to ten times the configured value, and no esc check condition newly failing"
    } else {
        ""
    });
    w.bool(known.is_some() && range.is_none());
    w.bool(false);
    match range {
        Some((low, high)) => {
            w.u32(1);
            w.f64(low);
            w.f64(high);
            w.f64(0.0);
        }
        None => w.u32(0),
    }
    w.u32(0); // integer_range
}

/// One rcl_interfaces/msg/SetParametersResult: successful, or the reason why not.
fn write_result(w: &mut Writer, result: Result<(), &String>) {
    w.bool(result.is_ok());
    w.string(result.err().map_or("", String::as_str));
}

/// The scenario assignment of a parameter, if it is one the node exposes, tunable and a number.
fn assignment(p: &Parameter) -> Result<(String, f64), String> {
    if params::entry(&p.name).is_none() {
        return Err(format!("`{}`: no such parameter", p.name));
    }
    if !TUNABLE.contains(&p.name.as_str()) {
        return Err(format!(
            "`{}`: read-only while running (settable: {})",
            p.name,
            TUNABLE.join(", ")
        ));
    }
    match p.value {
        ParameterValue::Double(x) => Ok((p.name.clone(), x)),
        ParameterValue::Integer(i) => Ok((p.name.clone(), i as f64)),
        ref other => Err(format!(
            "`{}`: a double is expected, the request has parameter type {}",
            p.name,
            other.type_id()
        )),
    }
}

/// Sets one parameter; the value set, or why not.
fn set(tuning: &Tuning, p: &Parameter) -> Result<f64, String> {
    let (name, value) = assignment(p)?;
    tuning.apply(&[(name, value.to_string())])?;
    Ok(value)
}

/// Sets every parameter in one change, or none of them: the parameters set, or why none was.
fn set_all(tuning: &Tuning, parameters: &[Parameter]) -> Result<Vec<Parameter>, String> {
    let refused = |reason: String| format!("none of the {} parameters set: {reason}", parameters.len());
    let assignments = parameters
        .iter()
        .map(assignment)
        .collect::<Result<Vec<_>, _>>()
        .map_err(&refused)?;
    let text: Vec<(String, String)> = assignments
        .iter()
        .map(|(n, v)| (n.clone(), v.to_string()))
        .collect();
    tuning.apply(&text).map_err(&refused)?;
    Ok(assignments
        .into_iter()
        .map(|(name, value)| Parameter {
            name,
            value: ParameterValue::Double(value),
        })
        .collect())
}
