//! A running model: how it steps, ticks, is tuned and saves its state, and how it is built.

use super::table::Values;
use crate::error::ModelError;
use serde::de::DeserializeOwned;
use serde::Serialize;

/// How a step ended.
#[derive(Debug, Clone, PartialEq)]
pub enum StepEnd {
    /// The model reached the end of the step.
    Completed,
    /// The model stopped at `time` (model time) and cannot go on: `reason` says why.
    Stopped {
        /// The model time (s) at which it stopped.
        time: f64,
        /// Why it stopped.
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
    /// FMI 3.0 clocked operation ([`ModelInfo::clock`](crate::model::ModelInfo::clock)): from now on only [`Running::tick`]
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
    /// A copy of this model behind a new box.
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

/// Builds a running model from the current values of a table, or says why it cannot.
pub type Build = fn(&Values) -> Result<Box<dyn Running>, ModelError>;
