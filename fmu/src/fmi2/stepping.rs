//! FMI 2.0 co-simulation stepping: fmi2DoStep, fmi2CancelStep and the status inquiries.

use super::types::{
    Fmi2Boolean, Fmi2Component, Fmi2Integer, Fmi2Real, Fmi2Status, Fmi2String, FMI2_DO_STEP_STATUS,
    FMI2_LAST_SUCCESSFUL_TIME, FMI2_PENDING_STATUS, FMI2_TERMINATED, MASK_CANCEL_STEP, MASK_DO_STEP,
    MASK_STATUS,
};
use crate::cosimulation::{instance_calls, Category, Instance};
use std::ffi::c_int;

/// One communication step; a model that stops inside it gives fmi2Discard, logged.
fn do_step(i: &mut Instance, function: &str, current: Fmi2Real, step: Fmi2Real) -> Fmi2Status {
    match i.do_step(function, current, step) {
        Ok(None) => Fmi2Status::Ok,
        Ok(Some(reason)) => {
            i.logger.log(
                Fmi2Status::Discard,
                Category::StatusWarning,
                &format!("{function}: stopped at t = {}: {reason}", i.machine.time),
            );
            Fmi2Status::Discard
        }
        Err(status) => status,
    }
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

/// Writes `status(i)` to `value` when `kind` is the one status kind `known` of this type.
///
/// # Safety
/// `value` must be null or writable.
unsafe fn status_of<T>(
    i: &Instance,
    function: &str,
    (kind, known): (c_int, c_int),
    value: *mut T,
    status: impl Fn(&Instance) -> T,
) -> Fmi2Status {
    if value.is_null() {
        return i.fail(function, "value is NULL");
    }
    if kind != known {
        return no_such_status(i, function, kind);
    }
    // SAFETY: `value` is not null (checked above) and, by this function's contract, writable.
    unsafe { *value = status(i) };
    Fmi2Status::Ok
}

instance_calls! { Fmi2Component;
    /// FMI 2.0 fmi2DoStep: advances the instance by one communication step (fmi2Discard when
    /// the model stops inside it).
    ///
    /// # Safety
    /// `instance` must be a live instance.
    fn fmi2DoStep(
        current_communication_point: Fmi2Real,
        communication_step_size: Fmi2Real,
        _no_set_fmu_state_prior_to_current_point: Fmi2Boolean,
    ) in MASK_DO_STEP, |i, function| do_step(i, function, current_communication_point, communication_step_size);

    /// FMI 2.0 fmi2CancelStep: never legal, as no step runs asynchronously.
    ///
    /// # Safety
    /// `instance` must be a live instance.
    fn fmi2CancelStep() in MASK_CANCEL_STEP, |_, _| Fmi2Status::Error;

    /// FMI 2.0 fmi2GetStatus: no status kind is an fmi2Status here, so always fmi2Discard.
    ///
    /// # Safety
    /// `instance` must be a live instance; `value` writable.
    fn fmi2GetStatus(kind: c_int, _value: *mut Fmi2Status) in MASK_STATUS, |i, function| no_such_status(i, function, kind);

    /// FMI 2.0 fmi2GetRealStatus: fmi2LastSuccessfulTime, the current communication point.
    ///
    /// # Safety
    /// `instance` must be a live instance; `value` writable.
    fn fmi2GetRealStatus(kind: c_int, value: *mut Fmi2Real) in MASK_STATUS, |i, function| {
        let known = (kind, FMI2_LAST_SUCCESSFUL_TIME);
        // SAFETY: by this function's contract `value` is null or writable.
        unsafe { status_of(i, function, known, value, |i| i.machine.time) }
    };

    /// FMI 2.0 fmi2GetIntegerStatus: no status kind is an Integer, so always fmi2Discard.
    ///
    /// # Safety
    /// `instance` must be a live instance; `value` writable.
    fn fmi2GetIntegerStatus(kind: c_int, _value: *mut Fmi2Integer) in MASK_STATUS, |i, function| no_such_status(i, function, kind);

    /// FMI 2.0 fmi2GetBooleanStatus: fmi2Terminated, whether the model ended the run.
    ///
    /// # Safety
    /// `instance` must be a live instance; `value` writable.
    fn fmi2GetBooleanStatus(kind: c_int, value: *mut Fmi2Boolean) in MASK_STATUS, |i, function| {
        let known = (kind, FMI2_TERMINATED);
        // SAFETY: by this function's contract `value` is null or writable.
        unsafe { status_of(i, function, known, value, |i| Fmi2Boolean::from(i.machine.stopped_by_model)) }
    };

    /// FMI 2.0 fmi2GetStringStatus: no status kind is a String, so always fmi2Discard.
    ///
    /// # Safety
    /// `instance` must be a live instance; `value` writable.
    fn fmi2GetStringStatus(kind: c_int, _value: *mut Fmi2String) in MASK_STATUS, |i, function| no_such_status(i, function, kind);
}
