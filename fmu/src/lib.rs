//! # esc-fmu: FMI 2.0 and FMI 3.0 co-simulation FMUs of the ESC source-seeking loop
//!
//! * [`cosimulation`]: the instance, its state machine, argument checks, logging, FMU states
//!   and panic guard, shared by both versions and every model.
//! * [`fmi2`], [`fmi3`]: the thin `extern "C"` layers of each version. One library serves the
//!   four FMUs of both; instantiation picks the model by GUID or instantiation token.
//! * [`models`]: one adapter per FMU over `esc-core` (`EscUnicycle`, `EscController`,
//!   `Unicycle`, `Objective`), each with its variable table.
//! * [`error`]: why a model cannot be built, stepped, tuned or restored.
//! * [`description`]: modelDescription.xml and documentation/index.html from a table.
//! * [`package`]: the `.fmu` archives, their platform folders.
//! * [`merge`]: one multi-platform `.fmu` from the builds of several hosts.
//! * [`ssp`]: `EscLoop.ssp`, the composed loop as an SSP 1.0 package.

pub mod cosimulation;
pub mod description;
pub mod error;
pub mod fmi2;
pub mod fmi3;
pub mod merge;
pub mod model;
pub mod models;
pub mod package;
pub mod ssp;
