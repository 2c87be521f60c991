//! What FMI 2.0 and FMI 3.0 co-simulation share: the instance, its state machine, argument
//! checks, logging, FMU states and the guard that keeps panics from crossing the C boundary
//! (as the Reference FMUs' `cosimulation.c`). [`crate::fmi2`] and [`crate::fmi3`] are thin
//! `extern "C"` layers over it: each names which states allow which function.
//!
//! A call that is rejected (illegal in the current state, a bad argument, a non-finite value)
//! returns Error, logs the reason under `logStatusError` and changes no value; the instance is
//! then in the Error state (after Fatal: the Fatal state). There only diagnosis, the FMU-state
//! functions, SetDebugLogging, Reset and FreeInstance are legal, and only Reset or restoring a
//! state got before the error leave it; in the Fatal state only FreeInstance is.

use crate::description::LOG_CATEGORIES;
use crate::model::{
    restore_state, start_values, Causality, Kind, ModelError, ModelInfo, Running, StepEnd, Value, Values,
    Variability,
};
use std::ffi::{c_char, c_void, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr::null_mut;

/// `fmi2Status` and `fmi3Status` (the same numbers; this library never returns Pending).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Version {
    Fmi2,
    Fmi3,
}

impl Version {
    fn prefix(self) -> &'static str {
        match self {
            Version::Fmi2 => "fmi2",
            Version::Fmi3 => "fmi3",
        }
    }
}

/// The states of both versions' co-simulation state machines.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum State {
    Instantiated,
    InitializationMode,
    /// FMI 2.0 stepComplete, FMI 3.0 Step Mode.
    StepComplete,
    /// The model ended the run inside a step (a divergence, the target reached): FMI 2.0
    /// stepFailed after fmi2Discard, FMI 3.0 after a step that asked to terminate.
    StepFailed,
    StepCanceled,
    /// FMI 3.0 Event Mode.
    EventMode,
    Terminated,
    Error,
    Fatal,
}

impl State {
    pub const fn bit(self) -> u32 {
        1 << self as u32
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Category {
    Events = 0,
    StatusWarning = 1,
    StatusError = 2,
    All = 3,
}

pub type Fmi2Logger =
    unsafe extern "C" fn(*mut c_void, *const c_char, Status, *const c_char, *const c_char, ...);
pub type Fmi3Logger = unsafe extern "C" fn(*mut c_void, Status, *const c_char, *const c_char);

/// Where log messages go: FMI 2.0's printf-style callback with the instance name, or FMI
/// 3.0's (which may be absent).
pub enum Sink {
    Fmi2 {
        callback: Fmi2Logger,
        environment: *mut c_void,
        name: CString,
    },
    Fmi3 {
        callback: Option<Fmi3Logger>,
        environment: *mut c_void,
    },
}

pub struct Logger {
    pub sink: Sink,
    pub enabled: [bool; 4],
}

impl Logger {
    /// Without logging on, rejected calls still say why (the master can switch that off).
    pub fn new(sink: Sink, logging_on: bool) -> Logger {
        Logger {
            sink,
            enabled: [logging_on, true, true, logging_on],
        }
    }

    pub fn log(&self, status: Status, category: Category, message: &str) {
        if !(self.enabled[category as usize] || self.enabled[Category::All as usize]) {
            return;
        }
        let text = CString::new(message.replace('\0', " ")).expect("NULs were replaced");
        let category = LOG_CATEGORIES[category as usize].0.as_ptr();
        match &self.sink {
            // The message goes in as the argument of "%s", so a '%' in it is never a directive.
            Sink::Fmi2 {
                callback,
                environment,
                name,
            } => unsafe {
                callback(
                    *environment,
                    name.as_ptr(),
                    status,
                    category,
                    c"%s".as_ptr(),
                    text.as_ptr(),
                )
            },
            Sink::Fmi3 {
                callback: Some(callback),
                environment,
            } => unsafe { callback(*environment, status, category, text.as_ptr()) },
            Sink::Fmi3 { callback: None, .. } => {}
        }
    }

    pub fn error(&self, function: &str, message: &str) -> Status {
        self.log(
            Status::Error,
            Category::StatusError,
            &format!("{function}: {message}"),
        );
        Status::Error
    }
}

/// What GetFMUstate hands out; `tag` tells our states from foreign pointers.
pub struct Snapshot {
    tag: u64,
    guid: String,
    machine: Machine,
    running: Option<Box<dyn Running>>,
    serialized: Option<Vec<u8>>,
}

const SNAPSHOT_TAG: u64 = 0x4553_4346_4d55_5354;

/// Everything of an instance that an FMU state saves and restores, except the running model.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Machine {
    pub state: State,
    pub data: Vec<Value>,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    pub time: f64,
    pub stopped_by_model: bool,
    /// FMI 3.0: the input clock was set active in this Event Mode.
    #[serde(default)]
    pub clock_active: bool,
    /// FMI 3.0: the clock's interval was reported since initialisation.
    #[serde(default)]
    pub interval_reported: bool,
}

impl Machine {
    fn new(info: &ModelInfo) -> Machine {
        Machine {
            state: State::Instantiated,
            data: start_values(&info.variables),
            start_time: 0.0,
            stop_time: None,
            time: 0.0,
            stopped_by_model: false,
            clock_active: false,
            interval_reported: false,
        }
    }
}

/// How an FMI 3.0 importer said it will run the instance (FMI 2.0: both false).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Fmi3Mode {
    pub event_mode_used: bool,
    pub early_return_allowed: bool,
}

pub struct Instance {
    pub version: Version,
    pub fmi3: Fmi3Mode,
    pub logger: Logger,
    pub info: ModelInfo,
    /// The GUID (FMI 2.0) or instantiation token (FMI 3.0) the instance was made with.
    pub guid: String,
    pub machine: Machine,
    pub running: Option<Box<dyn Running>>,
    outputs_fresh: bool,
}

impl Instance {
    /// A new instance of the model whose identity `token(model)` is `token`, or an error
    /// logged through `logger`.
    pub fn create(
        version: Version,
        logger: Logger,
        name: &str,
        token: Option<String>,
        identity: fn(&ModelInfo) -> String,
        resources: Option<String>,
    ) -> Option<Box<Instance>> {
        let function = format!("{}Instantiate", version.prefix());
        if name.is_empty() {
            logger.error(&function, "the instance name is missing or empty");
            return None;
        }
        let what = match version {
            Version::Fmi2 => "GUID",
            Version::Fmi3 => "instantiation token",
        };
        let Some(guid) = token else {
            logger.error(&function, &format!("the {what} is missing"));
            return None;
        };
        let Some(info) = crate::models::all().into_iter().find(|m| identity(m) == guid) else {
            logger.error(
                &function,
                &format!(
                    "{what} {guid} is not that of any model of this library (its modelDescription.xml is from another build)"
                ),
            );
            return None;
        };
        let instance = Instance {
            version,
            fmi3: Fmi3Mode::default(),
            logger,
            guid,
            machine: Machine::new(&info),
            running: None,
            outputs_fresh: false,
            info,
        };
        instance.event(&format!(
            "{function}: {} instance `{name}` (resources at {})",
            instance.info.identifier,
            resources.unwrap_or_else(|| "(none)".into())
        ));
        Some(Box::new(instance))
    }

    pub fn fail(&self, function: &str, message: &str) -> Status {
        self.logger.error(function, message)
    }

    pub fn event(&self, message: &str) {
        self.logger.log(Status::Ok, Category::Events, message);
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

    /// Start and stop time, checked (FMI 2.0 SetupExperiment, FMI 3.0 EnterInitializationMode).
    pub fn setup(&mut self, function: &str, start_time: f64, stop_time: Option<f64>) -> Status {
        if !start_time.is_finite() {
            return self.fail(function, &format!("startTime = {start_time} is not finite"));
        }
        if let Some(stop) = stop_time {
            if !(stop.is_finite() && stop >= start_time) {
                return self.fail(
                    function,
                    &format!("stopTime = {stop} must be finite and not before startTime = {start_time}"),
                );
            }
        }
        let m = &mut self.machine;
        m.start_time = start_time;
        m.time = start_time;
        m.stop_time = stop_time;
        Status::Ok
    }

    pub fn enter_initialization(&mut self, function: &str) -> Status {
        self.machine.state = State::InitializationMode;
        self.outputs_fresh = false;
        self.event(function);
        Status::Ok
    }

    /// Builds the model from the values set so far; `next` is the state it runs in.
    pub fn exit_initialization(&mut self, function: &str, next: State) -> Status {
        match self.build() {
            Ok(running) => {
                self.running = Some(running);
                self.outputs_fresh = false;
                self.machine.state = next;
                self.event(function);
                Status::Ok
            }
            Err(reason) => self.fail(function, &format!("the parameters do not make a model: {reason}")),
        }
    }

    pub fn enter(&mut self, function: &str, state: State) -> Status {
        self.machine.state = state;
        self.event(function);
        Status::Ok
    }

    pub fn reset(&mut self, function: &str) -> Status {
        self.machine = Machine::new(&self.info);
        self.running = None;
        self.outputs_fresh = false;
        self.event(function);
        Status::Ok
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
            // Parameters may still change: the model is built again when initialisation ends.
            self.running = None;
        }
        self.outputs_fresh = true;
        Ok(())
    }

    /// The table indices of `vrs`, each found by `find` (which says why one is not valid).
    pub fn lookup(
        &self,
        function: &str,
        vrs: &[u32],
        find: impl Fn(&ModelInfo, u32) -> Result<usize, String>,
    ) -> Result<Vec<usize>, Status> {
        vrs.iter()
            .map(|&vr| find(&self.info, vr).map_err(|why| self.fail(function, &why)))
            .collect()
    }

    pub fn get<T>(
        &mut self,
        function: &str,
        indices: &[usize],
        out: &mut [T],
        convert: impl Fn(Value) -> T,
    ) -> Status {
        let needs_outputs = indices.iter().any(|&i| !self.info.variables[i].settable());
        if needs_outputs {
            if let Err(reason) = self.refresh_outputs() {
                return self.fail(function, &format!("the outputs cannot be computed: {reason}"));
            }
        }
        for (slot, &i) in out.iter_mut().zip(indices) {
            let value = match self.info.variables[i].causality {
                Causality::Independent => Value::Real(self.machine.time),
                _ => self.machine.data[i],
            };
            *slot = convert(value);
        }
        Status::Ok
    }

    /// Checks every assignment first, so a rejected call writes nothing.
    pub fn set(&mut self, function: &str, indices: &[usize], values: Vec<Value>) -> Status {
        let state = self.machine.state;
        let initialising = matches!(state, State::Instantiated | State::InitializationMode);
        let mut tuned = false;
        for (&i, value) in indices.iter().zip(&values) {
            let v = &self.info.variables[i];
            let allowed = match (v.causality, v.variability) {
                (Causality::Parameter, Variability::Fixed) => initialising,
                (Causality::Parameter, _) | (Causality::Input, _) => true,
                _ => false,
            };
            if !allowed {
                let why = if v.settable() {
                    format!(
                        "a fixed parameter: it can be set only before {}ExitInitializationMode",
                        self.version.prefix()
                    )
                } else {
                    "not settable (it is computed by the model)".into()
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
            tuned |= v.causality == Causality::Parameter && !initialising;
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
        Status::Ok
    }

    pub fn set_debug_logging(&mut self, function: &str, on: bool, names: &[*const c_char]) -> Status {
        if names.is_empty() {
            self.logger.enabled = [on; 4];
            return Status::Ok;
        }
        let mut enabled = self.logger.enabled;
        for &name in names {
            let name = unsafe { text(name) }.unwrap_or_default();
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
                    return self.fail(
                        function,
                        &format!(
                            "unknown log category `{name}` (the categories are {})",
                            known.join(", ")
                        ),
                    );
                }
            }
        }
        self.logger.enabled = enabled;
        Status::Ok
    }

    /// FMI 3.0 clocked operation: the model samples only at ticks from now on.
    pub fn use_clock(&mut self) {
        if let Some(running) = self.running.as_mut() {
            running.use_clock();
            self.outputs_fresh = false;
        }
    }

    /// The tick of an active input clock at the current time (then the clock is inactive).
    pub fn tick(&mut self, function: &str) -> Status {
        if !std::mem::take(&mut self.machine.clock_active) {
            return Status::Ok;
        }
        let now = self.model_time();
        let running = self.running.as_mut().expect("a model runs after initialisation");
        let result = running.tick(
            &Values {
                variables: &self.info.variables,
                data: &mut self.machine.data,
            },
            now,
        );
        self.outputs_fresh = false;
        match result {
            Ok(()) => Status::Ok,
            Err(reason) => self.fail(function, &reason.to_string()),
        }
    }

    /// The value of parameter `name` (a Real of the table).
    pub fn real(&self, name: &str) -> Option<f64> {
        let i = self.info.variables.iter().position(|v| v.name == name)?;
        match self.machine.data[i] {
            Value::Real(x) => Some(x),
            _ => None,
        }
    }

    /// One communication step from `current` by `step`. `Ok(None)`: completed; `Ok(Some(why))`:
    /// the model stopped inside it, at `machine.time` (the state is then StepFailed).
    pub fn do_step(&mut self, function: &str, current: f64, step: f64) -> Result<Option<String>, Status> {
        let m = &self.machine;
        if !(step.is_finite() && step > 0.0) {
            return Err(self.fail(
                function,
                &format!("communicationStepSize = {step} must be a finite number > 0"),
            ));
        }
        let tolerance = 1e-12 * m.time.abs().max(1.0);
        if current.is_nan() || (current - m.time).abs() > tolerance {
            return Err(self.fail(
                function,
                &format!(
                    "currentCommunicationPoint = {current:.17} but the FMU is at t = {:.17}",
                    m.time
                ),
            ));
        }
        let end = current + step;
        if let Some(stop) = m.stop_time {
            if end > stop + 1e-12 * stop.abs().max(1.0) {
                return Err(self.fail(
                    function,
                    &format!("a step to t = {end} goes past the stop time {stop}"),
                ));
            }
        }
        let (from, to) = (current - m.start_time, end - m.start_time);
        let running = self.running.as_mut().expect("a model runs after initialisation");
        let result = running.step(
            &Values {
                variables: &self.info.variables,
                data: &mut self.machine.data,
            },
            from,
            to,
        );
        self.outputs_fresh = false;
        match result {
            Ok(StepEnd::Completed) => {
                self.machine.time = end;
                Ok(None)
            }
            Ok(StepEnd::Stopped { time, reason }) => {
                let m = &mut self.machine;
                m.time = m.start_time + time;
                m.state = State::StepFailed;
                m.stopped_by_model = true;
                Ok(Some(reason))
            }
            Err(reason) => Err(self.fail(function, &reason.to_string())),
        }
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

fn value_base(value: Value) -> crate::model::BaseType {
    use crate::model::BaseType;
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

/// Runs `body` on the instance behind `c` if `function` is legal in its state (`mask` of
/// [`State::bit`]s), catching any panic; Error and Fatal move the instance to those states.
///
/// # Safety
/// `c` must be null or a live instance of this library.
pub unsafe fn with_instance(
    c: *mut c_void,
    function: &str,
    mask: u32,
    body: impl FnOnce(&mut Instance) -> Status,
) -> Status {
    if c.is_null() {
        return Status::Error;
    }
    let instance = &mut *(c as *mut Instance);
    let status = if instance.machine.state.bit() & mask == 0 {
        let state = instance.machine.state;
        let prefix = instance.version.prefix();
        let hint = match state {
            State::Error => {
                format!("; call {prefix}Reset (and set the parameters again) or restore an earlier FMU state")
            }
            State::Fatal => format!("; only {prefix}FreeInstance is legal"),
            _ => String::new(),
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
        Status::Error if instance.machine.state != State::Fatal => instance.machine.state = State::Error,
        Status::Fatal => instance.machine.state = State::Fatal,
        _ => {}
    }
    status
}

/// Frees an instance from [`Instance::create`] (null: nothing).
///
/// # Safety
/// `c` must be null or a live instance of this library.
pub unsafe fn free_instance(c: *mut c_void, function: &str) {
    if c.is_null() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        let instance = Box::from_raw(c as *mut Instance);
        instance.event(function);
        drop(instance);
    }));
}

/// A new instance as the C handle, or null; never unwinds.
pub fn into_handle(create: impl FnOnce() -> Option<Box<Instance>>) -> *mut c_void {
    catch_unwind(AssertUnwindSafe(create))
        .ok()
        .flatten()
        .map_or(null_mut(), |i| Box::into_raw(i) as *mut c_void)
}

/// A slice from a C array, checking the pointer when the length is not zero.
///
/// # Safety
/// A non-null `pointer` must hold `len` elements.
pub unsafe fn slice<'a, T>(pointer: *const T, len: usize) -> Option<&'a [T]> {
    if len == 0 {
        Some(&[])
    } else if pointer.is_null() {
        None
    } else {
        Some(std::slice::from_raw_parts(pointer, len))
    }
}

/// # Safety
/// A non-null `pointer` must hold `len` writable elements.
pub unsafe fn slice_mut<'a, T>(pointer: *mut T, len: usize) -> Option<&'a mut [T]> {
    if len == 0 {
        Some(&mut [])
    } else if pointer.is_null() {
        None
    } else {
        Some(std::slice::from_raw_parts_mut(pointer, len))
    }
}

/// # Safety
/// `s` must be null or NUL-terminated.
pub unsafe fn text(s: *const c_char) -> Option<String> {
    (!s.is_null()).then(|| CStr::from_ptr(s).to_string_lossy().into_owned())
}

unsafe fn own_snapshot<'a>(state: *mut c_void) -> Option<&'a mut Snapshot> {
    let snapshot = (state as *mut Snapshot).as_mut()?;
    (snapshot.tag == SNAPSHOT_TAG).then_some(snapshot)
}

/// Stores `snapshot` at `*state`: over the state already there, or as a new one.
unsafe fn store(state: *mut *mut c_void, snapshot: Snapshot) {
    match own_snapshot(*state) {
        Some(existing) => *existing = snapshot,
        None => *state = Box::into_raw(Box::new(snapshot)) as *mut c_void,
    }
}

fn serialized(snapshot: &mut Snapshot) -> &[u8] {
    if snapshot.serialized.is_none() {
        snapshot.serialized = Some(Instance::serialize(snapshot));
    }
    snapshot.serialized.as_deref().expect("set above")
}

/// The FMU-state functions, the same in both versions.
impl Instance {
    /// # Safety
    /// `state` must be null or point to null or to a state of this library.
    pub unsafe fn get_fmu_state(&mut self, function: &str, state: *mut *mut c_void) -> Status {
        if state.is_null() {
            return self.fail(function, "FMUstate is NULL");
        }
        store(state, self.snapshot());
        Status::Ok
    }

    /// # Safety
    /// `state` must be null or a pointer this library may read as a state.
    pub unsafe fn set_fmu_state(&mut self, function: &str, state: *mut c_void) -> Status {
        let Some(snapshot) = own_snapshot(state) else {
            return self.fail(function, "FMUstate is NULL or not a state of this library");
        };
        if snapshot.guid != self.guid {
            return self.fail(function, "the state belongs to another model");
        }
        self.machine = snapshot.machine.clone();
        self.running = snapshot.running.as_ref().map(|r| r.boxed_clone());
        self.outputs_fresh = false;
        Status::Ok
    }

    /// # Safety
    /// `state` must be null or point to null or to a state of this library.
    pub unsafe fn free_fmu_state(&mut self, function: &str, state: *mut *mut c_void) -> Status {
        if state.is_null() || (*state).is_null() {
            return Status::Ok;
        }
        if own_snapshot(*state).is_none() {
            return self.fail(function, "not a state of this library");
        }
        drop(Box::from_raw(*state as *mut Snapshot));
        *state = null_mut();
        Status::Ok
    }

    /// # Safety
    /// `state` as for [`Instance::set_fmu_state`]; `size` null or writable.
    pub unsafe fn serialized_size(&mut self, function: &str, state: *mut c_void, size: *mut usize) -> Status {
        let (Some(snapshot), false) = (own_snapshot(state), size.is_null()) else {
            return self.fail(function, "FMUstate or size is NULL or foreign");
        };
        *size = serialized(snapshot).len();
        Status::Ok
    }

    /// # Safety
    /// `state` as for [`Instance::set_fmu_state`]; `bytes` null or holding `size` bytes.
    pub unsafe fn serialize_state(
        &mut self,
        function: &str,
        state: *mut c_void,
        bytes: *mut u8,
        size: usize,
    ) -> Status {
        let (Some(snapshot), Some(out)) = (own_snapshot(state), slice_mut(bytes, size)) else {
            return self.fail(function, "FMUstate or serializedState is NULL or foreign");
        };
        let data = serialized(snapshot);
        if data.len() != size {
            return self.fail(
                function,
                &format!(
                    "size = {size}, but the state takes {} bytes (SerializedFMUstateSize)",
                    data.len()
                ),
            );
        }
        out.copy_from_slice(data);
        Status::Ok
    }

    /// # Safety
    /// `bytes` null or holding `size` bytes; `state` as for [`Instance::get_fmu_state`].
    pub unsafe fn deserialize_state(
        &mut self,
        function: &str,
        bytes: *const u8,
        size: usize,
        state: *mut *mut c_void,
    ) -> Status {
        let (Some(data), false) = (slice(bytes, size), state.is_null()) else {
            return self.fail(function, "serializedState or FMUstate is NULL");
        };
        match self.deserialize(data) {
            Ok(snapshot) => {
                store(state, snapshot);
                Status::Ok
            }
            Err(reason) => self.fail(function, &format!("rejected: {reason}")),
        }
    }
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
