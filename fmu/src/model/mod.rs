//! What a model adapter provides: its variable table, its default experiment, and a running
//! model built from the table's current values. The FMI layer ([`crate::fmi2`]) owns everything
//! else (state machine, argument checks, logging).

mod fmi3_type;
mod info;
mod running;
mod table;

pub use crate::error::{LookupError, ModelError};
pub use fmi3_type::Fmi3Type;
pub use info::{ArrayVariable, ClockInfo, DefaultExperiment, ModelInfo};
pub use running::{restore_state, save_state, BoxedClone, Build, Running, StepEnd};
pub use table::{
    start_values, BaseType, BoolVar, Causality, EnumType, Initial, Kind, RealVar, Value, Values, Variability,
    Variable,
};
