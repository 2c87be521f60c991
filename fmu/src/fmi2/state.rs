//! FMI 2.0 FMU states: get, set, free, serialize and deserialize.

use super::types::{Fmi2Byte, Fmi2Component, Fmi2FmuState, Fmi2Status, ANY_STATE};
use crate::cosimulation::{with_instance, Instance};

/// FMI 2.0 fmi2GetFMUstate: saves the instance's state in `*state` (a new one, or over ours).
///
/// # Safety
/// `c` must be a live instance; `state` must point to NULL or to a state of this library.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    const F: &str = "fmi2GetFMUstate";
    let body = |instance: &mut Instance| {
        // SAFETY: by this function's contract `state` is null (get_fmu_state checks) or points
        // to NULL or to a state of this library.
        unsafe { instance.get_fmu_state(F, state) }
    };
    // SAFETY: `c` is null or a live instance, as with_instance requires (it checks for null):
    // by this function's contract the importer passes what fmi2Instantiate returned, not yet
    // freed, one call at a time (FMI 2.0 §2.1.5).
    unsafe { with_instance(c, F, ANY_STATE, body) }
}

/// FMI 2.0 fmi2SetFMUstate: restores a state got with fmi2GetFMUstate.
///
/// # Safety
/// `c` must be a live instance; `state` must be a state of this library.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status {
    const F: &str = "fmi2SetFMUstate";
    let body = |instance: &mut Instance| {
        // SAFETY: by this function's contract `state` is a state of this library (null is
        // checked by set_fmu_state).
        unsafe { instance.set_fmu_state(F, state) }
    };
    // SAFETY: `c` is null or a live instance, as with_instance requires (it checks for null):
    // by this function's contract the importer passes what fmi2Instantiate returned, not yet
    // freed, one call at a time (FMI 2.0 §2.1.5).
    unsafe { with_instance(c, F, ANY_STATE, body) }
}

/// FMI 2.0 fmi2FreeFMUstate: frees `*state` and sets it to NULL.
///
/// # Safety
/// `c` must be a live instance; `state` must point to NULL or to a state of this library.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    const F: &str = "fmi2FreeFMUstate";
    let body = |instance: &mut Instance| {
        // SAFETY: by this function's contract `state` is null (free_fmu_state checks) or points
        // to NULL or to a state of this library.
        unsafe { instance.free_fmu_state(F, state) }
    };
    // SAFETY: `c` is null or a live instance, as with_instance requires (it checks for null):
    // by this function's contract the importer passes what fmi2Instantiate returned, not yet
    // freed, one call at a time (FMI 2.0 §2.1.5).
    unsafe { with_instance(c, F, ANY_STATE, body) }
}

/// FMI 2.0 fmi2SerializedFMUstateSize: the number of bytes `state` serializes to.
///
/// # Safety
/// `c` must be a live instance; `state` a state of this library; `size` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: Fmi2Component,
    state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    const F: &str = "fmi2SerializedFMUstateSize";
    let body = |instance: &mut Instance| {
        // SAFETY: by this function's contract `state` is a state of this library and `size`
        // writable (null is checked by serialized_size for both).
        unsafe { instance.serialized_size(F, state, size) }
    };
    // SAFETY: `c` is null or a live instance, as with_instance requires (it checks for null):
    // by this function's contract the importer passes what fmi2Instantiate returned, not yet
    // freed, one call at a time (FMI 2.0 §2.1.5).
    unsafe { with_instance(c, F, ANY_STATE, body) }
}

/// FMI 2.0 fmi2SerializeFMUstate: writes `state`'s bytes to `bytes`.
///
/// # Safety
/// `c` must be a live instance; `state` a state of this library; `bytes` must hold `size` bytes.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: Fmi2Component,
    state: Fmi2FmuState,
    bytes: *mut Fmi2Byte,
    size: usize,
) -> Fmi2Status {
    const F: &str = "fmi2SerializeFMUstate";
    let body = |instance: &mut Instance| {
        // SAFETY: by this function's contract `state` is a state of this library and `bytes`
        // holds `size` writable bytes (null is checked by serialize_state for both).
        unsafe { instance.serialize_state(F, state, bytes as *mut u8, size) }
    };
    // SAFETY: `c` is null or a live instance, as with_instance requires (it checks for null):
    // by this function's contract the importer passes what fmi2Instantiate returned, not yet
    // freed, one call at a time (FMI 2.0 §2.1.5).
    unsafe { with_instance(c, F, ANY_STATE, body) }
}

/// FMI 2.0 fmi2DeSerializeFMUstate: makes a state from serialized bytes, into `*state`.
///
/// # Safety
/// `c` must be a live instance; `bytes` must hold `size` bytes; `state` must point to NULL or
/// to a state of this library.
#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: Fmi2Component,
    bytes: *const Fmi2Byte,
    size: usize,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    const F: &str = "fmi2DeSerializeFMUstate";
    let body = |instance: &mut Instance| {
        // SAFETY: by this function's contract `bytes` holds `size` bytes and `state` points to
        // NULL or to a state of this library (null is checked by deserialize_state for both).
        unsafe { instance.deserialize_state(F, bytes as *const u8, size, state) }
    };
    // SAFETY: `c` is null or a live instance, as with_instance requires (it checks for null):
    // by this function's contract the importer passes what fmi2Instantiate returned, not yet
    // freed, one call at a time (FMI 2.0 §2.1.5).
    unsafe { with_instance(c, F, ANY_STATE, body) }
}
