//! The FMI 3.0 co-simulation C ABI: which states allow which function, and the argument
//! conversions; everything else is [`crate::cosimulation`], shared with FMI 2.0. Every
//! `fmi3*` function of the standard is exported; those of model exchange, scheduled execution,
//! configuration mode and derivatives, which these FMUs do not offer, say so and return
//! fmi3Error.
//!
//! `EscController` has a periodic input clock (`tick`, interval 1/`control.rate_hz`, fixed
//! at initialisation and reported by fmi3GetIntervalDecimal). With event mode the importer
//! activates it in Event Mode (fmi3SetClock) and fmi3UpdateDiscreteStates runs the tick: J is
//! sampled and the clocked outputs v, omega, h update, then hold over the steps until the next
//! tick. Without event mode the controller samples at each communication point, as in FMI 2.0.
//!
//! Types: Real variables are Float64, Integer ones Int32, enumerations Enumeration (read and
//! written with fmi3GetInt64/fmi3SetInt64), Boolean ones Boolean. Value references are the
//! FMI 2.0 ones (unique over all types in every table). A model that ends the run inside a step
//! (divergence, target reached) returns early with `terminateSimulation` when the importer
//! allows early return, and fmi3Discard with `terminateSimulation` when it does not.

#![allow(non_snake_case)]

use crate::cosimulation::{
    free_instance, into_handle, slice, slice_mut, text, with_instance, Category, Fmi3Logger, Fmi3Mode,
    Instance, Logger, Sink, State, Status, Version,
};
use crate::model::{Causality, ClockInfo, Kind, ModelInfo, Value};
use std::ffi::{c_char, c_int, c_void};

pub type Fmi3Instance = *mut c_void;
pub type Fmi3FmuState = *mut c_void;
pub type Fmi3ValueReference = u32;
pub type Fmi3String = *const c_char;
pub type Fmi3IntermediateUpdate =
    Option<unsafe extern "C" fn(*mut c_void, f64, bool, bool, bool, bool, *mut bool, *mut f64)>;

/// `fmi3DependencyKind` fmi3Dependent.
const FMI3_DEPENDENT: c_int = 5;
/// `fmi3IntervalQualifier`.
const FMI3_INTERVAL_UNCHANGED: c_int = 1;
const FMI3_INTERVAL_CHANGED: c_int = 2;

const INSTANTIATED: u32 = State::Instantiated.bit();
const INITIALIZATION_MODE: u32 = State::InitializationMode.bit();
const EVENT_MODE: u32 = State::EventMode.bit();
const STEP_MODE: u32 = State::StepComplete.bit();
const STEP_FAILED: u32 = State::StepFailed.bit();
const TERMINATED: u32 = State::Terminated.bit();
const ERROR: u32 = State::Error.bit();

const ANY_STATE: u32 =
    INSTANTIATED | INITIALIZATION_MODE | EVENT_MODE | STEP_MODE | STEP_FAILED | TERMINATED | ERROR;
const MASK_ENTER_INITIALIZATION: u32 = INSTANTIATED;
const MASK_EXIT_INITIALIZATION: u32 = INITIALIZATION_MODE;
const MASK_ENTER_EVENT_MODE: u32 = STEP_MODE;
const MASK_ENTER_STEP_MODE: u32 = EVENT_MODE;
const MASK_UPDATE_DISCRETE_STATES: u32 = EVENT_MODE;
const MASK_TERMINATE: u32 = EVENT_MODE | STEP_MODE | STEP_FAILED;
const MASK_GET: u32 = INITIALIZATION_MODE | EVENT_MODE | STEP_MODE | STEP_FAILED | TERMINATED | ERROR;
const MASK_SET: u32 = INSTANTIATED | INITIALIZATION_MODE | EVENT_MODE | STEP_MODE;
const MASK_DO_STEP: u32 = STEP_MODE;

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

#[no_mangle]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

/// # Safety
/// `instance` must be a live instance; `categories` must hold `n_categories` strings.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    instance: Fmi3Instance,
    logging_on: bool,
    n_categories: usize,
    categories: *const Fmi3String,
) -> Status {
    const F: &str = "fmi3SetDebugLogging";
    with_instance(instance, F, ANY_STATE, |i| {
        match slice(categories, n_categories) {
            Some(names) => i.set_debug_logging(F, logging_on, names),
            None => i.fail(F, "categories[] is NULL"),
        }
    })
}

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
            &text(instance_name).unwrap_or_default(),
            text(instantiation_token),
            ModelInfo::instantiation_token,
            text(resource_path),
        )?;
        instance.fmi3 = Fmi3Mode {
            event_mode_used,
            early_return_allowed,
        };
        Some(instance)
    })
}

/// Refused: these FMUs are for co-simulation.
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

/// # Safety
/// `log_message`, when given, must be callable with `instance_environment`.
#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    _instance_name: Fmi3String,
    _instantiation_token: Fmi3String,
    _resource_path: Fmi3String,
    _visible: bool,
    _logging_on: bool,
    instance_environment: *mut c_void,
    log_message: Option<Fmi3Logger>,
) -> Fmi3Instance {
    not_co_simulation("fmi3InstantiateModelExchange", instance_environment, log_message)
}

/// # Safety
/// `log_message`, when given, must be callable with `instance_environment`.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    _instance_name: Fmi3String,
    _instantiation_token: Fmi3String,
    _resource_path: Fmi3String,
    _visible: bool,
    _logging_on: bool,
    instance_environment: *mut c_void,
    log_message: Option<Fmi3Logger>,
    _clock_update: Option<unsafe extern "C" fn(*mut c_void)>,
    _lock_preemption: Option<unsafe extern "C" fn()>,
    _unlock_preemption: Option<unsafe extern "C" fn()>,
) -> Fmi3Instance {
    not_co_simulation(
        "fmi3InstantiateScheduledExecution",
        instance_environment,
        log_message,
    )
}

/// # Safety
/// `instance` must be null or an instance from fmi3InstantiateCoSimulation not yet freed.
#[no_mangle]
pub unsafe extern "C" fn fmi3FreeInstance(instance: Fmi3Instance) {
    free_instance(instance, "fmi3FreeInstance");
}

/// # Safety
/// `instance` must be a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    instance: Fmi3Instance,
    _tolerance_defined: bool,
    _tolerance: f64,
    start_time: f64,
    stop_time_defined: bool,
    stop_time: f64,
) -> Status {
    const F: &str = "fmi3EnterInitializationMode";
    with_instance(instance, F, MASK_ENTER_INITIALIZATION, |i| {
        match i.setup(F, start_time, stop_time_defined.then_some(stop_time)) {
            Status::Ok => i.enter_initialization(F),
            status => status,
        }
    })
}

/// # Safety
/// `instance` must be a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: Fmi3Instance) -> Status {
    const F: &str = "fmi3ExitInitializationMode";
    with_instance(instance, F, MASK_EXIT_INITIALIZATION, |i| {
        let next = if i.fmi3.event_mode_used {
            State::EventMode
        } else {
            State::StepComplete
        };
        let status = i.exit_initialization(F, next);
        if status == Status::Ok && i.fmi3.event_mode_used && i.info.clock.is_some() {
            i.use_clock();
        }
        status
    })
}

/// # Safety
/// `instance` must be a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi3EnterEventMode(instance: Fmi3Instance) -> Status {
    const F: &str = "fmi3EnterEventMode";
    with_instance(instance, F, MASK_ENTER_EVENT_MODE, |i| {
        if !i.fmi3.event_mode_used {
            return i.fail(F, "the instance was created with eventModeUsed = false");
        }
        i.enter(F, State::EventMode)
    })
}

/// # Safety
/// `instance` must be a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi3EnterStepMode(instance: Fmi3Instance) -> Status {
    const F: &str = "fmi3EnterStepMode";
    with_instance(instance, F, MASK_ENTER_STEP_MODE, |i| {
        i.enter(F, State::StepComplete)
    })
}

/// # Safety
/// `instance` must be a live instance; every pointer must be writable.
#[no_mangle]
pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
    instance: Fmi3Instance,
    discrete_states_need_update: *mut bool,
    terminate_simulation: *mut bool,
    nominals_of_continuous_states_changed: *mut bool,
    values_of_continuous_states_changed: *mut bool,
    next_event_time_defined: *mut bool,
    next_event_time: *mut f64,
) -> Status {
    const F: &str = "fmi3UpdateDiscreteStates";
    with_instance(instance, F, MASK_UPDATE_DISCRETE_STATES, |i| {
        let flags = [
            discrete_states_need_update,
            terminate_simulation,
            nominals_of_continuous_states_changed,
            values_of_continuous_states_changed,
            next_event_time_defined,
        ];
        if flags.iter().any(|p| p.is_null()) || next_event_time.is_null() {
            return i.fail(F, "an output argument is NULL");
        }
        if i.tick(F) != Status::Ok {
            return Status::Error;
        }
        // A tick updates everything at once and there are no time events: the discrete states
        // never need another iteration.
        for p in flags {
            *p = false;
        }
        *terminate_simulation = i.machine.stopped_by_model;
        *next_event_time = 0.0;
        Status::Ok
    })
}

/// # Safety
/// `instance` must be a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(instance: Fmi3Instance) -> Status {
    with_instance(instance, "fmi3EvaluateDiscreteStates", EVENT_MODE, |_| Status::Ok)
}

/// # Safety
/// `instance` must be a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi3Terminate(instance: Fmi3Instance) -> Status {
    const F: &str = "fmi3Terminate";
    with_instance(instance, F, MASK_TERMINATE, |i| i.enter(F, State::Terminated))
}

/// # Safety
/// `instance` must be a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi3Reset(instance: Fmi3Instance) -> Status {
    with_instance(instance, "fmi3Reset", ANY_STATE, |i| i.reset("fmi3Reset"))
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
unsafe fn get_values<T>(
    instance: Fmi3Instance,
    function: &'static str,
    wanted: &'static str,
    vrs: (*const Fmi3ValueReference, usize),
    out: (*mut T, usize),
    convert: impl Fn(Value) -> T,
) -> Status {
    with_instance(instance, function, MASK_GET, |i| {
        let (Some(vrs), Some(out)) = (slice(vrs.0, vrs.1), slice_mut(out.0, out.1)) else {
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
    })
}

/// Writes `values` to `vrs` of family `wanted`; `convert` refuses a value out of range.
unsafe fn set_values<T: Copy + std::fmt::Display>(
    instance: Fmi3Instance,
    function: &'static str,
    wanted: &'static str,
    vrs: (*const Fmi3ValueReference, usize),
    values: (*const T, usize),
    convert: impl Fn(T) -> Option<Value>,
) -> Status {
    with_instance(instance, function, MASK_SET, |i| {
        let (Some(vrs), Some(values)) = (slice(vrs.0, vrs.1), slice(values.0, values.1)) else {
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
    })
}

macro_rules! typed_access {
    ($get:ident, $set:ident, $c_type:ty, $family:literal, $to_c:expr, $from_c:expr) => {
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
            get_values(
                instance,
                stringify!($get),
                $family,
                (vr, nvr),
                (values, n_values),
                $to_c,
            )
        }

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
            set_values(
                instance,
                stringify!($set),
                $family,
                (vr, nvr),
                (values, n_values),
                $from_c,
            )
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
            with_instance(instance, stringify!($get), MASK_GET, |i| {
                none_of(i, stringify!($get), $family, vr, nvr)
            })
        }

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
            with_instance(instance, stringify!($set), MASK_SET, |i| {
                none_of(i, stringify!($set), $family, vr, nvr)
            })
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

unsafe fn none_of(
    i: &Instance,
    function: &str,
    family: &str,
    vr: *const Fmi3ValueReference,
    nvr: usize,
) -> Status {
    match slice(vr, nvr) {
        Some([]) => Status::Ok,
        Some([first, ..]) => i.fail(
            function,
            &format!("no {family} variable has value reference {first}"),
        ),
        None => i.fail(function, "valueReferences[] is NULL"),
    }
}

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
    with_instance(instance, "fmi3GetBinary", MASK_GET, |i| {
        none_of(i, "fmi3GetBinary", "Binary", vr, nvr)
    })
}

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
    with_instance(instance, "fmi3SetBinary", MASK_SET, |i| {
        none_of(i, "fmi3SetBinary", "Binary", vr, nvr)
    })
}

/// The input clock with value reference `vr`, or why there is none.
fn clock_of(i: &Instance, vr: Fmi3ValueReference) -> Result<&ClockInfo, String> {
    i.info
        .clock
        .as_ref()
        .filter(|c| c.value_reference == vr)
        .ok_or_else(|| format!("no Clock variable has value reference {vr}"))
}

/// Runs `body` for each clock of `vrs` (with its position), after checking them all.
unsafe fn for_clocks(
    i: &mut Instance,
    function: &str,
    vrs: (*const Fmi3ValueReference, usize),
    mut body: impl FnMut(&mut Instance, usize),
) -> Status {
    let Some(vrs) = slice(vrs.0, vrs.1) else {
        return i.fail(function, "valueReferences[] is NULL");
    };
    if let Some(why) = vrs.iter().find_map(|&vr| clock_of(i, vr).err()) {
        return i.fail(function, &why);
    }
    for k in 0..vrs.len() {
        body(i, k);
    }
    Status::Ok
}

/// # Safety
/// `instance` must be a live instance; `vr` and `values` must hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetClock(
    instance: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *mut bool,
) -> Status {
    const F: &str = "fmi3GetClock";
    with_instance(instance, F, MASK_GET, |i| {
        let Some(out) = slice_mut(values, nvr) else {
            return i.fail(F, "values[] is NULL");
        };
        for_clocks(i, F, (vr, nvr), |i, k| out[k] = i.machine.clock_active)
    })
}

/// Activates (or not) the input clock for this Event Mode; fmi3UpdateDiscreteStates ticks it.
///
/// # Safety
/// `instance` must be a live instance; `vr` and `values` must hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetClock(
    instance: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *const bool,
) -> Status {
    const F: &str = "fmi3SetClock";
    with_instance(instance, F, EVENT_MODE, |i| {
        let Some(active) = slice(values, nvr) else {
            return i.fail(F, "values[] is NULL");
        };
        if !i.fmi3.event_mode_used {
            return i.fail(
                F,
                "the clock ticks only in Event Mode: instantiate with eventModeUsed = true",
            );
        }
        for_clocks(i, F, (vr, nvr), |i, k| i.machine.clock_active = active[k])
    })
}

/// The clock's interval, 1/`rate`: fmi3IntervalChanged the first time after initialisation,
/// fmi3IntervalUnchanged after.
///
/// # Safety
/// `instance` must be a live instance; `vr`, `intervals` and `qualifiers` must hold `nvr`
/// elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetIntervalDecimal(
    instance: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    intervals: *mut f64,
    qualifiers: *mut c_int,
) -> Status {
    const F: &str = "fmi3GetIntervalDecimal";
    with_instance(instance, F, MASK_GET, |i| {
        let (Some(intervals), Some(qualifiers)) = (slice_mut(intervals, nvr), slice_mut(qualifiers, nvr))
        else {
            return i.fail(F, "intervals[] or qualifiers[] is NULL");
        };
        let reported = std::mem::replace(&mut i.machine.interval_reported, true);
        for_clocks(i, F, (vr, nvr), |i, k| {
            let rate = i
                .info
                .clock
                .as_ref()
                .and_then(|c| i.real(c.rate))
                .unwrap_or(f64::NAN);
            intervals[k] = 1.0 / rate;
            qualifiers[k] = if reported {
                FMI3_INTERVAL_UNCHANGED
            } else {
                FMI3_INTERVAL_CHANGED
            };
        })
    })
}

/// # Safety
/// `instance` must be a live instance; `vr` and `shifts` must hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetShiftDecimal(
    instance: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    shifts: *mut f64,
) -> Status {
    const F: &str = "fmi3GetShiftDecimal";
    with_instance(instance, F, MASK_GET, |i| {
        let Some(shifts) = slice_mut(shifts, nvr) else {
            return i.fail(F, "shifts[] is NULL");
        };
        // The first tick is at the start time.
        for_clocks(i, F, (vr, nvr), |_, k| shifts[k] = 0.0)
    })
}

/// What the clock does not offer: each names a clock and is refused with why.
macro_rules! clock_refuses {
    ($($name:ident($($arg:ident: $ty:ty),*) => $why:literal),* $(,)?) => {$(
        /// # Safety
        /// `instance` must be a live instance; `vr` must hold `nvr` elements.
        #[no_mangle]
        pub unsafe extern "C" fn $name(
            instance: Fmi3Instance,
            vr: *const Fmi3ValueReference,
            nvr: usize,
            $($arg: $ty),*
        ) -> Status {
            $(let _ = $arg;)*
            const F: &str = stringify!($name);
            with_instance(instance, F, ANY_STATE, |i| match for_clocks(i, F, (vr, nvr), |_, _| {}) {
                Status::Ok if nvr > 0 => i.fail(F, $why),
                status => status,
            })
        }
    )*};
}

clock_refuses!(
    fmi3GetIntervalFraction(_counters: *mut u64, _resolutions: *mut u64, _qualifiers: *mut c_int)
        => "the clock gives its interval as a decimal (supportsFraction=\"false\")",
    fmi3GetShiftFraction(_counters: *mut u64, _resolutions: *mut u64)
        => "the clock gives its shift as a decimal (supportsFraction=\"false\")",
    fmi3SetIntervalDecimal(_intervals: *const f64)
        => "the interval is 1/control.rate_hz, fixed at initialisation (intervalVariability=\"fixed\")",
    fmi3SetIntervalFraction(_counters: *const u64, _resolutions: *const u64)
        => "the interval is 1/control.rate_hz, fixed at initialisation (intervalVariability=\"fixed\")",
    fmi3SetShiftDecimal(_shifts: *const f64)
        => "the clock has no shift to set",
    fmi3SetShiftFraction(_counters: *const u64, _resolutions: *const u64)
        => "the clock has no shift to set",
);

/// The inputs output `vr` depends on at the same instant, or why there are none to ask for.
fn dependencies(i: &Instance, vr: Fmi3ValueReference) -> Result<Vec<u32>, String> {
    let info = &i.info;
    if let Some(elements) = info.array_elements(vr) {
        let mut inputs = Vec::new();
        for e in elements {
            for d in dependencies(i, info.variables[e].value_reference)? {
                if !inputs.contains(&d) {
                    inputs.push(d);
                }
            }
        }
        return Ok(inputs);
    }
    let index = info
        .variable_of(vr)
        .ok_or_else(|| format!("no variable has value reference {vr}"))?;
    let v = &info.variables[index];
    if v.causality != Causality::Output {
        return Err(format!(
            "`{}` is not an output: only outputs have dependencies",
            v.name
        ));
    }
    let mut inputs: Vec<u32> = v
        .depends_on
        .iter()
        .filter_map(|n| info.variables.iter().find(|d| d.name == *n))
        .map(|d| d.value_reference)
        .collect();
    // A clocked output also depends on its clock (as ModelStructure says).
    if let Some(clock) = info.clock.as_ref().filter(|c| c.clocked.contains(&v.name)) {
        inputs.push(clock.value_reference);
    }
    Ok(inputs)
}

/// # Safety
/// `instance` must be a live instance; `n_dependencies` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
    instance: Fmi3Instance,
    vr: Fmi3ValueReference,
    n_dependencies: *mut usize,
) -> Status {
    const F: &str = "fmi3GetNumberOfVariableDependencies";
    with_instance(instance, F, MASK_GET, |i| {
        if n_dependencies.is_null() {
            return i.fail(F, "nDependencies is NULL");
        }
        match dependencies(i, vr) {
            Ok(d) => {
                *n_dependencies = d.len();
                Status::Ok
            }
            Err(why) => i.fail(F, &why),
        }
    })
}

/// # Safety
/// `instance` must be a live instance; the arrays must hold `n_dependencies` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetVariableDependencies(
    instance: Fmi3Instance,
    dependent: Fmi3ValueReference,
    element_indices_of_dependent: *mut usize,
    independents: *mut Fmi3ValueReference,
    element_indices_of_independents: *mut usize,
    dependency_kinds: *mut c_int,
    n_dependencies: usize,
) -> Status {
    const F: &str = "fmi3GetVariableDependencies";
    with_instance(instance, F, MASK_GET, |i| {
        let deps = match dependencies(i, dependent) {
            Ok(d) => d,
            Err(why) => return i.fail(F, &why),
        };
        if deps.len() != n_dependencies {
            return i.fail(
                F,
                &format!(
                    "nDependencies = {n_dependencies}, but the output has {}",
                    deps.len()
                ),
            );
        }
        let arrays = (
            slice_mut(element_indices_of_dependent, n_dependencies),
            slice_mut(independents, n_dependencies),
            slice_mut(element_indices_of_independents, n_dependencies),
            slice_mut(dependency_kinds, n_dependencies),
        );
        let (Some(own), Some(inputs), Some(their), Some(kinds)) = arrays else {
            return i.fail(F, "an output array is NULL");
        };
        for (k, vr) in deps.into_iter().enumerate() {
            own[k] = 0;
            inputs[k] = vr;
            their[k] = 0;
            kinds[k] = FMI3_DEPENDENT;
        }
        Status::Ok
    })
}

/// # Safety
/// `instance` must be a live instance; `state` must point to NULL or to a state of this library.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetFMUState(instance: Fmi3Instance, state: *mut Fmi3FmuState) -> Status {
    const F: &str = "fmi3GetFMUState";
    with_instance(instance, F, ANY_STATE, |i| i.get_fmu_state(F, state))
}

/// # Safety
/// `instance` must be a live instance; `state` must be a state of this library.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetFMUState(instance: Fmi3Instance, state: Fmi3FmuState) -> Status {
    const F: &str = "fmi3SetFMUState";
    with_instance(instance, F, ANY_STATE, |i| i.set_fmu_state(F, state))
}

/// # Safety
/// `instance` must be a live instance; `state` must point to NULL or to a state of this library.
#[no_mangle]
pub unsafe extern "C" fn fmi3FreeFMUState(instance: Fmi3Instance, state: *mut Fmi3FmuState) -> Status {
    const F: &str = "fmi3FreeFMUState";
    with_instance(instance, F, ANY_STATE, |i| i.free_fmu_state(F, state))
}

/// # Safety
/// `instance` must be a live instance; `state` a state of this library; `size` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
    instance: Fmi3Instance,
    state: Fmi3FmuState,
    size: *mut usize,
) -> Status {
    const F: &str = "fmi3SerializedFMUStateSize";
    with_instance(instance, F, ANY_STATE, |i| i.serialized_size(F, state, size))
}

/// # Safety
/// `instance` must be a live instance; `state` a state of this library; `bytes` must hold
/// `size` bytes.
#[no_mangle]
pub unsafe extern "C" fn fmi3SerializeFMUState(
    instance: Fmi3Instance,
    state: Fmi3FmuState,
    bytes: *mut u8,
    size: usize,
) -> Status {
    const F: &str = "fmi3SerializeFMUState";
    with_instance(instance, F, ANY_STATE, |i| {
        i.serialize_state(F, state, bytes, size)
    })
}

/// # Safety
/// `instance` must be a live instance; `bytes` must hold `size` bytes; `state` must point to
/// NULL or to a state of this library.
#[no_mangle]
pub unsafe extern "C" fn fmi3DeserializeFMUState(
    instance: Fmi3Instance,
    bytes: *const u8,
    size: usize,
    state: *mut Fmi3FmuState,
) -> Status {
    const F: &str = "fmi3DeserializeFMUState";
    with_instance(instance, F, ANY_STATE, |i| {
        i.deserialize_state(F, bytes, size, state)
    })
}

/// # Safety
/// `instance` must be a live instance; every pointer must be writable.
#[no_mangle]
pub unsafe extern "C" fn fmi3DoStep(
    instance: Fmi3Instance,
    current_communication_point: f64,
    communication_step_size: f64,
    _no_set_fmu_state_prior_to_current_point: bool,
    event_handling_needed: *mut bool,
    terminate_simulation: *mut bool,
    early_return: *mut bool,
    last_successful_time: *mut f64,
) -> Status {
    const F: &str = "fmi3DoStep";
    with_instance(instance, F, MASK_DO_STEP, |i| {
        if event_handling_needed.is_null()
            || terminate_simulation.is_null()
            || early_return.is_null()
            || last_successful_time.is_null()
        {
            return i.fail(F, "an output argument is NULL");
        }
        let outcome = match i.do_step(F, current_communication_point, communication_step_size) {
            Ok(outcome) => outcome,
            Err(status) => return status,
        };
        *event_handling_needed = false;
        *last_successful_time = i.machine.time;
        let Some(reason) = outcome else {
            *terminate_simulation = false;
            *early_return = false;
            return Status::Ok;
        };
        *terminate_simulation = true;
        *early_return = i.fmi3.early_return_allowed;
        let status = if i.fmi3.early_return_allowed {
            Status::Ok
        } else {
            Status::Discard
        };
        i.logger.log(
            status,
            Category::StatusWarning,
            &format!("{F}: stopped at t = {}: {reason}", i.machine.time),
        );
        status
    })
}

const NOT_MODEL_EXCHANGE: &str = "model exchange is not supported: this is a co-simulation FMU";

/// What these co-simulation FMUs do not provide: the call is legal, the answer fmi3Error.
macro_rules! not_provided {
    ($($name:ident($($arg:ident: $ty:ty),*) => $why:expr),* $(,)?) => {$(
        /// # Safety
        /// `instance` must be a live instance.
        #[no_mangle]
        pub unsafe extern "C" fn $name(instance: Fmi3Instance, $($arg: $ty),*) -> Status {
            $(let _ = $arg;)*
            with_instance(instance, stringify!($name), ANY_STATE, |i| i.fail(stringify!($name), $why))
        }
    )*};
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
