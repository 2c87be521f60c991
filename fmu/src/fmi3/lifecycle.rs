//! FMI 3.0 instance lifecycle and modes: version, logging, instantiation, freeing,
//! initialisation, Event and Step Mode, termination and reset.

use super::types::{
    Fmi3Instance, Fmi3IntermediateUpdate, Fmi3String, Fmi3ValueReference, ANY_STATE, MASK_ENTER_EVENT_MODE,
    MASK_ENTER_INITIALIZATION, MASK_ENTER_STEP_MODE, MASK_EXIT_INITIALIZATION, MASK_TERMINATE,
};
use crate::cosimulation::{
    free_instance, instance_calls, into_handle, text, Fmi3Logger, Fmi3Mode, Instance, Logger, Sink, State,
    Status, Version,
};
use crate::model::ModelInfo;
use std::ffi::{c_char, c_void};

/// FMI 3.0 fmi3GetVersion: the FMI version of the headers, "3.0".
#[no_mangle]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

instance_calls! { Fmi3Instance;
    /// FMI 3.0 fmi3SetDebugLogging: switches logging of the given categories (none: all) on or
    /// off.
    ///
    /// # Safety
    /// `instance` must be a live instance; `categories` must hold `n_categories` strings.
    fn fmi3SetDebugLogging(logging_on: bool, n_categories: usize, categories: *const Fmi3String) in ANY_STATE, |i, function| {
        // SAFETY: by this function's contract `categories` is null or holds `n_categories`
        // NUL-terminated strings.
        unsafe { i.set_debug_logging(function, logging_on, categories, n_categories) }
    };
}

/// FMI 3.0 fmi3InstantiateCoSimulation: creates a co-simulation instance of the model with
/// `instantiation_token`, or returns null (and logs why).
///
/// # Safety
/// The strings must be null or NUL-terminated; `required` must hold `n_required` references;
/// `log_message` must stay valid for the instance's lifetime.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instance_name: Fmi3String,
    instantiation_token: Fmi3String,
    resource_path: Fmi3String,
    _visible: bool,
    logging_on: bool,
    event_mode_used: bool,
    early_return_allowed: bool,
    _required_intermediate_variables: *const Fmi3ValueReference,
    n_required_intermediate_variables: usize,
    instance_environment: *mut c_void,
    log_message: Option<Fmi3Logger>,
    _intermediate_update: Fmi3IntermediateUpdate,
) -> Fmi3Instance {
    into_handle(|| {
        let logger = Logger::new(
            Sink::Fmi3 {
                callback: log_message,
                environment: instance_environment,
            },
            logging_on,
        );
        if n_required_intermediate_variables > 0 {
            logger.error(
                "fmi3InstantiateCoSimulation",
                "intermediate variables are not provided (providesIntermediateUpdate=\"false\")",
            );
            return None;
        }
        let mut instance = Instance::create(
            Version::Fmi3,
            logger,
            // SAFETY: by this function's contract `instance_name` is null or NUL-terminated.
            &unsafe { text(instance_name) }.unwrap_or_default(),
            // SAFETY: by this function's contract `instantiation_token` is null or
            // NUL-terminated.
            unsafe { text(instantiation_token) },
            ModelInfo::instantiation_token,
            // SAFETY: by this function's contract `resource_path` is null or NUL-terminated.
            unsafe { text(resource_path) },
        )?;
        instance.fmi3 = Fmi3Mode {
            event_mode_used,
            early_return_allowed,
        };
        Some(instance)
    })
}

/// Refused: these FMUs are for co-simulation.
///
/// # Safety
/// `log_message`, when given, must be callable with `environment` for the call.
unsafe fn not_co_simulation(
    function: &str,
    environment: *mut c_void,
    log_message: Option<Fmi3Logger>,
) -> Fmi3Instance {
    let logger = Logger::new(
        Sink::Fmi3 {
            callback: log_message,
            environment,
        },
        false,
    );
    logger.error(function, "not supported: these FMUs are for co-simulation");
    std::ptr::null_mut()
}

/// The instantiation functions of the other interface types: each logs why not and returns
/// null. Their arguments after the seven they share follow as the standard has them.
macro_rules! not_co_simulation {
    ($($name:ident($($arg:ident: $arg_type:ty),*)),* $(,)?) => {$(
        #[doc = concat!("FMI 3.0 ", stringify!($name), ": not supported, always null (and logs why).")]
        ///
        /// # Safety
        /// `log_message`, when given, must be callable with `instance_environment`.
        #[no_mangle]
        #[allow(clippy::too_many_arguments)]
        pub unsafe extern "C" fn $name(
            _instance_name: Fmi3String,
            _instantiation_token: Fmi3String,
            _resource_path: Fmi3String,
            _visible: bool,
            _logging_on: bool,
            instance_environment: *mut c_void,
            log_message: Option<Fmi3Logger>,
            $($arg: $arg_type),*
        ) -> Fmi3Instance {
            // SAFETY: by this function's contract `log_message`, when given, is callable with
            // `instance_environment`.
            unsafe { not_co_simulation(stringify!($name), instance_environment, log_message) }
        }
    )*};
}

not_co_simulation!(
    fmi3InstantiateModelExchange(),
    fmi3InstantiateScheduledExecution(
        _clock_update: Option<unsafe extern "C" fn(*mut c_void)>,
        _lock_preemption: Option<unsafe extern "C" fn()>,
        _unlock_preemption: Option<unsafe extern "C" fn()>
    ),
);

/// FMI 3.0 fmi3FreeInstance: frees the instance (null: nothing); `instance` is dangling
/// afterwards.
///
/// # Safety
/// `instance` must be null or an instance from fmi3InstantiateCoSimulation not yet freed.
#[no_mangle]
pub unsafe extern "C" fn fmi3FreeInstance(instance: Fmi3Instance) {
    // SAFETY: `instance` is null or a live instance, as free_instance requires (it checks for
    // null): by this function's contract the importer passes what fmi3InstantiateCoSimulation
    // returned, not yet freed, one call at a time.
    unsafe { free_instance(instance, "fmi3FreeInstance") };
}

instance_calls! { Fmi3Instance;
    /// FMI 3.0 fmi3EnterInitializationMode: sets the start and (optional) stop time and enters
    /// Initialization Mode.
    ///
    /// # Safety
    /// `instance` must be a live instance.
    fn fmi3EnterInitializationMode(
        _tolerance_defined: bool,
        _tolerance: f64,
        start_time: f64,
        stop_time_defined: bool,
        stop_time: f64,
    ) in MASK_ENTER_INITIALIZATION, |i, function| {
        match i.setup(function, start_time, stop_time_defined.then_some(stop_time)) {
            Status::Ok => i.enter_initialization(function),
            status => status,
        }
    };

    /// FMI 3.0 fmi3ExitInitializationMode: builds the model from the values set and enters
    /// Event Mode (with event mode) or Step Mode.
    ///
    /// # Safety
    /// `instance` must be a live instance.
    fn fmi3ExitInitializationMode() in MASK_EXIT_INITIALIZATION, |i, function| exit_initialization(i, function);

    /// FMI 3.0 fmi3EnterEventMode: enters Event Mode from Step Mode (only with event mode).
    ///
    /// # Safety
    /// `instance` must be a live instance.
    fn fmi3EnterEventMode() in MASK_ENTER_EVENT_MODE, |i, function| {
        if !i.fmi3.event_mode_used {
            return i.fail(function, "the instance was created with eventModeUsed = false");
        }
        i.enter(function, State::EventMode)
    };

    /// FMI 3.0 fmi3EnterStepMode: enters Step Mode from Event Mode.
    ///
    /// # Safety
    /// `instance` must be a live instance.
    fn fmi3EnterStepMode() in MASK_ENTER_STEP_MODE, |i, function| i.enter(function, State::StepComplete);

    /// FMI 3.0 fmi3Terminate: ends the simulation run.
    ///
    /// # Safety
    /// `instance` must be a live instance.
    fn fmi3Terminate() in MASK_TERMINATE, |i, function| i.enter(function, State::Terminated);

    /// FMI 3.0 fmi3Reset: returns the instance to the state just after instantiation.
    ///
    /// # Safety
    /// `instance` must be a live instance.
    fn fmi3Reset() in ANY_STATE, |i, function| i.reset(function);
}

/// Builds the model and enters Event Mode (with event mode, the clock then in use) or Step
/// Mode.
fn exit_initialization(i: &mut Instance, function: &str) -> Status {
    let next = if i.fmi3.event_mode_used {
        State::EventMode
    } else {
        State::StepComplete
    };
    let status = i.exit_initialization(function, next);
    if status == Status::Ok && i.fmi3.event_mode_used && i.info.clock.is_some() {
        i.use_clock();
    }
    status
}
