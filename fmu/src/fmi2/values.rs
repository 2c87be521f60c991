//! FMI 2.0 getters and setters: Real, Integer (enumerations too) and Boolean read and write the
//! table; there are no String variables.

use super::types::{
    Fmi2Boolean, Fmi2Component, Fmi2Integer, Fmi2Real, Fmi2String, Fmi2ValueReference, FMI2_FALSE, MASK_GET,
    MASK_SET,
};
use crate::cosimulation::{instance_calls, slice, slice_mut, Instance, Status};
use crate::model::{BaseType, LookupError, Value};

/// Reads the `base` variables `vr` into `value`, each converted by `convert`.
///
/// # Safety
/// `vr` must be null or hold `nvr` elements, `value` null or hold `nvr` writable ones that
/// nothing else accesses during the call.
unsafe fn get_values<T>(
    i: &mut Instance,
    function: &str,
    base: BaseType,
    (vr, nvr): (*const Fmi2ValueReference, usize),
    value: *mut T,
    convert: impl Fn(Value) -> T,
) -> Status {
    // SAFETY: by this function's contract `vr` is null or holds `nvr` elements.
    let vrs = unsafe { slice(vr, nvr) };
    // SAFETY: by this function's contract `value` is null or holds `nvr` writable elements,
    // which nothing else accesses during the call.
    let out = unsafe { slice_mut(value, nvr) };
    let (Some(vrs), Some(out)) = (vrs, out) else {
        return i.arrays_missing(function);
    };
    match i.lookup(function, vrs, |info, vr| info.variable(base, vr)) {
        Ok(indices) => i.get(function, &indices, out, convert),
        Err(status) => status,
    }
}

/// Sets the `base` variables `vr` to `value`, each converted by `convert` (all or none).
///
/// # Safety
/// `vr` and `value` must be null or hold `nvr` elements.
unsafe fn set_values<T: Copy>(
    i: &mut Instance,
    function: &str,
    base: BaseType,
    (vr, nvr): (*const Fmi2ValueReference, usize),
    value: *const T,
    convert: impl Fn(T) -> Value,
) -> Status {
    // SAFETY: by this function's contract `vr` is null or holds `nvr` elements.
    let vrs = unsafe { slice(vr, nvr) };
    // SAFETY: by this function's contract `value` is null or holds `nvr` elements.
    let values = unsafe { slice(value, nvr) };
    let (Some(vrs), Some(values)) = (vrs, values) else {
        return i.arrays_missing(function);
    };
    match i.lookup(function, vrs, |info, vr| info.variable(base, vr)) {
        Ok(indices) => i.set(function, &indices, values.iter().map(|&x| convert(x)).collect()),
        Err(status) => status,
    }
}

/// The getter and setter of one base type.
macro_rules! typed_access {
    ($get:ident, $set:ident, $c_type:ty, $base:expr, $to_c:expr, $from_c:expr) => {
        instance_calls! { Fmi2Component;
            #[doc = concat!("FMI 2.0 ", stringify!($get), ": reads the variables `vr` into `value`.")]
            ///
            /// # Safety
            /// `instance` must be a live instance; `vr` and `value` must hold `nvr` elements.
            fn $get(vr: *const Fmi2ValueReference, nvr: usize, value: *mut $c_type) in MASK_GET, |i, function| {
                // SAFETY: by this function's contract `vr` and `value` are null or hold `nvr`
                // elements, `value` writable and used by nothing else during the call.
                unsafe { get_values(i, function, $base, (vr, nvr), value, $to_c) }
            };

            #[doc = concat!("FMI 2.0 ", stringify!($set), ": sets the variables `vr` to `value` (all or none).")]
            ///
            /// # Safety
            /// `instance` must be a live instance; `vr` and `value` must hold `nvr` elements.
            fn $set(vr: *const Fmi2ValueReference, nvr: usize, value: *const $c_type) in MASK_SET, |i, function| {
                // SAFETY: by this function's contract `vr` and `value` are null or hold `nvr`
                // elements.
                unsafe { set_values(i, function, $base, (vr, nvr), value, $from_c) }
            };
        }
    };
}

typed_access!(
    fmi2GetReal,
    fmi2SetReal,
    Fmi2Real,
    BaseType::Real,
    |v| match v {
        Value::Real(x) => x,
        _ => f64::NAN,
    },
    Value::Real
);
typed_access!(
    fmi2GetInteger,
    fmi2SetInteger,
    Fmi2Integer,
    BaseType::Integer,
    |v| match v {
        Value::Integer(i) => i,
        _ => 0,
    },
    Value::Integer
);
typed_access!(
    fmi2GetBoolean,
    fmi2SetBoolean,
    Fmi2Boolean,
    BaseType::Boolean,
    |v| match v {
        Value::Boolean(b) => Fmi2Boolean::from(b),
        _ => FMI2_FALSE,
    },
    |b: Fmi2Boolean| Value::Boolean(b != FMI2_FALSE)
);

instance_calls! { Fmi2Component;
    /// FMI 2.0 fmi2GetString: no variable is a String, so only an empty request succeeds.
    ///
    /// # Safety
    /// `instance` must be a live instance; `vr` and `value` must hold `nvr` elements.
    fn fmi2GetString(vr: *const Fmi2ValueReference, nvr: usize, _value: *mut Fmi2String) in MASK_GET, |i, function| {
        // SAFETY: by this function's contract `vr` is null or holds `nvr` elements.
        unsafe { i.none_of(function, vr, nvr, |vr| LookupError::NoString { vr }) }
    };

    /// FMI 2.0 fmi2SetString: no variable is a String, so only an empty request succeeds.
    ///
    /// # Safety
    /// `instance` must be a live instance; `vr` and `value` must hold `nvr` elements.
    fn fmi2SetString(vr: *const Fmi2ValueReference, nvr: usize, _value: *const Fmi2String) in MASK_SET, |i, function| {
        // SAFETY: by this function's contract `vr` is null or holds `nvr` elements.
        unsafe { i.none_of(function, vr, nvr, |vr| LookupError::NoString { vr }) }
    };
}
