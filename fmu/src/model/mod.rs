//! What a model adapter provides: its variable table, its default experiment, and a running
//! model built from the table's current values. The FMI layer ([`crate::fmi2`]) owns everything
//! else (state machine, argument checks, logging).

mod info;
mod running;
mod table;

pub use crate::error::ModelError;
pub use info::{ArrayVariable, ClockInfo, DefaultExperiment, ModelInfo};
pub use running::{restore_state, save_state, BoxedClone, Build, Running, StepEnd};
pub use table::{
    start_values, BaseType, BoolVar, Causality, EnumType, Initial, Kind, RealVar, Value, Values, Variability,
    Variable,
};
