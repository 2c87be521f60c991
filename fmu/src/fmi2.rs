//! The FMI 2.0 co-simulation C ABI of every model: the state machine (as in the Reference FMUs),
//! argument checks, logging and the guard that keeps panics from crossing the boundary. One
//! library serves all four models: `fmi2Instantiate` picks the model whose GUID it is given.
//!
//! A call that is rejected (illegal in the current state, a bad argument, a non-finite value)
//! returns fmi2Error, logs the reason under `logStatusError` and changes no value, and, as FMI 2.0
//! §2.1.3 says, the instance is then in the Error state (a return of fmi2Fatal: the Fatal state).
//! There only the get functions for diagnosis, the FMU-state functions, fmi2SetDebugLogging,
//! fmi2Reset and fmi2FreeInstance are legal, and only fmi2Reset, fmi2SetFMUstate or
//! fmi2DeSerializeFMUstate (to a state got before the error) leave it; in the Fatal state only
//! fmi2FreeInstance is.

#![allow(non_snake_case)]

use crate::description::LOG_CATEGORIES;
use crate::model::{
    restore_state, start_values, BaseType, Causality, Kind, ModelError, ModelInfo, Running, StepEnd, Value,
    Values, Variability,
};
use std::ffi::{c_char, c_int, c_uint, c_void, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr::null_mut;

pub type Fmi2Component = *mut c_void;
pub type Fmi2ComponentEnvironment = *mut c_void;
pub type Fmi2FmuState = *mut c_void;
pub type Fmi2ValueReference = c_uint;
pub type Fmi2Real = f64;
pub type Fmi2Integer = c_int;
pub type Fmi2Boolean = c_int;
pub type Fmi2String = *const c_char;
pub type Fmi2Byte = c_char;

pub const FMI2_TRUE: Fmi2Boolean = 1;
pub const FMI2_FALSE: Fmi2Boolean = 0;

#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Fmi2Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
    Pending = 5,
}

/// `fmi2Type` (received as an int: a C caller may pass any value).
pub const FMI2_MODEL_EXCHANGE: c_int = 0;
pub const FMI2_CO_SIMULATION: c_int = 1;

/// `fmi2StatusKind`.
pub const FMI2_DO_STEP_STATUS: c_int = 0;
pub const FMI2_PENDING_STATUS: c_int = 1;
pub const FMI2_LAST_SUCCESSFUL_TIME: c_int = 2;
pub const FMI2_TERMINATED: c_int = 3;

pub type Fmi2CallbackLogger = Option<
    unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2String, Fmi2Status, Fmi2String, Fmi2String, ...),
>;
pub type Fmi2CallbackAllocateMemory = Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>;
pub type Fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(*mut c_void)>;
pub type Fmi2StepFinished = Option<unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2Status)>;

#[repr(C)]
pub struct Fmi2CallbackFunctions {
    pub logger: Fmi2CallbackLogger,
    pub allocate_memory: Fmi2CallbackAllocateMemory,
    pub free_memory: Fmi2CallbackFreeMemory,
    pub step_finished: Fmi2StepFinished,
    pub component_environment: Fmi2ComponentEnvironment,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
enum State {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
    Fatal,
}

impl State {
    fn bit(self) -> u32 {
        1 << self as u32
    }
}

const INSTANTIATED: u32 = 1 << State::Instantiated as u32;
const INITIALIZATION_MODE: u32 = 1 << State::InitializationMode as u32;
const STEP_COMPLETE: u32 = 1 << State::StepComplete as u32;
const STEP_FAILED: u32 = 1 << State::StepFailed as u32;
const STEP_CANCELED: u32 = 1 << State::StepCanceled as u32;
const TERMINATED: u32 = 1 << State::Terminated as u32;
const ERROR: u32 = 1 << State::Error as u32;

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

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Category {
    Events = 0,
    StatusWarning = 1,
    StatusError = 2,
    All = 3,
}

struct Logger {
    callback:
        unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2String, Fmi2Status, Fmi2String, Fmi2String, ...),
    environment: Fmi2ComponentEnvironment,
    name: CString,
    enabled: [bool; 4],
}

impl Logger {
    fn log(&self, status: Fmi2Status, category: Category, message: &str) {
        if !(self.enabled[category as usize] || self.enabled[Category::All as usize]) {
            return;
        }
        let text = CString::new(message.replace('\0', " ")).expect("NULs were replaced");
        // The message goes in as the argument of "%s", so a '%' in it is never a directive.
        unsafe {
            (self.callback)(
                self.environment,
                self.name.as_ptr(),
                status,
                LOG_CATEGORIES[category as usize].0.as_ptr(),
                c"%s".as_ptr(),
                text.as_ptr(),
            )
        }
    }

    fn error(&self, function: &str, message: &str) -> Fmi2Status {
        self.log(
            Fmi2Status::Error,
            Category::StatusError,
            &format!("{function}: {message}"),
        );
        Fmi2Status::Error
    }
}

/// What fmi2GetFMUstate hands out; `tag` tells our states from foreign pointers.
struct Snapshot {
    tag: u64,
    guid: String,
    machine: Machine,
    running: Option<Box<dyn Running>>,
    serialized: Option<Vec<u8>>,
}

const SNAPSHOT_TAG: u64 = 0x4553_4346_4d55_5354;

/// Everything of an instance that an FMU state saves and restores, except the running model.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
struct Machine {
    state: State,
    data: Vec<Value>,
    start_time: f64,
    stop_time: Option<f64>,
    time: f64,
    stopped_by_model: bool,
}

struct Instance {
    logger: Logger,
    info: ModelInfo,
    guid: String,
    machine: Machine,
    running: Option<Box<dyn Running>>,
    outputs_fresh: bool,
}

impl Instance {
    fn fail(&self, function: &str, message: &str) -> Fmi2Status {
        self.logger.error(function, message)
    }

    fn event(&self, message: &str) {
        self.logger.log(Fmi2Status::Ok, Category::Events, message);
    }

    fn model_time(&self) -> f64 {
        self.machine.time - self.machine.start_time
    }

    fn build(&mut self) -> Result<Box<dyn Running>, ModelError> {
        let values = Values {
            variables: &self.info.variables,
            data: &mut self.machine.data,
        };
        (self.info.build)(&values)
    }

    /// Brings the outputs up to date; before initialisation ends they come from a model built
    /// from the current values.
    fn refresh_outputs(&mut self) -> Result<(), ModelError> {
        if self.outputs_fresh {
            return Ok(());
        }
        let provisional = self.running.is_none();
        if provisional {
            self.running = Some(self.build()?);
        }
        let now = self.model_time();
        let running = self.running.as_mut().expect("built above");
        running.outputs(
            &mut Values {
                variables: &self.info.variables,
                data: &mut self.machine.data,
            },
            now,
        );
        if provisional {
            // Parameters may still change: the model is built again at fmi2ExitInitializationMode.
            self.running = None;
        }
        self.outputs_fresh = true;
        Ok(())
    }

    fn lookup(
        &self,
        function: &str,
        base: BaseType,
        vrs: &[Fmi2ValueReference],
    ) -> Result<Vec<usize>, Fmi2Status> {
        vrs.iter()
            .map(|&vr| {
                self.info.variable(base, vr).ok_or_else(|| {
                    self.fail(
                        function,
                        &format!("no {base:?} variable has value reference {vr}"),
                    )
                })
            })
            .collect()
    }

    fn get<T>(
        &mut self,
        function: &str,
        base: BaseType,
        vrs: &[Fmi2ValueReference],
        out: &mut [T],
        convert: impl Fn(Value) -> T,
    ) -> Fmi2Status {
        let indices = match self.lookup(function, base, vrs) {
            Ok(i) => i,
            Err(status) => return status,
        };
        let needs_outputs = indices.iter().any(|&i| !self.info.variables[i].settable());
        if needs_outputs {
            if let Err(reason) = self.refresh_outputs() {
                return self.fail(function, &format!("the outputs cannot be computed: {reason}"));
            }
        }
        for (slot, &i) in out.iter_mut().zip(&indices) {
            let value = match self.info.variables[i].causality {
                Causality::Independent => Value::Real(self.machine.time),
                _ => self.machine.data[i],
            };
            *slot = convert(value);
        }
        Fmi2Status::Ok
    }

    /// Checks every assignment first, so a rejected call writes nothing.
    fn set(
        &mut self,
        function: &str,
        base: BaseType,
        vrs: &[Fmi2ValueReference],
        values: Vec<Value>,
    ) -> Fmi2Status {
        let indices = match self.lookup(function, base, vrs) {
            Ok(i) => i,
            Err(status) => return status,
        };
        let state = self.machine.state;
        let mut tuned = false;
        for (&i, value) in indices.iter().zip(&values) {
            let v = &self.info.variables[i];
            let allowed = match (v.causality, v.variability) {
                (Causality::Parameter, Variability::Fixed) => {
                    matches!(state, State::Instantiated | State::InitializationMode)
                }
                (Causality::Parameter, _) | (Causality::Input, _) => true,
                _ => false,
            };
            if !allowed {
                let why = if v.settable() {
                    "a fixed parameter: it can be set only before fmi2ExitInitializationMode"
                } else {
                    "not settable (it is computed by the model)"
                };
                return self.fail(function, &format!("`{}` is {why}", v.name));
            }
            match (*value, v.kind) {
                (Value::Real(x), _) if !x.is_finite() => {
                    return self.fail(
                        function,
                        &format!("`{}` = {x}: not a finite number; nothing was set", v.name),
                    );
                }
                (Value::Integer(n), Kind::Enumeration(e)) if e.item(n).is_none() => {
                    return self.fail(
                        function,
                        &format!(
                            "`{}` = {n}: not an item of {} (1 to {})",
                            v.name,
                            e.name,
                            e.items.len()
                        ),
                    );
                }
                _ => {}
            }
            tuned |= v.causality == Causality::Parameter && state == State::StepComplete;
        }
        let before = self.machine.data.clone();
        for (&i, value) in indices.iter().zip(values) {
            self.machine.data[i] = value;
        }
        self.outputs_fresh = false;
        if tuned {
            let running = self.running.as_mut().expect("a model runs after initialisation");
            let result = running.tune(&Values {
                variables: &self.info.variables,
                data: &mut self.machine.data,
            });
            if let Err(reason) = result {
                self.machine.data = before;
                return self.fail(function, &format!("{reason}; nothing was set"));
            }
        }
        Fmi2Status::Ok
    }

    fn snapshot(&self) -> Snapshot {
        Snapshot {
            tag: SNAPSHOT_TAG,
            guid: self.guid.clone(),
            machine: self.machine.clone(),
            running: self.running.as_ref().map(|r| r.boxed_clone()),
            serialized: None,
        }
    }

    fn serialize(snapshot: &Snapshot) -> Vec<u8> {
        esc_core::snapshot::seal(&serde_json::json!({
            "guid": snapshot.guid,
            "machine": snapshot.machine,
            "running": snapshot.running.as_ref().map(|r| r.save()),
        }))
    }

    fn deserialize(&mut self, bytes: &[u8]) -> Result<Snapshot, ModelError> {
        #[derive(serde::Deserialize)]
        struct Saved {
            guid: String,
            machine: Machine,
            running: Option<Vec<u8>>,
        }
        let saved: Saved = restore_state(bytes)?;
        if saved.guid != self.guid {
            return Err(ModelError::OtherFmu {
                found: saved.guid,
                expected: self.guid.clone(),
            });
        }
        let types_match = saved.machine.data.len() == self.info.variables.len()
            && saved
                .machine
                .data
                .iter()
                .zip(&self.info.variables)
                .all(|(value, v)| value_base(*value) == v.kind.base());
        if !types_match {
            return Err(ModelError::ForeignState(
                "its values do not fit this model's variables".into(),
            ));
        }
        let mut machine = saved.machine;
        let running = match saved.running {
            None => None,
            Some(dynamic) => {
                let mut running = (self.info.build)(&Values {
                    variables: &self.info.variables,
                    data: &mut machine.data,
                })?;
                running.restore(&dynamic)?;
                Some(running)
            }
        };
        Ok(Snapshot {
            tag: SNAPSHOT_TAG,
            guid: saved.guid,
            machine,
            running,
            serialized: Some(bytes.to_vec()),
        })
    }
}

fn value_base(value: Value) -> BaseType {
    match value {
        Value::Real(_) => BaseType::Real,
        Value::Integer(_) => BaseType::Integer,
        Value::Boolean(_) => BaseType::Boolean,
    }
}

fn panic_message(panic: &(dyn std::any::Any + Send)) -> String {
    panic
        .downcast_ref::<String>()
        .cloned()
        .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
        .unwrap_or_else(|| "unknown panic".into())
}

/// Runs `body` on the instance if `function` is legal in its state, catching any panic.
unsafe fn with_instance(
    c: Fmi2Component,
    function: &str,
    mask: u32,
    body: impl FnOnce(&mut Instance) -> Fmi2Status,
) -> Fmi2Status {
    if c.is_null() {
        return Fmi2Status::Error;
    }
    let instance = &mut *(c as *mut Instance);
    let status = if instance.machine.state.bit() & mask == 0 {
        let state = instance.machine.state;
        let hint = match state {
            State::Error => "; call fmi2Reset (and set the parameters again) or fmi2SetFMUstate",
            State::Fatal => "; only fmi2FreeInstance is legal",
            _ => "",
        };
        instance.fail(
            function,
            &format!("Illegal call sequence: not allowed in state {state:?}{hint}"),
        )
    } else {
        match catch_unwind(AssertUnwindSafe(|| body(instance))) {
            Ok(status) => status,
            Err(panic) => {
                let instance = &mut *(c as *mut Instance);
                instance.fail(function, &format!("internal error: {}", panic_message(&*panic)))
            }
        }
    };
    let instance = &mut *(c as *mut Instance);
    match status {
        Fmi2Status::Error if instance.machine.state != State::Fatal => instance.machine.state = State::Error,
        Fmi2Status::Fatal => instance.machine.state = State::Fatal,
        _ => {}
    }
    status
}

/// A slice from a C array, checking the pointer when the length is not zero.
unsafe fn slice<'a, T>(pointer: *const T, len: usize) -> Option<&'a [T]> {
    if len == 0 {
        Some(&[])
    } else if pointer.is_null() {
        None
    } else {
        Some(std::slice::from_raw_parts(pointer, len))
    }
}

unsafe fn slice_mut<'a, T>(pointer: *mut T, len: usize) -> Option<&'a mut [T]> {
    if len == 0 {
        Some(&mut [])
    } else if pointer.is_null() {
        None
    } else {
        Some(std::slice::from_raw_parts_mut(pointer, len))
    }
}

unsafe fn text(s: Fmi2String) -> Option<String> {
    (!s.is_null()).then(|| CStr::from_ptr(s).to_string_lossy().into_owned())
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
    catch_unwind(AssertUnwindSafe(|| {
        instantiate(
            instance_name,
            fmu_type,
            fmu_guid,
            fmu_resource_location,
            functions,
            logging_on,
        )
    }))
    .unwrap_or(null_mut())
}

unsafe fn instantiate(
    instance_name: Fmi2String,
    fmu_type: c_int,
    fmu_guid: Fmi2String,
    fmu_resource_location: Fmi2String,
    functions: *const Fmi2CallbackFunctions,
    logging_on: Fmi2Boolean,
) -> Fmi2Component {
    let Some(functions) = functions.as_ref() else {
        return null_mut();
    };
    let Some(callback) = functions.logger else {
        return null_mut();
    };
    let name = text(instance_name).unwrap_or_default();
    let all = logging_on != FMI2_FALSE;
    let logger = Logger {
        callback,
        environment: functions.component_environment,
        name: CString::new(name.replace('\0', " ")).expect("NULs were replaced"),
        // Without logging on, rejected calls still say why (the master can switch that off).
        enabled: [all, true, true, all],
    };
    if name.is_empty() {
        logger.error("fmi2Instantiate", "the instance name is missing or empty");
        return null_mut();
    }
    if fmu_type != FMI2_CO_SIMULATION {
        let what = if fmu_type == FMI2_MODEL_EXCHANGE {
            "model exchange".to_string()
        } else {
            format!("fmuType {fmu_type}")
        };
        logger.error(
            "fmi2Instantiate",
            &format!("{what} is not supported: these FMUs are for co-simulation"),
        );
        return null_mut();
    }
    let Some(guid) = text(fmu_guid) else {
        logger.error("fmi2Instantiate", "the GUID is missing");
        return null_mut();
    };
    let Some(info) = crate::models::all().into_iter().find(|m| m.guid() == guid) else {
        logger.error(
            "fmi2Instantiate",
            &format!("GUID {guid} is not that of any model of this library (its modelDescription.xml is from another build)"),
        );
        return null_mut();
    };
    let data = start_values(&info.variables);
    let instance = Instance {
        logger,
        guid,
        machine: Machine {
            state: State::Instantiated,
            data,
            start_time: 0.0,
            stop_time: None,
            time: 0.0,
            stopped_by_model: false,
        },
        running: None,
        outputs_fresh: false,
        info,
    };
    instance.event(&format!(
        "fmi2Instantiate: {} instance `{name}` (resources at {})",
        instance.info.identifier,
        text(fmu_resource_location).unwrap_or_else(|| "(none)".into())
    ));
    Box::into_raw(Box::new(instance)) as Fmi2Component
}

/// # Safety
/// `c` must be null or an instance from fmi2Instantiate that is not yet freed.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: Fmi2Component) {
    if c.is_null() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        let instance = Box::from_raw(c as *mut Instance);
        instance.event("fmi2FreeInstance");
        drop(instance);
    }));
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
    with_instance(c, "fmi2SetDebugLogging", ANY_STATE, |instance| {
        let on = logging_on != FMI2_FALSE;
        let Some(names) = slice(categories, n_categories) else {
            return instance.fail("fmi2SetDebugLogging", "categories[] is NULL");
        };
        if names.is_empty() {
            instance.logger.enabled = [on; 4];
            return Fmi2Status::Ok;
        }
        let mut enabled = instance.logger.enabled;
        for &name in names {
            let name = text(name).unwrap_or_default();
            match LOG_CATEGORIES
                .iter()
                .position(|(n, _)| n.to_str() == Ok(name.as_str()))
            {
                Some(i) => enabled[i] = on,
                None => {
                    let known: Vec<&str> = LOG_CATEGORIES
                        .iter()
                        .filter_map(|(n, _)| n.to_str().ok())
                        .collect();
                    return instance.fail(
                        "fmi2SetDebugLogging",
                        &format!(
                            "unknown log category `{name}` (the categories are {})",
                            known.join(", ")
                        ),
                    );
                }
            }
        }
        instance.logger.enabled = enabled;
        Fmi2Status::Ok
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
    with_instance(c, "fmi2SetupExperiment", MASK_SETUP_EXPERIMENT, |instance| {
        if !start_time.is_finite() {
            return instance.fail(
                "fmi2SetupExperiment",
                &format!("startTime = {start_time} is not finite"),
            );
        }
        let stop = (stop_time_defined != FMI2_FALSE).then_some(stop_time);
        if let Some(stop) = stop {
            if !(stop.is_finite() && stop >= start_time) {
                return instance.fail(
                    "fmi2SetupExperiment",
                    &format!("stopTime = {stop} must be finite and not before startTime = {start_time}"),
                );
            }
        }
        let m = &mut instance.machine;
        m.start_time = start_time;
        m.time = start_time;
        m.stop_time = stop;
        Fmi2Status::Ok
    })
}

/// # Safety
/// `c` must be a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: Fmi2Component) -> Fmi2Status {
    with_instance(
        c,
        "fmi2EnterInitializationMode",
        MASK_ENTER_INITIALIZATION,
        |instance| {
            instance.machine.state = State::InitializationMode;
            instance.outputs_fresh = false;
            instance.event("fmi2EnterInitializationMode");
            Fmi2Status::Ok
        },
    )
}

/// # Safety
/// `c` must be a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: Fmi2Component) -> Fmi2Status {
    with_instance(
        c,
        "fmi2ExitInitializationMode",
        MASK_EXIT_INITIALIZATION,
        |instance| match instance.build() {
            Ok(running) => {
                instance.running = Some(running);
                instance.outputs_fresh = false;
                instance.machine.state = State::StepComplete;
                instance.event("fmi2ExitInitializationMode");
                Fmi2Status::Ok
            }
            Err(reason) => instance.fail(
                "fmi2ExitInitializationMode",
                &format!("the parameters do not make a model: {reason}"),
            ),
        },
    )
}

/// # Safety
/// `c` must be a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: Fmi2Component) -> Fmi2Status {
    with_instance(c, "fmi2Terminate", MASK_TERMINATE, |instance| {
        instance.machine.state = State::Terminated;
        instance.event("fmi2Terminate");
        Fmi2Status::Ok
    })
}

/// # Safety
/// `c` must be a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: Fmi2Component) -> Fmi2Status {
    with_instance(c, "fmi2Reset", ANY_STATE, |instance| {
        instance.machine = Machine {
            state: State::Instantiated,
            data: start_values(&instance.info.variables),
            start_time: 0.0,
            stop_time: None,
            time: 0.0,
            stopped_by_model: false,
        };
        instance.running = None;
        instance.outputs_fresh = false;
        instance.event("fmi2Reset");
        Fmi2Status::Ok
    })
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
            with_instance(c, stringify!($name), MASK_GET, |instance| {
                let (Some(vrs), Some(out)) = (slice(vr, nvr), slice_mut(value, nvr)) else {
                    return instance.fail(stringify!($name), "vr[] or value[] is NULL");
                };
                instance.get(stringify!($name), $base, vrs, out, $convert)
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
            with_instance(c, stringify!($name), MASK_SET, |instance| {
                let (Some(vrs), Some(values)) = (slice(vr, nvr), slice(value, nvr)) else {
                    return instance.fail(stringify!($name), "vr[] or value[] is NULL");
                };
                let values = values.iter().map(|&x| $convert(x)).collect();
                instance.set(stringify!($name), $base, vrs, values)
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

unsafe fn own_snapshot<'a>(state: Fmi2FmuState) -> Option<&'a mut Snapshot> {
    let snapshot = (state as *mut Snapshot).as_mut()?;
    (snapshot.tag == SNAPSHOT_TAG).then_some(snapshot)
}

/// Stores `snapshot` at `*state`: over the state already there, or as a new one.
unsafe fn store(state: *mut Fmi2FmuState, snapshot: Snapshot) {
    match own_snapshot(*state) {
        Some(existing) => *existing = snapshot,
        None => *state = Box::into_raw(Box::new(snapshot)) as Fmi2FmuState,
    }
}

/// # Safety
/// `c` must be a live instance; `state` must point to NULL or to a state of this library.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    with_instance(c, "fmi2GetFMUstate", ANY_STATE, |instance| {
        if state.is_null() {
            return instance.fail("fmi2GetFMUstate", "FMUstate is NULL");
        }
        store(state, instance.snapshot());
        Fmi2Status::Ok
    })
}

/// # Safety
/// `c` must be a live instance; `state` must be a state of this library.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status {
    with_instance(c, "fmi2SetFMUstate", ANY_STATE, |instance| {
        let Some(snapshot) = own_snapshot(state) else {
            return instance.fail(
                "fmi2SetFMUstate",
                "FMUstate is NULL or not a state of this library",
            );
        };
        if snapshot.guid != instance.guid {
            return instance.fail("fmi2SetFMUstate", "the state belongs to another model");
        }
        instance.machine = snapshot.machine.clone();
        instance.running = snapshot.running.as_ref().map(|r| r.boxed_clone());
        instance.outputs_fresh = false;
        Fmi2Status::Ok
    })
}

/// # Safety
/// `c` must be a live instance; `state` must point to NULL or to a state of this library.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    with_instance(c, "fmi2FreeFMUstate", ANY_STATE, |instance| {
        if state.is_null() || (*state).is_null() {
            return Fmi2Status::Ok;
        }
        if own_snapshot(*state).is_none() {
            return instance.fail("fmi2FreeFMUstate", "not a state of this library");
        }
        drop(Box::from_raw(*state as *mut Snapshot));
        *state = null_mut();
        Fmi2Status::Ok
    })
}

fn serialized(snapshot: &mut Snapshot) -> &[u8] {
    if snapshot.serialized.is_none() {
        snapshot.serialized = Some(Instance::serialize(snapshot));
    }
    snapshot.serialized.as_deref().expect("set above")
}

/// # Safety
/// `c` must be a live instance; `state` a state of this library; `size` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: Fmi2Component,
    state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    with_instance(c, "fmi2SerializedFMUstateSize", ANY_STATE, |instance| {
        let (Some(snapshot), false) = (own_snapshot(state), size.is_null()) else {
            return instance.fail(
                "fmi2SerializedFMUstateSize",
                "FMUstate or size is NULL or foreign",
            );
        };
        *size = serialized(snapshot).len();
        Fmi2Status::Ok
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
    with_instance(c, "fmi2SerializeFMUstate", ANY_STATE, |instance| {
        let (Some(snapshot), Some(out)) = (own_snapshot(state), slice_mut(bytes as *mut u8, size)) else {
            return instance.fail(
                "fmi2SerializeFMUstate",
                "FMUstate or serializedState is NULL or foreign",
            );
        };
        let data = serialized(snapshot);
        if data.len() != size {
            return instance.fail(
                "fmi2SerializeFMUstate",
                &format!(
                    "size = {size}, but the state takes {} bytes (fmi2SerializedFMUstateSize)",
                    data.len()
                ),
            );
        }
        out.copy_from_slice(data);
        Fmi2Status::Ok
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
    with_instance(c, "fmi2DeSerializeFMUstate", ANY_STATE, |instance| {
        let (Some(data), false) = (slice(bytes as *const u8, size), state.is_null()) else {
            return instance.fail("fmi2DeSerializeFMUstate", "serializedState or FMUstate is NULL");
        };
        match instance.deserialize(data) {
            Ok(snapshot) => {
                store(state, snapshot);
                Fmi2Status::Ok
            }
            Err(reason) => instance.fail("fmi2DeSerializeFMUstate", &format!("rejected: {reason}")),
        }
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
    with_instance(c, "fmi2GetDirectionalDerivative", MASK_GET, |instance| {
        instance.fail(
            "fmi2GetDirectionalDerivative",
            "not provided (providesDirectionalDerivative=\"false\")",
        )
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
    with_instance(
        c,
        "fmi2SetRealInputDerivatives",
        MASK_SET_INPUT_DERIVATIVES,
        |instance| {
            instance.fail(
                "fmi2SetRealInputDerivatives",
                "inputs are held over the step (canInterpolateInputs=\"false\")",
            )
        },
    )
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
    with_instance(
        c,
        "fmi2GetRealOutputDerivatives",
        MASK_GET_OUTPUT_DERIVATIVES,
        |instance| {
            instance.fail(
                "fmi2GetRealOutputDerivatives",
                "output derivatives are not provided (MaxOutputDerivativeOrder=\"0\")",
            )
        },
    )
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
    with_instance(c, "fmi2DoStep", MASK_DO_STEP, |instance| {
        do_step(instance, current_communication_point, communication_step_size)
    })
}

fn do_step(instance: &mut Instance, current: f64, step: f64) -> Fmi2Status {
    const F: &str = "fmi2DoStep";
    let m = &instance.machine;
    if !(step.is_finite() && step > 0.0) {
        return instance.fail(
            F,
            &format!("communicationStepSize = {step} must be a finite number > 0"),
        );
    }
    let tolerance = 1e-12 * m.time.abs().max(1.0);
    if current.is_nan() || (current - m.time).abs() > tolerance {
        return instance.fail(
            F,
            &format!(
                "currentCommunicationPoint = {current:.17} but the FMU is at t = {:.17}",
                m.time
            ),
        );
    }
    let end = current + step;
    if let Some(stop) = m.stop_time {
        if end > stop + 1e-12 * stop.abs().max(1.0) {
            return instance.fail(F, &format!("a step to t = {end} goes past the stop time {stop}"));
        }
    }
    let (from, to) = (current - m.start_time, end - m.start_time);
    let running = instance
        .running
        .as_mut()
        .expect("a model runs after initialisation");
    let result = running.step(
        &Values {
            variables: &instance.info.variables,
            data: &mut instance.machine.data,
        },
        from,
        to,
    );
    instance.outputs_fresh = false;
    match result {
        Ok(StepEnd::Completed) => {
            instance.machine.time = end;
            Fmi2Status::Ok
        }
        Ok(StepEnd::Stopped { time, reason }) => {
            let m = &mut instance.machine;
            m.time = m.start_time + time;
            m.state = State::StepFailed;
            m.stopped_by_model = true;
            instance.logger.log(
                Fmi2Status::Discard,
                Category::StatusWarning,
                &format!("{F}: stopped at t = {}: {reason}", instance.machine.time),
            );
            Fmi2Status::Discard
        }
        Err(reason) => instance.fail(F, &reason.to_string()),
    }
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
    with_instance(c, "fmi2GetRealStatus", MASK_STATUS, |instance| {
        if value.is_null() {
            return instance.fail("fmi2GetRealStatus", "value is NULL");
        }
        if kind != FMI2_LAST_SUCCESSFUL_TIME {
            return no_such_status(instance, "fmi2GetRealStatus", kind);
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
    with_instance(c, "fmi2GetBooleanStatus", MASK_STATUS, |instance| {
        if value.is_null() {
            return instance.fail("fmi2GetBooleanStatus", "value is NULL");
        }
        if kind != FMI2_TERMINATED {
            return no_such_status(instance, "fmi2GetBooleanStatus", kind);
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_category_indexes_its_name_in_the_one_table() {
        let names: Vec<&str> = [
            Category::Events,
            Category::StatusWarning,
            Category::StatusError,
            Category::All,
        ]
        .iter()
        .map(|&c| LOG_CATEGORIES[c as usize].0.to_str().unwrap())
        .collect();
        assert_eq!(
            names,
            ["logEvents", "logStatusWarning", "logStatusError", "logAll"]
        );
        assert_eq!(LOG_CATEGORIES.len(), Category::All as usize + 1);
    }
}
