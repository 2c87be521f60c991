//! The FMI 2.0 co-simulation C ABI: which states allow which function, and the argument
//! conversions; everything else is [`crate::cosimulation`]. One library serves all four
//! models: `fmi2Instantiate` picks the model whose GUID it is given.
//!
//! Safety: a *live instance* below is a pointer fmi2Instantiate returned and fmi2FreeInstance
//! has not yet been given, used by one call at a time (FMI does not require an instance to be
//! thread-safe). Each function that takes one accepts null too and then returns fmi2Error.

#![allow(non_snake_case)]

mod derivatives;
mod lifecycle;
mod state;
mod stepping;
mod types;
mod values;

pub use derivatives::*;
pub use lifecycle::*;
pub use state::*;
pub use stepping::*;
pub use types::{
    Fmi2Boolean, Fmi2Byte, Fmi2CallbackAllocateMemory, Fmi2CallbackFreeMemory, Fmi2CallbackFunctions,
    Fmi2Component, Fmi2ComponentEnvironment, Fmi2FmuState, Fmi2Integer, Fmi2Real, Fmi2Status,
    Fmi2StepFinished, Fmi2String, Fmi2ValueReference, FMI2_CO_SIMULATION, FMI2_DO_STEP_STATUS, FMI2_FALSE,
    FMI2_LAST_SUCCESSFUL_TIME, FMI2_MODEL_EXCHANGE, FMI2_PENDING_STATUS, FMI2_TERMINATED, FMI2_TRUE,
};
pub use values::*;
