//! The rcl_interfaces messages the parameter services and `/parameter_events` carry.

use crate::cdr::{CdrError, Message, Reader, Time, Writer};

/// rcl_interfaces/msg/ParameterType.
const NOT_SET: u8 = 0;
const BOOL: u8 = 1;
const INTEGER: u8 = 2;
const DOUBLE: u8 = 3;
const STRING: u8 = 4;

/// rcl_interfaces/msg/ParameterValue; the array types are kept only as their type.
#[derive(Debug, Clone, PartialEq)]
pub enum ParameterValue {
    /// No value (PARAMETER_NOT_SET).
    NotSet,
    /// A bool parameter.
    Bool(bool),
    /// An integer parameter.
    Integer(i64),
    /// A double parameter.
    Double(f64),
    /// A string parameter.
    String(String),
    /// One of the array types, by its type id.
    Array(u8),
}

impl ParameterValue {
    /// The rcl_interfaces/msg/ParameterType id.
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

    pub(super) fn write(&self, w: &mut Writer) {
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
    /// The parameter's name (`law.c`).
    pub name: String,
    /// Its value.
    pub value: ParameterValue,
}

impl Parameter {
    fn write(&self, w: &mut Writer) {
        w.string(&self.name);
        self.value.write(w);
    }

    pub(super) fn read(r: &mut Reader<'_>) -> Result<Self, CdrError> {
        Ok(Self {
            name: r.string("parameter.name")?,
            value: ParameterValue::read(r)?,
        })
    }
}

/// rcl_interfaces/msg/ParameterEvent, published on `/parameter_events`.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterEvent {
    /// The time of the change.
    pub stamp: Time,
    /// The node's fully qualified name (`/tb3_0/esc_node`).
    pub node: String,
    /// Parameters newly declared.
    pub new_parameters: Vec<Parameter>,
    /// Parameters changed.
    pub changed_parameters: Vec<Parameter>,
    /// Parameters deleted.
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
