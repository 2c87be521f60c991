//! The variable table: each variable's attributes and type, its values, and one instance's
//! values in table order.

use serde::{Deserialize, Serialize};

/// The FMI `causality` attribute of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// `causality="parameter"`: a value the importer sets, fixed or tunable.
    Parameter,
    /// `causality="input"`: a value the importer sets at communication points.
    Input,
    /// `causality="output"`: a value the model computes.
    Output,
    /// `causality="independent"`: the independent variable, time.
    Independent,
}

/// The FMI `variability` attribute of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    /// `variability="fixed"`: constant after initialisation.
    Fixed,
    /// `variability="tunable"`: a parameter the importer may change between steps.
    Tunable,
    /// `variability="discrete"`: changes only at communication points or clock ticks.
    Discrete,
    /// `variability="continuous"`: may change at any time (Reals only).
    Continuous,
}

/// The FMI `initial` attribute of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    /// `initial="exact"`: starts at its start value.
    Exact,
    /// `initial="calculated"`: computed by the model during initialisation.
    Calculated,
}

/// An FMI enumeration type: a scenario key's choices, numbered from 1.
pub use esc_core::scenario::keys::Choices as EnumType;

/// A variable's type: FMI 2.0 `Real`, `Integer`, `Boolean` or `Enumeration` (FMI 3.0 `Float64`,
/// `Int32`, `Boolean`, `Enumeration`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// `Real` (FMI 3.0 `Float64`).
    Real {
        /// The name of its unit (`m`, `rad/s`, ...), if it has one.
        unit: Option<&'static str>,
    },
    /// `Integer` (FMI 3.0 `Int32`).
    Integer,
    /// `Boolean`.
    Boolean,
    /// `Enumeration` of the given type, valued by item number.
    Enumeration(&'static EnumType),
}

/// The base types whose value references must be unique (an enumeration is an integer).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum BaseType {
    /// `Real` (FMI 3.0 `Float64`).
    Real,
    /// `Integer` and `Enumeration` (FMI 3.0 `Int32`).
    Integer,
    /// `Boolean`.
    Boolean,
}

impl Kind {
    /// The base type that holds values of this kind.
    pub fn base(&self) -> BaseType {
        match self {
            Kind::Real { .. } => BaseType::Real,
            Kind::Integer | Kind::Enumeration(_) => BaseType::Integer,
            Kind::Boolean => BaseType::Boolean,
        }
    }
}

/// A variable's value, by base type.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Value {
    /// A `Real` (FMI 3.0 `Float64`) value.
    Real(f64),
    /// An `Integer` value or an enumeration's item number.
    Integer(i32),
    /// A `Boolean` value.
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
    /// The `name` attribute, e.g. `law.a`.
    pub name: &'static str,
    /// The `valueReference` attribute.
    pub value_reference: u32,
    /// Its type and unit.
    pub kind: Kind,
    /// The `causality` attribute.
    pub causality: Causality,
    /// The `variability` attribute.
    pub variability: Variability,
    /// The `initial` attribute, or None to leave it out.
    pub initial: Option<Initial>,
    /// The `description` attribute.
    pub description: String,
    /// The `start` attribute, or None for none (an instance then starts at 0 or false).
    pub start: Option<Value>,
    /// For outputs: the inputs it depends on at the same instant (direct feedthrough).
    pub depends_on: &'static [&'static str],
}

impl Variable {
    /// The independent variable `time` (s), value reference 0.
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

    /// A fixed parameter, `initial="exact"`, starting at `start`.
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

    /// This variable with `variability="tunable"`.
    pub fn tunable(mut self) -> Variable {
        self.variability = Variability::Tunable;
        self
    }

    /// A continuous Real input starting at `start`, in `unit` if any.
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

    /// A continuous Real output, `initial="calculated"`, in `unit` if any.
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

    /// A Boolean output (discrete, as FMI requires of Booleans), `initial="calculated"`.
    pub fn boolean_output(name: &'static str, vr: u32, description: &str) -> Variable {
        Variable {
            kind: Kind::Boolean,
            variability: Variability::Discrete,
            ..Variable::output(name, vr, None, description)
        }
    }

    /// This variable with `variability="discrete"`.
    pub fn discrete(mut self) -> Variable {
        self.variability = Variability::Discrete;
        self
    }

    /// This output with direct feedthrough from the inputs named `inputs`.
    pub fn depending_on(mut self, inputs: &'static [&'static str]) -> Variable {
        self.depends_on = inputs;
        self
    }

    /// The unit of a Real variable; None for other types and for Reals without one.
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
    /// The model's variable table.
    pub variables: &'a [Variable],
    /// One value per row of the table.
    pub data: &'a mut [Value],
}

/// A Real variable of a table, resolved once when a model is built (a name that is not in the
/// table fails there, in every model's build test, never in a step).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RealVar(usize);

/// A Boolean variable of a table, resolved once like [`RealVar`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BoolVar(usize);

impl Values<'_> {
    /// The Boolean variable `name`.
    pub fn bool_var(&self, name: &str) -> BoolVar {
        let i = self.index(name);
        assert!(
            matches!(self.variables[i].kind, Kind::Boolean),
            "`{name}` is not a Boolean"
        );
        BoolVar(i)
    }

    /// Sets `var` to `b`.
    pub fn set_bool(&mut self, var: BoolVar, b: bool) {
        self.data[var.0] = Value::Boolean(b);
    }

    /// The Real variable `name`.
    pub fn real_var(&self, name: &str) -> RealVar {
        let i = self.index(name);
        assert!(
            matches!(self.variables[i].kind, Kind::Real { .. }),
            "`{name}` is not a Real"
        );
        RealVar(i)
    }

    /// The current value of `var`.
    pub fn get(&self, var: RealVar) -> f64 {
        match self.data[var.0] {
            Value::Real(x) => x,
            other => unreachable!("a RealVar points at a Real, found {other:?}"),
        }
    }

    /// Sets `var` to `x`.
    pub fn set(&mut self, var: RealVar, x: f64) {
        self.data[var.0] = Value::Real(x);
    }

    /// The table index of the variable `name`; panics if the table has none.
    pub fn index(&self, name: &str) -> usize {
        self.variables
            .iter()
            .position(|v| v.name == name)
            .unwrap_or_else(|| panic!("the variable table has no `{name}`"))
    }

    /// The value of the Real variable `name`; panics if it is not a Real.
    pub fn real(&self, name: &str) -> f64 {
        match self.data[self.index(name)] {
            Value::Real(x) => x,
            other => panic!("`{name}` is not a Real: {other:?}"),
        }
    }

    /// The value of the Integer (or enumeration) variable `name`; panics if it is not one.
    pub fn integer(&self, name: &str) -> i32 {
        match self.data[self.index(name)] {
            Value::Integer(x) => x,
            other => panic!("`{name}` is not an Integer: {other:?}"),
        }
    }

    /// The value of the Boolean variable `name`; panics if it is not a Boolean.
    pub fn boolean(&self, name: &str) -> bool {
        match self.data[self.index(name)] {
            Value::Boolean(x) => x,
            other => panic!("`{name}` is not a Boolean: {other:?}"),
        }
    }
}
