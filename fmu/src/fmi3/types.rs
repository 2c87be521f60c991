//! The FMI 3.0 C types, and the states each group of functions is legal in.

pub(super) use crate::cosimulation::bits::EVENT_MODE;
use crate::cosimulation::bits::{
    ERROR, INITIALIZATION_MODE, INSTANTIATED, STEP_COMPLETE as STEP_MODE, STEP_FAILED, TERMINATED,
};
use std::ffi::{c_char, c_void};

/// `fmi3Instance`: the handle of an instance.
pub type Fmi3Instance = *mut c_void;
/// `fmi3FMUState`: the handle of a saved FMU state.
pub type Fmi3FmuState = *mut c_void;
/// `fmi3ValueReference`.
pub type Fmi3ValueReference = u32;
/// `fmi3String`: a NUL-terminated C string.
pub type Fmi3String = *const c_char;
/// `fmi3IntermediateUpdateCallback` (unused: no intermediate update is provided).
pub type Fmi3IntermediateUpdate =
    Option<unsafe extern "C" fn(*mut c_void, f64, bool, bool, bool, bool, *mut bool, *mut f64)>;

pub(super) const ANY_STATE: u32 =
    INSTANTIATED | INITIALIZATION_MODE | EVENT_MODE | STEP_MODE | STEP_FAILED | TERMINATED | ERROR;
pub(super) const MASK_ENTER_INITIALIZATION: u32 = INSTANTIATED;
pub(super) const MASK_EXIT_INITIALIZATION: u32 = INITIALIZATION_MODE;
pub(super) const MASK_ENTER_EVENT_MODE: u32 = STEP_MODE;
pub(super) const MASK_ENTER_STEP_MODE: u32 = EVENT_MODE;
pub(super) const MASK_UPDATE_DISCRETE_STATES: u32 = EVENT_MODE;
pub(super) const MASK_TERMINATE: u32 = EVENT_MODE | STEP_MODE | STEP_FAILED;
pub(super) const MASK_GET: u32 =
    INITIALIZATION_MODE | EVENT_MODE | STEP_MODE | STEP_FAILED | TERMINATED | ERROR;
pub(super) const MASK_SET: u32 = INSTANTIATED | INITIALIZATION_MODE | EVENT_MODE | STEP_MODE;
pub(super) const MASK_DO_STEP: u32 = STEP_MODE;
