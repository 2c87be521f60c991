//! FMI 3.0 co-simulation stepping: fmi3DoStep, with early return.

use super::types::{Fmi3Instance, MASK_DO_STEP};
use crate::cosimulation::{with_instance, Category, Instance, Status};

/// FMI 3.0 fmi3DoStep: advances the instance by one communication step (returning early, or
/// fmi3Discard, with `terminate_simulation` when the model stops inside it).
///
/// # Safety
/// `instance` must be a live instance; every pointer must be writable.
#[no_mangle]
pub unsafe extern "C" fn fmi3DoStep(
    instance: Fmi3Instance,
    current_communication_point: f64,
    communication_step_size: f64,
    _no_set_fmu_state_prior_to_current_point: bool,
    event_handling_needed: *mut bool,
    terminate_simulation: *mut bool,
    early_return: *mut bool,
    last_successful_time: *mut f64,
) -> Status {
    const F: &str = "fmi3DoStep";
    let body = |i: &mut Instance| {
        if event_handling_needed.is_null()
            || terminate_simulation.is_null()
            || early_return.is_null()
            || last_successful_time.is_null()
        {
            return i.fail(F, "an output argument is NULL");
        }
        let outcome = match i.do_step(F, current_communication_point, communication_step_size) {
            Ok(outcome) => outcome,
            Err(status) => return status,
        };
        // SAFETY: both are not null (checked above) and, by this function's contract, writable.
        unsafe {
            *event_handling_needed = false;
            *last_successful_time = i.machine.time;
        }
        let Some(reason) = outcome else {
            // SAFETY: both are not null (checked above) and, by this function's contract,
            // writable.
            unsafe {
                *terminate_simulation = false;
                *early_return = false;
            }
            return Status::Ok;
        };
        // SAFETY: both are not null (checked above) and, by this function's contract, writable.
        unsafe {
            *terminate_simulation = true;
            *early_return = i.fmi3.early_return_allowed;
        }
        let status = if i.fmi3.early_return_allowed {
            Status::Ok
        } else {
            Status::Discard
        };
        i.logger.log(
            status,
            Category::StatusWarning,
            &format!("{F}: stopped at t = {}: {reason}", i.machine.time),
        );
        status
    };
    // SAFETY: `instance` is null or a live instance, as with_instance requires (it checks for
    // null): by this function's contract the importer passes what fmi3InstantiateCoSimulation
    // returned, not yet freed, one call at a time.
    unsafe { with_instance(instance, F, MASK_DO_STEP, body) }
}
