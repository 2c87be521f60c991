//! FMI 3.0 FMU states: get, set, free, serialize and deserialize.

use super::types::{Fmi3FmuState, Fmi3Instance, ANY_STATE};
use crate::cosimulation::{with_instance, Instance, Status};

/// FMI 3.0 fmi3GetFMUState: saves the instance's state in `*state` (a new one, or over ours).
///
/// # Safety
/// `instance` must be a live instance; `state` must point to NULL or to a state of this library.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetFMUState(instance: Fmi3Instance, state: *mut Fmi3FmuState) -> Status {
    const F: &str = "fmi3GetFMUState";
    let body = |i: &mut Instance| {
        // SAFETY: by this function's contract `state` is null (get_fmu_state checks) or points
        // to NULL or to a state of this library.
        unsafe { i.get_fmu_state(F, state) }
    };
    // SAFETY: `instance` is null or a live instance, as with_instance requires (it checks for
    // null): by this function's contract the importer passes what fmi3InstantiateCoSimulation
    // returned, not yet freed, one call at a time.
    unsafe { with_instance(instance, F, ANY_STATE, body) }
}

/// FMI 3.0 fmi3SetFMUState: restores a state got with fmi3GetFMUState.
///
/// # Safety
/// `instance` must be a live instance; `state` must be a state of this library.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetFMUState(instance: Fmi3Instance, state: Fmi3FmuState) -> Status {
    const F: &str = "fmi3SetFMUState";
    let body = |i: &mut Instance| {
        // SAFETY: by this function's contract `state` is a state of this library (null is
        // checked by set_fmu_state).
        unsafe { i.set_fmu_state(F, state) }
    };
    // SAFETY: `instance` is null or a live instance, as with_instance requires (it checks for
    // null): by this function's contract the importer passes what fmi3InstantiateCoSimulation
    // returned, not yet freed, one call at a time.
    unsafe { with_instance(instance, F, ANY_STATE, body) }
}

/// FMI 3.0 fmi3FreeFMUState: frees `*state` and sets it to NULL.
///
/// # Safety
/// `instance` must be a live instance; `state` must point to NULL or to a state of this library.
#[no_mangle]
pub unsafe extern "C" fn fmi3FreeFMUState(instance: Fmi3Instance, state: *mut Fmi3FmuState) -> Status {
    const F: &str = "fmi3FreeFMUState";
    let body = |i: &mut Instance| {
        // SAFETY: by this function's contract `state` is null (free_fmu_state checks) or points
        // to NULL or to a state of this library.
        unsafe { i.free_fmu_state(F, state) }
    };
    // SAFETY: `instance` is null or a live instance, as with_instance requires (it checks for
    // null): by this function's contract the importer passes what fmi3InstantiateCoSimulation
    // returned, not yet freed, one call at a time.
    unsafe { with_instance(instance, F, ANY_STATE, body) }
}

/// FMI 3.0 fmi3SerializedFMUStateSize: the number of bytes `state` serializes to.
///
/// # Safety
/// `instance` must be a live instance; `state` a state of this library; `size` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
    instance: Fmi3Instance,
    state: Fmi3FmuState,
    size: *mut usize,
) -> Status {
    const F: &str = "fmi3SerializedFMUStateSize";
    let body = |i: &mut Instance| {
        // SAFETY: by this function's contract `state` is a state of this library and `size`
        // writable (null is checked by serialized_size for both).
        unsafe { i.serialized_size(F, state, size) }
    };
    // SAFETY: `instance` is null or a live instance, as with_instance requires (it checks for
    // null): by this function's contract the importer passes what fmi3InstantiateCoSimulation
    // returned, not yet freed, one call at a time.
    unsafe { with_instance(instance, F, ANY_STATE, body) }
}

/// FMI 3.0 fmi3SerializeFMUState: writes `state`'s bytes to `bytes`.
///
/// # Safety
/// `instance` must be a live instance; `state` a state of this library; `bytes` must hold
/// `size` bytes.
#[no_mangle]
pub unsafe extern "C" fn fmi3SerializeFMUState(
    instance: Fmi3Instance,
    state: Fmi3FmuState,
    bytes: *mut u8,
    size: usize,
) -> Status {
    const F: &str = "fmi3SerializeFMUState";
    let body = |i: &mut Instance| {
        // SAFETY: by this function's contract `state` is a state of this library and `bytes`
        // holds `size` writable bytes (null is checked by serialize_state for both).
        unsafe { i.serialize_state(F, state, bytes, size) }
    };
    // SAFETY: `instance` is null or a live instance, as with_instance requires (it checks for
    // null): by this function's contract the importer passes what fmi3InstantiateCoSimulation
    // returned, not yet freed, one call at a time.
    unsafe { with_instance(instance, F, ANY_STATE, body) }
}

/// FMI 3.0 fmi3DeserializeFMUState: makes a state from serialized bytes, into `*state`.
///
/// # Safety
/// `instance` must be a live instance; `bytes` must hold `size` bytes; `state` must point to
/// NULL or to a state of this library.
#[no_mangle]
pub unsafe extern "C" fn fmi3DeserializeFMUState(
    instance: Fmi3Instance,
    bytes: *const u8,
    size: usize,
    state: *mut Fmi3FmuState,
) -> Status {
    const F: &str = "fmi3DeserializeFMUState";
    let body = |i: &mut Instance| {
        // SAFETY: by this function's contract `bytes` holds `size` bytes and `state` points to
        // NULL or to a state of this library (null is checked by deserialize_state for both).
        unsafe { i.deserialize_state(F, bytes, size, state) }
    };
    // SAFETY: `instance` is null or a live instance, as with_instance requires (it checks for
    // null): by this function's contract the importer passes what fmi3InstantiateCoSimulation
    // returned, not yet freed, one call at a time.
    unsafe { with_instance(instance, F, ANY_STATE, body) }
}
