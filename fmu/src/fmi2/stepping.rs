//! FMI 2.0 co-simulation stepping: fmi2DoStep, fmi2CancelStep and the status inquiries.

use super::types::{
    Fmi2Boolean, Fmi2Component, Fmi2Integer, Fmi2Real, Fmi2Status, Fmi2String, FMI2_DO_STEP_STATUS,
    FMI2_LAST_SUCCESSFUL_TIME, FMI2_PENDING_STATUS, FMI2_TERMINATED, MASK_CANCEL_STEP, MASK_DO_STEP,
    MASK_STATUS,
};
use crate::cosimulation::{with_instance, Category, Instance};
use std::ffi::c_int;

/// FMI 2.0 fmi2DoStep: advances the instance by one communication step (fmi2Discard when the
/// model stops inside it).
///
/// # Safety
/// `c` must be a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: Fmi2Component,
    current_communication_point: Fmi2Real,
    communication_step_size: Fmi2Real,
    _no_set_fmu_state_prior_to_current_point: Fmi2Boolean,
) -> Fmi2Status {
    const F: &str = "fmi2DoStep";
    let body = |instance: &mut Instance| {
        let outcome = instance.do_step(F, current_communication_point, communication_step_size);
        match outcome {
            Ok(None) => Fmi2Status::Ok,
            Ok(Some(reason)) => {
                instance.logger.log(
                    Fmi2Status::Discard,
                    Category::StatusWarning,
                    &format!("{F}: stopped at t = {}: {reason}", instance.machine.time),
                );
                Fmi2Status::Discard
            }
            Err(status) => status,
        }
    };
    // SAFETY: `c` is null or a live instance, as with_instance requires (it checks for null):
    // by this function's contract the importer passes what fmi2Instantiate returned, not yet
    // freed, one call at a time (FMI 2.0 §2.1.5).
    unsafe { with_instance(c, F, MASK_DO_STEP, body) }
}

/// FMI 2.0 fmi2CancelStep: never legal, as no step runs asynchronously.
///
/// # Safety
/// `c` must be a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: Fmi2Component) -> Fmi2Status {
    let body = |_: &mut Instance| Fmi2Status::Error;
    // SAFETY: `c` is null or a live instance, as with_instance requires (it checks for null):
    // by this function's contract the importer passes what fmi2Instantiate returned, not yet
    // freed, one call at a time (FMI 2.0 §2.1.5).
    unsafe { with_instance(c, "fmi2CancelStep", MASK_CANCEL_STEP, body) }
}

fn no_such_status(instance: &Instance, function: &str, kind: c_int) -> Fmi2Status {
    let what = match kind {
        FMI2_DO_STEP_STATUS | FMI2_PENDING_STATUS => "steps never run asynchronously (no fmi2Pending)",
        FMI2_LAST_SUCCESSFUL_TIME => "fmi2LastSuccessfulTime is a Real status",
        FMI2_TERMINATED => "fmi2Terminated is a Boolean status",
        _ => "not an fmi2StatusKind",
    };
    instance.logger.log(
        Fmi2Status::Discard,
        Category::StatusWarning,
        &format!("{function}: status kind {kind}: {what}"),
    );
    Fmi2Status::Discard
}

/// FMI 2.0 fmi2GetStatus: no status kind is an fmi2Status here, so always fmi2Discard.
///
/// # Safety
/// `c` must be a live instance; `value` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(c: Fmi2Component, kind: c_int, _value: *mut Fmi2Status) -> Fmi2Status {
    let body = |instance: &mut Instance| no_such_status(instance, "fmi2GetStatus", kind);
    // SAFETY: `c` is null or a live instance, as with_instance requires (it checks for null):
    // by this function's contract the importer passes what fmi2Instantiate returned, not yet
    // freed, one call at a time (FMI 2.0 §2.1.5).
    unsafe { with_instance(c, "fmi2GetStatus", MASK_STATUS, body) }
}

/// FMI 2.0 fmi2GetRealStatus: fmi2LastSuccessfulTime, the current communication point.
///
/// # Safety
/// `c` must be a live instance; `value` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: Fmi2Component,
    kind: c_int,
    value: *mut Fmi2Real,
) -> Fmi2Status {
    const F: &str = "fmi2GetRealStatus";
    let body = |instance: &mut Instance| {
        if value.is_null() {
            return instance.fail(F, "value is NULL");
        }
        if kind != FMI2_LAST_SUCCESSFUL_TIME {
            return no_such_status(instance, F, kind);
        }
        // SAFETY: `value` is not null (checked above) and, by this function's contract,
        // writable.
        unsafe { *value = instance.machine.time };
        Fmi2Status::Ok
    };
    // SAFETY: `c` is null or a live instance, as with_instance requires (it checks for null):
    // by this function's contract the importer passes what fmi2Instantiate returned, not yet
    // freed, one call at a time (FMI 2.0 §2.1.5).
    unsafe { with_instance(c, F, MASK_STATUS, body) }
}

/// FMI 2.0 fmi2GetIntegerStatus: no status kind is an Integer, so always fmi2Discard.
///
/// # Safety
/// `c` must be a live instance; `value` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: Fmi2Component,
    kind: c_int,
    _value: *mut Fmi2Integer,
) -> Fmi2Status {
    let body = |instance: &mut Instance| no_such_status(instance, "fmi2GetIntegerStatus", kind);
    // SAFETY: `c` is null or a live instance, as with_instance requires (it checks for null):
    // by this function's contract the importer passes what fmi2Instantiate returned, not yet
    // freed, one call at a time (FMI 2.0 §2.1.5).
    unsafe { with_instance(c, "fmi2GetIntegerStatus", MASK_STATUS, body) }
}

/// FMI 2.0 fmi2GetBooleanStatus: fmi2Terminated, whether the model ended the run.
///
/// # Safety
/// `c` must be a live instance; `value` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: Fmi2Component,
    kind: c_int,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    const F: &str = "fmi2GetBooleanStatus";
    let body = |instance: &mut Instance| {
        if value.is_null() {
            return instance.fail(F, "value is NULL");
        }
        if kind != FMI2_TERMINATED {
            return no_such_status(instance, F, kind);
        }
        // SAFETY: `value` is not null (checked above) and, by this function's contract,
        // writable.
        unsafe { *value = Fmi2Boolean::from(instance.machine.stopped_by_model) };
        Fmi2Status::Ok
    };
    // SAFETY: `c` is null or a live instance, as with_instance requires (it checks for null):
    // by this function's contract the importer passes what fmi2Instantiate returned, not yet
    // freed, one call at a time (FMI 2.0 §2.1.5).
    unsafe { with_instance(c, F, MASK_STATUS, body) }
}

/// FMI 2.0 fmi2GetStringStatus: no status kind is a String, so always fmi2Discard.
///
/// # Safety
/// `c` must be a live instance; `value` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: Fmi2Component,
    kind: c_int,
    _value: *mut Fmi2String,
) -> Fmi2Status {
    let body = |instance: &mut Instance| no_such_status(instance, "fmi2GetStringStatus", kind);
    // SAFETY: `c` is null or a live instance, as with_instance requires (it checks for null):
    // by this function's contract the importer passes what fmi2Instantiate returned, not yet
    // freed, one call at a time (FMI 2.0 §2.1.5).
    unsafe { with_instance(c, "fmi2GetStringStatus", MASK_STATUS, body) }
}
