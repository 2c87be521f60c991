//! The C handle of an instance: creating it, running a call on it (state check and panic
//! guard), freeing it.

use super::instance::Instance;
use super::state::{State, Status};
use std::ffi::c_void;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr::null_mut;

fn panic_message(panic: &(dyn std::any::Any + Send)) -> String {
    panic
        .downcast_ref::<String>()
        .cloned()
        .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
        .unwrap_or_else(|| "unknown panic".into())
}

/// Runs `body` on the instance behind `c` if `function` is legal in its state (`mask` of
/// [`State::bit`]s), catching any panic; Error and Fatal move the instance to those states.
///
/// Only null is detected: any other pointer is taken to be an instance.
///
/// # Safety
/// `c` must be null or a live instance of this library (a handle from [`into_handle`] not yet
/// given to [`free_instance`]), and no other call may use that instance at the same time.
pub unsafe fn with_instance(
    c: *mut c_void,
    function: &str,
    mask: u32,
    body: impl FnOnce(&mut Instance) -> Status,
) -> Status {
    if c.is_null() {
        return Status::Error;
    }
    // SAFETY: `c` is not null (checked above), so by this function's contract it is a live
    // `Box<Instance>` from into_handle that no other call is using: valid, aligned, exclusive.
    let instance = unsafe { &mut *(c as *mut Instance) };
    let status = if instance.machine.state.bit() & mask == 0 {
        let state = instance.machine.state;
        let prefix = instance.version.prefix();
        let hint = match state {
            State::Error => {
                format!("; call {prefix}Reset (and set the parameters again) or restore an earlier FMU state")
            }
            State::Fatal => format!("; only {prefix}FreeInstance is legal"),
            _ => String::new(),
        };
        instance.fail(
            function,
            &format!("Illegal call sequence: not allowed in state {state:?}{hint}"),
        )
    } else {
        match catch_unwind(AssertUnwindSafe(|| body(instance))) {
            Ok(status) => status,
            Err(panic) => {
                // SAFETY: as above; the borrow `body` had ended when it unwound.
                let instance = unsafe { &mut *(c as *mut Instance) };
                instance.fail(function, &format!("internal error: {}", panic_message(&*panic)))
            }
        }
    };
    // SAFETY: as above; every earlier borrow of the instance has ended.
    let instance = unsafe { &mut *(c as *mut Instance) };
    match status {
        Status::Error if instance.machine.state != State::Fatal => instance.machine.state = State::Error,
        Status::Fatal => instance.machine.state = State::Fatal,
        _ => {}
    }
    status
}

/// Frees an instance from [`Instance::create`] (null: nothing).
///
/// # Safety
/// `c` must be null or a live instance of this library (a handle from [`into_handle`] not yet
/// freed) that no other call is using; it is dangling afterwards.
pub unsafe fn free_instance(c: *mut c_void, function: &str) {
    if c.is_null() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `c` is not null, so by this function's contract it is the pointer
        // into_handle got from Box::into_raw of a Box<Instance>, not yet freed and unused
        // elsewhere: taking the Box back frees it exactly once.
        let instance = unsafe { Box::from_raw(c as *mut Instance) };
        instance.event(function);
        drop(instance);
    }));
}

/// A new instance as the C handle, or null; never unwinds.
pub fn into_handle(create: impl FnOnce() -> Option<Box<Instance>>) -> *mut c_void {
    catch_unwind(AssertUnwindSafe(create))
        .ok()
        .flatten()
        .map_or(null_mut(), |i| Box::into_raw(i) as *mut c_void)
}
