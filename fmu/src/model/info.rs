//! One FMU's model info: its identity, default experiment, clock and arrays, with the GUID
//! and instantiation token hashed from its description.

use super::fmi3_type::Fmi3Type;
use super::running::Build;
use super::table::{BaseType, Causality, Variable};
use crate::error::LookupError;

/// A model's FMI `DefaultExperiment`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DefaultExperiment {
    /// `startTime` (s).
    pub start: f64,
    /// `stopTime` (s).
    pub stop: f64,
    /// `stepSize`: the communication step (s).
    pub step: f64,
}

impl DefaultExperiment {
    /// 10 s in communication steps of 0.02 s: the plant models' experiment.
    pub const TEN_SECONDS_AT_50_HZ: DefaultExperiment = DefaultExperiment {
        start: 0.0,
        stop: 10.0,
        step: 0.02,
    };
}

/// An FMI 3.0 periodic input clock that ticks a sampled model (FMI 2.0 has none: there every
/// communication point is a sample).
#[derive(Debug, Clone, PartialEq)]
pub struct ClockInfo {
    /// The clock variable's name.
    pub name: &'static str,
    /// Its value reference (unique over all types).
    pub value_reference: u32,
    /// Its `description` attribute.
    pub description: &'static str,
    /// The parameter (Hz) whose inverse is the clock's interval.
    pub rate: &'static str,
    /// The outputs that change only at a tick.
    pub clocked: &'static [&'static str],
}

/// An FMI 3.0 array variable over scalar variables of the table, which stay as its aliases
/// (FMI 2.0 has no arrays: there only the scalars exist). Reading it reads its elements in order.
#[derive(Debug, Clone, PartialEq)]
pub struct ArrayVariable {
    /// The array variable's name.
    pub name: &'static str,
    /// Its value reference (unique over all types).
    pub value_reference: u32,
    /// Its `description` attribute.
    pub description: &'static str,
    /// The scalar variables it is made of, by name.
    pub elements: &'static [&'static str],
}

impl ArrayVariable {
    /// The pose `[x, y, theta]` over the scalar outputs of the same names, at the first value
    /// reference after `variables`'.
    pub fn pose(variables: &[Variable]) -> ArrayVariable {
        let last = variables.iter().map(|v| v.value_reference).max().unwrap_or(0);
        ArrayVariable {
            name: "pose",
            value_reference: last + 1,
            description: "Robot pose [x, y, theta] (m, m, rad): the scalar outputs x, y, theta as one array",
            elements: &["x", "y", "theta"],
        }
    }
}

/// One FMU: its identity, its variable table and how to build it.
pub struct ModelInfo {
    /// The model identifier: `modelName`, `modelIdentifier` and the library's file name.
    pub identifier: &'static str,
    /// The model's `description` attribute.
    pub description: &'static str,
    /// HTML paragraphs for documentation/index.html.
    pub documentation: &'static str,
    /// The variable table.
    pub variables: Vec<Variable>,
    /// The default experiment.
    pub experiment: DefaultExperiment,
    /// Builds a running model from the table's current values.
    pub build: Build,
    /// The input clock of its FMI 3.0 version, if it has one.
    pub clock: Option<ClockInfo>,
    /// Its FMI 3.0 version's array variables.
    pub arrays: Vec<ArrayVariable>,
}

impl ModelInfo {
    /// The table index of the variable of base type `base` with value reference `vr` (FMI 2.0
    /// numbers each base type on its own).
    pub fn variable(&self, base: BaseType, vr: u32) -> Result<usize, LookupError> {
        self.variables
            .iter()
            .position(|v| v.kind.base() == base && v.value_reference == vr)
            .ok_or(LookupError::NoVariableOfBase { base, vr })
    }

    /// The table indices of the elements of the array variable with value reference `vr`.
    pub fn array_elements(&self, vr: u32) -> Option<Vec<usize>> {
        let array = self.arrays.iter().find(|a| a.value_reference == vr)?;
        let index = |name: &&str| {
            self.variables
                .iter()
                .position(|v| v.name == *name)
                .unwrap_or_else(|| panic!("array `{}` names no variable `{name}`", array.name))
        };
        Some(array.elements.iter().map(index).collect())
    }

    /// The variable with value reference `vr` of any type (FMI 3.0: they are unique).
    pub fn variable_of(&self, vr: u32) -> Result<usize, LookupError> {
        self.variables
            .iter()
            .position(|v| v.value_reference == vr)
            .ok_or(LookupError::NoVariable { vr })
    }

    /// The variable with value reference `vr`, which FMI 3.0 functions of type `wanted` read
    /// and write.
    pub fn variable_of_type(&self, wanted: Fmi3Type, vr: u32) -> Result<usize, LookupError> {
        let index = self.variable_of(vr)?;
        let v = &self.variables[index];
        let found = Fmi3Type::access(v.kind);
        if found != wanted {
            return Err(LookupError::WrongType {
                vr,
                name: v.name,
                found,
                wanted,
            });
        }
        Ok(index)
    }

    /// The input clock with value reference `vr` (FMI 3.0).
    pub fn clock_of(&self, vr: u32) -> Result<&ClockInfo, LookupError> {
        self.clock
            .as_ref()
            .filter(|c| c.value_reference == vr)
            .ok_or(LookupError::NoVariableOfType {
                wanted: Fmi3Type::Clock,
                vr,
            })
    }

    /// The output with value reference `vr` (FMI 3.0 dependencies).
    pub fn output_of(&self, vr: u32) -> Result<&Variable, LookupError> {
        let v = &self.variables[self.variable_of(vr)?];
        if v.causality != Causality::Output {
            return Err(LookupError::NotAnOutput { vr, name: v.name });
        }
        Ok(v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::esc_controller;

    fn vr_of(info: &ModelInfo, name: &str) -> u32 {
        info.variables
            .iter()
            .find(|v| v.name == name)
            .unwrap()
            .value_reference
    }

    /// Each lookup by value reference names the reference and the types in its error, and
    /// finds the variable the name says when the reference is right.
    #[test]
    fn lookups_return_typed_errors_naming_the_reference() {
        let info = esc_controller::info();
        let order = vr_of(&info, "law.order");
        let found = info.variable_of_type(Fmi3Type::Int64, order).unwrap();
        assert_eq!(info.variables[found].name, "law.order");
        let wrong = info.variable_of_type(Fmi3Type::Int32, order).unwrap_err();
        assert_eq!(
            wrong,
            LookupError::WrongType {
                vr: order,
                name: "law.order",
                found: Fmi3Type::Int64,
                wanted: Fmi3Type::Int32
            }
        );
        assert_eq!(
            wrong.to_string(),
            format!("value reference {order} is `law.order`, a Int64, not a Int32 variable")
        );
        assert_eq!(
            info.variable_of(99_999),
            Err(LookupError::NoVariable { vr: 99_999 })
        );
        let base = info.variable(BaseType::Real, order).unwrap_err();
        assert_eq!(
            base.to_string(),
            format!("no Real variable has value reference {order}")
        );
        let tick = info.clock.as_ref().unwrap().value_reference;
        assert_eq!(info.clock_of(tick).unwrap().name, "tick");
        let j = vr_of(&info, "J");
        assert_eq!(
            info.clock_of(j).unwrap_err().to_string(),
            format!("no Clock variable has value reference {j}")
        );
        assert_eq!(info.output_of(vr_of(&info, "v")).unwrap().name, "v");
        assert_eq!(
            info.output_of(j),
            Err(LookupError::NotAnOutput { vr: j, name: "J" })
        );
    }
}
