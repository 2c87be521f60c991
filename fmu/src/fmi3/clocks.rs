//! FMI 3.0 clocks and Event Mode: the discrete-state update that ticks the input clock, and
//! the clock's getters and setters.

use super::types::{
    Fmi3Instance, Fmi3ValueReference, ANY_STATE, EVENT_MODE, MASK_GET, MASK_UPDATE_DISCRETE_STATES,
};
use crate::cosimulation::{slice, slice_mut, with_instance, Instance, Status};
use std::ffi::c_int;

/// `fmi3IntervalQualifier`.
const FMI3_INTERVAL_UNCHANGED: c_int = 1;
const FMI3_INTERVAL_CHANGED: c_int = 2;

/// FMI 3.0 fmi3UpdateDiscreteStates: runs the tick of an active input clock; the discrete
/// states then need no further update.
///
/// # Safety
/// `instance` must be a live instance; every pointer must be writable.
#[no_mangle]
pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
    instance: Fmi3Instance,
    discrete_states_need_update: *mut bool,
    terminate_simulation: *mut bool,
    nominals_of_continuous_states_changed: *mut bool,
    values_of_continuous_states_changed: *mut bool,
    next_event_time_defined: *mut bool,
    next_event_time: *mut f64,
) -> Status {
    const F: &str = "fmi3UpdateDiscreteStates";
    let body = |i: &mut Instance| {
        let flags = [
            discrete_states_need_update,
            terminate_simulation,
            nominals_of_continuous_states_changed,
            values_of_continuous_states_changed,
            next_event_time_defined,
        ];
        if flags.iter().any(|p| p.is_null()) || next_event_time.is_null() {
            return i.fail(F, "an output argument is NULL");
        }
        if i.tick(F) != Status::Ok {
            return Status::Error;
        }
        // A tick updates everything at once and there are no time events: the discrete states
        // never need another iteration.
        for p in flags {
            // SAFETY: every flag pointer is not null (checked above) and, by this function's
            // contract, writable.
            unsafe { *p = false };
        }
        // SAFETY: `terminate_simulation` and `next_event_time` are not null (checked above) and,
        // by this function's contract, writable.
        unsafe {
            *terminate_simulation = i.machine.stopped_by_model;
            *next_event_time = 0.0;
        }
        Status::Ok
    };
    // SAFETY: `instance` is null or a live instance, as with_instance requires (it checks for
    // null): by this function's contract the importer passes what fmi3InstantiateCoSimulation
    // returned, not yet freed, one call at a time.
    unsafe { with_instance(instance, F, MASK_UPDATE_DISCRETE_STATES, body) }
}

/// FMI 3.0 fmi3EvaluateDiscreteStates: nothing to evaluate (the tick is in
/// fmi3UpdateDiscreteStates), always fmi3OK in Event Mode.
///
/// # Safety
/// `instance` must be a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(instance: Fmi3Instance) -> Status {
    let body = |_: &mut Instance| Status::Ok;
    // SAFETY: `instance` is null or a live instance, as with_instance requires (it checks for
    // null): by this function's contract the importer passes what fmi3InstantiateCoSimulation
    // returned, not yet freed, one call at a time.
    unsafe { with_instance(instance, "fmi3EvaluateDiscreteStates", EVENT_MODE, body) }
}

/// Runs `body` for each clock of `vrs` (with its position), after checking them all.
///
/// # Safety
/// `vrs.0` must be null or hold `vrs.1` elements.
unsafe fn for_clocks(
    i: &mut Instance,
    function: &str,
    vrs: (*const Fmi3ValueReference, usize),
    mut body: impl FnMut(&mut Instance, usize),
) -> Status {
    // SAFETY: by this function's contract `vrs.0` is null or holds `vrs.1` elements.
    let Some(vrs) = (unsafe { slice(vrs.0, vrs.1) }) else {
        return i.fail(function, "valueReferences[] is NULL");
    };
    if let Some(why) = vrs.iter().find_map(|&vr| i.info.clock_of(vr).err()) {
        return i.fail(function, &why.to_string());
    }
    for k in 0..vrs.len() {
        body(i, k);
    }
    Status::Ok
}

/// FMI 3.0 fmi3GetClock: whether the input clock is active.
///
/// # Safety
/// `instance` must be a live instance; `vr` and `values` must hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetClock(
    instance: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *mut bool,
) -> Status {
    const F: &str = "fmi3GetClock";
    let body = |i: &mut Instance| {
        // SAFETY: by this function's contract `values` is null or holds `nvr` writable
        // elements, which nothing else accesses during the call.
        let Some(out) = (unsafe { slice_mut(values, nvr) }) else {
            return i.fail(F, "values[] is NULL");
        };
        // SAFETY: by this function's contract `vr` is null or holds `nvr` elements.
        unsafe { for_clocks(i, F, (vr, nvr), |i, k| out[k] = i.machine.clock_active) }
    };
    // SAFETY: `instance` is null or a live instance, as with_instance requires (it checks for
    // null): by this function's contract the importer passes what fmi3InstantiateCoSimulation
    // returned, not yet freed, one call at a time.
    unsafe { with_instance(instance, F, MASK_GET, body) }
}

/// FMI 3.0 fmi3SetClock: activates (or not) the input clock for this Event Mode;
/// fmi3UpdateDiscreteStates ticks it.
///
/// # Safety
/// `instance` must be a live instance; `vr` and `values` must hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetClock(
    instance: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *const bool,
) -> Status {
    const F: &str = "fmi3SetClock";
    let body = |i: &mut Instance| {
        // SAFETY: by this function's contract `values` is null or holds `nvr` elements.
        let Some(active) = (unsafe { slice(values, nvr) }) else {
            return i.fail(F, "values[] is NULL");
        };
        if !i.fmi3.event_mode_used {
            return i.fail(
                F,
                "the clock ticks only in Event Mode: instantiate with eventModeUsed = true",
            );
        }
        // SAFETY: by this function's contract `vr` is null or holds `nvr` elements.
        unsafe { for_clocks(i, F, (vr, nvr), |i, k| i.machine.clock_active = active[k]) }
    };
    // SAFETY: `instance` is null or a live instance, as with_instance requires (it checks for
    // null): by this function's contract the importer passes what fmi3InstantiateCoSimulation
    // returned, not yet freed, one call at a time.
    unsafe { with_instance(instance, F, EVENT_MODE, body) }
}

/// FMI 3.0 fmi3GetIntervalDecimal: the clock's interval, 1/`rate`: fmi3IntervalChanged the
/// first time after initialisation, fmi3IntervalUnchanged after.
///
/// # Safety
/// `instance` must be a live instance; `vr`, `intervals` and `qualifiers` must hold `nvr`
/// elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetIntervalDecimal(
    instance: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    intervals: *mut f64,
    qualifiers: *mut c_int,
) -> Status {
    const F: &str = "fmi3GetIntervalDecimal";
    let body = |i: &mut Instance| {
        // SAFETY: by this function's contract `intervals` is null or holds `nvr` writable
        // elements, which nothing else accesses during the call.
        let intervals = unsafe { slice_mut(intervals, nvr) };
        // SAFETY: by this function's contract `qualifiers` is null or holds `nvr` writable
        // elements, which nothing else accesses during the call.
        let qualifiers = unsafe { slice_mut(qualifiers, nvr) };
        let (Some(intervals), Some(qualifiers)) = (intervals, qualifiers) else {
            return i.fail(F, "intervals[] or qualifiers[] is NULL");
        };
        let reported = std::mem::replace(&mut i.machine.interval_reported, true);
        let each = |i: &mut Instance, k: usize| {
            let rate = i
                .info
                .clock
                .as_ref()
                .and_then(|c| i.real(c.rate))
                .unwrap_or(f64::NAN);
            intervals[k] = 1.0 / rate;
            qualifiers[k] = if reported {
                FMI3_INTERVAL_UNCHANGED
            } else {
                FMI3_INTERVAL_CHANGED
            };
        };
        // SAFETY: by this function's contract `vr` is null or holds `nvr` elements.
        unsafe { for_clocks(i, F, (vr, nvr), each) }
    };
    // SAFETY: `instance` is null or a live instance, as with_instance requires (it checks for
    // null): by this function's contract the importer passes what fmi3InstantiateCoSimulation
    // returned, not yet freed, one call at a time.
    unsafe { with_instance(instance, F, MASK_GET, body) }
}

/// FMI 3.0 fmi3GetShiftDecimal: the clock's shift, 0 (the first tick is at the start time).
///
/// # Safety
/// `instance` must be a live instance; `vr` and `shifts` must hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetShiftDecimal(
    instance: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    shifts: *mut f64,
) -> Status {
    const F: &str = "fmi3GetShiftDecimal";
    let body = |i: &mut Instance| {
        // SAFETY: by this function's contract `shifts` is null or holds `nvr` writable
        // elements, which nothing else accesses during the call.
        let Some(shifts) = (unsafe { slice_mut(shifts, nvr) }) else {
            return i.fail(F, "shifts[] is NULL");
        };
        // The first tick is at the start time.
        // SAFETY: by this function's contract `vr` is null or holds `nvr` elements.
        unsafe { for_clocks(i, F, (vr, nvr), |_, k| shifts[k] = 0.0) }
    };
    // SAFETY: `instance` is null or a live instance, as with_instance requires (it checks for
    // null): by this function's contract the importer passes what fmi3InstantiateCoSimulation
    // returned, not yet freed, one call at a time.
    unsafe { with_instance(instance, F, MASK_GET, body) }
}

/// What the clock does not offer: each names a clock and is refused with why.
macro_rules! clock_refuses {
    ($($name:ident($($arg:ident: $ty:ty),*) => $why:literal),* $(,)?) => {$(
        #[doc = concat!("FMI 3.0 ", stringify!($name), ": not offered by the clock (fmi3Error).")]
        ///
        /// # Safety
        /// `instance` must be a live instance; `vr` must hold `nvr` elements.
        #[no_mangle]
        pub unsafe extern "C" fn $name(
            instance: Fmi3Instance,
            vr: *const Fmi3ValueReference,
            nvr: usize,
            $($arg: $ty),*
        ) -> Status {
            $(let _ = $arg;)*
            const F: &str = stringify!($name);
            let body = |i: &mut Instance| {
                // SAFETY: by this function's contract `vr` is null or holds `nvr` elements.
                match unsafe { for_clocks(i, F, (vr, nvr), |_, _| {}) } {
                    Status::Ok if nvr > 0 => i.fail(F, $why),
                    status => status,
                }
            };
            // SAFETY: `instance` is null or a live instance, as with_instance requires (it checks for
            // null): by this function's contract the importer passes what fmi3InstantiateCoSimulation
            // returned, not yet freed, one call at a time.
            unsafe { with_instance(instance, F, ANY_STATE, body) }
        }
    )*};
}

clock_refuses!(
    fmi3GetIntervalFraction(_counters: *mut u64, _resolutions: *mut u64, _qualifiers: *mut c_int)
        => "the clock gives its interval as a decimal (supportsFraction=\"false\")",
    fmi3GetShiftFraction(_counters: *mut u64, _resolutions: *mut u64)
        => "the clock gives its shift as a decimal (supportsFraction=\"false\")",
    fmi3SetIntervalDecimal(_intervals: *const f64)
        => "the interval is 1/control.rate_hz, fixed at initialisation (intervalVariability=\"fixed\")",
    fmi3SetIntervalFraction(_counters: *const u64, _resolutions: *const u64)
        => "the interval is 1/control.rate_hz, fixed at initialisation (intervalVariability=\"fixed\")",
    fmi3SetShiftDecimal(_shifts: *const f64)
        => "the clock has no shift to set",
    fmi3SetShiftFraction(_counters: *const u64, _resolutions: *const u64)
        => "the clock has no shift to set",
);
