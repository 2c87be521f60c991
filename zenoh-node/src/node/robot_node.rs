//! One robot's node: its control state and zenoh entities, and what each step publishes.

use crate::cdr::{Header, Message, Time, Twist, TwistStamped};
use crate::config::CmdVelType;
use crate::node::control::{RobotControl, Step};
use crate::node::source::SourcePublisher;
use crate::node::telemetry::Telemetry;
use crate::node::visualisation::Visualisation;
use crate::record::{Channel, RecordError, Recorder};
use crate::ros_graph::services::RosParameters;
use crate::sync::lock;
use crate::transport::keys::esc_key;
use crate::transport::publisher::RosPublisher;
use std::sync::{Arc, Mutex, OnceLock};
use std::time::Instant;
use zenoh::liveliness::LivelinessToken;
use zenoh::pubsub::{Publisher, Subscriber};
use zenoh::query::Queryable;
use zenoh::Wait;

/// Where an input or output is recorded, once recording starts ([`RobotNode::record`]).
pub(super) type Tap = Arc<OnceLock<(Arc<Recorder>, Channel)>>;

/// A recorded stream of one robot: its tap, ROS topic and type.
pub(super) struct Recorded {
    pub(super) tap: Tap,
    pub(super) topic: String,
    pub(super) ros_type: &'static str,
}

/// One robot: its control state and its zenoh entities.
pub struct RobotNode {
    /// ROS namespace of the robot's topics, without surrounding `/` (empty for none).
    pub namespace: String,
    /// Pose, measurement (if read), command last.
    pub(super) recorded: Vec<Recorded>,
    pub(super) telemetry_tap: Tap,
    /// The robot's control state, shared with the subscriber callbacks.
    pub control: Arc<Mutex<RobotControl>>,
    pub(super) period: f64,
    pub(super) cmd_vel: RosPublisher,
    pub(super) cmd_vel_type: CmdVelType,
    pub(super) telemetry: Publisher<'static>,
    pub(super) sim_time: bool,
    pub(super) _subscribers: Vec<Subscriber<()>>,
    pub(super) _params: Queryable<()>,
    pub(super) _ros_parameters: Option<RosParameters>,
    pub(super) _alive: LivelinessToken,
    pub(super) _graph: Vec<LivelinessToken>,
    pub(super) visualisation: Option<Visualisation>,
    /// `<ns>/esc/source`, with `law.rest = "auto"`.
    pub(super) source: Option<SourcePublisher>,
}

impl RobotNode {
    fn stamp(&self, t: f64) -> Time {
        if self.sim_time {
            Time::from_seconds(t)
        } else {
            let now = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH);
            Time::from_seconds(now.map_or(0.0, |d| d.as_secs_f64()))
        }
    }

    /// The cmd_vel sample for (v, Ω) at node time `t`.
    pub fn command_payload(&self, v: f64, omega: f64, t: f64) -> Vec<u8> {
        let twist = Twist::planar(v, omega);
        match self.cmd_vel_type {
            CmdVelType::Twist => twist.to_cdr(),
            CmdVelType::TwistStamped => TwistStamped {
                header: Header::new(self.stamp(t), "base_link"),
                twist,
            }
            .to_cdr(),
        }
    }

    /// Publishes (v, Ω), with the rmw_zenoh attachment when that is the flavour.
    pub fn publish_command(&self, v: f64, omega: f64, t: f64) {
        let payload = self.command_payload(v, omega, t);
        if let Some((recorder, channel)) = self.recorded.last().and_then(|r| r.tap.get()) {
            recorder.write(*channel, &payload);
        }
        self.cmd_vel.put(payload);
    }

    /// Records this robot's pose and measurement samples, commands and telemetry from now on.
    pub fn record(&self, recorder: &Arc<Recorder>) -> Result<(), RecordError> {
        for r in &self.recorded {
            let channel = recorder.ros_channel(&r.topic, r.ros_type)?;
            let _ = r.tap.set((recorder.clone(), channel));
        }
        let channel = recorder.telemetry_channel(&esc_key(&self.namespace, "telemetry"))?;
        let _ = self.telemetry_tap.set((recorder.clone(), channel));
        Ok(())
    }

    /// One control step at node time `t`: command, then telemetry. Returns the step and when
    /// the command's put returned.
    pub fn tick(&self, t: f64) -> (Step, Instant) {
        let (step, record) = {
            let mut c = lock(&self.control);
            let before = c.state;
            let step = c.step(t);
            if step.state != before {
                tracing::info!("{}: {} at t = {t:.3} s", self.label(), step.state.name());
            }
            if let Some(delay) = c.measured_delay.as_mut() {
                if let Some(tau_c) = delay.take_change() {
                    let age = delay.median_age_at_use().unwrap_or(f64::NAN);
                    tracing::info!(
                        "{}: delay compensation τc = {:.1} ms (median pose age at use {:.1} ms + half a control period)",
                        self.label(),
                        tau_c * 1e3,
                        age * 1e3
                    );
                }
            }
            let conflict = c.sources.conflict.map(|(input, _, _)| input);
            let mut record = Telemetry::new(&step, &c.counters, &c.pose_ages, c.enabled, conflict);
            record.delay_compensation = c.controller.law.delay_compensation;
            (step, record)
        };
        self.publish_command(step.v, step.omega, t);
        let commanded = Instant::now();
        let _ = self.telemetry.put(record.to_cbor()).wait();
        if let Some((recorder, channel)) = self.telemetry_tap.get() {
            if let Ok(json) = serde_json::to_vec(&record) {
                recorder.write(*channel, &json);
            }
        }
        if let Some(v) = &self.visualisation {
            v.publish(&step);
        }
        if let Some(source) = &self.source {
            source.publish(&step, self.stamp(t));
        }
        (step, commanded)
    }

    /// The pose age's median and 99th percentile, for the log.
    pub fn pose_age_summary(&self) -> String {
        let c = lock(&self.control);
        let ms = |q: f64| {
            c.pose_ages
                .quantile(q)
                .map_or("-".to_string(), |a| format!("{:.1} ms", 1e3 * a))
        };
        format!(
            "{}: pose age (node clock − header stamp) median {}, p99 {}; {} poses refused for their stamp",
            self.namespace,
            ms(0.5),
            ms(0.99),
            c.counters.stamp_rejected
        )
    }

    /// Zero velocity, a few times (the robot keeps the last command it hears).
    pub fn stop(&self, t: f64) {
        for _ in 0..3 {
            self.publish_command(0.0, 0.0, t);
        }
    }

    /// The control period, s.
    pub fn period(&self) -> f64 {
        self.period
    }

    /// The robot in log lines: its namespace, or `/` for none.
    fn label(&self) -> &str {
        if self.namespace.is_empty() {
            "/"
        } else {
            &self.namespace
        }
    }
}
