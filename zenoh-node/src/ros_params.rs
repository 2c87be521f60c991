//! ROS 2 parameters of `/<ns>/esc_node` in the rmw_zenoh flavour, so that `ros2 param
//! list/get/set/describe` work: the `rcl_interfaces` services as rmw_zenoh serves them (a
//! queryable on `<domain>/<ns>/esc_node/<service>/<dds type>/<hash>`, the request's attachment
//! answered with its sequence number and client GID) and `/parameter_events` on each change.
//!
//! The parameters are those of `<ns>/esc/params`; `law.a` and `law.c` can be set, within the
//! same safe range ([`Tuning::apply`]), the others are read-only and a set is refused with the
//! reason in the response.

use crate::cdr::{CdrError, Message, Reader, Time, Writer};
use crate::graph::NODE_NAME;
use crate::keys::{
    is_rihs01, topic_key, unix_ns, Attachment, AttachmentSequence, Distro, Flavour, HUMBLE_HASH,
};
use crate::params::{self, Tuning, TUNABLE};
use crate::session::{declare_error, SessionError};
use esc_core::Scenario;
use std::sync::{Arc, Mutex};
use zenoh::query::{Query, Queryable};
use zenoh::Wait;

/// rcl_interfaces/msg/ParameterType.
const NOT_SET: u8 = 0;
const BOOL: u8 = 1;
const INTEGER: u8 = 2;
const DOUBLE: u8 = 3;
const STRING: u8 = 4;

/// rcl_interfaces/msg/ParameterValue; the array types are kept only as their type.
#[derive(Debug, Clone, PartialEq)]
pub enum ParameterValue {
    NotSet,
    Bool(bool),
    Integer(i64),
    Double(f64),
    String(String),
    Array(u8),
}

impl ParameterValue {
    pub fn type_id(&self) -> u8 {
        match self {
            ParameterValue::NotSet => NOT_SET,
            ParameterValue::Bool(_) => BOOL,
            ParameterValue::Integer(_) => INTEGER,
            ParameterValue::Double(_) => DOUBLE,
            ParameterValue::String(_) => STRING,
            ParameterValue::Array(t) => *t,
        }
    }

    fn write(&self, w: &mut Writer) {
        w.u8(self.type_id());
        w.bool(matches!(self, ParameterValue::Bool(true)));
        w.i64(match self {
            ParameterValue::Integer(i) => *i,
            _ => 0,
        });
        w.f64(match self {
            ParameterValue::Double(x) => *x,
            _ => 0.0,
        });
        w.string(match self {
            ParameterValue::String(s) => s,
            _ => "",
        });
        for _ in 0..5 {
            w.u32(0); // byte, bool, integer, double and string arrays: empty
        }
    }

    fn read(r: &mut Reader<'_>) -> Result<Self, CdrError> {
        let kind = r.u8("value.type")?;
        let b = r.bool("value.bool_value")?;
        let i = r.i64("value.integer_value")?;
        let x = r.f64("value.double_value")?;
        let s = r.string("value.string_value")?;
        r.sequence("value.byte_array_value", |r| r.u8("byte"))?;
        r.sequence("value.bool_array_value", |r| r.bool("bool"))?;
        r.sequence("value.integer_array_value", |r| r.i64("integer"))?;
        r.sequence("value.double_array_value", |r| r.f64("double"))?;
        r.sequence("value.string_array_value", |r| r.string("string"))?;
        Ok(match kind {
            NOT_SET => ParameterValue::NotSet,
            BOOL => ParameterValue::Bool(b),
            INTEGER => ParameterValue::Integer(i),
            DOUBLE => ParameterValue::Double(x),
            STRING => ParameterValue::String(s),
            other => ParameterValue::Array(other),
        })
    }
}

/// rcl_interfaces/msg/Parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    pub name: String,
    pub value: ParameterValue,
}

impl Parameter {
    fn write(&self, w: &mut Writer) {
        w.string(&self.name);
        self.value.write(w);
    }

    fn read(r: &mut Reader<'_>) -> Result<Self, CdrError> {
        Ok(Self {
            name: r.string("parameter.name")?,
            value: ParameterValue::read(r)?,
        })
    }
}

/// rcl_interfaces/msg/ParameterEvent, published on `/parameter_events`.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterEvent {
    pub stamp: Time,
    pub node: String,
    pub new_parameters: Vec<Parameter>,
    pub changed_parameters: Vec<Parameter>,
    pub deleted_parameters: Vec<Parameter>,
}

impl Message for ParameterEvent {
    const ROS_TYPE: &'static str = "rcl_interfaces/msg/ParameterEvent";
    const DDS_TYPE: &'static str = "rcl_interfaces::msg::dds_::ParameterEvent_";
    const SIZE_HINT: usize = 160;

    fn write(&self, w: &mut Writer) {
        w.i32(self.stamp.sec);
        w.u32(self.stamp.nanosec);
        w.string(&self.node);
        for list in [
            &self.new_parameters,
            &self.changed_parameters,
            &self.deleted_parameters,
        ] {
            w.sequence(list, |w, p| p.write(w));
        }
    }

    fn read(r: &mut Reader<'_>) -> Result<Self, CdrError> {
        Ok(Self {
            stamp: Time {
                sec: r.i32("stamp.sec")?,
                nanosec: r.u32("stamp.nanosec")?,
            },
            node: r.string("node")?,
            new_parameters: r.sequence("new_parameters", Parameter::read)?,
            changed_parameters: r.sequence("changed_parameters", Parameter::read)?,
            deleted_parameters: r.sequence("deleted_parameters", Parameter::read)?,
        })
    }
}

/// `(service name leaf, type name, Jazzy RIHS01 hash)` of each [`Service`], in its order (the
/// hashes as rmw_zenoh announces Jazzy's rcl_interfaces services).
const SERVICE_FACTS: [(&str, &str, &str); 5] = [
    (
        "get_parameters",
        "GetParameters",
        "RIHS01_bf9803d5c74cf989a5de3e0c2e99444599a627c7ff75f97b8c05b01003675cbc",
    ),
    (
        "get_parameter_types",
        "GetParameterTypes",
        "RIHS01_da199c878688b3e530bdfe3ca8f74cb9fa0c303101e980a9e8f260e25e1c80ca",
    ),
    (
        "set_parameters",
        "SetParameters",
        "RIHS01_56eed9a67e169f9cb6c1f987bc88f868c14a8fc9f743a263bc734c154015d7e0",
    ),
    (
        "list_parameters",
        "ListParameters",
        "RIHS01_3e6062bfbb27bfb8730d4cef2558221f51a11646d78e7bb30a1e83afac3aad9d",
    ),
    (
        "describe_parameters",
        "DescribeParameters",
        "RIHS01_845b484d71eb0673dae682f2e3ba3c4851a65a3dcfb97bddd82c5b57e91e4cff",
    ),
];

const _: () = {
    let mut i = 0;
    while i < SERVICE_FACTS.len() {
        assert!(
            is_rihs01(SERVICE_FACTS[i].2),
            "a service hash is not RIHS01_<64 hex>"
        );
        i += 1;
    }
};

/// The parameter services of a node (rclcpp's, without the atomic set).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Service {
    GetParameters,
    GetParameterTypes,
    SetParameters,
    ListParameters,
    DescribeParameters,
}

impl Service {
    pub const ALL: [Service; 5] = [
        Service::GetParameters,
        Service::GetParameterTypes,
        Service::SetParameters,
        Service::ListParameters,
        Service::DescribeParameters,
    ];

    /// `(service name leaf, type name, Jazzy RIHS01 hash)`.
    fn facts(self) -> (&'static str, &'static str, &'static str) {
        SERVICE_FACTS[self as usize]
    }

    pub fn leaf(self) -> &'static str {
        self.facts().0
    }

    pub fn dds_type(self) -> String {
        format!("rcl_interfaces::srv::dds_::{}_", self.facts().1)
    }

    pub fn type_hash(self, distro: Distro) -> &'static str {
        match distro {
            Distro::Humble => HUMBLE_HASH,
            Distro::Jazzy => self.facts().2,
        }
    }

    /// `tb3_0/esc_node/get_parameters` for namespace `tb3_0`.
    pub fn name(self, ns: &str) -> String {
        let node = crate::keys::topic_name(ns, NODE_NAME);
        format!("{node}/{}", self.leaf())
    }

    pub fn key(self, domain_id: u32, distro: Distro, ns: &str) -> String {
        format!(
            "{domain_id}/{}/{}/{}",
            self.name(ns),
            self.dds_type(),
            self.type_hash(distro)
        )
    }
}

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
                w.bool(result.is_ok());
                match result {
                    Ok(value) => {
                        w.string("");
                        changed.push(Parameter {
                            name: p.name,
                            value: ParameterValue::Double(value),
                        });
                    }
                    Err(reason) => w.string(&reason),
                }
            }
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

/// Sets one parameter; the value set, or why not.
fn set(tuning: &Tuning, p: &Parameter) -> Result<f64, String> {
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
    let value = match p.value {
        ParameterValue::Double(x) => x,
        ParameterValue::Integer(i) => i as f64,
        ref other => {
            return Err(format!(
                "`{}`: a double is expected, the request has parameter type {}",
                p.name,
                other.type_id()
            ))
        }
    };
    tuning.apply(&[(p.name.clone(), value.to_string())])?;
    Ok(value)
}

/// The services' queryables and the `/parameter_events` publisher of one robot's node.
pub struct RosParameters {
    _queryables: Vec<Queryable<()>>,
}

struct Events {
    publisher: zenoh::pubsub::Publisher<'static>,
    sequence: Mutex<AttachmentSequence>,
    node: String,
}

impl Events {
    fn publish(&self, changed: Vec<Parameter>) {
        if changed.is_empty() {
            return;
        }
        let event = ParameterEvent {
            stamp: Time::from_seconds(unix_ns() as f64 * 1e-9),
            node: self.node.clone(),
            new_parameters: Vec::new(),
            changed_parameters: changed,
            deleted_parameters: Vec::new(),
        };
        let attachment = crate::sync::lock(&self.sequence).next_attachment();
        if let Err(e) = self
            .publisher
            .put(event.to_cdr())
            .attachment(attachment.to_bytes().to_vec())
            .wait()
        {
            tracing::warn!("/parameter_events: {e}");
        }
    }
}

impl RosParameters {
    pub async fn declare(
        session: &zenoh::Session,
        domain_id: u32,
        distro: Distro,
        ns: &str,
        tuning: Arc<Tuning>,
    ) -> Result<Self, SessionError> {
        let flavour = Flavour::RmwZenoh { domain_id, distro };
        let events_key = topic_key::<ParameterEvent>(flavour, "parameter_events");
        let publisher = session
            .declare_publisher(events_key.clone())
            .await
            .map_err(|e| declare_error(&events_key, e))?;
        let gid = crate::keys::publisher_gid(&session.zid().to_le_bytes(), &events_key);
        let events = Arc::new(Events {
            publisher,
            sequence: Mutex::new(AttachmentSequence::new(gid)),
            node: format!("/{}", crate::keys::topic_name(ns, NODE_NAME)),
        });
        let mut queryables = Vec::new();
        for service in Service::ALL {
            let key = service.key(domain_id, distro, ns);
            let (tuning, events) = (tuning.clone(), events.clone());
            let queryable = session
                .declare_queryable(key.clone())
                .callback(move |query| serve(service, &tuning, &events, &query))
                .await
                .map_err(|e| declare_error(&key, e))?;
            queryables.push(queryable);
        }
        Ok(Self {
            _queryables: queryables,
        })
    }
}

/// Answers one request; the reply carries the request's sequence number and client GID.
fn serve(service: Service, tuning: &Tuning, events: &Events, query: &Query) {
    let attachment = query.attachment().map(|a| a.to_bytes());
    let Some(request) = attachment.as_deref().and_then(|a| Attachment::from_bytes(a).ok()) else {
        let _ = query
            .reply_err("an rmw_zenoh request carries a 33-byte attachment; this one has none")
            .wait();
        return;
    };
    let payload = query.payload().map(|p| p.to_bytes().to_vec()).unwrap_or_default();
    match answer(service, tuning, &payload) {
        Ok((response, changed)) => {
            let reply = Attachment {
                sequence_number: request.sequence_number,
                source_timestamp_ns: unix_ns(),
                gid: request.gid,
            };
            let sent = query
                .reply(query.key_expr().clone(), response)
                .attachment(reply.to_bytes().to_vec())
                .wait();
            if let Err(e) = sent {
                tracing::warn!("{}: reply failed: {e}", service.leaf());
            }
            events.publish(changed);
        }
        Err(e) => {
            let _ = query.reply_err(format!("{}: {e}", service.leaf())).wait();
        }
    }
}
