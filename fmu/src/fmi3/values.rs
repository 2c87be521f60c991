//! FMI 3.0 getters and setters of every type, arrays included: Float64, Int32, Int64
//! (enumerations) and Boolean read and write the table; the other types have no variables.

use super::types::{Fmi3Instance, Fmi3String, Fmi3ValueReference, MASK_GET, MASK_SET};
use crate::cosimulation::{slice, slice_mut, with_instance, Instance, Status};
use crate::model::{Kind, ModelInfo, Value};

/// The table index of the variable with value reference `vr`, which must be of FMI 3.0 type
/// `wanted` (as [`type_name`] names it).
fn find(wanted: &'static str) -> impl Fn(&ModelInfo, u32) -> Result<usize, String> {
    move |info, vr| match info.variable_of(vr) {
        Some(i) if type_name(info.variables[i].kind) == wanted => Ok(i),
        Some(i) => Err(format!(
            "value reference {vr} is `{}`, a {}, not a {wanted} variable",
            info.variables[i].name,
            type_name(info.variables[i].kind)
        )),
        None => Err(format!("no variable has value reference {vr}")),
    }
}

/// The FMI 3.0 function family that reads and writes a kind: enumerations go through Int64.
fn type_name(kind: Kind) -> &'static str {
    match kind {
        Kind::Real { .. } => "Float64",
        Kind::Integer => "Int32",
        Kind::Enumeration(_) => "Int64",
        Kind::Boolean => "Boolean",
    }
}

/// `vrs` with each Float64 array's value reference replaced by its elements' (FMI 3.0: an
/// array's values follow one another in `values[]`).
fn scalar_references(info: &ModelInfo, wanted: &str, vrs: &[u32]) -> Vec<u32> {
    let mut scalars = Vec::with_capacity(vrs.len());
    for &vr in vrs {
        match info.array_elements(vr).filter(|_| wanted == "Float64") {
            Some(elements) => scalars.extend(elements.iter().map(|&e| info.variables[e].value_reference)),
            None => scalars.push(vr),
        }
    }
    scalars
}

fn count_mismatch(n_values: usize, n_scalars: usize) -> String {
    format!("nValues = {n_values} but the value references hold {n_scalars} values")
}

/// Reads `vrs` of family `wanted` into `out` (`n_values` must equal the number of values they
/// hold: one per scalar, three for `pose`).
///
/// # Safety
/// `instance` must be null or a live instance; `vrs.0` must be null or hold `vrs.1` elements,
/// `out.0` null or hold `out.1` writable ones.
unsafe fn get_values<T>(
    instance: Fmi3Instance,
    function: &'static str,
    wanted: &'static str,
    vrs: (*const Fmi3ValueReference, usize),
    out: (*mut T, usize),
    convert: impl Fn(Value) -> T,
) -> Status {
    let body = |i: &mut Instance| {
        // SAFETY: by this function's contract `vrs.0` is null or holds `vrs.1` elements.
        let vrs = unsafe { slice(vrs.0, vrs.1) };
        // SAFETY: by this function's contract `out.0` is null or holds `out.1` writable
        // elements, which nothing else accesses during the call.
        let out = unsafe { slice_mut(out.0, out.1) };
        let (Some(vrs), Some(out)) = (vrs, out) else {
            return i.fail(function, "valueReferences[] or values[] is NULL");
        };
        let vrs = scalar_references(&i.info, wanted, vrs);
        if vrs.len() != out.len() {
            return i.fail(function, &count_mismatch(out.len(), vrs.len()));
        }
        match i.lookup(function, &vrs, find(wanted)) {
            Ok(indices) => i.get(function, &indices, out, convert),
            Err(status) => status,
        }
    };
    // SAFETY: by this function's contract `instance` is null or a live instance, as
    // with_instance requires (it checks for null).
    unsafe { with_instance(instance, function, MASK_GET, body) }
}

/// Writes `values` to `vrs` of family `wanted`; `convert` refuses a value out of range.
///
/// # Safety
/// `instance` must be null or a live instance; `vrs.0` must be null or hold `vrs.1` elements,
/// `values.0` null or hold `values.1`.
unsafe fn set_values<T: Copy + std::fmt::Display>(
    instance: Fmi3Instance,
    function: &'static str,
    wanted: &'static str,
    vrs: (*const Fmi3ValueReference, usize),
    values: (*const T, usize),
    convert: impl Fn(T) -> Option<Value>,
) -> Status {
    let body = |i: &mut Instance| {
        // SAFETY: by this function's contract `vrs.0` is null or holds `vrs.1` elements.
        let vrs = unsafe { slice(vrs.0, vrs.1) };
        // SAFETY: by this function's contract `values.0` is null or holds `values.1` elements.
        let values = unsafe { slice(values.0, values.1) };
        let (Some(vrs), Some(values)) = (vrs, values) else {
            return i.fail(function, "valueReferences[] or values[] is NULL");
        };
        let vrs = scalar_references(&i.info, wanted, vrs);
        if vrs.len() != values.len() {
            return i.fail(function, &count_mismatch(values.len(), vrs.len()));
        }
        let indices = match i.lookup(function, &vrs, find(wanted)) {
            Ok(indices) => indices,
            Err(status) => return status,
        };
        let mut converted = Vec::with_capacity(values.len());
        for (&x, &index) in values.iter().zip(&indices) {
            match convert(x) {
                Some(v) => converted.push(v),
                None => {
                    let name = i.info.variables[index].name;
                    return i.fail(
                        function,
                        &format!("`{name}` = {x}: out of range; nothing was set"),
                    );
                }
            }
        }
        i.set(function, &indices, converted)
    };
    // SAFETY: by this function's contract `instance` is null or a live instance, as
    // with_instance requires (it checks for null).
    unsafe { with_instance(instance, function, MASK_SET, body) }
}

macro_rules! typed_access {
    ($get:ident, $set:ident, $c_type:ty, $family:literal, $to_c:expr, $from_c:expr) => {
        #[doc = concat!("FMI 3.0 ", stringify!($get), ": reads ", $family, " variables `vr` into `values`.")]
        ///
        /// # Safety
        /// `instance` must be a live instance; `vr` must hold `nvr` and `values` `n_values`
        /// elements.
        #[no_mangle]
        pub unsafe extern "C" fn $get(
            instance: Fmi3Instance,
            vr: *const Fmi3ValueReference,
            nvr: usize,
            values: *mut $c_type,
            n_values: usize,
        ) -> Status {
            // SAFETY: by this function's contract `instance` is null or a live instance, `vr`
            // holds `nvr` elements and `values` `n_values` writable ones, as get_values
            // requires.
            unsafe {
                get_values(
                    instance,
                    stringify!($get),
                    $family,
                    (vr, nvr),
                    (values, n_values),
                    $to_c,
                )
            }
        }

        #[doc = concat!("FMI 3.0 ", stringify!($set), ": sets ", $family, " variables `vr` (all or none).")]
        ///
        /// # Safety
        /// `instance` must be a live instance; `vr` must hold `nvr` and `values` `n_values`
        /// elements.
        #[no_mangle]
        pub unsafe extern "C" fn $set(
            instance: Fmi3Instance,
            vr: *const Fmi3ValueReference,
            nvr: usize,
            values: *const $c_type,
            n_values: usize,
        ) -> Status {
            // SAFETY: by this function's contract `instance` is null or a live instance, `vr`
            // holds `nvr` elements and `values` `n_values`, as set_values requires.
            unsafe {
                set_values(
                    instance,
                    stringify!($set),
                    $family,
                    (vr, nvr),
                    (values, n_values),
                    $from_c,
                )
            }
        }
    };
}

typed_access!(
    fmi3GetFloat64,
    fmi3SetFloat64,
    f64,
    "Float64",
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
    "Int32",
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
    "Int64",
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
    "Boolean",
    |v| matches!(v, Value::Boolean(true)),
    |b| Some(Value::Boolean(b))
);

/// The families no variable of these models has: an empty request is fine, any value
/// reference is an error.
macro_rules! no_variables_of {
    ($get:ident, $set:ident, $c_type:ty, $family:literal) => {
        #[doc = concat!("FMI 3.0 ", stringify!($get), ": no ", $family, " variables: Ok only if `nvr` = 0.")]
        ///
        /// # Safety
        /// `instance` must be a live instance; `vr` must hold `nvr` elements.
        #[no_mangle]
        pub unsafe extern "C" fn $get(
            instance: Fmi3Instance,
            vr: *const Fmi3ValueReference,
            nvr: usize,
            _values: *mut $c_type,
            _n_values: usize,
        ) -> Status {
            let body = |i: &mut Instance| {
                // SAFETY: by this function's contract `vr` is null or holds `nvr` elements.
                unsafe { none_of(i, stringify!($get), $family, vr, nvr) }
            };
            // SAFETY: `instance` is null or a live instance, as with_instance requires (it checks for
            // null): by this function's contract the importer passes what fmi3InstantiateCoSimulation
            // returned, not yet freed, one call at a time.
            unsafe { with_instance(instance, stringify!($get), MASK_GET, body) }
        }

        #[doc = concat!("FMI 3.0 ", stringify!($set), ": no ", $family, " variables: Ok only if `nvr` = 0.")]
        ///
        /// # Safety
        /// `instance` must be a live instance; `vr` must hold `nvr` elements.
        #[no_mangle]
        pub unsafe extern "C" fn $set(
            instance: Fmi3Instance,
            vr: *const Fmi3ValueReference,
            nvr: usize,
            _values: *const $c_type,
            _n_values: usize,
        ) -> Status {
            let body = |i: &mut Instance| {
                // SAFETY: by this function's contract `vr` is null or holds `nvr` elements.
                unsafe { none_of(i, stringify!($set), $family, vr, nvr) }
            };
            // SAFETY: `instance` is null or a live instance, as with_instance requires (it checks for
            // null): by this function's contract the importer passes what fmi3InstantiateCoSimulation
            // returned, not yet freed, one call at a time.
            unsafe { with_instance(instance, stringify!($set), MASK_SET, body) }
        }
    };
}

no_variables_of!(fmi3GetFloat32, fmi3SetFloat32, f32, "Float32");
no_variables_of!(fmi3GetInt8, fmi3SetInt8, i8, "Int8");
no_variables_of!(fmi3GetUInt8, fmi3SetUInt8, u8, "UInt8");
no_variables_of!(fmi3GetInt16, fmi3SetInt16, i16, "Int16");
no_variables_of!(fmi3GetUInt16, fmi3SetUInt16, u16, "UInt16");
no_variables_of!(fmi3GetUInt32, fmi3SetUInt32, u32, "UInt32");
no_variables_of!(fmi3GetUInt64, fmi3SetUInt64, u64, "UInt64");
no_variables_of!(fmi3GetString, fmi3SetString, Fmi3String, "String");

/// Ok for no value references, else Error: no variable is of `family`.
///
/// # Safety
/// `vr` must be null or hold `nvr` elements.
unsafe fn none_of(
    i: &Instance,
    function: &str,
    family: &str,
    vr: *const Fmi3ValueReference,
    nvr: usize,
) -> Status {
    // SAFETY: by this function's contract `vr` is null or holds `nvr` elements.
    match unsafe { slice(vr, nvr) } {
        Some([]) => Status::Ok,
        Some([first, ..]) => i.fail(
            function,
            &format!("no {family} variable has value reference {first}"),
        ),
        None => i.fail(function, "valueReferences[] is NULL"),
    }
}

/// FMI 3.0 fmi3GetBinary: no variable is a Binary, so only an empty request succeeds.
///
/// # Safety
/// `instance` must be a live instance; `vr` must hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetBinary(
    instance: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    _value_sizes: *mut usize,
    _values: *mut *const u8,
    _n_values: usize,
) -> Status {
    let body = |i: &mut Instance| {
        // SAFETY: by this function's contract `vr` is null or holds `nvr` elements.
        unsafe { none_of(i, "fmi3GetBinary", "Binary", vr, nvr) }
    };
    // SAFETY: `instance` is null or a live instance, as with_instance requires (it checks for
    // null): by this function's contract the importer passes what fmi3InstantiateCoSimulation
    // returned, not yet freed, one call at a time.
    unsafe { with_instance(instance, "fmi3GetBinary", MASK_GET, body) }
}

/// FMI 3.0 fmi3SetBinary: no variable is a Binary, so only an empty request succeeds.
///
/// # Safety
/// `instance` must be a live instance; `vr` must hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetBinary(
    instance: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    _value_sizes: *const usize,
    _values: *const *const u8,
    _n_values: usize,
) -> Status {
    let body = |i: &mut Instance| {
        // SAFETY: by this function's contract `vr` is null or holds `nvr` elements.
        unsafe { none_of(i, "fmi3SetBinary", "Binary", vr, nvr) }
    };
    // SAFETY: `instance` is null or a live instance, as with_instance requires (it checks for
    // null): by this function's contract the importer passes what fmi3InstantiateCoSimulation
    // returned, not yet freed, one call at a time.
    unsafe { with_instance(instance, "fmi3SetBinary", MASK_SET, body) }
}
