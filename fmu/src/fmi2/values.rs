//! FMI 2.0 getters and setters: Real, Integer (enumerations too) and Boolean read and write the
//! table; there are no String variables.

use super::types::{
    Fmi2Boolean, Fmi2Component, Fmi2Integer, Fmi2Real, Fmi2String, Fmi2ValueReference, FMI2_FALSE, MASK_GET,
    MASK_SET,
};
use crate::cosimulation::{instance_calls, slice, slice_mut, Instance, Status};
use crate::model::{BaseType, LookupError, Value};

/// Runs `then` with the table indices of the `base` variables `vrs` and the value array, once
/// neither is NULL and every reference names a variable.
fn with_indices<S>(
    i: &mut Instance,
    function: &str,
    base: BaseType,
    (vrs, values): (Option<&[Fmi2ValueReference]>, Option<S>),
    then: impl FnOnce(&mut Instance, Vec<usize>, S) -> Status,
) -> Status {
    let (Some(vrs), Some(values)) = (vrs, values) else {
        return i.arrays_missing(function);
    };
    match i.lookup(function, vrs, |info, vr| info.variable(base, vr)) {
        Ok(indices) => then(i, indices, values),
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
                let arrays = unsafe { (slice(vr, nvr), slice_mut(value, nvr)) };
                with_indices(i, function, $base, arrays, |i, indices, out| i.get(function, &indices, out, $to_c))
            };

            #[doc = concat!("FMI 2.0 ", stringify!($set), ": sets the variables `vr` to `value` (all or none).")]
            ///
            /// # Safety
            /// `instance` must be a live instance; `vr` and `value` must hold `nvr` elements.
            fn $set(vr: *const Fmi2ValueReference, nvr: usize, value: *const $c_type) in MASK_SET, |i, function| {
                // SAFETY: by this function's contract `vr` and `value` are null or hold `nvr`
                // elements.
                let arrays = unsafe { (slice(vr, nvr), slice(value, nvr)) };
                let values = |values: &[$c_type]| values.iter().map(|&x| ($from_c)(x)).collect();
                with_indices(i, function, $base, arrays, |i, indices, v| i.set(function, &indices, values(v)))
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
