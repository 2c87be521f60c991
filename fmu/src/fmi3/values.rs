//! FMI 3.0 getters and setters of every type, arrays included: Float64, Int32, Int64
//! (enumerations) and Boolean read and write the table; the other types have no variables.

use super::types::{Fmi3Instance, Fmi3String, Fmi3ValueReference, MASK_GET, MASK_SET};
use crate::cosimulation::{instance_calls, slice, slice_mut, Instance, Status};
use crate::model::{Fmi3Type, LookupError, ModelInfo, Value};

/// `vrs` with each Float64 array's value reference replaced by its elements' (FMI 3.0: an
/// array's values follow one another in `values[]`).
fn scalar_references(info: &ModelInfo, wanted: Fmi3Type, vrs: &[u32]) -> Vec<u32> {
    let mut scalars = Vec::with_capacity(vrs.len());
    for &vr in vrs {
        match info.array_elements(vr).filter(|_| wanted == Fmi3Type::Float64) {
            Some(elements) => scalars.extend(elements.iter().map(|&e| info.variables[e].value_reference)),
            None => scalars.push(vr),
        }
    }
    scalars
}

/// The table indices of the `wanted` variables `vrs` (arrays by their elements), which must
/// hold `n_values` values: one per scalar, three for `pose`.
fn indices(
    i: &Instance,
    function: &str,
    wanted: Fmi3Type,
    vrs: &[u32],
    n_values: usize,
) -> Result<Vec<usize>, Status> {
    let vrs = scalar_references(&i.info, wanted, vrs);
    if vrs.len() != n_values {
        return Err(i.fail(
            function,
            &format!(
                "nValues = {n_values} but the value references hold {} values",
                vrs.len()
            ),
        ));
    }
    i.lookup(function, &vrs, |info, vr| info.variable_of_type(wanted, vr))
}

/// Reads `vrs` of type `wanted` into `out`.
///
/// # Safety
/// `vrs.0` must be null or hold `vrs.1` elements, `out.0` null or hold `out.1` writable ones
/// that nothing else accesses during the call.
unsafe fn get_values<T>(
    i: &mut Instance,
    function: &str,
    wanted: Fmi3Type,
    vrs: (*const Fmi3ValueReference, usize),
    out: (*mut T, usize),
    convert: impl Fn(Value) -> T,
) -> Status {
    // SAFETY: by this function's contract `vrs.0` is null or holds `vrs.1` elements.
    let vrs = unsafe { slice(vrs.0, vrs.1) };
    // SAFETY: by this function's contract `out.0` is null or holds `out.1` writable elements,
    // which nothing else accesses during the call.
    let out = unsafe { slice_mut(out.0, out.1) };
    let (Some(vrs), Some(out)) = (vrs, out) else {
        return i.arrays_missing(function);
    };
    match indices(i, function, wanted, vrs, out.len()) {
        Ok(indices) => i.get(function, &indices, out, convert),
        Err(status) => status,
    }
}

/// `values` converted for the variables at `indices`; `convert` refuses a value out of range.
fn converted<T: Copy + std::fmt::Display>(
    i: &Instance,
    function: &str,
    indices: &[usize],
    values: &[T],
    convert: impl Fn(T) -> Option<Value>,
) -> Result<Vec<Value>, Status> {
    let convert_one = |(&x, &index): (&T, &usize)| {
        convert(x).ok_or_else(|| {
            let name = i.info.variables[index].name;
            i.fail(
                function,
                &format!("`{name}` = {x}: out of range; nothing was set"),
            )
        })
    };
    values.iter().zip(indices).map(convert_one).collect()
}

/// Writes `values` to `vrs` of type `wanted` (all or none).
///
/// # Safety
/// `vrs.0` must be null or hold `vrs.1` elements, `values.0` null or hold `values.1`.
unsafe fn set_values<T: Copy + std::fmt::Display>(
    i: &mut Instance,
    function: &str,
    wanted: Fmi3Type,
    vrs: (*const Fmi3ValueReference, usize),
    values: (*const T, usize),
    convert: impl Fn(T) -> Option<Value>,
) -> Status {
    // SAFETY: by this function's contract `vrs.0` is null or holds `vrs.1` elements.
    let vrs = unsafe { slice(vrs.0, vrs.1) };
    // SAFETY: by this function's contract `values.0` is null or holds `values.1` elements.
    let values = unsafe { slice(values.0, values.1) };
    let (Some(vrs), Some(values)) = (vrs, values) else {
        return i.arrays_missing(function);
    };
    let checked = indices(i, function, wanted, vrs, values.len())
        .and_then(|indices| Ok((converted(i, function, &indices, values, convert)?, indices)));
    match checked {
        Ok((values, indices)) => i.set(function, &indices, values),
        Err(status) => status,
    }
}

/// The getter and setter of one type with variables.
macro_rules! typed_access {
    ($get:ident, $set:ident, $c_type:ty, $type:expr, $to_c:expr, $from_c:expr) => {
        instance_calls! { Fmi3Instance;
            #[doc = concat!("FMI 3.0 ", stringify!($get), ": reads variables `vr` into `values`.")]
            ///
            /// # Safety
            /// `instance` must be a live instance; `vr` must hold `nvr` and `values` `n_values`
            /// elements.
            fn $get(vr: *const Fmi3ValueReference, nvr: usize, values: *mut $c_type, n_values: usize) in MASK_GET, |i, function| {
                // SAFETY: by this function's contract `vr` holds `nvr` elements and `values`
                // `n_values` writable ones (or they are null), as get_values requires.
                unsafe { get_values(i, function, $type, (vr, nvr), (values, n_values), $to_c) }
            };

            #[doc = concat!("FMI 3.0 ", stringify!($set), ": sets variables `vr` (all or none).")]
            ///
            /// # Safety
            /// `instance` must be a live instance; `vr` must hold `nvr` and `values` `n_values`
            /// elements.
            fn $set(vr: *const Fmi3ValueReference, nvr: usize, values: *const $c_type, n_values: usize) in MASK_SET, |i, function| {
                // SAFETY: by this function's contract `vr` holds `nvr` elements and `values`
                // `n_values` (or they are null), as set_values requires.
                unsafe { set_values(i, function, $type, (vr, nvr), (values, n_values), $from_c) }
            };
        }
    };
}

typed_access!(
    fmi3GetFloat64,
    fmi3SetFloat64,
    f64,
    Fmi3Type::Float64,
    |v| match v {
        Value::Real(x) => x,
        _ => f64::NAN,
    },
    |x| Some(Value::Real(x))
);
typed_access!(
    fmi3GetInt32,
    fmi3SetInt32,
    i32,
    Fmi3Type::Int32,
    |v| match v {
        Value::Integer(n) => n,
        _ => 0,
    },
    |n| Some(Value::Integer(n))
);
typed_access!(
    fmi3GetInt64,
    fmi3SetInt64,
    i64,
    Fmi3Type::Int64,
    |v| match v {
        Value::Integer(n) => i64::from(n),
        _ => 0,
    },
    |n: i64| i32::try_from(n).ok().map(Value::Integer)
);
typed_access!(
    fmi3GetBoolean,
    fmi3SetBoolean,
    bool,
    Fmi3Type::Boolean,
    |v| matches!(v, Value::Boolean(true)),
    |b| Some(Value::Boolean(b))
);

/// What no variable of `wanted` has: every value reference is an error.
fn none(wanted: Fmi3Type) -> impl Fn(u32) -> LookupError {
    move |vr| LookupError::NoVariableOfType { wanted, vr }
}

/// The getter and setter of a type no variable of these models has: an empty request is
/// fine, any value reference is an error. The value arguments follow `nvr` as the type's
/// signature has them.
macro_rules! no_variables_of {
    ($get:ident, $set:ident, $type:expr, ($($get_arg:ident: $get_type:ty),*), ($($set_arg:ident: $set_type:ty),*)) => {
        instance_calls! { Fmi3Instance;
            #[doc = concat!("FMI 3.0 ", stringify!($get), ": no variables of its type: Ok only if `nvr` = 0.")]
            ///
            /// # Safety
            /// `instance` must be a live instance; `vr` must hold `nvr` elements.
            fn $get(vr: *const Fmi3ValueReference, nvr: usize, $($get_arg: $get_type),*) in MASK_GET, |i, function| {
                // SAFETY: by this function's contract `vr` is null or holds `nvr` elements.
                unsafe { i.none_of(function, vr, nvr, none($type)) }
            };

            #[doc = concat!("FMI 3.0 ", stringify!($set), ": no variables of its type: Ok only if `nvr` = 0.")]
            ///
            /// # Safety
            /// `instance` must be a live instance; `vr` must hold `nvr` elements.
            fn $set(vr: *const Fmi3ValueReference, nvr: usize, $($set_arg: $set_type),*) in MASK_SET, |i, function| {
                // SAFETY: by this function's contract `vr` is null or holds `nvr` elements.
                unsafe { i.none_of(function, vr, nvr, none($type)) }
            };
        }
    };
    ($get:ident, $set:ident, $c_type:ty, $type:expr) => {
        no_variables_of!(
            $get, $set, $type,
            (_values: *mut $c_type, _n_values: usize),
            (_values: *const $c_type, _n_values: usize)
        );
    };
}

no_variables_of!(fmi3GetFloat32, fmi3SetFloat32, f32, Fmi3Type::Float32);
no_variables_of!(fmi3GetInt8, fmi3SetInt8, i8, Fmi3Type::Int8);
no_variables_of!(fmi3GetUInt8, fmi3SetUInt8, u8, Fmi3Type::UInt8);
no_variables_of!(fmi3GetInt16, fmi3SetInt16, i16, Fmi3Type::Int16);
no_variables_of!(fmi3GetUInt16, fmi3SetUInt16, u16, Fmi3Type::UInt16);
no_variables_of!(fmi3GetUInt32, fmi3SetUInt32, u32, Fmi3Type::UInt32);
no_variables_of!(fmi3GetUInt64, fmi3SetUInt64, u64, Fmi3Type::UInt64);
no_variables_of!(fmi3GetString, fmi3SetString, Fmi3String, Fmi3Type::String);
no_variables_of!(
    fmi3GetBinary,
    fmi3SetBinary,
    Fmi3Type::Binary,
    (_value_sizes: *mut usize, _values: *mut *const u8, _n_values: usize),
    (_value_sizes: *const usize, _values: *const *const u8, _n_values: usize)
);
