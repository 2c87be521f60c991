//! FMI 2.0 derivatives, which these FMUs do not provide: each is answered with fmi2Error.

use super::types::{
    Fmi2Component, Fmi2Integer, Fmi2Real, Fmi2Status, Fmi2ValueReference, MASK_GET,
    MASK_GET_OUTPUT_DERIVATIVES, MASK_SET_INPUT_DERIVATIVES,
};
use crate::cosimulation::{with_instance, Instance};

/// FMI 2.0 fmi2GetDirectionalDerivative: not provided, always fmi2Error.
///
/// # Safety
/// `c` must be a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: Fmi2Component,
    _v_unknown: *const Fmi2ValueReference,
    _n_unknown: usize,
    _v_known: *const Fmi2ValueReference,
    _n_known: usize,
    _dv_known: *const Fmi2Real,
    _dv_unknown: *mut Fmi2Real,
) -> Fmi2Status {
    const F: &str = "fmi2GetDirectionalDerivative";
    let body =
        |instance: &mut Instance| instance.fail(F, "not provided (providesDirectionalDerivative=\"false\")");
    // SAFETY: `c` is null or a live instance, as with_instance requires (it checks for null):
    // by this function's contract the importer passes what fmi2Instantiate returned, not yet
    // freed, one call at a time (FMI 2.0 §2.1.5).
    unsafe { with_instance(c, F, MASK_GET, body) }
}

/// FMI 2.0 fmi2SetRealInputDerivatives: not provided (inputs are held), always fmi2Error.
///
/// # Safety
/// `c` must be a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: Fmi2Component,
    _vr: *const Fmi2ValueReference,
    _nvr: usize,
    _order: *const Fmi2Integer,
    _value: *const Fmi2Real,
) -> Fmi2Status {
    const F: &str = "fmi2SetRealInputDerivatives";
    let body = |instance: &mut Instance| {
        instance.fail(
            F,
            "inputs are held over the step (canInterpolateInputs=\"false\")",
        )
    };
    // SAFETY: `c` is null or a live instance, as with_instance requires (it checks for null):
    // by this function's contract the importer passes what fmi2Instantiate returned, not yet
    // freed, one call at a time (FMI 2.0 §2.1.5).
    unsafe { with_instance(c, F, MASK_SET_INPUT_DERIVATIVES, body) }
}

/// FMI 2.0 fmi2GetRealOutputDerivatives: not provided, always fmi2Error.
///
/// # Safety
/// `c` must be a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: Fmi2Component,
    _vr: *const Fmi2ValueReference,
    _nvr: usize,
    _order: *const Fmi2Integer,
    _value: *mut Fmi2Real,
) -> Fmi2Status {
    const F: &str = "fmi2GetRealOutputDerivatives";
    let body = |instance: &mut Instance| {
        instance.fail(
            F,
            "output derivatives are not provided (MaxOutputDerivativeOrder=\"0\")",
        )
    };
    // SAFETY: `c` is null or a live instance, as with_instance requires (it checks for null):
    // by this function's contract the importer passes what fmi2Instantiate returned, not yet
    // freed, one call at a time (FMI 2.0 §2.1.5).
    unsafe { with_instance(c, F, MASK_GET_OUTPUT_DERIVATIVES, body) }
}
