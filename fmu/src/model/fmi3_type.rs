//! The FMI 3.0 variable types: the element a variable is in modelDescription.xml, and the
//! family of getters and setters that reads and writes it.

use super::table::Kind;

/// An FMI 3.0 variable type, as the standard names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fmi3Type {
    /// `Float32`.
    Float32,
    /// `Float64`.
    Float64,
    /// `Int8`.
    Int8,
    /// `UInt8`.
    UInt8,
    /// `Int16`.
    Int16,
    /// `UInt16`.
    UInt16,
    /// `Int32`.
    Int32,
    /// `UInt32`.
    UInt32,
    /// `Int64`.
    Int64,
    /// `UInt64`.
    UInt64,
    /// `Boolean`.
    Boolean,
    /// `String`.
    String,
    /// `Binary`.
    Binary,
    /// `Clock`.
    Clock,
    /// `Enumeration` (read and written as Int64).
    Enumeration,
}

impl Fmi3Type {
    /// The standard's name: the XML element and the suffix of its getter and setter.
    pub const fn name(self) -> &'static str {
        match self {
            Fmi3Type::Float32 => "Float32",
            Fmi3Type::Float64 => "Float64",
            Fmi3Type::Int8 => "Int8",
            Fmi3Type::UInt8 => "UInt8",
            Fmi3Type::Int16 => "Int16",
            Fmi3Type::UInt16 => "UInt16",
            Fmi3Type::Int32 => "Int32",
            Fmi3Type::UInt32 => "UInt32",
            Fmi3Type::Int64 => "Int64",
            Fmi3Type::UInt64 => "UInt64",
            Fmi3Type::Boolean => "Boolean",
            Fmi3Type::String => "String",
            Fmi3Type::Binary => "Binary",
            Fmi3Type::Clock => "Clock",
            Fmi3Type::Enumeration => "Enumeration",
        }
    }

    /// The type of a variable of `kind` in modelDescription.xml.
    pub const fn of(kind: Kind) -> Fmi3Type {
        match kind {
            Kind::Real { .. } => Fmi3Type::Float64,
            Kind::Integer => Fmi3Type::Int32,
            Kind::Boolean => Fmi3Type::Boolean,
            Kind::Enumeration(_) => Fmi3Type::Enumeration,
        }
    }

    /// The getters and setters that read and write a variable of `kind`: an enumeration's go
    /// through Int64.
    pub const fn access(kind: Kind) -> Fmi3Type {
        match Fmi3Type::of(kind) {
            Fmi3Type::Enumeration => Fmi3Type::Int64,
            other => other,
        }
    }
}

impl std::fmt::Display for Fmi3Type {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::scenario_parameters::LAW_ORDER;

    /// An enumeration is an Enumeration in the XML but read with fmi3GetInt64; the other kinds
    /// are read by the family of their own type.
    #[test]
    fn enumerations_are_read_as_int64_and_the_rest_as_themselves() {
        let cases = [
            (Kind::Real { unit: None }, "Float64", "Float64"),
            (Kind::Integer, "Int32", "Int32"),
            (Kind::Boolean, "Boolean", "Boolean"),
            (Kind::Enumeration(&LAW_ORDER), "Enumeration", "Int64"),
        ];
        for (kind, element, family) in cases {
            assert_eq!(Fmi3Type::of(kind).name(), element);
            assert_eq!(Fmi3Type::access(kind).to_string(), family);
        }
    }
}
