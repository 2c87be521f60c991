//! FMI 2.0 getters and setters: Real, Integer (enumerations too) and Boolean read and write the
//! table; there are no String variables.

use super::types::{
    Fmi2Boolean, Fmi2Component, Fmi2Integer, Fmi2Real, Fmi2Status, Fmi2String, Fmi2ValueReference,
    FMI2_FALSE, MASK_GET, MASK_SET,
};
use crate::cosimulation::{slice, slice_mut, with_instance, Instance};
use crate::model::{BaseType, ModelInfo, Value};

/// The table index of the `base` variable with FMI 2.0 value reference `vr`.
fn find(base: BaseType) -> impl Fn(&ModelInfo, u32) -> Result<usize, String> {
    move |info, vr| {
        info.variable(base, vr)
            .ok_or_else(|| format!("no {base:?} variable has value reference {vr}"))
    }
}

macro_rules! getter {
    ($name:ident, $c_type:ty, $base:expr, $convert:expr) => {
        #[doc = concat!("FMI 2.0 ", stringify!($name), ": reads the variables `vr` into `value`.")]
        ///
        /// # Safety
        /// `c` must be a live instance; `vr` and `value` must hold `nvr` elements.
        #[no_mangle]
        pub unsafe extern "C" fn $name(
            c: Fmi2Component,
            vr: *const Fmi2ValueReference,
            nvr: usize,
            value: *mut $c_type,
        ) -> Fmi2Status {
            const F: &str = stringify!($name);
            let body = |instance: &mut Instance| {
                // SAFETY: by this function's contract `vr` is null or holds `nvr` elements.
                let vrs = unsafe { slice(vr, nvr) };
                // SAFETY: by this function's contract `value` is null or holds `nvr` writable
                // elements, which nothing else accesses during the call.
                let out = unsafe { slice_mut(value, nvr) };
                let (Some(vrs), Some(out)) = (vrs, out) else {
                    return instance.fail(F, "vr[] or value[] is NULL");
                };
                match instance.lookup(F, vrs, find($base)) {
                    Ok(indices) => instance.get(F, &indices, out, $convert),
                    Err(status) => status,
                }
            };
            // SAFETY: `c` is null or a live instance, as with_instance requires (it checks for null):
            // by this function's contract the importer passes what fmi2Instantiate returned, not yet
            // freed, one call at a time (FMI 2.0 §2.1.5).
            unsafe { with_instance(c, F, MASK_GET, body) }
        }
    };
}

getter!(fmi2GetReal, Fmi2Real, BaseType::Real, |v| match v {
    Value::Real(x) => x,
    _ => f64::NAN,
});
getter!(fmi2GetInteger, Fmi2Integer, BaseType::Integer, |v| match v {
    Value::Integer(i) => i,
    _ => 0,
});
getter!(fmi2GetBoolean, Fmi2Boolean, BaseType::Boolean, |v| match v {
    Value::Boolean(b) => Fmi2Boolean::from(b),
    _ => FMI2_FALSE,
});

macro_rules! setter {
    ($name:ident, $c_type:ty, $base:expr, $convert:expr) => {
        #[doc = concat!("FMI 2.0 ", stringify!($name), ": sets the variables `vr` to `value` (all or none).")]
        ///
        /// # Safety
        /// `c` must be a live instance; `vr` and `value` must hold `nvr` elements.
        #[no_mangle]
        pub unsafe extern "C" fn $name(
            c: Fmi2Component,
            vr: *const Fmi2ValueReference,
            nvr: usize,
            value: *const $c_type,
        ) -> Fmi2Status {
            const F: &str = stringify!($name);
            let body = |instance: &mut Instance| {
                // SAFETY: by this function's contract `vr` is null or holds `nvr` elements.
                let vrs = unsafe { slice(vr, nvr) };
                // SAFETY: by this function's contract `value` is null or holds `nvr` elements.
                let values = unsafe { slice(value, nvr) };
                let (Some(vrs), Some(values)) = (vrs, values) else {
                    return instance.fail(F, "vr[] or value[] is NULL");
                };
                match instance.lookup(F, vrs, find($base)) {
                    Ok(indices) => instance.set(F, &indices, values.iter().map(|&x| $convert(x)).collect()),
                    Err(status) => status,
                }
            };
            // SAFETY: `c` is null or a live instance, as with_instance requires (it checks for null):
            // by this function's contract the importer passes what fmi2Instantiate returned, not yet
            // freed, one call at a time (FMI 2.0 §2.1.5).
            unsafe { with_instance(c, F, MASK_SET, body) }
        }
    };
}

setter!(fmi2SetReal, Fmi2Real, BaseType::Real, Value::Real);
setter!(fmi2SetInteger, Fmi2Integer, BaseType::Integer, Value::Integer);
setter!(
    fmi2SetBoolean,
    Fmi2Boolean,
    BaseType::Boolean,
    |b: Fmi2Boolean| Value::Boolean(b != FMI2_FALSE)
);

/// FMI 2.0 fmi2GetString: no variable is a String, so only an empty request succeeds.
///
/// # Safety
/// `c` must be a live instance; `vr` and `value` must hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    _value: *mut Fmi2String,
) -> Fmi2Status {
    let body = |instance: &mut Instance| {
        // SAFETY: by this function's contract `vr` is null or holds `nvr` elements.
        unsafe { no_strings(instance, "fmi2GetString", vr, nvr) }
    };
    // SAFETY: `c` is null or a live instance, as with_instance requires (it checks for null):
    // by this function's contract the importer passes what fmi2Instantiate returned, not yet
    // freed, one call at a time (FMI 2.0 §2.1.5).
    unsafe { with_instance(c, "fmi2GetString", MASK_GET, body) }
}

/// FMI 2.0 fmi2SetString: no variable is a String, so only an empty request succeeds.
///
/// # Safety
/// `c` must be a live instance; `vr` and `value` must hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    _value: *const Fmi2String,
) -> Fmi2Status {
    let body = |instance: &mut Instance| {
        // SAFETY: by this function's contract `vr` is null or holds `nvr` elements.
        unsafe { no_strings(instance, "fmi2SetString", vr, nvr) }
    };
    // SAFETY: `c` is null or a live instance, as with_instance requires (it checks for null):
    // by this function's contract the importer passes what fmi2Instantiate returned, not yet
    // freed, one call at a time (FMI 2.0 §2.1.5).
    unsafe { with_instance(c, "fmi2SetString", MASK_SET, body) }
}

/// Ok for no value references, else Error: there are no String variables.
///
/// # Safety
/// `vr` must be null or hold `nvr` elements.
unsafe fn no_strings(
    instance: &Instance,
    function: &str,
    vr: *const Fmi2ValueReference,
    nvr: usize,
) -> Fmi2Status {
    // SAFETY: by this function's contract `vr` is null or holds `nvr` elements.
    match unsafe { slice(vr, nvr) } {
        Some([]) => Fmi2Status::Ok,
        Some([first, ..]) => instance.fail(
            function,
            &format!("no String variable has value reference {first}"),
        ),
        None => instance.fail(function, "vr[] is NULL"),
    }
}
