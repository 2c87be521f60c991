//! FMI 2.0 instance lifecycle: platform and version, instantiation, freeing, logging, the
//! experiment, initialisation, termination and reset.

use super::types::{
    Fmi2Boolean, Fmi2CallbackFunctions, Fmi2Component, Fmi2Real, Fmi2String, ANY_STATE, FMI2_CO_SIMULATION,
    FMI2_FALSE, FMI2_MODEL_EXCHANGE, MASK_ENTER_INITIALIZATION, MASK_EXIT_INITIALIZATION,
    MASK_SETUP_EXPERIMENT, MASK_TERMINATE,
};
use crate::cosimulation::{
    free_instance, instance_calls, into_handle, text, Instance, Logger, Sink, State, Version,
};
use crate::model::ModelInfo;
use std::ffi::{c_char, c_int, CString};

/// FMI 2.0 fmi2GetTypesPlatform: the types platform of the headers, "default".
#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

/// FMI 2.0 fmi2GetVersion: the FMI version of the headers, "2.0".
#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// FMI 2.0 fmi2Instantiate: creates a co-simulation instance of the model with GUID
/// `fmu_guid`, or returns null (and logs why, if it can).
///
/// # Safety
/// `functions` must be null or point to callbacks valid for the instance's lifetime; the
/// strings must be null or NUL-terminated.
#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: Fmi2String,
    fmu_type: c_int,
    fmu_guid: Fmi2String,
    fmu_resource_location: Fmi2String,
    functions: *const Fmi2CallbackFunctions,
    _visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
) -> Fmi2Component {
    into_handle(|| {
        // SAFETY: by this function's contract `functions` is null (as_ref gives None) or points
        // to the importer's fmi2CallbackFunctions, valid for this call.
        let functions = unsafe { functions.as_ref() }?;
        let callback = functions.logger?;
        // SAFETY: by this function's contract `instance_name` is null or NUL-terminated.
        let name = unsafe { text(instance_name) }.unwrap_or_default();
        let sink = Sink::Fmi2 {
            callback,
            environment: functions.component_environment,
            name: CString::new(name.replace('\0', " ")).expect("NULs were replaced"),
        };
        let logger = Logger::new(sink, logging_on != FMI2_FALSE);
        if fmu_type != FMI2_CO_SIMULATION && !name.is_empty() {
            let what = if fmu_type == FMI2_MODEL_EXCHANGE {
                "model exchange".to_string()
            } else {
                format!("fmuType {fmu_type}")
            };
            logger.error(
                "fmi2Instantiate",
                &format!("{what} is not supported: these FMUs are for co-simulation"),
            );
            return None;
        }
        Instance::create(
            Version::Fmi2,
            logger,
            &name,
            // SAFETY: by this function's contract `fmu_guid` is null or NUL-terminated.
            unsafe { text(fmu_guid) },
            ModelInfo::guid,
            // SAFETY: by this function's contract `fmu_resource_location` is null or
            // NUL-terminated.
            unsafe { text(fmu_resource_location) },
        )
    })
}

/// FMI 2.0 fmi2FreeInstance: frees the instance (null: nothing); `c` is dangling afterwards.
///
/// # Safety
/// `c` must be null or an instance from fmi2Instantiate that is not yet freed.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: Fmi2Component) {
    // SAFETY: `c` is null or a live instance, as free_instance requires (it checks for null):
    // by this function's contract the importer passes what fmi2Instantiate returned, not yet
    // freed, one call at a time (FMI 2.0 §2.1.5).
    unsafe { free_instance(c, "fmi2FreeInstance") };
}

instance_calls! { Fmi2Component;
    /// FMI 2.0 fmi2SetDebugLogging: switches logging of the given categories (none: all) on or
    /// off.
    ///
    /// # Safety
    /// `instance` must be a live instance; `categories` must hold `n_categories` strings.
    fn fmi2SetDebugLogging(logging_on: Fmi2Boolean, n_categories: usize, categories: *const Fmi2String) in ANY_STATE, |i, function| {
        // SAFETY: by this function's contract `categories` is null or holds `n_categories`
        // NUL-terminated strings.
        unsafe { i.set_debug_logging(function, logging_on != FMI2_FALSE, categories, n_categories) }
    };

    /// FMI 2.0 fmi2SetupExperiment: sets the start and (optional) stop time.
    ///
    /// # Safety
    /// `instance` must be a live instance.
    fn fmi2SetupExperiment(
        _tolerance_defined: Fmi2Boolean,
        _tolerance: Fmi2Real,
        start_time: Fmi2Real,
        stop_time_defined: Fmi2Boolean,
        stop_time: Fmi2Real,
    ) in MASK_SETUP_EXPERIMENT, |i, function| {
        i.setup(function, start_time, (stop_time_defined != FMI2_FALSE).then_some(stop_time))
    };

    /// FMI 2.0 fmi2EnterInitializationMode: enters Initialization Mode.
    ///
    /// # Safety
    /// `instance` must be a live instance.
    fn fmi2EnterInitializationMode() in MASK_ENTER_INITIALIZATION, |i, function| i.enter_initialization(function);

    /// FMI 2.0 fmi2ExitInitializationMode: builds the model from the values set and enters
    /// stepComplete.
    ///
    /// # Safety
    /// `instance` must be a live instance.
    fn fmi2ExitInitializationMode() in MASK_EXIT_INITIALIZATION, |i, function| i.exit_initialization(function, State::StepComplete);

    /// FMI 2.0 fmi2Terminate: ends the simulation run.
    ///
    /// # Safety
    /// `instance` must be a live instance.
    fn fmi2Terminate() in MASK_TERMINATE, |i, function| i.enter(function, State::Terminated);

    /// FMI 2.0 fmi2Reset: returns the instance to the state just after fmi2Instantiate.
    ///
    /// # Safety
    /// `instance` must be a live instance.
    fn fmi2Reset() in ANY_STATE, |i, function| i.reset(function);
}
