//! Why a model cannot be built, stepped, tuned or restored: the message the FMI layer logs with
//! fmi2Error.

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
