//! The FMI 2.0 co-simulation C ABI: which states allow which function, and the argument
//! conversions; everything else is [`crate::cosimulation`]. One library serves all four
//! models: `fmi2Instantiate` picks the model whose GUID it is given.

#![allow(non_snake_case)]

use crate::cosimulation::{
    free_instance, into_handle, slice, slice_mut, text, with_instance, Category, Fmi2Logger, Instance,
    Logger, Sink, State, Status, Version,
};
use crate::model::{BaseType, ModelInfo, Value};
use std::ffi::{c_char, c_int, c_uint, c_void, CString};

pub type Fmi2Component = *mut c_void;
pub type Fmi2ComponentEnvironment = *mut c_void;
pub type Fmi2FmuState = *mut c_void;
pub type Fmi2ValueReference = c_uint;
pub type Fmi2Real = f64;
pub type Fmi2Integer = c_int;
pub type Fmi2Boolean = c_int;
pub type Fmi2String = *const c_char;
pub type Fmi2Byte = c_char;
pub type Fmi2Status = Status;

pub const FMI2_TRUE: Fmi2Boolean = 1;
pub const FMI2_FALSE: Fmi2Boolean = 0;

/// `fmi2Type` (received as an int: a C caller may pass any value).
pub const FMI2_MODEL_EXCHANGE: c_int = 0;
pub const FMI2_CO_SIMULATION: c_int = 1;

/// `fmi2StatusKind`.
pub const FMI2_DO_STEP_STATUS: c_int = 0;
pub const FMI2_PENDING_STATUS: c_int = 1;
pub const FMI2_LAST_SUCCESSFUL_TIME: c_int = 2;
pub const FMI2_TERMINATED: c_int = 3;

pub type Fmi2CallbackAllocateMemory = Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>;
pub type Fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(*mut c_void)>;
pub type Fmi2StepFinished = Option<unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2Status)>;

#[repr(C)]
pub struct Fmi2CallbackFunctions {
    pub logger: Option<Fmi2Logger>,
    pub allocate_memory: Fmi2CallbackAllocateMemory,
    pub free_memory: Fmi2CallbackFreeMemory,
    pub step_finished: Fmi2StepFinished,
    pub component_environment: Fmi2ComponentEnvironment,
}

const INSTANTIATED: u32 = State::Instantiated.bit();
const INITIALIZATION_MODE: u32 = State::InitializationMode.bit();
const STEP_COMPLETE: u32 = State::StepComplete.bit();
const STEP_FAILED: u32 = State::StepFailed.bit();
const STEP_CANCELED: u32 = State::StepCanceled.bit();
const TERMINATED: u32 = State::Terminated.bit();
const ERROR: u32 = State::Error.bit();

const ANY_STATE: u32 =
    INSTANTIATED | INITIALIZATION_MODE | STEP_COMPLETE | STEP_FAILED | STEP_CANCELED | TERMINATED | ERROR;
const MASK_SETUP_EXPERIMENT: u32 = INSTANTIATED;
const MASK_ENTER_INITIALIZATION: u32 = INSTANTIATED;
const MASK_EXIT_INITIALIZATION: u32 = INITIALIZATION_MODE;
const MASK_TERMINATE: u32 = STEP_COMPLETE | STEP_FAILED;
const MASK_GET: u32 = INITIALIZATION_MODE | STEP_COMPLETE | STEP_FAILED | STEP_CANCELED | TERMINATED | ERROR;
const MASK_SET: u32 = INSTANTIATED | INITIALIZATION_MODE | STEP_COMPLETE;
const MASK_SET_INPUT_DERIVATIVES: u32 = INSTANTIATED | INITIALIZATION_MODE | STEP_COMPLETE;
const MASK_GET_OUTPUT_DERIVATIVES: u32 = STEP_COMPLETE | STEP_FAILED | STEP_CANCELED | TERMINATED | ERROR;
const MASK_DO_STEP: u32 = STEP_COMPLETE;
const MASK_STATUS: u32 = STEP_COMPLETE | STEP_FAILED | TERMINATED | ERROR;
/// No step runs asynchronously, so the step-in-progress state never occurs.
const MASK_CANCEL_STEP: u32 = 0;

/// The table index of the `base` variable with FMI 2.0 value reference `vr`.
fn find(base: BaseType) -> impl Fn(&ModelInfo, u32) -> Result<usize, String> {
    move |info, vr| {
        info.variable(base, vr)
            .ok_or_else(|| format!("no {base:?} variable has value reference {vr}"))
    }
}

#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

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
        let functions = functions.as_ref()?;
        let callback = functions.logger?;
        let name = text(instance_name).unwrap_or_default();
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
            text(fmu_guid),
            ModelInfo::guid,
            text(fmu_resource_location),
        )
    })
}

/// # Safety
/// `c` must be null or an instance from fmi2Instantiate that is not yet freed.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: Fmi2Component) {
    free_instance(c, "fmi2FreeInstance");
}

/// # Safety
/// `c` must be a live instance; `categories` must hold `n_categories` strings.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: Fmi2Component,
    logging_on: Fmi2Boolean,
    n_categories: usize,
    categories: *const Fmi2String,
) -> Fmi2Status {
    const F: &str = "fmi2SetDebugLogging";
    with_instance(c, F, ANY_STATE, |instance| {
        match slice(categories, n_categories) {
            Some(names) => instance.set_debug_logging(F, logging_on != FMI2_FALSE, names),
            None => instance.fail(F, "categories[] is NULL"),
        }
    })
}

/// # Safety
/// `c` must be a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: Fmi2Component,
    _tolerance_defined: Fmi2Boolean,
    _tolerance: Fmi2Real,
    start_time: Fmi2Real,
    stop_time_defined: Fmi2Boolean,
    stop_time: Fmi2Real,
) -> Fmi2Status {
    const F: &str = "fmi2SetupExperiment";
    with_instance(c, F, MASK_SETUP_EXPERIMENT, |instance| {
        instance.setup(
            F,
            start_time,
            (stop_time_defined != FMI2_FALSE).then_some(stop_time),
        )
    })
}

/// # Safety
/// `c` must be a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: Fmi2Component) -> Fmi2Status {
    const F: &str = "fmi2EnterInitializationMode";
    with_instance(c, F, MASK_ENTER_INITIALIZATION, |instance| {
        instance.enter_initialization(F)
    })
}

/// # Safety
/// `c` must be a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: Fmi2Component) -> Fmi2Status {
    const F: &str = "fmi2ExitInitializationMode";
    with_instance(c, F, MASK_EXIT_INITIALIZATION, |instance| {
        instance.exit_initialization(F, State::StepComplete)
    })
}

/// # Safety
/// `c` must be a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: Fmi2Component) -> Fmi2Status {
    const F: &str = "fmi2Terminate";
    with_instance(c, F, MASK_TERMINATE, |instance| {
        instance.enter(F, State::Terminated)
    })
}

/// # Safety
/// `c` must be a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: Fmi2Component) -> Fmi2Status {
    with_instance(c, "fmi2Reset", ANY_STATE, |instance| instance.reset("fmi2Reset"))
}

macro_rules! getter {
    ($name:ident, $c_type:ty, $base:expr, $convert:expr) => {
        /// # Safety
        /// `c` must be a live instance; `vr` and `value` must hold `nvr` elements.
        #[no_mangle]
        pub unsafe extern "C" fn $name(
            c: Fmi2Component,
            vr: *const Fmi2ValueReference,
            nvr: usize,
            value: *mut $c_type,
        ) -> Fmi2Status {
            const F: &str = stringify!($name);
            with_instance(c, F, MASK_GET, |instance| {
                let (Some(vrs), Some(out)) = (slice(vr, nvr), slice_mut(value, nvr)) else {
                    return instance.fail(F, "vr[] or value[] is NULL");
                };
                match instance.lookup(F, vrs, find($base)) {
                    Ok(indices) => instance.get(F, &indices, out, $convert),
                    Err(status) => status,
                }
            })
        }
    };
}

getter!(fmi2GetReal, Fmi2Real, BaseType::Real, |v| match v {
    Value::Real(x) => x,
    _ => f64::NAN,
});
getter!(fmi2GetInteger, Fmi2Integer, BaseType::Integer, |v| match v {
    Value::Integer(i) => i,
    _ => 0,
});
getter!(fmi2GetBoolean, Fmi2Boolean, BaseType::Boolean, |v| match v {
    Value::Boolean(b) => Fmi2Boolean::from(b),
    _ => FMI2_FALSE,
});

macro_rules! setter {
    ($name:ident, $c_type:ty, $base:expr, $convert:expr) => {
        /// # Safety
        /// `c` must be a live instance; `vr` and `value` must hold `nvr` elements.
        #[no_mangle]
        pub unsafe extern "C" fn $name(
            c: Fmi2Component,
            vr: *const Fmi2ValueReference,
            nvr: usize,
            value: *const $c_type,
        ) -> Fmi2Status {
            const F: &str = stringify!($name);
            with_instance(c, F, MASK_SET, |instance| {
                let (Some(vrs), Some(values)) = (slice(vr, nvr), slice(value, nvr)) else {
                    return instance.fail(F, "vr[] or value[] is NULL");
                };
                match instance.lookup(F, vrs, find($base)) {
                    Ok(indices) => instance.set(F, &indices, values.iter().map(|&x| $convert(x)).collect()),
                    Err(status) => status,
                }
            })
        }
    };
}

setter!(fmi2SetReal, Fmi2Real, BaseType::Real, Value::Real);
setter!(fmi2SetInteger, Fmi2Integer, BaseType::Integer, Value::Integer);
setter!(
    fmi2SetBoolean,
    Fmi2Boolean,
    BaseType::Boolean,
    |b: Fmi2Boolean| Value::Boolean(b != FMI2_FALSE)
);

/// # Safety
/// `c` must be a live instance; `vr` and `value` must hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    _value: *mut Fmi2String,
) -> Fmi2Status {
    with_instance(c, "fmi2GetString", MASK_GET, |instance| {
        no_strings(instance, "fmi2GetString", vr, nvr)
    })
}

/// # Safety
/// `c` must be a live instance; `vr` and `value` must hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    _value: *const Fmi2String,
) -> Fmi2Status {
    with_instance(c, "fmi2SetString", MASK_SET, |instance| {
        no_strings(instance, "fmi2SetString", vr, nvr)
    })
}

unsafe fn no_strings(
    instance: &Instance,
    function: &str,
    vr: *const Fmi2ValueReference,
    nvr: usize,
) -> Fmi2Status {
    match slice(vr, nvr) {
        Some([]) => Fmi2Status::Ok,
        Some([first, ..]) => instance.fail(
            function,
            &format!("no String variable has value reference {first}"),
        ),
        None => instance.fail(function, "vr[] is NULL"),
    }
}

/// # Safety
/// `c` must be a live instance; `state` must point to NULL or to a state of this library.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    const F: &str = "fmi2GetFMUstate";
    with_instance(c, F, ANY_STATE, |instance| instance.get_fmu_state(F, state))
}

/// # Safety
/// `c` must be a live instance; `state` must be a state of this library.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status {
    const F: &str = "fmi2SetFMUstate";
    with_instance(c, F, ANY_STATE, |instance| instance.set_fmu_state(F, state))
}

/// # Safety
/// `c` must be a live instance; `state` must point to NULL or to a state of this library.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    const F: &str = "fmi2FreeFMUstate";
    with_instance(c, F, ANY_STATE, |instance| instance.free_fmu_state(F, state))
}

/// # Safety
/// `c` must be a live instance; `state` a state of this library; `size` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: Fmi2Component,
    state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    const F: &str = "fmi2SerializedFMUstateSize";
    with_instance(c, F, ANY_STATE, |instance| {
        instance.serialized_size(F, state, size)
    })
}

/// # Safety
/// `c` must be a live instance; `state` a state of this library; `bytes` must hold `size` bytes.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: Fmi2Component,
    state: Fmi2FmuState,
    bytes: *mut Fmi2Byte,
    size: usize,
) -> Fmi2Status {
    const F: &str = "fmi2SerializeFMUstate";
    with_instance(c, F, ANY_STATE, |instance| {
        instance.serialize_state(F, state, bytes as *mut u8, size)
    })
}

/// # Safety
/// `c` must be a live instance; `bytes` must hold `size` bytes; `state` must point to NULL or
/// to a state of this library.
#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: Fmi2Component,
    bytes: *const Fmi2Byte,
    size: usize,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    const F: &str = "fmi2DeSerializeFMUstate";
    with_instance(c, F, ANY_STATE, |instance| {
        instance.deserialize_state(F, bytes as *const u8, size, state)
    })
}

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
    with_instance(c, F, MASK_GET, |instance| {
        instance.fail(F, "not provided (providesDirectionalDerivative=\"false\")")
    })
}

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
    with_instance(c, F, MASK_SET_INPUT_DERIVATIVES, |instance| {
        instance.fail(
            F,
            "inputs are held over the step (canInterpolateInputs=\"false\")",
        )
    })
}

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
    with_instance(c, F, MASK_GET_OUTPUT_DERIVATIVES, |instance| {
        instance.fail(
            F,
            "output derivatives are not provided (MaxOutputDerivativeOrder=\"0\")",
        )
    })
}

/// # Safety
/// `c` must be a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: Fmi2Component,
    current_communication_point: Fmi2Real,
    communication_step_size: Fmi2Real,
    _no_set_fmu_state_prior_to_current_point: Fmi2Boolean,
) -> Fmi2Status {
    const F: &str = "fmi2DoStep";
    with_instance(c, F, MASK_DO_STEP, |instance| {
        match instance.do_step(F, current_communication_point, communication_step_size) {
            Ok(None) => Fmi2Status::Ok,
            Ok(Some(reason)) => {
                instance.logger.log(
                    Fmi2Status::Discard,
                    Category::StatusWarning,
                    &format!("{F}: stopped at t = {}: {reason}", instance.machine.time),
                );
                Fmi2Status::Discard
            }
            Err(status) => status,
        }
    })
}

/// # Safety
/// `c` must be a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: Fmi2Component) -> Fmi2Status {
    with_instance(c, "fmi2CancelStep", MASK_CANCEL_STEP, |_| Fmi2Status::Error)
}

fn no_such_status(instance: &Instance, function: &str, kind: c_int) -> Fmi2Status {
    let what = match kind {
        FMI2_DO_STEP_STATUS | FMI2_PENDING_STATUS => "steps never run asynchronously (no fmi2Pending)",
        FMI2_LAST_SUCCESSFUL_TIME => "fmi2LastSuccessfulTime is a Real status",
        FMI2_TERMINATED => "fmi2Terminated is a Boolean status",
        _ => "not an fmi2StatusKind",
    };
    instance.logger.log(
        Fmi2Status::Discard,
        Category::StatusWarning,
        &format!("{function}: status kind {kind}: {what}"),
    );
    Fmi2Status::Discard
}

/// # Safety
/// `c` must be a live instance; `value` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(c: Fmi2Component, kind: c_int, _value: *mut Fmi2Status) -> Fmi2Status {
    with_instance(c, "fmi2GetStatus", MASK_STATUS, |instance| {
        no_such_status(instance, "fmi2GetStatus", kind)
    })
}

/// # Safety
/// `c` must be a live instance; `value` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: Fmi2Component,
    kind: c_int,
    value: *mut Fmi2Real,
) -> Fmi2Status {
    const F: &str = "fmi2GetRealStatus";
    with_instance(c, F, MASK_STATUS, |instance| {
        if value.is_null() {
            return instance.fail(F, "value is NULL");
        }
        if kind != FMI2_LAST_SUCCESSFUL_TIME {
            return no_such_status(instance, F, kind);
        }
        *value = instance.machine.time;
        Fmi2Status::Ok
    })
}

/// # Safety
/// `c` must be a live instance; `value` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: Fmi2Component,
    kind: c_int,
    _value: *mut Fmi2Integer,
) -> Fmi2Status {
    with_instance(c, "fmi2GetIntegerStatus", MASK_STATUS, |instance| {
        no_such_status(instance, "fmi2GetIntegerStatus", kind)
    })
}

/// # Safety
/// `c` must be a live instance; `value` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: Fmi2Component,
    kind: c_int,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    const F: &str = "fmi2GetBooleanStatus";
    with_instance(c, F, MASK_STATUS, |instance| {
        if value.is_null() {
            return instance.fail(F, "value is NULL");
        }
        if kind != FMI2_TERMINATED {
            return no_such_status(instance, F, kind);
        }
        *value = Fmi2Boolean::from(instance.machine.stopped_by_model);
        Fmi2Status::Ok
    })
}

/// # Safety
/// `c` must be a live instance; `value` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: Fmi2Component,
    kind: c_int,
    _value: *mut Fmi2String,
) -> Fmi2Status {
    with_instance(c, "fmi2GetStringStatus", MASK_STATUS, |instance| {
        no_such_status(instance, "fmi2GetStringStatus", kind)
    })
}
