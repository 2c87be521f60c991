//! FMI 2.0 derivatives, which these FMUs do not provide: each is answered with fmi2Error.

use super::types::{
    Fmi2Component, Fmi2Integer, Fmi2Real, Fmi2ValueReference, MASK_GET, MASK_GET_OUTPUT_DERIVATIVES,
    MASK_SET_INPUT_DERIVATIVES,
};
use crate::cosimulation::instance_calls;

instance_calls! { Fmi2Component;
    /// FMI 2.0 fmi2GetDirectionalDerivative: not provided, always fmi2Error.
    ///
    /// # Safety
    /// `instance` must be a live instance.
    fn fmi2GetDirectionalDerivative(
        _v_unknown: *const Fmi2ValueReference,
        _n_unknown: usize,
        _v_known: *const Fmi2ValueReference,
        _n_known: usize,
        _dv_known: *const Fmi2Real,
        _dv_unknown: *mut Fmi2Real,
    ) in MASK_GET, |i, function| i.fail(function, "not provided (providesDirectionalDerivative=\"false\")");

    /// FMI 2.0 fmi2SetRealInputDerivatives: not provided (inputs are held), always fmi2Error.
    ///
    /// # Safety
    /// `instance` must be a live instance.
    fn fmi2SetRealInputDerivatives(_vr: *const Fmi2ValueReference, _nvr: usize, _order: *const Fmi2Integer, _value: *const Fmi2Real) in MASK_SET_INPUT_DERIVATIVES, |i, function| {
        i.fail(function, "inputs are held over the step (canInterpolateInputs=\"false\")")
    };

    /// FMI 2.0 fmi2GetRealOutputDerivatives: not provided, always fmi2Error.
    ///
    /// # Safety
    /// `instance` must be a live instance.
    fn fmi2GetRealOutputDerivatives(_vr: *const Fmi2ValueReference, _nvr: usize, _order: *const Fmi2Integer, _value: *mut Fmi2Real) in MASK_GET_OUTPUT_DERIVATIVES, |i, function| {
        i.fail(function, "output derivatives are not provided (MaxOutputDerivativeOrder=\"0\")")
    };
}
