//! `esc-robot-sim`: a virtual TurtleBot on the same topics and formats as a real one. It
//! takes cmd_vel (with the model's limits and 0.01 truncation, an optional command delay and
//! the 500 ms heartbeat), integrates the unicycle exactly over each step, and publishes odom,
//! an optional PoseStamped, an optional sensor reading of a core objective (with noise) and
//! the clock, at a chosen multiple of real time.

use crate::cdr::{
    Clock, Covariance, Float32, Float64, Header, Message, Odometry, Pose as RosPose, PoseStamped,
    PoseWithCovariance, Quaternion, Time, Twist, TwistStamped, TwistWithCovariance, Vector3,
};
use crate::config::{
    build_scenario, check_name, invalid, read_document, resolve, CmdVelType, ConfigError, RobotModel,
    ScenarioOverrides, TransportConfig,
};
use crate::keys::{admits, topic_name, Flavour};
use crate::publisher::{Delivery, RosPublisher};
use crate::session::{declare_error, SessionError};
use crate::sync::lock;
use esc_core::measurement::HeldNoise;
use esc_core::objective::{Field, Objective};
use esc_core::unicycle::{Command, Limits, Pose};
use esc_core::Scenario;
use serde::Deserialize;
use std::collections::VecDeque;
use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::time::{Duration, Instant};
use zenoh::pubsub::Subscriber;

/// The sensor a virtual robot carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Sensor {
    None,
    Float32,
    Float64,
}

/// One virtual robot.
#[derive(Debug, Clone, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimRobotConfig {
    pub namespace: String,
    pub model: RobotModel,
    pub cmd_vel_type: CmdVelType,
    pub cmd_vel_topic: String,
    pub odom_topic: String,
    pub odom_rate_hz: f64,
    /// Also publish a geometry_msgs/PoseStamped (frame `map`) on this topic.
    pub pose_topic: Option<String>,
    pub sensor: Sensor,
    pub sensor_topic: String,
    pub sensor_rate_hz: f64,
    /// Commands take effect this long after they arrive, s.
    pub command_delay: f64,
    /// Without a command for this long the robot stops (TurtleBot3: 0.5 s), s.
    pub command_timeout: f64,
    /// The core preset: initial pose (`robot.x0`…), objective, noise (`measurement.*`).
    pub preset: String,
    pub scenario: ScenarioOverrides,
}

impl Default for SimRobotConfig {
    fn default() -> Self {
        Self {
            namespace: String::new(),
            model: RobotModel::Burger,
            cmd_vel_type: CmdVelType::Twist,
            cmd_vel_topic: "cmd_vel".into(),
            odom_topic: "odom".into(),
            odom_rate_hz: 20.0,
            pose_topic: None,
            sensor: Sensor::None,
            sensor_topic: "light".into(),
            sensor_rate_hz: 50.0,
            command_delay: 0.0,
            command_timeout: 0.5,
            preset: "table2".into(),
            scenario: ScenarioOverrides::new(),
        }
    }
}

/// The whole `esc-robot-sim` file.
#[derive(Debug, Clone, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimConfig {
    #[serde(flatten)]
    pub transport: TransportConfig,
    /// Simulated seconds per wall-clock second.
    pub speedup: f64,
    /// Integration and clock step, simulated s.
    pub step: f64,
    pub publish_clock: bool,
    /// Stop after this much simulated time, s.
    pub t_end: Option<f64>,
    /// At this rate (the controller's), wait after the clock for each robot's command before
    /// stepping on (at most 1 s of wall time): a command then acts from the step it answers,
    /// whatever the machine's load, like a sampled-data loop without transport delay. Time
    /// also holds at 0, republished every 50 ms, until every robot's first command (at most
    /// `lockstep_start_timeout`), so that a run from a node started later is the core's
    /// sampled simulation.
    pub lockstep_hz: Option<f64>,
    /// Wall seconds a lockstep simulator holds t = 0 for the first commands.
    pub lockstep_start_timeout: f64,
    pub robots: Vec<SimRobotConfig>,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            transport: TransportConfig::default(),
            speedup: 1.0,
            step: 0.01,
            publish_clock: true,
            t_end: None,
            lockstep_hz: None,
            lockstep_start_timeout: 60.0,
            robots: vec![SimRobotConfig::default()],
        }
    }
}

fn positive(field: String, v: f64) -> Result<(), ConfigError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(invalid(field, v, "must be a finite number > 0"))
    }
}

impl SimConfig {
    pub fn from_file(path: &Path) -> Result<Self, ConfigError> {
        let mut c: SimConfig = read_document(path)?;
        c.transport.zenoh_config = resolve(path, c.transport.zenoh_config.take());
        Ok(c)
    }

    /// Checks everything; each robot's scenario.
    pub fn validate(&self) -> Result<(Flavour, Vec<Scenario>), ConfigError> {
        let flavour = self.transport.flavour()?;
        positive("speedup".into(), self.speedup)?;
        positive("step".into(), self.step)?;
        if let Some(t) = self.t_end {
            positive("t_end".into(), t)?;
        }
        if let Some(hz) = self.lockstep_hz {
            positive("lockstep_hz".into(), hz)?;
        }
        positive("lockstep_start_timeout".into(), self.lockstep_start_timeout)?;
        if self.robots.is_empty() {
            return Err(invalid("robots", "[]", "list at least one robot"));
        }
        let mut scenarios = Vec::new();
        for (i, r) in self.robots.iter().enumerate() {
            let f = |k: &str| format!("robots[{i}].{k}");
            check_name(&f("namespace"), &r.namespace, true)?;
            check_name(&f("cmd_vel_topic"), &r.cmd_vel_topic, false)?;
            check_name(&f("odom_topic"), &r.odom_topic, false)?;
            check_name(&f("sensor_topic"), &r.sensor_topic, false)?;
            if let Some(p) = &r.pose_topic {
                check_name(&f("pose_topic"), p, false)?;
            }
            positive(f("odom_rate_hz"), r.odom_rate_hz)?;
            positive(f("sensor_rate_hz"), r.sensor_rate_hz)?;
            positive(f("command_timeout"), r.command_timeout)?;
            if !(r.command_delay.is_finite() && r.command_delay >= 0.0) {
                return Err(invalid(
                    f("command_delay"),
                    r.command_delay,
                    "must be a finite number ≥ 0",
                ));
            }
            scenarios.push(build_scenario(
                &f("scenario"),
                &r.preset,
                r.model,
                50.0,
                &r.scenario,
            )?);
        }
        Ok((flavour, scenarios))
    }
}

/// Commands as they arrive: (arrival sim time, command), and counters.
#[derive(Debug, Default)]
struct Inbox {
    pending: Vec<(f64, Command)>,
    received: u64,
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
    pub pose: Pose,
    pub executed: Command,
    objective: Objective,
    limits: Limits,
    noise: Option<HeldNoise>,
    delay: f64,
    timeout: f64,
    queue: VecDeque<(f64, Command)>,
    last_command: f64,
    inbox: Arc<Mutex<Inbox>>,
    /// Notified on each command (a lockstep simulator waits on it).
    arrival: Arc<Condvar>,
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

impl SimRobot {
    pub async fn declare(
        session: &zenoh::Session,
        flavour: Flavour,
        cfg: &SimRobotConfig,
        scenario: &Scenario,
        sim_time: Arc<AtomicU64>,
        delivery: Delivery,
    ) -> Result<Self, SessionError> {
        let ns = cfg.namespace.trim_matches('/');
        let inbox = Arc::new(Mutex::new(Inbox::default()));
        let cmd_name = topic_name(ns, &cfg.cmd_vel_topic);
        let cmd_key = cfg.cmd_vel_type.message_type().topic_key(flavour, &cmd_name);
        let stamped = cfg.cmd_vel_type == CmdVelType::TwistStamped;
        let arrival = Arc::new(Condvar::new());
        let (sink, notify) = (inbox.clone(), arrival.clone());
        let cmd_vel = session
            .declare_subscriber(cmd_key.clone())
            .callback(move |sample| {
                let bytes = sample.payload().to_bytes();
                let attachment = sample.attachment().map(|a| a.to_bytes());
                // rmw_zenoh drops a sample without its attachment, as the robot's rmw would.
                let decoded = admits(flavour, attachment.as_deref())
                    .then(|| {
                        if stamped {
                            TwistStamped::from_cdr(&bytes).map(|m| m.twist).ok()
                        } else {
                            Twist::from_cdr(&bytes).ok()
                        }
                    })
                    .flatten();
                let now = f64::from_bits(sim_time.load(Ordering::Acquire));
                let mut inbox = lock(&sink);
                match decoded {
                    Some(twist) => {
                        inbox.received += 1;
                        inbox.pending.push((now, command_of(&twist)));
                    }
                    None => inbox.rejected += 1,
                }
                notify.notify_all();
            })
            .await
            .map_err(|e| declare_error(&cmd_key, e))?;
        let odom =
            RosPublisher::declare::<Odometry>(session, flavour, &topic_name(ns, &cfg.odom_topic), delivery)
                .await?;
        let pose_out = match &cfg.pose_topic {
            Some(p) => Some(
                RosPublisher::declare::<PoseStamped>(session, flavour, &topic_name(ns, p), delivery).await?,
            ),
            None => None,
        };
        let sensor_name = topic_name(ns, &cfg.sensor_topic);
        let sensor = match cfg.sensor {
            Sensor::None => None,
            Sensor::Float32 => {
                Some(RosPublisher::declare::<Float32>(session, flavour, &sensor_name, delivery).await?)
            }
            Sensor::Float64 => {
                Some(RosPublisher::declare::<Float64>(session, flavour, &sensor_name, delivery).await?)
            }
        }
        .map(|p| (cfg.sensor, p, Every::new(cfg.sensor_rate_hz)));
        let m = &scenario.measurement;
        let r = &scenario.robot;
        Ok(Self {
            pose: Pose {
                x: r.x0,
                y: r.y0,
                theta: r.theta0,
            },
            executed: Command::STOP,
            objective: scenario.objective(),
            limits: scenario.limits(),
            noise: (m.noise_variance > 0.0)
                .then(|| HeldNoise::new(m.noise_variance, m.noise_sample_time, m.seed)),
            delay: cfg.command_delay,
            timeout: cfg.command_timeout,
            queue: VecDeque::new(),
            last_command: f64::NEG_INFINITY,
            inbox,
            arrival,
            odom,
            odom_every: Every::new(cfg.odom_rate_hz),
            pose_out,
            sensor,
            _cmd_vel: cmd_vel,
        })
    }

    /// Commands received and rejected so far.
    pub fn counters(&self) -> (u64, u64) {
        let i = lock(&self.inbox);
        (i.received, i.rejected)
    }

    /// The sensor reading at the current pose and time `t`.
    pub fn reading(&mut self, t: f64) -> f64 {
        let j = self.objective.value(self.pose.x, self.pose.y);
        j + self.noise.as_mut().map_or(0.0, |n| n.at(t))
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

/// How long a lockstep simulator waits for a command before it steps on without one.
const LOCKSTEP_WAIT: Duration = Duration::from_secs(1);
/// How often it republishes while it holds time at 0 for the first commands.
const LOCKSTEP_REPUBLISH: Duration = Duration::from_millis(50);
const LOCKSTEP_SPIN: Duration = Duration::from_micros(500);

/// Waits until every robot that has ever had a command has received one since `before` (or
/// `limit` passes): a robot no node drives does not hold the others.
fn await_commands(robots: &[SimRobot], before: &[u64], limit: Duration) {
    let driven: Vec<(&SimRobot, u64)> = robots
        .iter()
        .zip(before)
        .filter(|(r, _)| r.counters().0 > 0)
        .map(|(r, b)| (r, *b))
        .collect();
    let end = Instant::now() + limit;
    // Spin first: the answer usually comes within a few hundred µs, and a thread put to sleep
    // (a halted vCPU on a VM) takes tens of µs more to wake.
    let spin_end = Instant::now() + LOCKSTEP_SPIN;
    while Instant::now() < spin_end {
        if driven.iter().all(|(r, b)| r.counters().0 > *b) {
            return;
        }
        std::hint::spin_loop();
    }
    for (r, b) in driven {
        let mut inbox = lock(&r.inbox);
        while inbox.received <= b {
            let left = end.saturating_duration_since(Instant::now());
            if left.is_zero() {
                return;
            }
            inbox = r
                .arrival
                .wait_timeout(inbox, left)
                .unwrap_or_else(|p| p.into_inner())
                .0;
        }
    }
}

/// The simulation loop on this thread: publishes, steps, keeps pace with `speedup`, until
/// `t_end` or `shutdown`. Returns the final simulated time.
pub fn run(
    robots: &mut [SimRobot],
    clock: Option<&RosPublisher>,
    sim_time: &AtomicU64,
    config: &SimConfig,
    shutdown: &AtomicBool,
) -> f64 {
    let mut start = Instant::now();
    let mut k: u64 = 0;
    let mut last_lockstep = None;
    loop {
        let t = k as f64 * config.step;
        sim_time.store(t.to_bits(), Ordering::Release);
        if shutdown.load(Ordering::Relaxed) || config.t_end.is_some_and(|end| t > end + 1e-9) {
            return t;
        }
        let before: Vec<u64> = robots.iter().map(|r| r.counters().0).collect();
        publish_step(robots, clock, t);
        if let Some(hz) = config.lockstep_hz {
            if k == 0 {
                let limit = Duration::from_secs_f64(config.lockstep_start_timeout.min(1e6));
                hold_for_first_commands(robots, clock, shutdown, limit);
                start = Instant::now();
            }
            let index = (t * hz + 1e-6).floor() as i64;
            if last_lockstep != Some(index) {
                last_lockstep = Some(index);
                await_commands(robots, &before, LOCKSTEP_WAIT);
            }
        }
        k += 1;
        // The arc spans t(k+1) − t(k), as the core's sampled simulation steps its grid.
        let dt = k as f64 * config.step - t;
        for r in robots.iter_mut() {
            r.advance(t, dt);
        }
        let deadline = start + Duration::from_secs_f64(k as f64 * config.step / config.speedup);
        let now = Instant::now();
        if deadline > now {
            std::thread::sleep(deadline - now);
        }
    }
}

/// Odom, poses and readings due at `t`, then the clock, so that a node stepping on the clock
/// sees this step's inputs.
fn publish_step(robots: &mut [SimRobot], clock: Option<&RosPublisher>, t: f64) {
    for r in robots.iter_mut() {
        r.publish(t);
    }
    if let Some(c) = clock {
        c.put(
            Clock {
                clock: Time::from_seconds(t),
            }
            .to_cdr(),
        );
    }
}

/// Lockstep at t = 0: republishes until every robot has a command (a node that starts later
/// then sees the first step), or `limit` passes.
fn hold_for_first_commands(
    robots: &mut [SimRobot],
    clock: Option<&RosPublisher>,
    shutdown: &AtomicBool,
    limit: Duration,
) {
    let end = Instant::now() + limit;
    while Instant::now() < end && !shutdown.load(Ordering::Relaxed) {
        if robots.iter().all(|r| r.counters().0 > 0) {
            return;
        }
        std::thread::sleep(LOCKSTEP_REPUBLISH.min(end.saturating_duration_since(Instant::now())));
        if robots.iter().any(|r| r.counters().0 == 0) {
            publish_step(robots, clock, 0.0);
        }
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

    #[test]
    fn config_errors_name_the_field() {
        let c: SimConfig = toml::from_str("speedup = 0.0").unwrap();
        assert!(c.validate().unwrap_err().to_string().starts_with("`speedup` = 0"));
        let c: SimConfig = toml::from_str("[[robots]]\ncommand_delay = -1.0").unwrap();
        assert!(c
            .validate()
            .unwrap_err()
            .to_string()
            .contains("robots[0].command_delay"));
        let c: SimConfig = toml::from_str("[[robots]]\nsensor = \"float64\"").unwrap();
        assert!(c.validate().is_ok());
    }
}
