//! The FMI 2.0 C types and constants, and the states each group of functions is legal in.

use crate::cosimulation::bits::{
    ERROR, INITIALIZATION_MODE, INSTANTIATED, STEP_CANCELED, STEP_COMPLETE, STEP_FAILED, TERMINATED,
};
use crate::cosimulation::{Fmi2Logger, Status};
use std::ffi::{c_char, c_int, c_uint, c_void};

/// `fmi2Component`: the handle of an instance.
pub type Fmi2Component = *mut c_void;
/// `fmi2ComponentEnvironment`: the importer's pointer, passed back to its callbacks.
pub type Fmi2ComponentEnvironment = *mut c_void;
/// `fmi2FMUstate`: the handle of a saved FMU state.
pub type Fmi2FmuState = *mut c_void;
/// `fmi2ValueReference`.
pub type Fmi2ValueReference = c_uint;
/// `fmi2Real`.
pub type Fmi2Real = f64;
/// `fmi2Integer`.
pub type Fmi2Integer = c_int;
/// `fmi2Boolean`: [`FMI2_FALSE`] or (any other value) true.
pub type Fmi2Boolean = c_int;
/// `fmi2String`: a NUL-terminated C string.
pub type Fmi2String = *const c_char;
/// `fmi2Byte`: an element of a serialized FMU state.
pub type Fmi2Byte = c_char;
/// `fmi2Status`.
pub type Fmi2Status = Status;

/// `fmi2True`.
pub const FMI2_TRUE: Fmi2Boolean = 1;
/// `fmi2False`.
pub const FMI2_FALSE: Fmi2Boolean = 0;

/// `fmi2Type` (received as an int: a C caller may pass any value).
pub const FMI2_MODEL_EXCHANGE: c_int = 0;
/// `fmi2Type` fmi2CoSimulation, the only type these FMUs instantiate.
pub const FMI2_CO_SIMULATION: c_int = 1;

/// `fmi2StatusKind`.
pub const FMI2_DO_STEP_STATUS: c_int = 0;
/// `fmi2StatusKind` fmi2PendingStatus.
pub const FMI2_PENDING_STATUS: c_int = 1;
/// `fmi2StatusKind` fmi2LastSuccessfulTime.
pub const FMI2_LAST_SUCCESSFUL_TIME: c_int = 2;
/// `fmi2StatusKind` fmi2Terminated.
pub const FMI2_TERMINATED: c_int = 3;

/// `fmi2CallbackAllocateMemory` (unused: this library allocates with Rust's allocator).
pub type Fmi2CallbackAllocateMemory = Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>;
/// `fmi2CallbackFreeMemory` (unused).
pub type Fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(*mut c_void)>;
/// `fmi2StepFinished` (unused: steps never run asynchronously).
pub type Fmi2StepFinished = Option<unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2Status)>;

/// `fmi2CallbackFunctions`, which the importer passes to fmi2Instantiate.
#[repr(C)]
pub struct Fmi2CallbackFunctions {
    /// `logger`: where log messages go (required).
    pub logger: Option<Fmi2Logger>,
    /// `allocateMemory` (unused).
    pub allocate_memory: Fmi2CallbackAllocateMemory,
    /// `freeMemory` (unused).
    pub free_memory: Fmi2CallbackFreeMemory,
    /// `stepFinished` (unused).
    pub step_finished: Fmi2StepFinished,
    /// `componentEnvironment`: passed back to `logger`.
    pub component_environment: Fmi2ComponentEnvironment,
}

pub(super) const ANY_STATE: u32 =
    INSTANTIATED | INITIALIZATION_MODE | STEP_COMPLETE | STEP_FAILED | STEP_CANCELED | TERMINATED | ERROR;
pub(super) const MASK_SETUP_EXPERIMENT: u32 = INSTANTIATED;
pub(super) const MASK_ENTER_INITIALIZATION: u32 = INSTANTIATED;
pub(super) const MASK_EXIT_INITIALIZATION: u32 = INITIALIZATION_MODE;
pub(super) const MASK_TERMINATE: u32 = STEP_COMPLETE | STEP_FAILED;
pub(super) const MASK_GET: u32 =
    INITIALIZATION_MODE | STEP_COMPLETE | STEP_FAILED | STEP_CANCELED | TERMINATED | ERROR;
pub(super) const MASK_SET: u32 = INSTANTIATED | INITIALIZATION_MODE | STEP_COMPLETE;
pub(super) const MASK_SET_INPUT_DERIVATIVES: u32 = INSTANTIATED | INITIALIZATION_MODE | STEP_COMPLETE;
pub(super) const MASK_GET_OUTPUT_DERIVATIVES: u32 =
    STEP_COMPLETE | STEP_FAILED | STEP_CANCELED | TERMINATED | ERROR;
pub(super) const MASK_DO_STEP: u32 = STEP_COMPLETE;
pub(super) const MASK_STATUS: u32 = STEP_COMPLETE | STEP_FAILED | TERMINATED | ERROR;
/// No step runs asynchronously, so the step-in-progress state never occurs.
pub(super) const MASK_CANCEL_STEP: u32 = 0;
