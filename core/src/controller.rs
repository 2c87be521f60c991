//! The sampled-data controller: measured J at time t → (v, Ω), with the high-pass filter's
//! state, the robot's limits and command quantisation. It is independent of any simulator:
//! the sampled simulation, the FMUs and the zenoh node all drive this type.

use crate::filter::HighPass;
use crate::law::{
    BoundedLaw, BoundedState, Order, RestMode, RestPhase, RestState, RestSupervisor, VelocityLaw,
};
use crate::scenario::Scenario;
use crate::unicycle::{Command, Limits, Quantisation};

/// Why an update produced no command (the caller must then send [`Command::STOP`]).
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum ControllerError {
    /// The measurement J is NaN or infinite.
    #[error("measurement J = {0} is not a finite number")]
    NonFiniteMeasurement(f64),
    /// The update time t is NaN or infinite.
    #[error("time t = {0} is not a finite number")]
    NonFiniteTime(f64),
    /// The update time is earlier than the previous update's.
    #[error("time went back from t = {previous} to t = {now}")]
    TimeWentBack {
        /// Time of the previous update, s.
        previous: f64,
        /// Time of this update, s.
        now: f64,
    },
    /// The law gave a NaN or infinite speed at time t (s).
    #[error("the law gave a non-finite speed at t = {0}")]
    NonFiniteCommand(f64),
}

/// What a controller remembers between updates (for FMU state save and restore).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ControllerState {
    /// High-pass filter state h (0 without the filter).
    pub filter_state: f64,
    /// Time and measured J of the last update, `(t, J)`.
    pub previous: Option<(f64, f64)>,
    /// J̃ of the last update.
    pub j_tilde: f64,
    /// The last command returned (STOP before the first update).
    pub command: Command,
    /// Error feedback's part of earlier commands not yet sent (zero when truncating).
    #[serde(default)]
    pub carried: Command,
    /// The bounded law's phase and running gradient size.
    #[serde(default)]
    pub bounded: BoundedState,
    /// The rest supervisor's state (`law.rest = "auto"`).
    #[serde(default)]
    pub rest: RestState,
}

/// The sampled-data controller: measured J at time t → command (v, Ω).
#[derive(Debug, Clone, PartialEq)]
pub struct Controller {
    /// The velocity law that gives v (replaced by the bounded law for `law.order = "bounded"`).
    pub law: VelocityLaw,
    /// The constant turn rate Ω the law pairs with, rad/s.
    pub turn_rate: f64,
    /// The robot's speed limits and command quanta.
    pub limits: Limits,
    /// How commands are put on the robot's quantisation grid.
    pub quantisation: Quantisation,
    filter: Option<HighPass>,
    initial_filter_state: f64,
    previous: Option<(f64, f64)>,
    j_tilde: f64,
    command: Command,
    carried: Command,
    /// `law.order = "bounded"`: the law that replaces `law`'s velocity, and its state.
    bounded: Option<BoundedLaw>,
    bounded_state: BoundedState,
    /// `law.rest = "auto"`: the supervisor that scales the speed to rest, and its state.
    rest: Option<RestSupervisor>,
    rest_state: RestState,
}

/// Whether the bounded law's G at rest is the readings' noise, `E|Δn|/Δt = 2σ/(√π Δt)` (within
/// a factor of two), the G a warm-up would measure again: a robot restarting on noisy readings
/// then drifts at once instead of standing a dither period (2 cm behind a lamp moving at
/// 3 cm/s). On readings without noise G decays at rest and the warm-up measures it afresh.
fn noise_sets_rate(law: &BoundedState, rest: &RestState, dt: f64) -> bool {
    let noise_rate = 2.0 * rest.noise_variance().sqrt() / (std::f64::consts::PI.sqrt() * dt);
    dt > 0.0 && law.rate > 0.0 && law.rate >= 0.5 * noise_rate
}

impl Controller {
    /// A controller of `law`, turn rate Ω (rad/s), an optional filter and `limits`, truncating commands.
    pub fn new(law: VelocityLaw, turn_rate: f64, filter: Option<HighPass>, limits: Limits) -> Self {
        Self {
            law,
            turn_rate,
            limits,
            quantisation: Quantisation::Truncate,
            initial_filter_state: filter.map_or(0.0, |f| f.h),
            filter,
            previous: None,
            j_tilde: 0.0,
            command: Command::STOP,
            carried: Command::STOP,
            bounded: None,
            bounded_state: BoundedState::default(),
            rest: None,
            rest_state: RestState::default(),
        }
    }

    /// The controller a scenario describes: its law, filter, limits and quantisation.
    pub fn from_scenario(s: &Scenario) -> Self {
        let filter = s.filter.enabled.then(|| HighPass::new(s.filter.e, s.filter.h0));
        Self {
            quantisation: s.control.quantisation,
            bounded: (s.law.order == Order::Bounded).then(|| s.bounded_law()),
            rest: (s.law.rest == RestMode::Auto).then_some(RestSupervisor {
                window: s.law.rest_window,
                decay: s.law.rest_decay,
                resolution: s.law.rest_resolution,
            }),
            ..Self::new(s.velocity_law(), s.law.omega, filter, s.limits())
        }
    }

    /// Takes over every key of scenario `s` (law, turn rate, filter, limits, quantisation,
    /// bounded law, rest supervisor) and goes on from the state it has: the next update runs
    /// with `s`'s gains on the filter, command and phase the earlier updates left.
    pub fn retune(&mut self, s: &Scenario) {
        let state = self.state();
        *self = Self::from_scenario(s);
        self.set_state(state);
    }

    /// The command for measurement `j_measured` taken at `t`. Between updates the filter
    /// integrates the previous measurement held constant.
    pub fn update(&mut self, t: f64, j_measured: f64) -> Result<Command, ControllerError> {
        self.check_sample(t, j_measured)?;
        if let (Some((previous, j_previous)), Some(f)) = (self.previous, &mut self.filter) {
            f.hold_step(j_previous, t - previous);
        }
        let j_tilde = match &self.filter {
            Some(f) => HighPass::output(f.e, f.h, j_measured),
            None => j_measured,
        };
        let (mut bounded_state, mut rest_state) = (self.bounded_state, self.rest_state);
        let scale = self.rest_scale(&mut bounded_state, &mut rest_state, t, j_measured);
        let v = match &self.bounded {
            Some(law) => law.update(&mut bounded_state, t, j_tilde),
            None => self.law.velocity_at(t, j_tilde),
        };
        if !v.is_finite() {
            return Err(ControllerError::NonFiniteCommand(t));
        }
        self.previous = Some((t, j_measured));
        self.bounded_state = bounded_state;
        self.rest_state = rest_state;
        self.j_tilde = j_tilde;
        if rest_state.phase == RestPhase::Resting {
            self.carried = Command::STOP;
            self.command = Command::STOP;
        } else {
            self.send(Command {
                v: v * scale,
                omega: self.turn_rate,
            });
        }
        Ok(self.command)
    }

    /// A sample the controller can take: finite, and not before the last one.
    fn check_sample(&self, t: f64, j_measured: f64) -> Result<(), ControllerError> {
        if !t.is_finite() {
            return Err(ControllerError::NonFiniteTime(t));
        }
        if !j_measured.is_finite() {
            return Err(ControllerError::NonFiniteMeasurement(j_measured));
        }
        match self.previous {
            Some((previous, _)) if t < previous => Err(ControllerError::TimeWentBack { previous, now: t }),
            _ => Ok(()),
        }
    }

    /// The rest supervisor's scale of the law's speed (1 without rest mode); on a restart the
    /// law starts afresh unless the noise already sets its rate.
    fn rest_scale(
        &self,
        bounded_state: &mut BoundedState,
        rest_state: &mut RestState,
        t: f64,
        j: f64,
    ) -> f64 {
        let Some(rest) = &self.rest else {
            return 1.0;
        };
        let (scale, restarted) = rest.update(rest_state, t, j, (self.command.v, self.command.omega));
        let dt = self.previous.map_or(0.0, |(previous, _)| t - previous);
        if restarted && !noise_sets_rate(bounded_state, rest_state, dt) {
            // The law starts afresh (the bounded law's warm-up measures G again), where it
            // stands: the phase is kept.
            *bounded_state = BoundedState {
                phase: bounded_state.phase,
                ..BoundedState::default()
            };
        }
        scale
    }

    /// Sends `wanted` through the robot's limits and the speed quantum.
    fn send(&mut self, wanted: Command) {
        self.command = match self.quantisation {
            Quantisation::Truncate => self.limits.apply(wanted),
            Quantisation::ErrorFeedback => {
                let (sent, carried) = self.limits.apply_with_feedback(wanted, self.carried);
                self.carried = carried;
                sent
            }
        };
    }

    /// Forgets the history: the next update starts the filter from its initial state.
    pub fn reset(&mut self) {
        if let Some(f) = &mut self.filter {
            f.h = self.initial_filter_state;
        }
        self.previous = None;
        self.j_tilde = 0.0;
        self.command = Command::STOP;
        self.carried = Command::STOP;
        self.bounded_state = BoundedState::default();
        self.rest_state = RestState::default();
    }

    /// The state to save (restore it with [`Controller::set_state`]).
    pub fn state(&self) -> ControllerState {
        ControllerState {
            filter_state: self.filter_state(),
            previous: self.previous,
            j_tilde: self.j_tilde,
            command: self.command,
            carried: self.carried,
            bounded: self.bounded_state,
            rest: self.rest_state,
        }
    }

    /// Restores a state from [`Controller::state`].
    pub fn set_state(&mut self, state: ControllerState) {
        if let Some(f) = &mut self.filter {
            f.h = state.filter_state;
        }
        self.previous = state.previous;
        self.j_tilde = state.j_tilde;
        self.command = state.command;
        self.carried = state.carried;
        self.bounded_state = state.bounded;
        self.rest_state = state.rest;
    }

    /// The filter state h (0 without the filter).
    pub fn filter_state(&self) -> f64 {
        self.filter.map_or(0.0, |f| f.h)
    }

    /// J̃ of the last update.
    pub fn j_tilde(&self) -> f64 {
        self.j_tilde
    }

    /// The rest supervisor's state (the default, seeking, without `law.rest = "auto"`).
    pub fn rest_state(&self) -> &RestState {
        &self.rest_state
    }

    /// Whether the controller is at rest (sending STOP and watching the readings).
    pub fn at_rest(&self) -> bool {
        self.rest_state.phase == RestPhase::Resting
    }

    /// The last command returned by [`Controller::update`] (STOP before the first).
    pub fn command(&self) -> Command {
        self.command
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::presets::preset;

    #[test]
    fn first_command_is_the_papers_v0() {
        let mut c = Controller::from_scenario(&preset("table2").unwrap());
        let cmd = c.update(0.0, 0.2592).unwrap();
        assert!((cmd.v - 0.2199).abs() < 1e-4 && cmd.omega == 1.4);
    }

    #[test]
    fn bad_inputs_are_errors_and_leave_the_state_alone() {
        let mut c = Controller::from_scenario(&preset("table2").unwrap());
        c.update(0.0, 0.2592).unwrap();
        let h = c.filter_state();
        assert!(matches!(
            c.update(0.02, f64::NAN),
            Err(ControllerError::NonFiniteMeasurement(_))
        ));
        assert!(matches!(
            c.update(-1.0, 0.2),
            Err(ControllerError::TimeWentBack { .. })
        ));
        assert_eq!(c.filter_state(), h);
        c.update(0.02, 0.2592).unwrap();
        // h after 0.02 s of J = 0.2592 held, e = 1: 0.2592 (1 − e^−0.02).
        assert!((c.filter_state() - 0.2592 * (1.0 - (-0.02f64).exp())).abs() < 1e-15);
    }

    #[test]
    fn limits_apply_to_the_command() {
        let mut s = preset("table1").unwrap();
        s.robot.v_max = 0.22;
        let mut c = Controller::from_scenario(&s);
        assert_eq!(c.update(0.0, 0.2592).unwrap().v, 0.22);
        c.reset();
        assert_eq!(c.command(), Command::STOP);
    }
}
