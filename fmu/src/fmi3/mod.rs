//! The FMI 3.0 co-simulation C ABI: which states allow which function, and the argument
//! conversions; everything else is [`crate::cosimulation`], shared with FMI 2.0. Every
//! `fmi3*` function of the standard is exported; those of model exchange, scheduled execution,
//! configuration mode and derivatives, which these FMUs do not offer, say so and return
//! fmi3Error.
//!
//! `EscController` has a periodic input clock (`tick`, interval 1/`control.rate_hz`, fixed
//! at initialisation and reported by fmi3GetIntervalDecimal). With event mode the importer
//! activates it in Event Mode (fmi3SetClock) and fmi3UpdateDiscreteStates runs the tick: J is
//! sampled and the clocked outputs v, omega, h update, then hold over the steps until the next
//! tick. Without event mode the controller samples at each communication point, as in FMI 2.0.
//!
//! Types: Real variables are Float64, Integer ones Int32, enumerations Enumeration (read and
//! written with fmi3GetInt64/fmi3SetInt64), Boolean ones Boolean. Value references are the
//! FMI 2.0 ones (unique over all types in every table). A model that ends the run inside a step
//! (divergence, target reached) returns early with `terminateSimulation` when the importer
//! allows early return, and fmi3Discard with `terminateSimulation` when it does not.
//!
//! Safety: a *live instance* below is a pointer fmi3InstantiateCoSimulation returned and
//! fmi3FreeInstance has not yet been given, used by one call at a time (FMI does not require an
//! instance to be thread-safe). Each function that takes one accepts null too and then returns
//! fmi3Error.

#![allow(non_snake_case)]

mod clocks;
mod dependencies;
mod lifecycle;
mod state;
mod stepping;
mod types;
mod unsupported;
mod values;

pub use clocks::*;
pub use dependencies::*;
pub use lifecycle::*;
pub use state::*;
pub use stepping::*;
pub use types::{Fmi3FmuState, Fmi3Instance, Fmi3IntermediateUpdate, Fmi3String, Fmi3ValueReference};
pub use unsupported::*;
pub use values::*;
