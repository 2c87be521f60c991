//! One virtual robot: its cmd_vel subscriber, its pose, and the odom, pose and sensor samples
//! it publishes.

use super::config::{Sensor, SimRobotConfig};
use crate::cdr::{
    Covariance, Float32, Float64, Header, Message, Odometry, Pose as RosPose, PoseStamped,
    PoseWithCovariance, Quaternion, Time, Twist, TwistStamped, TwistWithCovariance, Vector3,
};
use crate::config::CmdVelType;
use crate::sync::lock;
use crate::transport::keys::{admits, topic_name, Flavour};
use crate::transport::publisher::{Delivery, RosPublisher};
use crate::transport::session::{declare_error, SessionError};
use esc_core::measurement::{quantise, HeldNoise, SensorLag};
use esc_core::objective::{Field, Motion, Objective};
use esc_core::unicycle::{Command, Limits, Pose};
use esc_core::Scenario;
use std::collections::VecDeque;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use zenoh::pubsub::Subscriber;

/// Commands as they arrive: (arrival sim time, command), and counters.
#[derive(Debug, Default)]
pub(super) struct Inbox {
    pending: Vec<(f64, Command)>,
    pub(super) received: u64,
    rejected: u64,
}

/// Something that happens every `period` of sim time.
#[derive(Debug, Clone, Copy)]
struct Every {
    period: f64,
    next: f64,
    /// The time it last fired: a step published again fires again.
    fired: Option<f64>,
}

impl Every {
    fn new(rate_hz: f64) -> Self {
        Self {
            period: 1.0 / rate_hz,
            next: 0.0,
            fired: None,
        }
    }

    fn due(&mut self, t: f64) -> bool {
        if self.fired == Some(t) {
            return true;
        }
        if t + 1e-9 >= self.next {
            self.fired = Some(t);
            self.next += self.period;
            if self.next <= t {
                self.next = t + self.period;
            }
            true
        } else {
            false
        }
    }
}

/// One virtual robot's state and zenoh entities.
pub struct SimRobot {
    /// The simulated pose (x, y in m, θ in rad).
    pub pose: Pose,
    /// The command being executed, after the model's limits (zero after the command timeout).
    pub executed: Command,
    objective: Objective,
    /// The source's motion (`objective.motion`).
    motion: Motion,
    limits: Limits,
    /// The sensor's lag, noise and quantum (`measurement.lag`, `noise_variance`, `quantum`).
    lag: Option<SensorLag>,
    noise: Option<HeldNoise>,
    quantum: f64,
    delay: f64,
    timeout: f64,
    queue: VecDeque<(f64, Command)>,
    last_command: f64,
    pub(super) inbox: Arc<Mutex<Inbox>>,
    /// Notified on each command (a lockstep simulator waits on it).
    pub(super) arrival: Arc<Condvar>,
    odom: RosPublisher,
    odom_every: Every,
    pose_out: Option<RosPublisher>,
    sensor: Option<(Sensor, RosPublisher, Every)>,
    _cmd_vel: Subscriber<()>,
}

fn command_of(t: &Twist) -> Command {
    let c = Command {
        v: t.linear.x,
        omega: t.angular.z,
    };
    if c.v.is_finite() && c.omega.is_finite() {
        c
    } else {
        Command::STOP
    }
}

/// The cmd_vel subscriber: decoded commands go to `inbox`, stamped with the sim time
/// (`sim_time`, f64 bits, s), and each arrival notifies `arrival`.
async fn subscribe_commands(
    session: &zenoh::Session,
    flavour: Flavour,
    cfg: &SimRobotConfig,
    sim_time: Arc<AtomicU64>,
    (inbox, arrival): (Arc<Mutex<Inbox>>, Arc<Condvar>),
) -> Result<Subscriber<()>, SessionError> {
    let cmd_name = topic_name(cfg.namespace.trim_matches('/'), &cfg.cmd_vel_topic);
    let cmd_key = cfg.cmd_vel_type.message_type().topic_key(flavour, &cmd_name);
    let stamped = cfg.cmd_vel_type == CmdVelType::TwistStamped;
    session
        .declare_subscriber(cmd_key.clone())
        .callback(move |sample| {
            let bytes = sample.payload().to_bytes();
            let attachment = sample.attachment().map(|a| a.to_bytes());
            // rmw_zenoh drops a sample without its attachment, as the robot's rmw would.
            let decoded = admits(flavour, attachment.as_deref())
                .then(|| match stamped {
                    true => TwistStamped::from_cdr(&bytes).map(|m| m.twist).ok(),
                    false => Twist::from_cdr(&bytes).ok(),
                })
                .flatten();
            let now = f64::from_bits(sim_time.load(Ordering::Acquire));
            let mut inbox = lock(&inbox);
            match decoded {
                Some(twist) => {
                    inbox.received += 1;
                    inbox.pending.push((now, command_of(&twist)));
                }
                None => inbox.rejected += 1,
            }
            arrival.notify_all();
        })
        .await
        .map_err(|e| declare_error(&cmd_key, e))
}

/// The robot's publishers: odom, the optional pose and the optional sensor.
struct Outputs {
    odom: RosPublisher,
    pose_out: Option<RosPublisher>,
    sensor: Option<(Sensor, RosPublisher, Every)>,
}

impl Outputs {
    async fn declare(
        session: &zenoh::Session,
        flavour: Flavour,
        cfg: &SimRobotConfig,
        delivery: Delivery,
    ) -> Result<Self, SessionError> {
        let name = |topic: &str| topic_name(cfg.namespace.trim_matches('/'), topic);
        let odom =
            RosPublisher::declare::<Odometry>(session, flavour, &name(&cfg.odom_topic), delivery).await?;
        let pose_out = match &cfg.pose_topic {
            Some(p) => {
                Some(RosPublisher::declare::<PoseStamped>(session, flavour, &name(p), delivery).await?)
            }
            None => None,
        };
        let sensor_name = name(&cfg.sensor_topic);
        let sensor = match cfg.sensor {
            Sensor::None => None,
            Sensor::Float32 => {
                Some(RosPublisher::declare::<Float32>(session, flavour, &sensor_name, delivery).await?)
            }
            Sensor::Float64 => {
                Some(RosPublisher::declare::<Float64>(session, flavour, &sensor_name, delivery).await?)
            }
        };
        Ok(Self {
            odom,
            pose_out,
            sensor: sensor.map(|p| (cfg.sensor, p, Every::new(cfg.sensor_rate_hz))),
        })
    }
}

impl SimRobot {
    /// Declares the robot's cmd_vel subscriber and its odom, pose and sensor publishers; it
    /// starts at the scenario's initial pose, and `sim_time` (f64 bits, s) times command arrivals.
    pub async fn declare(
        session: &zenoh::Session,
        flavour: Flavour,
        cfg: &SimRobotConfig,
        scenario: &Scenario,
        sim_time: Arc<AtomicU64>,
        delivery: Delivery,
    ) -> Result<Self, SessionError> {
        let inbox = Arc::new(Mutex::new(Inbox::default()));
        let arrival = Arc::new(Condvar::new());
        let signals = (inbox.clone(), arrival.clone());
        let cmd_vel = subscribe_commands(session, flavour, cfg, sim_time, signals).await?;
        let outputs = Outputs::declare(session, flavour, cfg, delivery).await?;
        let (m, r) = (&scenario.measurement, &scenario.robot);
        Ok(Self {
            pose: Pose {
                x: r.x0,
                y: r.y0,
                theta: r.theta0,
            },
            executed: Command::STOP,
            objective: scenario.objective(),
            motion: scenario.motion(),
            limits: scenario.limits(),
            lag: (m.lag > 0.0).then(|| SensorLag::new(m.lag, scenario.objective().value(r.x0, r.y0))),
            noise: (m.noise_variance > 0.0)
                .then(|| HeldNoise::new(m.noise_variance, m.noise_sample_time, m.seed)),
            quantum: m.quantum,
            delay: cfg.command_delay,
            timeout: cfg.command_timeout,
            queue: VecDeque::new(),
            last_command: f64::NEG_INFINITY,
            inbox,
            arrival,
            odom: outputs.odom,
            odom_every: Every::new(cfg.odom_rate_hz),
            pose_out: outputs.pose_out,
            sensor: outputs.sensor,
            _cmd_vel: cmd_vel,
        })
    }

    /// Commands received and rejected so far.
    pub fn counters(&self) -> (u64, u64) {
        let i = lock(&self.inbox);
        (i.received, i.rejected)
    }

    /// The sensor reading at the current pose and time `t`: the field where the source is
    /// now, through the sensor's lag, plus noise, on the ADC's quantum.
    pub fn reading(&mut self, t: f64) -> f64 {
        let (dx, dy) = self.motion.displacement(t);
        let j = self.objective.value(self.pose.x - dx, self.pose.y - dy);
        let lagged = self.lag.as_mut().map_or(j, |lag| lag.advance(t, j));
        quantise(
            lagged + self.noise.as_mut().map_or(0.0, |n| n.at(t)),
            self.quantum,
        )
    }

    /// Takes the commands that have arrived and are due at `t` (after the command delay).
    fn take_commands(&mut self, t: f64) {
        let arrived = std::mem::take(&mut lock(&self.inbox).pending);
        self.queue
            .extend(arrived.into_iter().map(|(at, c)| (at + self.delay, c)));
        while self.queue.front().is_some_and(|(at, _)| *at <= t) {
            let (at, c) = self.queue.pop_front().expect("checked");
            self.executed = self.limits.apply(c);
            self.last_command = at;
        }
        if t - self.last_command > self.timeout {
            self.executed = Command::STOP;
        }
    }

    /// Publishes what is due at `t` (odom, pose, sensor).
    pub fn publish(&mut self, t: f64) {
        self.take_commands(t);
        let stamp = Time::from_seconds(t);
        let ros_pose = RosPose {
            position: Vector3 {
                x: self.pose.x,
                y: self.pose.y,
                z: 0.0,
            },
            orientation: Quaternion::from_yaw(self.pose.theta),
        };
        if self.odom_every.due(t) {
            let odom = Odometry {
                header: Header::new(stamp, "odom"),
                child_frame_id: "base_footprint".into(),
                pose: PoseWithCovariance {
                    pose: ros_pose,
                    covariance: Covariance::default(),
                },
                twist: TwistWithCovariance {
                    twist: Twist::planar(self.executed.v, self.executed.omega),
                    covariance: Covariance::default(),
                },
            };
            self.odom.put(odom.to_cdr());
            if let Some(p) = &self.pose_out {
                let msg = PoseStamped {
                    header: Header::new(stamp, "map"),
                    pose: ros_pose,
                };
                p.put(msg.to_cdr());
            }
        }
        if self.sensor.as_mut().is_some_and(|(_, _, every)| every.due(t)) {
            let j = self.reading(t);
            let (kind, publisher, _) = self.sensor.as_ref().expect("checked");
            match kind {
                Sensor::Float32 => publisher.put(Float32 { data: j as f32 }.to_cdr()),
                _ => publisher.put(Float64 { data: j }.to_cdr()),
            }
        }
    }

    /// Takes the commands due at `t` and integrates to `t + dt`.
    pub fn advance(&mut self, t: f64, dt: f64) {
        self.take_commands(t);
        self.pose = self.pose.advanced(self.executed, dt);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_fires_at_its_rate() {
        let mut e = Every::new(20.0);
        let fired = (0..100).filter(|k| e.due(f64::from(*k) * 0.01)).count();
        assert_eq!(fired, 20);
        // A step published again (a lockstep simulator holding t) publishes the same things.
        let mut e = Every::new(20.0);
        assert!(e.due(0.0) && e.due(0.0) && !e.due(0.01) && e.due(0.05) && e.due(0.05));
    }
}
