//! FMI 3.0 clocks and Event Mode: the discrete-state update that ticks the input clock, and
//! the clock's getters and setters.

use super::types::{
    Fmi3Instance, Fmi3ValueReference, ANY_STATE, EVENT_MODE, MASK_GET, MASK_UPDATE_DISCRETE_STATES,
};
use crate::cosimulation::{instance_calls, slice, slice_mut, Instance, Status};
use std::ffi::c_int;

/// `fmi3IntervalQualifier`.
const FMI3_INTERVAL_UNCHANGED: c_int = 1;
const FMI3_INTERVAL_CHANGED: c_int = 2;

/// The output flags of fmi3UpdateDiscreteStates, in the standard's order, and the next event
/// time.
struct DiscreteStateFlags {
    flags: [*mut bool; 5],
    next_event_time: *mut f64,
}

/// Runs the tick of an active input clock and writes the flags: the discrete states then need
/// no further update.
///
/// # Safety
/// Every pointer of `out` must be null or writable.
unsafe fn update_discrete_states(i: &mut Instance, function: &str, out: DiscreteStateFlags) -> Status {
    if out.flags.iter().any(|p| p.is_null()) || out.next_event_time.is_null() {
        return i.fail(function, "an output argument is NULL");
    }
    if i.tick(function) != Status::Ok {
        return Status::Error;
    }
    // A tick updates everything at once and there are no time events: the discrete states
    // never need another iteration.
    for p in out.flags {
        // SAFETY: every flag pointer is not null (checked above) and, by this function's
        // contract, writable.
        unsafe { *p = false };
    }
    // SAFETY: the terminate flag (the second) and `next_event_time` are not null (checked
    // above) and, by this function's contract, writable.
    unsafe {
        *out.flags[1] = i.machine.stopped_by_model;
        *out.next_event_time = 0.0;
    }
    Status::Ok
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

/// Writes `each(i, k)` to the `k`th element of `out` for each clock `vrs`.
///
/// # Safety
/// `vrs.0` must be null or hold `vrs.1` elements, `out` null or hold `vrs.1` writable ones
/// that nothing else accesses during the call; `name` is `out`'s, for the log.
unsafe fn write_per_clock<T>(
    i: &mut Instance,
    function: &str,
    vrs: (*const Fmi3ValueReference, usize),
    (out, name): (*mut T, &str),
    each: impl Fn(&Instance) -> T,
) -> Status {
    // SAFETY: by this function's contract `out` is null or holds `vrs.1` writable elements,
    // which nothing else accesses during the call.
    let Some(out) = (unsafe { slice_mut(out, vrs.1) }) else {
        return i.fail(function, &format!("{name} is NULL"));
    };
    // SAFETY: by this function's contract `vrs.0` is null or holds `vrs.1` elements.
    unsafe { for_clocks(i, function, vrs, |i, k| out[k] = each(i)) }
}

/// Sets the input clocks `vrs` active or not for this Event Mode.
///
/// # Safety
/// `vrs.0` and `values` must be null or hold `vrs.1` elements.
unsafe fn set_clocks(
    i: &mut Instance,
    function: &str,
    vrs: (*const Fmi3ValueReference, usize),
    values: *const bool,
) -> Status {
    // SAFETY: by this function's contract `values` is null or holds `vrs.1` elements.
    let Some(active) = (unsafe { slice(values, vrs.1) }) else {
        return i.fail(function, "values[] is NULL");
    };
    if !i.fmi3.event_mode_used {
        return i.fail(
            function,
            "the clock ticks only in Event Mode: instantiate with eventModeUsed = true",
        );
    }
    // SAFETY: by this function's contract `vrs.0` is null or holds `vrs.1` elements.
    unsafe { for_clocks(i, function, vrs, |i, k| i.machine.clock_active = active[k]) }
}

/// The clock's interval, 1/`rate`, and its qualifier: changed the first time after
/// initialisation, unchanged after.
///
/// # Safety
/// `vrs.0`, `intervals` and `qualifiers` must be null or hold `vrs.1` elements, the last two
/// writable and used by nothing else during the call.
unsafe fn intervals(
    i: &mut Instance,
    function: &str,
    vrs: (*const Fmi3ValueReference, usize),
    intervals: *mut f64,
    qualifiers: *mut c_int,
) -> Status {
    // SAFETY: by this function's contract `intervals` is null or holds `vrs.1` writable
    // elements, which nothing else accesses during the call.
    let intervals = unsafe { slice_mut(intervals, vrs.1) };
    // SAFETY: as for `intervals`, for `qualifiers`.
    let qualifiers = unsafe { slice_mut(qualifiers, vrs.1) };
    let (Some(intervals), Some(qualifiers)) = (intervals, qualifiers) else {
        return i.fail(function, "intervals[] or qualifiers[] is NULL");
    };
    let qualifier = if std::mem::replace(&mut i.machine.interval_reported, true) {
        FMI3_INTERVAL_UNCHANGED
    } else {
        FMI3_INTERVAL_CHANGED
    };
    let each = |i: &mut Instance, k: usize| {
        let rate = i.info.clock.as_ref().and_then(|c| i.real(c.rate));
        intervals[k] = 1.0 / rate.unwrap_or(f64::NAN);
        qualifiers[k] = qualifier;
    };
    // SAFETY: by this function's contract `vrs.0` is null or holds `vrs.1` elements.
    unsafe { for_clocks(i, function, vrs, each) }
}

instance_calls! { Fmi3Instance;
    /// FMI 3.0 fmi3UpdateDiscreteStates: runs the tick of an active input clock; the discrete
    /// states then need no further update.
    ///
    /// # Safety
    /// `instance` must be a live instance; every pointer must be writable.
    fn fmi3UpdateDiscreteStates(
        discrete_states_need_update: *mut bool,
        terminate_simulation: *mut bool,
        nominals_of_continuous_states_changed: *mut bool,
        values_of_continuous_states_changed: *mut bool,
        next_event_time_defined: *mut bool,
        next_event_time: *mut f64,
    ) in MASK_UPDATE_DISCRETE_STATES, |i, function| {
        let out = DiscreteStateFlags {
            flags: [
                discrete_states_need_update,
                terminate_simulation,
                nominals_of_continuous_states_changed,
                values_of_continuous_states_changed,
                next_event_time_defined,
            ],
            next_event_time,
        };
        // SAFETY: by this function's contract every pointer is writable (or null).
        unsafe { update_discrete_states(i, function, out) }
    };

    /// FMI 3.0 fmi3EvaluateDiscreteStates: nothing to evaluate (the tick is in
    /// fmi3UpdateDiscreteStates), always fmi3OK in Event Mode.
    ///
    /// # Safety
    /// `instance` must be a live instance.
    fn fmi3EvaluateDiscreteStates() in EVENT_MODE, |_, _| Status::Ok;

    /// FMI 3.0 fmi3GetClock: whether the input clock is active.
    ///
    /// # Safety
    /// `instance` must be a live instance; `vr` and `values` must hold `nvr` elements.
    fn fmi3GetClock(vr: *const Fmi3ValueReference, nvr: usize, values: *mut bool) in MASK_GET, |i, function| {
        // SAFETY: by this function's contract `vr` and `values` are null or hold `nvr`
        // elements, `values` writable and used by nothing else during the call.
        unsafe { write_per_clock(i, function, (vr, nvr), (values, "values[]"), |i| i.machine.clock_active) }
    };

    /// FMI 3.0 fmi3SetClock: activates (or not) the input clock for this Event Mode;
    /// fmi3UpdateDiscreteStates ticks it.
    ///
    /// # Safety
    /// `instance` must be a live instance; `vr` and `values` must hold `nvr` elements.
    fn fmi3SetClock(vr: *const Fmi3ValueReference, nvr: usize, values: *const bool) in EVENT_MODE, |i, function| {
        // SAFETY: by this function's contract `vr` and `values` are null or hold `nvr` elements.
        unsafe { set_clocks(i, function, (vr, nvr), values) }
    };

    /// FMI 3.0 fmi3GetIntervalDecimal: the clock's interval, 1/`rate`: fmi3IntervalChanged the
    /// first time after initialisation, fmi3IntervalUnchanged after.
    ///
    /// # Safety
    /// `instance` must be a live instance; `vr`, `intervals` and `qualifiers` must hold `nvr`
    /// elements.
    fn fmi3GetIntervalDecimal(
        vr: *const Fmi3ValueReference,
        nvr: usize,
        intervals_out: *mut f64,
        qualifiers: *mut c_int,
    ) in MASK_GET, |i, function| {
        // SAFETY: by this function's contract `vr`, `intervals_out` and `qualifiers` are null
        // or hold `nvr` elements, the last two writable and used by nothing else.
        unsafe { intervals(i, function, (vr, nvr), intervals_out, qualifiers) }
    };

    /// FMI 3.0 fmi3GetShiftDecimal: the clock's shift, 0 (the first tick is at the start time).
    ///
    /// # Safety
    /// `instance` must be a live instance; `vr` and `shifts` must hold `nvr` elements.
    fn fmi3GetShiftDecimal(vr: *const Fmi3ValueReference, nvr: usize, shifts: *mut f64) in MASK_GET, |i, function| {
        // SAFETY: by this function's contract `vr` and `shifts` are null or hold `nvr`
        // elements, `shifts` writable and used by nothing else during the call.
        unsafe { write_per_clock(i, function, (vr, nvr), (shifts, "shifts[]"), |_| 0.0) }
    };
}

/// What the clock does not offer: each names a clock and is refused with why.
macro_rules! clock_refuses {
    ($($name:ident($($arg:ident: $ty:ty),*) => $why:literal),* $(,)?) => {
        instance_calls! { Fmi3Instance; $(
            #[doc = concat!("FMI 3.0 ", stringify!($name), ": not offered by the clock (fmi3Error).")]
            ///
            /// # Safety
            /// `instance` must be a live instance; `vr` must hold `nvr` elements.
            fn $name(vr: *const Fmi3ValueReference, nvr: usize, $($arg: $ty),*) in ANY_STATE, |i, function| {
                // SAFETY: by this function's contract `vr` is null or holds `nvr` elements.
                match unsafe { for_clocks(i, function, (vr, nvr), |_, _| {}) } {
                    Status::Ok if nvr > 0 => i.fail(function, $why),
                    status => status,
                }
            };
        )* }
    };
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
