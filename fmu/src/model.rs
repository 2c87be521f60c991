//! What a model adapter provides: its variable table, its default experiment, and a running
//! model built from the table's current values. The FMI layer ([`crate::fmi2`]) owns everything
//! else (state machine, argument checks, logging).

pub use crate::error::ModelError;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    Input,
    Output,
    Independent,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Calculated,
}

/// An FMI enumeration type: a scenario key's choices, numbered from 1.
pub use esc_core::scenario::keys::Choices as EnumType;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Real { unit: Option<&'static str> },
    Integer,
    Boolean,
    Enumeration(&'static EnumType),
}

/// The base types whose value references must be unique (an enumeration is an integer).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum BaseType {
    Real,
    Integer,
    Boolean,
}

impl Kind {
    pub fn base(&self) -> BaseType {
        match self {
            Kind::Real { .. } => BaseType::Real,
            Kind::Integer | Kind::Enumeration(_) => BaseType::Integer,
            Kind::Boolean => BaseType::Boolean,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

impl Value {
    fn zero(kind: Kind) -> Value {
        match kind.base() {
            BaseType::Real => Value::Real(0.0),
            BaseType::Integer => Value::Integer(0),
            BaseType::Boolean => Value::Boolean(false),
        }
    }
}

/// One row of a model's variable table.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    pub name: &'static str,
    pub value_reference: u32,
    pub kind: Kind,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<Initial>,
    pub description: String,
    pub start: Option<Value>,
    /// For outputs: the inputs it depends on at the same instant (direct feedthrough).
    pub depends_on: &'static [&'static str],
}

impl Variable {
    pub fn independent_time() -> Variable {
        Variable {
            name: "time",
            value_reference: 0,
            kind: Kind::Real { unit: Some("s") },
            causality: Causality::Independent,
            variability: Variability::Continuous,
            initial: None,
            description: "Simulation time".into(),
            start: None,
            depends_on: &[],
        }
    }

    pub fn parameter(name: &'static str, vr: u32, kind: Kind, start: Value, description: &str) -> Variable {
        Variable {
            name,
            value_reference: vr,
            kind,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            initial: Some(Initial::Exact),
            description: description.into(),
            start: Some(start),
            depends_on: &[],
        }
    }

    pub fn tunable(mut self) -> Variable {
        self.variability = Variability::Tunable;
        self
    }

    pub fn input(
        name: &'static str,
        vr: u32,
        unit: Option<&'static str>,
        start: f64,
        description: &str,
    ) -> Variable {
        Variable {
            name,
            value_reference: vr,
            kind: Kind::Real { unit },
            causality: Causality::Input,
            variability: Variability::Continuous,
            initial: None,
            description: description.into(),
            start: Some(Value::Real(start)),
            depends_on: &[],
        }
    }

    pub fn output(name: &'static str, vr: u32, unit: Option<&'static str>, description: &str) -> Variable {
        Variable {
            name,
            value_reference: vr,
            kind: Kind::Real { unit },
            causality: Causality::Output,
            variability: Variability::Continuous,
            initial: Some(Initial::Calculated),
            description: description.into(),
            start: None,
            depends_on: &[],
        }
    }

    pub fn discrete(mut self) -> Variable {
        self.variability = Variability::Discrete;
        self
    }

    pub fn depending_on(mut self, inputs: &'static [&'static str]) -> Variable {
        self.depends_on = inputs;
        self
    }

    pub fn unit(&self) -> Option<&'static str> {
        match self.kind {
            Kind::Real { unit } => unit,
            _ => None,
        }
    }

    /// Parameters and inputs hold a value the importer sets; outputs a value the model computes.
    pub fn settable(&self) -> bool {
        matches!(self.causality, Causality::Parameter | Causality::Input)
    }
}

/// The start values of a table, in table order.
pub fn start_values(variables: &[Variable]) -> Vec<Value> {
    variables
        .iter()
        .map(|v| v.start.unwrap_or(Value::zero(v.kind)))
        .collect()
}

/// One instance's values (parameters, inputs and the last computed outputs), in table order.
pub struct Values<'a> {
    pub variables: &'a [Variable],
    pub data: &'a mut [Value],
}

/// A Real variable of a table, resolved once when a model is built (a name that is not in the
/// table fails there, in every model's build test, never in a step).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RealVar(usize);

impl Values<'_> {
    /// The Real variable `name`.
    pub fn real_var(&self, name: &str) -> RealVar {
        let i = self.index(name);
        assert!(
            matches!(self.variables[i].kind, Kind::Real { .. }),
            "`{name}` is not a Real"
        );
        RealVar(i)
    }

    pub fn get(&self, var: RealVar) -> f64 {
        match self.data[var.0] {
            Value::Real(x) => x,
            other => unreachable!("a RealVar points at a Real, found {other:?}"),
        }
    }

    pub fn set(&mut self, var: RealVar, x: f64) {
        self.data[var.0] = Value::Real(x);
    }

    pub fn index(&self, name: &str) -> usize {
        self.variables
            .iter()
            .position(|v| v.name == name)
            .unwrap_or_else(|| panic!("the variable table has no `{name}`"))
    }

    pub fn real(&self, name: &str) -> f64 {
        match self.data[self.index(name)] {
            Value::Real(x) => x,
            other => panic!("`{name}` is not a Real: {other:?}"),
        }
    }

    pub fn integer(&self, name: &str) -> i32 {
        match self.data[self.index(name)] {
            Value::Integer(x) => x,
            other => panic!("`{name}` is not an Integer: {other:?}"),
        }
    }

    pub fn boolean(&self, name: &str) -> bool {
        match self.data[self.index(name)] {
            Value::Boolean(x) => x,
            other => panic!("`{name}` is not a Boolean: {other:?}"),
        }
    }
}

/// How a step ended.
#[derive(Debug, Clone, PartialEq)]
pub enum StepEnd {
    Completed,
    /// The model stopped at `time` (model time) and cannot go on: `reason` says why.
    Stopped {
        time: f64,
        reason: String,
    },
}

/// A model running from the values it was built with. Times are model times: seconds since
/// the experiment's start time.
pub trait Running: Send + BoxedClone {
    /// Advances from `from` to `to` with the inputs in `values` held over the interval.
    fn step(&mut self, values: &Values, from: f64, to: f64) -> Result<StepEnd, ModelError>;
    /// Writes every output for time `now` into `values`.
    fn outputs(&mut self, values: &mut Values, now: f64);
    /// Takes over changed tunable parameters; an error leaves the model as it was. Default:
    /// nothing is tunable.
    fn tune(&mut self, _values: &Values) -> Result<(), ModelError> {
        Ok(())
    }
    /// The dynamic state as bytes, for a model built from the same values ([`save_state`]).
    fn save(&self) -> Vec<u8>;
    /// Restores what [`Running::save`] gave ([`restore_state`]).
    fn restore(&mut self, bytes: &[u8]) -> Result<(), ModelError>;
    /// FMI 3.0 clocked operation ([`ModelInfo::clock`]): from now on only [`Running::tick`]
    /// samples the inputs; steps only let time pass. Default: no clock.
    fn use_clock(&mut self) {}
    /// One tick of the input clock at `now`: samples the inputs and updates the clocked
    /// outputs, which then hold until the next tick.
    fn tick(&mut self, _values: &Values, _now: f64) -> Result<(), ModelError> {
        Ok(())
    }
}

/// Every cloneable model can be copied behind the trait object (FMU states hold copies).
pub trait BoxedClone {
    fn boxed_clone(&self) -> Box<dyn Running>;
}

impl<T: Running + Clone + 'static> BoxedClone for T {
    fn boxed_clone(&self) -> Box<dyn Running> {
        Box::new(self.clone())
    }
}

/// `state` as a checksummed snapshot: what every model's [`Running::save`] returns.
pub fn save_state(state: &impl Serialize) -> Vec<u8> {
    esc_core::snapshot::seal(&serde_json::to_value(state).expect("a model state always serialises"))
}

/// The state [`save_state`] sealed, or why the bytes are not one of this model.
pub fn restore_state<S: DeserializeOwned>(bytes: &[u8]) -> Result<S, ModelError> {
    let value = esc_core::snapshot::open(bytes)?;
    serde_json::from_value(value).map_err(|e| ModelError::ForeignState(e.to_string()))
}

pub type Build = fn(&Values) -> Result<Box<dyn Running>, ModelError>;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DefaultExperiment {
    pub start: f64,
    pub stop: f64,
    pub step: f64,
}

/// An FMI 3.0 periodic input clock that ticks a sampled model (FMI 2.0 has none: there every
/// communication point is a sample).
#[derive(Debug, Clone, PartialEq)]
pub struct ClockInfo {
    pub name: &'static str,
    pub value_reference: u32,
    pub description: &'static str,
    /// The parameter (Hz) whose inverse is the clock's interval.
    pub rate: &'static str,
    /// The outputs that change only at a tick.
    pub clocked: &'static [&'static str],
}

/// An FMI 3.0 array variable over scalar variables of the table, which stay as its aliases
/// (FMI 2.0 has no arrays: there only the scalars exist). Reading it reads its elements in order.
#[derive(Debug, Clone, PartialEq)]
pub struct ArrayVariable {
    pub name: &'static str,
    pub value_reference: u32,
    pub description: &'static str,
    /// The scalar variables it is made of, by name.
    pub elements: &'static [&'static str],
}

impl ArrayVariable {
    /// The pose `[x, y, theta]` over the scalar outputs of the same names, at the first value
    /// reference after `variables`'.
    pub fn pose(variables: &[Variable]) -> ArrayVariable {
        let last = variables.iter().map(|v| v.value_reference).max().unwrap_or(0);
        ArrayVariable {
            name: "pose",
            value_reference: last + 1,
            description: "Robot pose [x, y, theta] (m, m, rad): the scalar outputs x, y, theta as one array",
            elements: &["x", "y", "theta"],
        }
    }
}

/// One FMU: its identity, its variable table and how to build it.
pub struct ModelInfo {
    pub identifier: &'static str,
    pub description: &'static str,
    /// HTML paragraphs for documentation/index.html.
    pub documentation: &'static str,
    pub variables: Vec<Variable>,
    pub experiment: DefaultExperiment,
    pub build: Build,
    /// The input clock of its FMI 3.0 version, if it has one.
    pub clock: Option<ClockInfo>,
    /// Its FMI 3.0 version's array variables.
    pub arrays: Vec<ArrayVariable>,
}

impl ModelInfo {
    /// Stable across builds and compilers: a hash of the model's modelDescription.xml without
    /// its GUID (every variable, type, unit, start, description and the default experiment, in
    /// the standard's own serialisation), so any change of the interface changes it.
    pub fn guid(&self) -> String {
        identity(&crate::description::render(self, ""))
    }

    /// The FMI 3.0 instantiation token: as [`ModelInfo::guid`], of the FMI 3.0 description.
    pub fn instantiation_token(&self) -> String {
        identity(&crate::description::render3(self, ""))
    }

    pub fn variable(&self, base: BaseType, vr: u32) -> Option<usize> {
        self.variables
            .iter()
            .position(|v| v.kind.base() == base && v.value_reference == vr)
    }

    /// The table indices of the elements of the array variable with value reference `vr`.
    pub fn array_elements(&self, vr: u32) -> Option<Vec<usize>> {
        let array = self.arrays.iter().find(|a| a.value_reference == vr)?;
        let index = |name: &&str| {
            self.variables
                .iter()
                .position(|v| v.name == *name)
                .unwrap_or_else(|| panic!("array `{}` names no variable `{name}`", array.name))
        };
        Some(array.elements.iter().map(index).collect())
    }

    /// The variable with value reference `vr` of any type (FMI 3.0: they are unique).
    pub fn variable_of(&self, vr: u32) -> Option<usize> {
        self.variables.iter().position(|v| v.value_reference == vr)
    }
}

/// A GUID-shaped hash of `text`.
fn identity(text: &str) -> String {
    let a = fnv1a(0xcbf2_9ce4_8422_2325, text.as_bytes());
    let b = fnv1a(0x6c62_272e_07bb_0142, text.as_bytes());
    format!(
        "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
        a >> 32,
        (a >> 16) & 0xffff,
        a & 0xffff,
        b >> 48,
        b & 0xffff_ffff_ffff
    )
}

fn fnv1a(seed: u64, bytes: &[u8]) -> u64 {
    bytes
        .iter()
        .fold(seed, |h, b| (h ^ u64::from(*b)).wrapping_mul(0x0100_0000_01b3))
}
