//! One FMU instance and its state machine: creation, experiment setup, initialisation, getting
//! and setting values, logging categories, the clock and the communication step.

use super::ffi::{slice, text};
use super::logger::LOG_CATEGORIES;
use super::logger::{Category, Logger};
use super::machine::{Fmi3Mode, Machine};
use super::state::{State, Status, Version};
use crate::model::{Causality, Kind, ModelError, ModelInfo, Running, StepEnd, Value, Values, Variability};
use std::ffi::c_char;

/// One FMU instance, of either version: what the C handle points to.
pub struct Instance {
    /// The FMI version it was created through.
    pub version: Version,
    /// How an FMI 3.0 importer runs it.
    pub fmi3: Fmi3Mode,
    /// Its log.
    pub logger: Logger,
    /// The model: its variable table and how to build it.
    pub info: ModelInfo,
    /// The GUID (FMI 2.0) or instantiation token (FMI 3.0) the instance was made with.
    pub guid: String,
    /// Its state, values and time.
    pub machine: Machine,
    /// The model built at ExitInitializationMode (None before).
    pub running: Option<Box<dyn Running>>,
    pub(super) outputs_fresh: bool,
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
        let Some(info) = crate::models::instantiable()
            .into_iter()
            .find(|m| identity(m) == guid)
        else {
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

    /// Logs why `function` was rejected and returns Error.
    pub fn fail(&self, function: &str, message: &str) -> Status {
        self.logger.error(function, message)
    }

    /// Logs `message` under `logEvents`.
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

    /// Enters Initialization Mode.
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

    /// Moves to `state` and logs `function`.
    pub fn enter(&mut self, function: &str, state: State) -> Status {
        self.machine.state = state;
        self.event(function);
        Status::Ok
    }

    /// Back to the Instantiated state with the start values (FMI Reset).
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

    /// Writes the values of the variables at `indices` to `out`, each converted by `convert`;
    /// outputs are brought up to date first.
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
            let result = self.on_running(|running, values| running.tune(values));
            if let Err(reason) = result {
                self.machine.data = before;
                return self.fail(function, &format!("{reason}; nothing was set"));
            }
        }
        Status::Ok
    }

    /// Runs `call` on the running model with the table's values; the outputs are stale after.
    fn on_running<R>(&mut self, call: impl FnOnce(&mut dyn Running, &Values) -> R) -> R {
        let running = self.running.as_mut().expect("a model runs after initialisation");
        let values = Values {
            variables: &self.info.variables,
            data: &mut self.machine.data,
        };
        let result = call(running.as_mut(), &values);
        self.outputs_fresh = false;
        result
    }

    /// Switches the `n` categories `categories` (none: all of them) on or off.
    ///
    /// # Safety
    /// `categories` must be null or hold `n` pointers, each null or pointing to a
    /// NUL-terminated string.
    pub unsafe fn set_debug_logging(
        &mut self,
        function: &str,
        on: bool,
        categories: *const *const c_char,
        n: usize,
    ) -> Status {
        // SAFETY: by this function's contract `categories` is null or holds `n` pointers.
        let Some(names) = (unsafe { slice(categories, n) }) else {
            return self.fail(function, "categories[] is NULL");
        };
        if names.is_empty() {
            self.logger.enabled = [on; 4];
            return Status::Ok;
        }
        let mut enabled = self.logger.enabled;
        for &name in names {
            // SAFETY: by this function's contract each name is null (text checks for it) or
            // NUL-terminated.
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
        let result = self.on_running(|running, values| running.tick(values, now));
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
        let result = self.on_running(|running, values| running.step(values, from, to));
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
}
