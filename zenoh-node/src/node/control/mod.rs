//! One robot's control step, free of any transport: the latest pose and measurement, the
//! watchdog, the enable switch and the core controller → the command to publish.
//! Every path that is not a healthy update commands zero velocity.

use crate::config::MeasurementSource;
pub use crate::config::SecondSource;
pub use crate::node::delay::Ages;
use crate::node::delay::MeasuredDelay;
use crate::node::watchdog::{Latest, Watchdog};
use esc_core::estimate::{SourceEstimate, SourceLocator};
use esc_core::law::RestPhase;
use esc_core::objective::{Field, Objective};
use esc_core::unicycle::{Command, Pose};
use esc_core::{Controller, ControllerError, Scenario};
use serde::{Deserialize, Serialize};

/// What the last step did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum State {
    /// No step yet.
    Waiting,
    /// A healthy step: the controller's command.
    Running,
    /// Switched off (`<ns>/esc/enable`): zero velocity.
    Disabled,
    /// An input J depends on is missing or older than the timeout.
    Stale,
    /// A non-finite input or a controller error.
    Fault,
}

impl State {
    /// The snake_case name, as in the telemetry (`running`).
    pub fn name(self) -> &'static str {
        match self {
            State::Waiting => "waiting",
            State::Running => "running",
            State::Disabled => "disabled",
            State::Stale => "stale",
            State::Fault => "fault",
        }
    }
}

/// The inputs whose publisher the node tracks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Input {
    /// The pose topic.
    Pose,
    /// The measurement topic.
    Measurement,
    /// The clock topic of `use_sim_time`, shared by every robot of the node.
    Clock,
}

impl Input {
    /// The input's name in log lines and the telemetry (`pose`, `measurement`, `clock`).
    pub fn name(self) -> &'static str {
        match self {
            Input::Pose => "pose",
            Input::Measurement => "measurement",
            Input::Clock => "clock",
        }
    }
}

/// The publisher (rmw_zenoh GID) first seen on each input, and the first conflict.
#[derive(Debug, Clone, Default)]
pub struct Sources {
    pose: Option<[u8; 16]>,
    measurement: Option<[u8; 16]>,
    clock: Option<[u8; 16]>,
    /// The input, its first publisher and the second one.
    pub conflict: Option<(Input, [u8; 16], [u8; 16])>,
}

fn hex(gid: &[u8; 16]) -> String {
    gid.iter().map(|b| format!("{b:02x}")).collect()
}

/// Message counters of one robot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Counters {
    /// Samples decoded and taken.
    pub received: u64,
    /// Samples that did not decode, carried non-finite values or a wrong attachment.
    pub rejected: u64,
    /// Steps that found their input stale.
    pub stale: u64,
    /// Of `rejected`, the poses whose header stamp was outside the window.
    #[serde(default)]
    pub stamp_rejected: u64,
}

/// The result of one step, for the publisher and the telemetry (its field names are the
/// telemetry's).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Step {
    /// Node time of the step, s.
    pub t: f64,
    /// Pose x, m (NaN without a pose).
    pub x: f64,
    /// Pose y, m (NaN without a pose).
    pub y: f64,
    /// J of the step (NaN when stale).
    #[serde(rename = "J")]
    pub j: f64,
    /// J̃ of the controller's last update (J after the high-pass filter).
    #[serde(rename = "J_tilde")]
    pub j_tilde: f64,
    /// The controller's filter state h (0 without the filter).
    pub h: f64,
    /// Commanded forward speed, m/s.
    pub v: f64,
    /// Commanded turn rate, rad/s.
    pub omega: f64,
    /// What the step did.
    pub state: State,
    /// Where the rest supervisor is: `seeking`, `settling` or `resting` (always `seeking`
    /// without `law.rest = "auto"`).
    #[serde(default, with = "rest_name")]
    pub rest: RestPhase,
    /// The source gets away faster than the law follows.
    #[serde(default)]
    pub lost: bool,
    /// Where the controller says the source is (settling or at rest): `source_x`, `source_y`
    /// and `source_radius`, the radius that holds the source with 99 % confidence, m.
    #[serde(flatten, with = "source_fields")]
    pub source: Option<SourceEstimate>,
}

/// A rest phase by its telemetry name (`seeking`, `settling`, `resting`).
mod rest_name {
    use esc_core::law::RestPhase;
    use serde::{Deserialize, Deserializer, Serializer};

    const NAMES: [(RestPhase, &str); 3] = [
        (RestPhase::Seeking, "seeking"),
        (RestPhase::Settling, "settling"),
        (RestPhase::Resting, "resting"),
    ];

    fn name(phase: RestPhase) -> &'static str {
        NAMES
            .iter()
            .find(|(p, _)| *p == phase)
            .map_or("seeking", |(_, n)| n)
    }

    pub fn serialize<S: Serializer>(phase: &RestPhase, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(name(*phase))
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<RestPhase, D::Error> {
        let text = String::deserialize(d)?;
        NAMES
            .iter()
            .find(|(_, n)| *n == text)
            .map(|(p, _)| *p)
            .ok_or_else(|| serde::de::Error::unknown_variant(&text, &["seeking", "settling", "resting"]))
    }
}

/// A source estimate as the telemetry's three optional fields.
mod source_fields {
    use esc_core::estimate::SourceEstimate;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    #[derive(Serialize, Deserialize, Default)]
    struct Fields {
        #[serde(default)]
        source_x: Option<f64>,
        #[serde(default)]
        source_y: Option<f64>,
        #[serde(default)]
        source_radius: Option<f64>,
    }

    pub fn serialize<S: Serializer>(e: &Option<SourceEstimate>, s: S) -> Result<S::Ok, S::Error> {
        Fields {
            source_x: e.map(|e| e.x),
            source_y: e.map(|e| e.y),
            source_radius: e.map(|e| e.radius),
        }
        .serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<SourceEstimate>, D::Error> {
        let f = Fields::deserialize(d)?;
        Ok(match (f.source_x, f.source_y, f.source_radius) {
            (Some(x), Some(y), Some(radius)) => Some(SourceEstimate { x, y, radius }),
            _ => None,
        })
    }
}

/// One robot's controller with its inputs.
#[derive(Debug, Clone)]
pub struct RobotControl {
    /// The core controller.
    pub controller: Controller,
    /// The scenario's objective: J from the pose with a `known` measurement.
    pub objective: Objective,
    /// Where J comes from.
    pub source: MeasurementSource,
    /// Input staleness check.
    pub watchdog: Watchdog,
    /// The enable switch; off commands zero velocity.
    pub enabled: bool,
    /// The law is evaluated at `t + lead` (the loop's known delay, s).
    pub lead: f64,
    /// The latest pose and its arrival time.
    pub pose: Option<Latest<Pose>>,
    /// The latest measured J and its arrival time.
    pub measurement: Option<Latest<f64>>,
    /// Message counters.
    pub counters: Counters,
    /// What the last step did.
    pub state: State,
    /// The ages of the poses that carried a stamp.
    pub pose_ages: Ages,
    /// The latest pose's age when it arrived and its arrival time (None: unstamped).
    pose_age: Option<(f64, f64)>,
    /// `delay_compensation = "measured"`: τc follows the pose age.
    pub measured_delay: Option<MeasuredDelay>,
    /// `(max_age, max_future)`: a pose stamped more than `max_age` before the node's clock or
    /// more than `max_future` after it is rejected (None: stamps are not checked).
    pub stamp_window: Option<(f64, f64)>,
    /// The publishers seen on the inputs (rmw_zenoh, whose samples name their publisher).
    pub sources: Sources,
    /// What a second publisher on an input does.
    pub second_source: SecondSource,
    /// The source estimate from the (pose, J) pairs of the running steps.
    pub locator: SourceLocator,
    last_t: Option<f64>,
}

impl RobotControl {
    /// The controller of `scenario`, J from `source`, inputs stale after `timeout` s.
    pub fn new(scenario: &Scenario, source: MeasurementSource, timeout: f64, enabled: bool) -> Self {
        Self {
            controller: Controller::from_scenario(scenario),
            objective: scenario.objective(),
            source,
            watchdog: Watchdog { timeout },
            enabled,
            lead: 0.0,
            pose: None,
            measurement: None,
            counters: Counters::default(),
            state: State::Waiting,
            pose_ages: Ages::default(),
            pose_age: None,
            measured_delay: None,
            stamp_window: None,
            sources: Sources::default(),
            second_source: SecondSource::Fault,
            locator: SourceLocator::for_scenario(scenario),
            last_t: None,
        }
    }

    /// Runs on with every key of `scenario` (a retuned one); a measured τc stays the measured one.
    pub fn retune(&mut self, scenario: &Scenario) {
        self.controller.retune(scenario);
        if let Some(delay) = &self.measured_delay {
            self.controller.law = self.controller.law.with_delay_compensation(delay.applied());
        }
    }

    /// A sample on `input` from publisher `gid`: the first publisher is remembered; another one
    /// is a conflict, and the first conflict returns the log line naming both.
    pub fn source_seen(&mut self, input: Input, gid: [u8; 16]) -> Option<String> {
        let first = match input {
            Input::Pose => &mut self.sources.pose,
            Input::Measurement => &mut self.sources.measurement,
            Input::Clock => &mut self.sources.clock,
        };
        let known = *first.get_or_insert(gid);
        if known == gid || self.sources.conflict.is_some() {
            return None;
        }
        self.sources.conflict = Some((input, known, gid));
        let what = match self.second_source {
            SecondSource::Fault => "zero velocity until the node restarts",
            SecondSource::Warn => "second_source = \"warn\": going on",
        };
        Some(format!(
            "a second publisher on the {} input: {} after {} ({what})",
            input.name(),
            hex(&gid),
            hex(&known)
        ))
    }

    /// A pose arrived at `now`; a non-finite one is kept (the next step commands zero) and counted.
    pub fn pose_arrived(&mut self, pose: Pose, now: f64) {
        let finite = [pose.x, pose.y, pose.theta].iter().all(|v| v.is_finite());
        self.pose = Some(self.counted(pose, finite, now));
        self.pose_age = None;
    }

    /// An input's value as it arrived at `now`, counted as received, or rejected when it is not
    /// finite (kept all the same: the next step commands zero).
    fn counted<T>(&mut self, value: T, finite: bool, now: f64) -> Latest<T> {
        match finite {
            true => self.counters.received += 1,
            false => self.counters.rejected += 1,
        }
        Latest { value, arrived: now }
    }

    /// A pose stamped `age` seconds before the node's clock arrived at `now`: its age is
    /// recorded, and outside the stamp window it is rejected and counted.
    pub fn stamped_pose_arrived(&mut self, pose: Pose, now: f64, age: f64) {
        if let Some((max_age, max_future)) = self.stamp_window {
            if !(age.is_finite() && (-max_future..=max_age).contains(&age)) {
                self.counters.rejected += 1;
                self.counters.stamp_rejected += 1;
                return;
            }
        }
        self.pose_arrived(pose, now);
        if age.is_finite() {
            self.pose_ages.push(age);
            self.pose_age = Some((age, now));
        }
    }

    /// A measured J arrived at `now`; a non-finite one is kept (the next step commands zero) and counted.
    pub fn measurement_arrived(&mut self, j: f64, now: f64) {
        self.measurement = Some(self.counted(j, j.is_finite(), now));
    }

    /// Inputs that arrived before the clock topic's first sample (stamped NaN) count as
    /// arriving at `t`, the first clock time the loop sees.
    pub fn clock_started(&mut self, t: f64) {
        if let Some(p) = self.pose.as_mut().filter(|p| p.arrived.is_nan()) {
            p.arrived = t;
        }
        if let Some(m) = self.measurement.as_mut().filter(|m| m.arrived.is_nan()) {
            m.arrived = t;
        }
    }

    /// Whether the input J comes from has ever arrived.
    pub fn has_inputs(&self) -> bool {
        match self.source {
            MeasurementSource::Known => self.pose.is_some(),
            MeasurementSource::Float32 | MeasurementSource::Float64 => self.measurement.is_some(),
        }
    }

    /// A sample that did not decode.
    pub fn rejected(&mut self) {
        self.counters.rejected += 1;
    }

    /// The clock went back (a simulator restarted): forget the inputs and the controller's history.
    pub fn restart(&mut self) {
        self.controller.reset();
        self.locator.reset();
        self.pose = None;
        self.measurement = None;
        self.last_t = None;
    }

    /// With a measured delay: the used pose's age at `t` updates τc.
    fn follow_measured_delay(&mut self, t: f64) {
        let (Some(delay), Some((age, arrived))) = (self.measured_delay.as_mut(), self.pose_age) else {
            return;
        };
        if let Some(tau_c) = delay.used(age + (t - arrived)) {
            self.controller.law = self.controller.law.with_delay_compensation(tau_c);
        }
    }

    /// The step at node time `t`.
    pub fn step(&mut self, t: f64) -> Step {
        if self.last_t.is_some_and(|last| t < last) {
            self.restart();
        }
        self.last_t = Some(t);
        let pose = self.pose.map(|p| p.value);
        let (x, y) = pose.map_or((f64::NAN, f64::NAN), |p| (p.x, p.y));
        let fresh_j = match self.source {
            MeasurementSource::Known => self
                .watchdog
                .is_fresh(&self.pose, t)
                .then(|| self.objective.value(x, y)),
            MeasurementSource::Float32 | MeasurementSource::Float64 => self
                .watchdog
                .is_fresh(&self.measurement, t)
                .then(|| self.measurement.map_or(f64::NAN, |m| m.value)),
        };
        if fresh_j.is_some() {
            self.follow_measured_delay(t);
        }
        let pose_ok = pose.is_none_or(|p| [p.x, p.y, p.theta].iter().all(|v| v.is_finite()));
        let spoofed = self.sources.conflict.is_some() && self.second_source == SecondSource::Fault;
        let (state, command, j) = match fresh_j {
            _ if !self.enabled => (State::Disabled, Command::STOP, fresh_j.unwrap_or(f64::NAN)),
            _ if spoofed => (State::Fault, Command::STOP, fresh_j.unwrap_or(f64::NAN)),
            None => {
                self.counters.stale += 1;
                (State::Stale, Command::STOP, f64::NAN)
            }
            Some(j) if !j.is_finite() || !pose_ok => (State::Fault, Command::STOP, j),
            Some(j) => match self.controller.update(t + self.lead, j) {
                Ok(c) => (State::Running, c, j),
                Err(ControllerError::TimeWentBack { .. }) => {
                    self.controller.reset();
                    match self.controller.update(t + self.lead, j) {
                        Ok(c) => (State::Running, c, j),
                        Err(_) => (State::Fault, Command::STOP, j),
                    }
                }
                Err(_) => (State::Fault, Command::STOP, j),
            },
        };
        self.state = state;
        if state == State::Running && x.is_finite() && y.is_finite() {
            let phase = self.controller.rest_state().phase;
            self.locator.observe(t + self.lead, phase, x, y, j);
        }
        let rest = self.controller.rest_state();
        Step {
            t,
            x,
            y,
            j,
            j_tilde: self.controller.j_tilde(),
            h: self.controller.filter_state(),
            v: command.v,
            omega: command.omega,
            state,
            rest: rest.phase,
            lost: rest.lost,
            source: self.locator.estimate(),
        }
    }
}

#[cfg(test)]
mod tests;
