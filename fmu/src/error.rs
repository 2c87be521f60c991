//! Why a model cannot be built, stepped, tuned or restored, and why a value reference names no
//! variable a call can use: the messages the FMI layer logs with Error.

use crate::model::{BaseType, Fmi3Type};
use esc_core::scenario::ScenarioError;
use esc_core::snapshot::SnapshotError;

/// Why a model cannot be built, stepped, tuned or restored.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// The parameters do not make a valid scenario (the key and the value are named).
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// A saved state that is corrupt, of another version or of another simulation.
    #[error(transparent)]
    Snapshot(#[from] SnapshotError),
    /// A saved state whose payload is not this model's.
    #[error("not a state of this model: {0}")]
    ForeignState(String),
    /// A parameter outside its range.
    #[error("`{key}` = {value}: {reason}")]
    Parameter {
        /// The parameter's name.
        key: String,
        /// Its value, as text.
        value: String,
        /// What is wrong with the value.
        reason: String,
    },
    /// A state of another FMU.
    #[error("a state of the FMU with GUID {found}, not of this one ({expected})")]
    OtherFmu {
        /// The GUID the state was saved by.
        found: String,
        /// This FMU's GUID.
        expected: String,
    },
}

/// Why a value reference names no variable the call can use: the FMI layer logs it and returns
/// Error.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum LookupError {
    /// FMI 2.0: no variable of the base type the function reads or writes has it.
    #[error("no {base:?} variable has value reference {vr}")]
    NoVariableOfBase {
        /// The base type of the function.
        base: BaseType,
        /// The value reference asked for.
        vr: u32,
    },
    /// FMI 2.0: these models have no String variable.
    #[error("no String variable has value reference {vr}")]
    NoString {
        /// The value reference asked for.
        vr: u32,
    },
    /// FMI 3.0: no variable of any type has it.
    #[error("no variable has value reference {vr}")]
    NoVariable {
        /// The value reference asked for.
        vr: u32,
    },
    /// FMI 3.0: no variable of the type the function reads or writes has it.
    #[error("no {wanted} variable has value reference {vr}")]
    NoVariableOfType {
        /// The type of the function.
        wanted: Fmi3Type,
        /// The value reference asked for.
        vr: u32,
    },
    /// FMI 3.0: it is a variable of another type than the function's.
    #[error("value reference {vr} is `{name}`, a {found}, not a {wanted} variable")]
    WrongType {
        /// The value reference asked for.
        vr: u32,
        /// The variable's name.
        name: &'static str,
        /// The variable's type (the family that reads it).
        found: Fmi3Type,
        /// The type of the function.
        wanted: Fmi3Type,
    },
    /// FMI 3.0 dependencies: only outputs have them.
    #[error("`{name}` is not an output: only outputs have dependencies")]
    NotAnOutput {
        /// The value reference asked for.
        vr: u32,
        /// The variable's name.
        name: &'static str,
    },
}
