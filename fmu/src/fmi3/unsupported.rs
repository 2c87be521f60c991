//! What these FMI 3.0 co-simulation FMUs do not provide: derivatives, configuration mode,
//! model exchange and scheduled execution, each legal to call and answered with fmi3Error.

use super::types::{Fmi3Instance, ANY_STATE};
use crate::cosimulation::instance_calls;

const NOT_MODEL_EXCHANGE: &str = "model exchange is not supported: this is a co-simulation FMU";

/// What these co-simulation FMUs do not provide: the call is legal, the answer fmi3Error.
macro_rules! not_provided {
    ($($name:ident($($arg:ident: $ty:ty),*) => $why:expr),* $(,)?) => {
        instance_calls! { Fmi3Instance; $(
            #[doc = concat!("FMI 3.0 ", stringify!($name), ": not provided by these FMUs (fmi3Error).")]
            ///
            /// # Safety
            /// `instance` must be a live instance.
            fn $name($($arg: $ty),*) in ANY_STATE, |i, function| i.fail(function, $why);
        )* }
    };
}

not_provided!(
    fmi3GetDirectionalDerivative(
        _unknowns: *const u32, _n_unknowns: usize, _knowns: *const u32, _n_knowns: usize,
        _seed: *const f64, _n_seed: usize, _sensitivity: *mut f64, _n_sensitivity: usize
    ) => "not provided (providesDirectionalDerivatives=\"false\")",
    fmi3GetAdjointDerivative(
        _unknowns: *const u32, _n_unknowns: usize, _knowns: *const u32, _n_knowns: usize,
        _seed: *const f64, _n_seed: usize, _sensitivity: *mut f64, _n_sensitivity: usize
    ) => "not provided (providesAdjointDerivatives=\"false\")",
    fmi3GetOutputDerivatives(
        _vr: *const u32, _nvr: usize, _orders: *const i32, _values: *mut f64, _n_values: usize
    ) => "output derivatives are not provided (maxOutputDerivativeOrder=\"0\")",
    fmi3EnterConfigurationMode() => "these FMUs have no structural parameters",
    fmi3ExitConfigurationMode() => "these FMUs have no structural parameters",
    fmi3EnterContinuousTimeMode() => NOT_MODEL_EXCHANGE,
    fmi3CompletedIntegratorStep(
        _no_set_fmu_state_prior: bool, _enter_event_mode: *mut bool, _terminate_simulation: *mut bool
    ) => NOT_MODEL_EXCHANGE,
    fmi3SetTime(_time: f64) => NOT_MODEL_EXCHANGE,
    fmi3SetContinuousStates(_states: *const f64, _n: usize)
        => NOT_MODEL_EXCHANGE,
    fmi3GetContinuousStateDerivatives(_derivatives: *mut f64, _n: usize)
        => NOT_MODEL_EXCHANGE,
    fmi3GetEventIndicators(_indicators: *mut f64, _n: usize)
        => NOT_MODEL_EXCHANGE,
    fmi3GetContinuousStates(_states: *mut f64, _n: usize)
        => NOT_MODEL_EXCHANGE,
    fmi3GetNominalsOfContinuousStates(_nominals: *mut f64, _n: usize)
        => NOT_MODEL_EXCHANGE,
    fmi3GetNumberOfEventIndicators(_n: *mut usize)
        => NOT_MODEL_EXCHANGE,
    fmi3GetNumberOfContinuousStates(_n: *mut usize)
        => NOT_MODEL_EXCHANGE,
    fmi3ActivateModelPartition(_clock_reference: u32, _activation_time: f64)
        => "scheduled execution is not supported: this is a co-simulation FMU",
);
