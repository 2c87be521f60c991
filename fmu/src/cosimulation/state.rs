//! The status codes, the FMI versions and the states of the co-simulation state machine.

/// `fmi2Status` and `fmi3Status` (the same numbers; this library never returns Pending).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    /// All well.
    Ok = 0,
    /// Done, but something is worth a look (logged).
    Warning = 1,
    /// The step was not completed as asked (FMI 2.0: the model stopped inside it).
    Discard = 2,
    /// The call failed; the instance is in the Error state.
    Error = 3,
    /// The instance is unusable; only FreeInstance is legal.
    Fatal = 4,
}

/// Which FMI version's ABI an instance was created through.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Version {
    /// FMI 2.0 (`fmi2*` functions).
    Fmi2,
    /// FMI 3.0 (`fmi3*` functions).
    Fmi3,
}

impl Version {
    pub(super) fn prefix(self) -> &'static str {
        match self {
            Version::Fmi2 => "fmi2",
            Version::Fmi3 => "fmi3",
        }
    }

    /// What the version's headers call the value-reference and value arrays of a getter.
    pub(super) fn array_names(self) -> (&'static str, &'static str) {
        match self {
            Version::Fmi2 => ("vr[]", "value[]"),
            Version::Fmi3 => ("valueReferences[]", "values[]"),
        }
    }
}

/// The states of both versions' co-simulation state machines.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum State {
    /// After Instantiate or Reset.
    Instantiated,
    /// Between EnterInitializationMode and ExitInitializationMode.
    InitializationMode,
    /// FMI 2.0 stepComplete, FMI 3.0 Step Mode.
    StepComplete,
    /// The model ended the run inside a step (a divergence, the target reached): FMI 2.0
    /// stepFailed after fmi2Discard, FMI 3.0 after a step that asked to terminate.
    StepFailed,
    /// FMI 2.0 stepCanceled (never reached: steps never run asynchronously).
    StepCanceled,
    /// FMI 3.0 Event Mode.
    EventMode,
    /// After Terminate.
    Terminated,
    /// After a call returned Error: see the module documentation for what is still legal.
    Error,
    /// After a call returned Fatal: only FreeInstance is legal.
    Fatal,
}

impl State {
    /// This state's bit in a mask of the states a function is legal in.
    pub const fn bit(self) -> u32 {
        1 << self as u32
    }
}

/// The bit of each state, for the masks of the states a function is legal in.
pub mod bits {
    use super::State;

    /// [`State::Instantiated`].
    pub const INSTANTIATED: u32 = State::Instantiated.bit();
    /// [`State::InitializationMode`].
    pub const INITIALIZATION_MODE: u32 = State::InitializationMode.bit();
    /// [`State::StepComplete`] (FMI 3.0 Step Mode).
    pub const STEP_COMPLETE: u32 = State::StepComplete.bit();
    /// [`State::StepFailed`].
    pub const STEP_FAILED: u32 = State::StepFailed.bit();
    /// [`State::StepCanceled`].
    pub const STEP_CANCELED: u32 = State::StepCanceled.bit();
    /// [`State::EventMode`].
    pub const EVENT_MODE: u32 = State::EventMode.bit();
    /// [`State::Terminated`].
    pub const TERMINATED: u32 = State::Terminated.bit();
    /// [`State::Error`].
    pub const ERROR: u32 = State::Error.bit();
}
