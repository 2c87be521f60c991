//! `esc-node`: for each robot, subscribers that keep the latest pose and measurement, a fixed-
//! rate loop that runs the core controller and publishes cmd_vel, telemetry, the enable switch,
//! the parameter queryable and the liveliness token.

use crate::cdr::{
    Float32, Float64, Header, Message, Odometry, PoseStamped, Time, Twist, TwistStamped, MAX_SAMPLE_BYTES,
};
use crate::clock::{ClockSample, NodeClock, SimClock};
use crate::config::{CmdVelType, MeasurementSource, PoseSource, ValidRobot};
use crate::control::{Input, RobotControl, Step};
use crate::delay::{DelayCompensation, MeasuredDelay};
use crate::graph::{GraphNode, Role};
use crate::keys::{admits, esc_key, topic_key, topic_name, Attachment, Flavour};
use crate::params;
use crate::publisher::{Delivery, RosPublisher};
use crate::record::{Channel, RecordError, Recorder};
use crate::ros_params::{ParameterEvent, RosParameters, Service};
use crate::session::{declare_error, SessionError};
use crate::sync::lock;
use crate::telemetry::Telemetry;
use crate::visualisation::Visualisation;
use esc_core::unicycle::Pose;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, OnceLock};
use std::time::{Duration, Instant};
use zenoh::liveliness::LivelinessToken;
use zenoh::pubsub::{Publisher, Subscriber};
use zenoh::qos::CongestionControl;
use zenoh::query::Queryable;
use zenoh::Wait;

/// One robot: its control state and its zenoh entities.
/// Where an input or output is recorded, once recording starts ([`RobotNode::record`]).
type Tap = Arc<OnceLock<(Arc<Recorder>, Channel)>>;

/// A recorded stream of one robot: its tap, ROS topic and type.
struct Recorded {
    tap: Tap,
    topic: String,
    ros_type: &'static str,
}

pub struct RobotNode {
    pub namespace: String,
    /// Pose, measurement (if read), command last.
    recorded: Vec<Recorded>,
    telemetry_tap: Tap,
    pub control: Arc<Mutex<RobotControl>>,
    period: f64,
    cmd_vel: RosPublisher,
    cmd_vel_type: CmdVelType,
    telemetry: Publisher<'static>,
    sim_time: bool,
    _subscribers: Vec<Subscriber<()>>,
    _params: Queryable<()>,
    _ros_parameters: Option<RosParameters>,
    _alive: LivelinessToken,
    _graph: Vec<LivelinessToken>,
    visualisation: Option<Visualisation>,
}

/// The robot's pose; NaN (a fault: zero velocity) unless the message's pose is finite and its
/// orientation a rotation.
fn planar_pose(pose: &crate::cdr::Pose) -> Pose {
    let (x, y, theta) = pose.planar();
    Pose { x, y, theta }
}

fn pose_of_odometry(o: &Odometry) -> Pose {
    planar_pose(&o.pose.pose)
}

fn pose_of_stamped(p: &PoseStamped) -> Pose {
    planar_pose(&p.pose)
}

/// Subscribes `key` (the robot's `input`), decoding `M` and handing it to `take` with the
/// arrival time; samples that do not decode, or that `flavour` would drop (rmw_zenoh without
/// its attachment), are counted as rejected. With rmw_zenoh the attachment names the
/// publisher: a second one on the input is logged once and, as configured, faults.
async fn subscribe<M, F>(
    session: &zenoh::Session,
    flavour: Flavour,
    (key, input, tap): (String, Input, Tap),
    control: Arc<Mutex<RobotControl>>,
    clock: NodeClock,
    take: F,
) -> Result<Subscriber<()>, SessionError>
where
    M: Message + 'static,
    F: Fn(&mut RobotControl, M, f64, f64) + Send + Sync + 'static,
{
    let name = key.clone();
    session
        .declare_subscriber(key.clone())
        .callback(move |sample| {
            let (now, stamp_now) = (clock.now(), clock.stamp_now());
            let attachment = sample.attachment().map(|a| a.to_bytes());
            // The size first: an oversized sample is never copied.
            let fits = sample.payload().len() <= MAX_SAMPLE_BYTES;
            let payload = sample.payload().to_bytes();
            let decoded = (fits && admits(flavour, attachment.as_deref()))
                .then(|| M::from_cdr(&payload).ok())
                .flatten();
            let mut c = lock(&control);
            match decoded {
                Some(m) => {
                    if let Some((recorder, channel)) = tap.get() {
                        recorder.write(*channel, &payload);
                    }
                    let publisher = attachment.as_deref().and_then(|a| Attachment::from_bytes(a).ok());
                    if let Some(line) = publisher.and_then(|a| c.source_seen(input, a.gid)) {
                        tracing::warn!("{name}: {line}");
                    }
                    take(&mut c, m, now, stamp_now)
                }
                None => c.rejected(),
            }
        })
        .await
        .map_err(|e| declare_error(&key, e))
}

/// `true`/`false` (also `1`/`0`, `on`/`off`) as text.
pub fn parse_enable(payload: &[u8]) -> Option<bool> {
    match std::str::from_utf8(payload)
        .ok()?
        .trim()
        .to_ascii_lowercase()
        .as_str()
    {
        "true" | "1" | "on" => Some(true),
        "false" | "0" | "off" => Some(false),
        _ => None,
    }
}

/// rmw_zenoh: the graph tokens of the robot's controller node and its topics (none for ros2dds).
async fn declare_graph(
    session: &zenoh::Session,
    flavour: Flavour,
    ns: &str,
    cfg: &crate::config::RobotConfig,
) -> Result<Vec<LivelinessToken>, SessionError> {
    let Flavour::RmwZenoh { domain_id, distro } = flavour else {
        return Ok(Vec::new());
    };
    let node = GraphNode::new(domain_id, distro, &session.zid().to_string(), ns);
    let cmd = topic_name(ns, &cfg.cmd_vel_topic);
    let pose = topic_name(ns, cfg.pose_topic());
    let reading = topic_name(ns, &cfg.measurement_topic);
    let mut keys = vec![
        node.node_token(),
        node.token_of(cfg.cmd_vel_type.message_type(), Role::Publisher, &cmd),
        node.token_of(cfg.pose_source.message_type(), Role::Subscription, &pose),
    ];
    if let Some(reading_type) = cfg.measurement.message_type() {
        keys.push(node.token_of(reading_type, Role::Subscription, &reading));
    }
    keys.push(node.topic_token::<ParameterEvent>(Role::Publisher, "parameter_events"));
    keys.extend(Service::ALL.map(|s| node.service_token(&s.name(ns), &s.dds_type(), s.type_hash(distro))));
    let mut tokens = Vec::new();
    for key in keys {
        tokens.push(
            session
                .liveliness()
                .declare_token(key.clone())
                .await
                .map_err(|e| declare_error(&key, e))?,
        );
    }
    Ok(tokens)
}

impl RobotNode {
    pub async fn declare(
        session: &zenoh::Session,
        flavour: Flavour,
        robot: &ValidRobot,
        clock: NodeClock,
    ) -> Result<Self, SessionError> {
        let cfg = &robot.config;
        let ns = cfg.namespace.trim_matches('/').to_string();
        let mut state = RobotControl::new(&robot.scenario, cfg.measurement, cfg.stale_timeout, cfg.enabled);
        state.lead = cfg.loop_delay;
        if cfg.delay_compensation == DelayCompensation::Measured {
            let initial = robot.scenario.law.delay_compensation;
            state.measured_delay = Some(MeasuredDelay::new(cfg.rate_hz, initial));
        }
        state.stamp_window = (cfg.stamp_max_age > 0.0).then_some((cfg.stamp_max_age, cfg.stamp_max_future));
        state.second_source = cfg.second_source;
        let control = Arc::new(Mutex::new(state));
        let cmd_name = topic_name(&ns, &cfg.cmd_vel_topic);
        // On sim time the simulator's clock waits for the command: dropping one loses a step.
        let delivery = match &clock {
            NodeClock::Sim(_) => Delivery::Lossless,
            NodeClock::Wall(_) => Delivery::Express,
        };
        let cmd_vel = match cfg.cmd_vel_type {
            CmdVelType::Twist => {
                RosPublisher::declare::<Twist>(session, flavour, &cmd_name, delivery).await?
            }
            CmdVelType::TwistStamped => {
                RosPublisher::declare::<TwistStamped>(session, flavour, &cmd_name, delivery).await?
            }
        };
        let telemetry_key = esc_key(&ns, "telemetry");
        let telemetry = session
            .declare_publisher(telemetry_key.clone())
            .congestion_control(CongestionControl::Drop)
            .await
            .map_err(|e| declare_error(&telemetry_key, e))?;

        let mut subscribers = Vec::new();
        let mut recorded = Vec::new();
        let mut recorded_as = |topic: &str, ros_type: &'static str| -> Tap {
            let tap = Tap::default();
            recorded.push(Recorded {
                tap: tap.clone(),
                topic: topic.to_string(),
                ros_type,
            });
            tap
        };
        let pose_name = topic_name(&ns, cfg.pose_topic());
        let pose_tap = recorded_as(&pose_name, cfg.pose_source.message_type().ros_type);
        let m_name = topic_name(&ns, &cfg.measurement_topic);
        let m_tap = cfg
            .measurement
            .message_type()
            .map_or_else(Tap::default, |m| recorded_as(&m_name, m.ros_type));
        recorded_as(&cmd_name, cfg.cmd_vel_type.message_type().ros_type);
        subscribers.push(match cfg.pose_source {
            PoseSource::Odom => {
                let key = topic_key::<Odometry>(flavour, &pose_name);
                subscribe::<Odometry, _>(
                    session,
                    flavour,
                    (key, Input::Pose, pose_tap.clone()),
                    control.clone(),
                    clock.clone(),
                    |c, m, now, stamp_now| {
                        let age = stamp_now - m.header.stamp.seconds();
                        c.stamped_pose_arrived(pose_of_odometry(&m), now, age)
                    },
                )
                .await?
            }
            PoseSource::Pose => {
                let key = topic_key::<PoseStamped>(flavour, &pose_name);
                subscribe::<PoseStamped, _>(
                    session,
                    flavour,
                    (key, Input::Pose, pose_tap),
                    control.clone(),
                    clock.clone(),
                    |c, m, now, stamp_now| {
                        let age = stamp_now - m.header.stamp.seconds();
                        c.stamped_pose_arrived(pose_of_stamped(&m), now, age)
                    },
                )
                .await?
            }
        });
        match cfg.measurement {
            MeasurementSource::Known => {}
            MeasurementSource::Float32 => {
                let key = topic_key::<Float32>(flavour, &m_name);
                subscribers.push(
                    subscribe::<Float32, _>(
                        session,
                        flavour,
                        (key, Input::Measurement, m_tap.clone()),
                        control.clone(),
                        clock.clone(),
                        |c, m, now, _| c.measurement_arrived(f64::from(m.data), now),
                    )
                    .await?,
                );
            }
            MeasurementSource::Float64 => {
                let key = topic_key::<Float64>(flavour, &m_name);
                subscribers.push(
                    subscribe::<Float64, _>(
                        session,
                        flavour,
                        (key, Input::Measurement, m_tap.clone()),
                        control.clone(),
                        clock.clone(),
                        |c, m, now, _| c.measurement_arrived(m.data, now),
                    )
                    .await?,
                );
            }
        }
        let enable_key = esc_key(&ns, "enable");
        let switch = control.clone();
        subscribers.push(
            session
                .declare_subscriber(enable_key.clone())
                .callback(move |sample| {
                    if let Some(on) = parse_enable(&sample.payload().to_bytes()) {
                        lock(&switch).enabled = on;
                    }
                })
                .await
                .map_err(|e| declare_error(&enable_key, e))?,
        );
        let tuning = params::Tuning::new(robot.scenario.clone(), control.clone());
        let params = params::declare(session, esc_key(&ns, "params"), tuning.clone()).await?;
        let ros_parameters = match flavour {
            Flavour::RmwZenoh { domain_id, distro } => {
                Some(RosParameters::declare(session, domain_id, distro, &ns, tuning).await?)
            }
            Flavour::Ros2dds => None,
        };
        let alive_key = esc_key(&ns, "alive");
        let alive = session
            .liveliness()
            .declare_token(alive_key.clone())
            .await
            .map_err(|e| declare_error(&alive_key, e))?;
        let graph = declare_graph(session, flavour, &ns, cfg).await?;
        let visualisation = if cfg.visualisation {
            let (target, dither_period) = {
                let c = lock(&control);
                let known = cfg.measurement == MeasurementSource::Known;
                (
                    known.then(|| esc_core::objective::Field::target(&c.objective)),
                    c.controller.law.dither_period(),
                )
            };
            Some(Visualisation::declare(session, flavour, &ns, target, dither_period, cfg.rate_hz).await?)
        } else {
            None
        };
        Ok(Self {
            visualisation,
            recorded,
            telemetry_tap: Tap::default(),
            namespace: ns,
            control,
            period: 1.0 / cfg.rate_hz,
            cmd_vel,
            cmd_vel_type: cfg.cmd_vel_type,
            telemetry,
            sim_time: matches!(clock, NodeClock::Sim(..)),
            _subscribers: subscribers,
            _params: params,
            _ros_parameters: ros_parameters,
            _alive: alive,
            _graph: graph,
        })
    }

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
        (step, commanded)
    }

    /// Zero velocity, a few times (the robot keeps the last command it hears).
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

    pub fn stop(&self, t: f64) {
        for _ in 0..3 {
            self.publish_command(0.0, 0.0, t);
        }
    }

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

/// What a loop measured: with the clock topic, the time from a clock sample's arrival to the
/// return of the cmd_vel put it triggered (the first `LATENCY_SAMPLES` steps).
#[derive(Debug, Clone, Default)]
pub struct LoopStats {
    pub latencies: Vec<Duration>,
}

const LATENCY_SAMPLES: usize = 1_000_000;

/// The last stretch before a deadline that the wall-clock loop spins instead of sleeping: a
/// sleeping thread (a halted vCPU on a VM) can wake a millisecond late. At most a tenth of
/// the shortest period, so that a fast SCHED_FIFO loop still leaves its core to others.
const SPIN: Duration = Duration::from_millis(1);

/// Runs every robot's loop on this thread on the wall clock until `shutdown`, then sends each
/// zero velocity. Each robot steps at its own rate, on deadlines (no drift; a late step is not
/// repeated). With `priority` > 0 the thread first asks for SCHED_FIFO at that priority.
pub fn run(nodes: &[RobotNode], clock: &NodeClock, shutdown: &AtomicBool, priority: u8) {
    if priority > 0 {
        if let Err(e) = crate::realtime::raise(priority) {
            tracing::warn!("control loop at normal priority ({e})");
        }
    }
    let poll = Duration::from_millis(50);
    let shortest = nodes.iter().map(|n| n.period).fold(f64::INFINITY, f64::min);
    let spin = SPIN.min(Duration::from_secs_f64((shortest / 10.0).min(1.0)));
    let start = Instant::now();
    let mut next: Vec<(u64, Instant)> = nodes.iter().map(|_| (0, start)).collect();
    while !shutdown.load(Ordering::Relaxed) {
        let due = next.iter().map(|n| n.1).min().unwrap_or(start + poll);
        let now = Instant::now();
        if due > now {
            // Sleep to just before the deadline, then spin: the sleep's overshoot (tens of
            // µs, more under load) stays out of the period.
            let left = due - now;
            if left > spin {
                std::thread::sleep((left - spin).min(poll));
            } else {
                std::hint::spin_loop();
            }
            continue;
        }
        let t = clock.now();
        for (node, (k, at)) in nodes.iter().zip(next.iter_mut()) {
            if *at <= now {
                let _ = node.tick(t);
                let period = Duration::from_secs_f64(node.period);
                // Skip the periods already missed rather than bunching steps.
                while *at <= Instant::now() {
                    *k += 1;
                    *at = start + period.mul_f64(*k as f64);
                }
            }
        }
    }
    stop_all(nodes, clock.now());
}

fn stop_all(nodes: &[RobotNode], t: f64) {
    for node in nodes {
        node.stop(t);
        tracing::info!("{}", node.pose_age_summary());
    }
}

/// `use_sim_time`: robots step in the clock subscriber's callback, each on the first sample
/// of each of its periods once its first input has arrived, so a step waits for no thread
/// hand-over.
pub struct ClockDriven {
    nodes: Vec<RobotNode>,
    steps: Mutex<ClockSteps>,
}

#[derive(Default)]
struct ClockSteps {
    last: Vec<Option<i64>>,
    stats: LoopStats,
    arrived: Option<Instant>,
    stalled: bool,
    /// Shut down: samples still in flight step nothing after the final zero.
    closed: bool,
}

impl ClockDriven {
    /// Subscribes the clock topic `topic` (setting `clock`, a [`NodeClock::sim`]) and steps
    /// `nodes` on its samples; the loop lives as long as the returned subscriber.
    pub async fn subscribe(
        session: &zenoh::Session,
        flavour: Flavour,
        topic: &str,
        clock: &NodeClock,
        nodes: Vec<RobotNode>,
    ) -> Result<(Arc<Self>, SimClock), SessionError> {
        let steps = ClockSteps {
            last: vec![None; nodes.len()],
            ..ClockSteps::default()
        };
        let driven = Arc::new(Self {
            nodes,
            steps: Mutex::new(steps),
        });
        let on_sample = driven.clone();
        let subscriber =
            SimClock::subscribe(session, flavour, topic, clock, move |s| on_sample.on_sample(s)).await?;
        Ok((driven, subscriber))
    }

    /// Every robot records the clock's publisher; a second one faults each (one log line).
    fn track_clock_source(&self, gid: [u8; 16]) {
        let lines: Vec<String> = self
            .nodes
            .iter()
            .filter_map(|node| lock(&node.control).source_seen(Input::Clock, gid))
            .collect();
        if let Some(line) = lines.first() {
            tracing::warn!("clock: {line}");
        }
    }

    pub fn on_sample(&self, sample: ClockSample) {
        if !sample.t.is_finite() {
            return;
        }
        let mut guard = lock(&self.steps);
        let steps = &mut *guard;
        if steps.closed {
            return;
        }
        if let Some(gid) = sample.source {
            self.track_clock_source(gid);
        }
        steps.arrived = Some(sample.arrived);
        steps.stalled = false;
        for (node, last) in self.nodes.iter().zip(steps.last.iter_mut()) {
            let index = (sample.t / node.period + 1e-6).floor() as i64;
            // A clock that went back (a restarted simulator) starts the count anew.
            if last.is_none_or(|l| index > l || index < l - 1) {
                {
                    let mut control = lock(&node.control);
                    // Before its first input a robot has had no command: it waits silently
                    // (a lockstep simulator republishes the step) rather than take a zero.
                    if !control.has_inputs() {
                        continue;
                    }
                    control.clock_started(sample.t);
                }
                *last = Some(index);
                let (_, commanded) = node.tick(sample.t);
                if steps.stats.latencies.len() < LATENCY_SAMPLES {
                    steps.stats.latencies.push(commanded - sample.arrived);
                }
            }
        }
    }

    /// Until `shutdown`: whenever the clock topic falls silent for `stall` of wall time (a
    /// simulator that died or froze), zero velocity once; at the end zero velocity.
    pub fn supervise(&self, clock: &NodeClock, shutdown: &AtomicBool, stall: Duration) -> LoopStats {
        while !shutdown.load(Ordering::Relaxed) {
            std::thread::sleep(Duration::from_millis(20).min(stall));
            let mut steps = lock(&self.steps);
            if !steps.stalled && steps.arrived.is_some_and(|at| at.elapsed() > stall) {
                steps.stalled = true;
                stop_all(&self.nodes, clock.now());
            }
        }
        let mut steps = lock(&self.steps);
        steps.closed = true;
        stop_all(&self.nodes, clock.now());
        steps.stats.clone()
    }
}

/// The keys a robot uses, one per line (`esc-node --check`).
pub fn describe_keys(flavour: Flavour, cfg: &crate::config::RobotConfig) -> String {
    let ns = cfg.namespace.trim_matches('/');
    let cmd = topic_name(ns, &cfg.cmd_vel_topic);
    let pose = topic_name(ns, cfg.pose_topic());
    let m = topic_name(ns, &cfg.measurement_topic);
    let mut lines = vec![
        format!(
            "cmd_vel    {}",
            cfg.cmd_vel_type.message_type().topic_key(flavour, &cmd)
        ),
        format!(
            "pose       {}",
            cfg.pose_source.message_type().topic_key(flavour, &pose)
        ),
    ];
    lines.push(match cfg.measurement.message_type() {
        None => "measurement known (J from the pose)".into(),
        Some(t) => format!("measurement {}", t.topic_key(flavour, &m)),
    });
    for leaf in ["telemetry", "enable", "params", "alive"] {
        lines.push(format!("{leaf:<10} {}", esc_key(ns, leaf)));
    }
    if cfg.visualisation {
        for leaf in ["j", "j_tilde"] {
            lines.push(format!(
                "{leaf:<10} {}",
                topic_key::<Float64>(flavour, &esc_key(ns, leaf))
            ));
        }
        lines.push(format!(
            "path       {}",
            topic_key::<crate::cdr::Path>(flavour, &esc_key(ns, "path"))
        ));
        if cfg.measurement == MeasurementSource::Known {
            let target = topic_key::<crate::cdr::PointStamped>(flavour, &esc_key(ns, "target"));
            lines.push(format!("target     {target}"));
        }
    }
    lines.join("\n")
}
