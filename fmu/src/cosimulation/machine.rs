//! What an FMU state saves of an instance (its state, values and time), and how an FMI 3.0
//! importer runs it.

use super::state::State;
use crate::model::{start_values, ModelInfo, Value};

/// Everything of an instance that an FMU state saves and restores, except the running model.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Machine {
    /// Where the instance is in the state machine.
    pub state: State,
    /// The value of each variable of the table, by index.
    pub data: Vec<Value>,
    /// The start time of the experiment.
    pub start_time: f64,
    /// The stop time, if the importer gave one.
    pub stop_time: Option<f64>,
    /// The current communication point.
    pub time: f64,
    /// The model ended the run inside a step (FMI 2.0 fmi2Terminated, FMI 3.0
    /// terminateSimulation).
    pub stopped_by_model: bool,
    /// FMI 3.0: the input clock was set active in this Event Mode.
    #[serde(default)]
    pub clock_active: bool,
    /// FMI 3.0: the clock's interval was reported since initialisation.
    #[serde(default)]
    pub interval_reported: bool,
}

impl Machine {
    pub(super) fn new(info: &ModelInfo) -> Machine {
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
    /// `eventModeUsed`: the importer enters Event Mode (and ticks the input clock there).
    pub event_mode_used: bool,
    /// `earlyReturnAllowed`: a step may return early when the model stops inside it.
    pub early_return_allowed: bool,
}
