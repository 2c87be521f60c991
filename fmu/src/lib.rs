//! # esc-fmu: FMI 2.0 co-simulation FMUs of the ESC source-seeking loop
//!
//! * [`fmi2`]: the C ABI, state machine, argument checks, logging and panic guard, shared by
//!   every model. One library serves the four FMUs; `fmi2Instantiate` picks the model by GUID.
//! * [`models`]: one adapter per FMU over `esc-core` (`EscUnicycle`, `EscController`,
//!   `Unicycle`, `Objective`), each with its variable table.
//! * [`error`]: why a model cannot be built, stepped, tuned or restored.
//! * [`description`]: modelDescription.xml and documentation/index.html from a table.
//! * [`package`]: the `.fmu` archives, their platform folders.
//! * [`merge`]: one multi-platform `.fmu` from the builds of several hosts.
//! * [`ssp`]: `EscLoop.ssp`, the composed loop as an SSP 1.0 package.

pub mod description;
pub mod error;
pub mod fmi2;
pub mod merge;
pub mod model;
pub mod models;
pub mod package;
pub mod ssp;
