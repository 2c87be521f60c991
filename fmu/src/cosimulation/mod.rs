//! What FMI 2.0 and FMI 3.0 co-simulation share: the instance, its state machine, argument
//! checks, logging, FMU states and the guard that keeps panics from crossing the C boundary
//! (as the Reference FMUs' `cosimulation.c`). [`crate::fmi2`] and [`crate::fmi3`] are thin
//! `extern "C"` layers over it: each names which states allow which function.
//!
//! A call that is rejected (illegal in the current state, a bad argument, a non-finite value)
//! returns Error, logs the reason under `logStatusError` and changes no value; the instance is
//! then in the Error state (after Fatal: the Fatal state). There only diagnosis, the FMU-state
//! functions, SetDebugLogging, Reset and FreeInstance are legal, and only Reset or restoring a
//! state got before the error leave it; in the Fatal state only FreeInstance is.

mod export;
mod ffi;
mod handle;
mod instance;
mod logger;
mod lookup;
mod machine;
mod snapshot;
mod state;

pub(crate) use export::{fmu_state_functions, instance_calls};
pub use ffi::{slice, slice_mut, text};
pub use handle::{free_instance, into_handle, with_instance};
pub use instance::Instance;
pub use logger::{Category, Fmi2Logger, Fmi3Logger, Logger, Sink, LOG_CATEGORIES};
pub use machine::{Fmi3Mode, Machine};
pub use snapshot::Snapshot;
pub use state::{bits, State, Status, Version};
