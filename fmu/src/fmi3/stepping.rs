//! FMI 3.0 co-simulation stepping: fmi3DoStep, with early return.

use super::types::{Fmi3Instance, MASK_DO_STEP};
use crate::cosimulation::{instance_calls, Category, Instance, Status};

/// What fmi3DoStep writes besides its status.
struct StepOutputs {
    event_handling_needed: *mut bool,
    terminate_simulation: *mut bool,
    early_return: *mut bool,
    last_successful_time: *mut f64,
}

/// One communication step from `current` by `step`; a model that stops inside it returns
/// early (or gives fmi3Discard) with `terminate_simulation`, logged.
///
/// # Safety
/// Every pointer of `out` must be null or writable.
unsafe fn do_step(i: &mut Instance, function: &str, (current, step): (f64, f64), out: StepOutputs) -> Status {
    if out.event_handling_needed.is_null()
        || out.terminate_simulation.is_null()
        || out.early_return.is_null()
        || out.last_successful_time.is_null()
    {
        return i.fail(function, "an output argument is NULL");
    }
    let outcome = match i.do_step(function, current, step) {
        Ok(outcome) => outcome,
        Err(status) => return status,
    };
    let early = outcome.is_some() && i.fmi3.early_return_allowed;
    // SAFETY: every pointer of `out` is not null (checked above) and, by this function's
    // contract, writable.
    unsafe {
        *out.event_handling_needed = false;
        *out.last_successful_time = i.machine.time;
        *out.terminate_simulation = outcome.is_some();
        *out.early_return = early;
    }
    let Some(reason) = outcome else {
        return Status::Ok;
    };
    let status = if early { Status::Ok } else { Status::Discard };
    i.logger.log(
        status,
        Category::StatusWarning,
        &format!("{function}: stopped at t = {}: {reason}", i.machine.time),
    );
    status
}

instance_calls! { Fmi3Instance;
    /// FMI 3.0 fmi3DoStep: advances the instance by one communication step (returning early,
    /// or fmi3Discard, with `terminate_simulation` when the model stops inside it).
    ///
    /// # Safety
    /// `instance` must be a live instance; every pointer must be writable.
    fn fmi3DoStep(
        current_communication_point: f64,
        communication_step_size: f64,
        _no_set_fmu_state_prior_to_current_point: bool,
        event_handling_needed: *mut bool,
        terminate_simulation: *mut bool,
        early_return: *mut bool,
        last_successful_time: *mut f64,
    ) in MASK_DO_STEP, |i, function| {
        let out = StepOutputs {
            event_handling_needed,
            terminate_simulation,
            early_return,
            last_successful_time,
        };
        let step = (current_communication_point, communication_step_size);
        // SAFETY: by this function's contract every pointer is writable (or null).
        unsafe { do_step(i, function, step, out) }
    };
}
