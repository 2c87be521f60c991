//! Declaring one robot's node: its subscribers, publishers, queryables and liveliness tokens.

use super::robot_node::{Recorded, RobotNode, Tap};
use crate::cdr::{
    Float32, Float64, Message, Odometry, PoseStamped, PoseWithCovarianceStamped, Twist, TwistStamped,
    MAX_SAMPLE_BYTES,
};
use crate::config::{CmdVelType, MeasurementSource, PoseSource, RobotConfig, ValidRobot};
use crate::node::clock::NodeClock;
use crate::node::control::{Input, RobotControl};
use crate::node::delay::{DelayCompensation, MeasuredDelay};
use crate::node::source::SourcePublisher;
use crate::node::visualisation::Visualisation;
use crate::ros_graph::params;
use crate::ros_graph::services::{ParameterEvent, RosParameters, Service};
use crate::ros_graph::tokens::{GraphNode, Role};
use crate::sync::lock;
use crate::transport::keys::{admits, esc_key, topic_key, topic_name, Attachment, Flavour};
use crate::transport::publisher::{Delivery, RosPublisher};
use crate::transport::session::{declare_error, SessionError};
use esc_core::unicycle::Pose;
use std::sync::{Arc, Mutex};
use zenoh::liveliness::LivelinessToken;
use zenoh::pubsub::{Publisher, Subscriber};
use zenoh::qos::CongestionControl;
use zenoh::query::Queryable;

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

/// A message the node reads as one of a robot's inputs, and what its arrival does.
trait InputMessage: Message + 'static {
    /// Hands the message, arrived at node time `now` (`stamp_now` on the stamps' clock), to the
    /// robot's control state.
    fn arrived(self, c: &mut RobotControl, now: f64, stamp_now: f64);
}

impl InputMessage for Odometry {
    fn arrived(self, c: &mut RobotControl, now: f64, stamp_now: f64) {
        let age = stamp_now - self.header.stamp.seconds();
        c.stamped_pose_arrived(pose_of_odometry(&self), now, age)
    }
}

impl InputMessage for PoseStamped {
    fn arrived(self, c: &mut RobotControl, now: f64, stamp_now: f64) {
        let age = stamp_now - self.header.stamp.seconds();
        c.stamped_pose_arrived(pose_of_stamped(&self), now, age)
    }
}

impl InputMessage for Float32 {
    fn arrived(self, c: &mut RobotControl, now: f64, _: f64) {
        c.measurement_arrived(f64::from(self.data), now)
    }
}

impl InputMessage for Float64 {
    fn arrived(self, c: &mut RobotControl, now: f64, _: f64) {
        c.measurement_arrived(self.data, now)
    }
}

/// What every declaration of one robot's node shares: the session, the flavour, the robot's
/// namespace, its control state and the node's clock.
struct Declaring<'a> {
    session: &'a zenoh::Session,
    flavour: Flavour,
    ns: String,
    control: Arc<Mutex<RobotControl>>,
    clock: NodeClock,
}

impl Declaring<'_> {
    /// Subscribes topic `name` (the robot's `input`), decoding `M`; samples that do not decode,
    /// or that the flavour would drop (rmw_zenoh without its attachment), are counted as
    /// rejected. With rmw_zenoh the attachment names the publisher: a second one on the input
    /// is logged once and, as configured, faults.
    async fn subscribe<M: InputMessage>(
        &self,
        name: &str,
        input: Input,
        tap: Tap,
    ) -> Result<Subscriber<()>, SessionError> {
        let key = topic_key::<M>(self.flavour, name);
        let (flavour, control, clock, label) = (
            self.flavour,
            self.control.clone(),
            self.clock.clone(),
            key.clone(),
        );
        self.session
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
                            tracing::warn!("{label}: {line}");
                        }
                        m.arrived(&mut c, now, stamp_now)
                    }
                    None => c.rejected(),
                }
            })
            .await
            .map_err(|e| declare_error(&key, e))
    }

    /// The pose subscription and, unless J is known from the pose, the measurement's.
    async fn subscribe_all(
        &self,
        cfg: &RobotConfig,
        (pose, pose_tap): (&str, Tap),
        (measurement, m_tap): (&str, Tap),
    ) -> Result<Vec<Subscriber<()>>, SessionError> {
        let mut subscribers = vec![match cfg.pose_source {
            PoseSource::Odom => self.subscribe::<Odometry>(pose, Input::Pose, pose_tap).await?,
            PoseSource::Pose => self.subscribe::<PoseStamped>(pose, Input::Pose, pose_tap).await?,
        }];
        let m = Input::Measurement;
        match cfg.measurement {
            MeasurementSource::Known => {}
            MeasurementSource::Float32 => {
                subscribers.push(self.subscribe::<Float32>(measurement, m, m_tap).await?)
            }
            MeasurementSource::Float64 => {
                subscribers.push(self.subscribe::<Float64>(measurement, m, m_tap).await?)
            }
        }
        subscribers.push(self.enable().await?);
        Ok(subscribers)
    }

    /// `<ns>/esc/enable`: `true` or `false` switches the robot's control on or off.
    async fn enable(&self) -> Result<Subscriber<()>, SessionError> {
        let key = esc_key(&self.ns, "enable");
        let control = self.control.clone();
        self.session
            .declare_subscriber(key.clone())
            .callback(move |sample| {
                if let Some(on) = parse_enable(&sample.payload().to_bytes()) {
                    lock(&control).enabled = on;
                }
            })
            .await
            .map_err(|e| declare_error(&key, e))
    }

    /// The cmd_vel publisher of the configured type; on sim time lossless (the simulator's
    /// clock waits for the command: dropping one loses a step).
    async fn cmd_vel(&self, kind: CmdVelType, name: &str) -> Result<RosPublisher, SessionError> {
        let delivery = match self.clock {
            NodeClock::Sim(_) => Delivery::Lossless,
            NodeClock::Wall(_) => Delivery::Express,
        };
        let (session, flavour) = (self.session, self.flavour);
        match kind {
            CmdVelType::Twist => RosPublisher::declare::<Twist>(session, flavour, name, delivery).await,
            CmdVelType::TwistStamped => {
                RosPublisher::declare::<TwistStamped>(session, flavour, name, delivery).await
            }
        }
    }

    /// `<ns>/esc/telemetry`, dropped under congestion (the next step sends a newer one).
    async fn telemetry(&self) -> Result<Publisher<'static>, SessionError> {
        let key = esc_key(&self.ns, "telemetry");
        self.session
            .declare_publisher(key.clone())
            .congestion_control(CongestionControl::Drop)
            .await
            .map_err(|e| declare_error(&key, e))
    }

    /// `<ns>/esc/params` and, with rmw_zenoh, the ROS 2 parameter services, over one tuning.
    async fn parameters(
        &self,
        scenario: &esc_core::Scenario,
    ) -> Result<(Queryable<()>, Option<RosParameters>), SessionError> {
        let tuning = params::Tuning::new(scenario.clone(), self.control.clone());
        let queryable = params::declare(self.session, esc_key(&self.ns, "params"), tuning.clone()).await?;
        let services = match self.flavour {
            Flavour::RmwZenoh { domain_id, distro } => {
                Some(RosParameters::declare(self.session, domain_id, distro, &self.ns, tuning).await?)
            }
            Flavour::Ros2dds => None,
        };
        Ok((queryable, services))
    }

    /// A liveliness token on `key`.
    async fn token(&self, key: String) -> Result<LivelinessToken, SessionError> {
        self.session
            .liveliness()
            .declare_token(key.clone())
            .await
            .map_err(|e| declare_error(&key, e))
    }

    /// rmw_zenoh: the graph tokens of the robot's controller node and its topics (none for
    /// ros2dds).
    async fn graph(&self, cfg: &RobotConfig) -> Result<Vec<LivelinessToken>, SessionError> {
        let Flavour::RmwZenoh { domain_id, distro } = self.flavour else {
            return Ok(Vec::new());
        };
        let ns = self.ns.as_str();
        let node = GraphNode::new(domain_id, distro, &self.session.zid().to_string(), ns);
        let mut keys = vec![
            node.node_token(),
            node.token_of(
                cfg.cmd_vel_type.message_type(),
                Role::Publisher,
                &topic_name(ns, &cfg.cmd_vel_topic),
            ),
            node.token_of(
                cfg.pose_source.message_type(),
                Role::Subscription,
                &topic_name(ns, cfg.pose_topic()),
            ),
        ];
        if let Some(reading_type) = cfg.measurement.message_type() {
            let reading = topic_name(ns, &cfg.measurement_topic);
            keys.push(node.token_of(reading_type, Role::Subscription, &reading));
        }
        keys.push(node.topic_token::<ParameterEvent>(Role::Publisher, "parameter_events"));
        keys.extend(
            Service::ALL.map(|s| node.service_token(&s.name(ns), &s.dds_type(), s.type_hash(distro))),
        );
        let mut tokens = Vec::new();
        for key in keys {
            tokens.push(self.token(key).await?);
        }
        Ok(tokens)
    }

    /// The optional publishers: the rviz2/Foxglove topics when configured (with the target
    /// when J is known from the pose), the source with `law.rest = "auto"`.
    async fn extras(
        &self,
        robot: &ValidRobot,
    ) -> Result<(Option<Visualisation>, Option<SourcePublisher>), SessionError> {
        let cfg = &robot.config;
        let visualisation = match cfg.visualisation {
            true => {
                let (target, dither_period) = {
                    let c = lock(&self.control);
                    let known = cfg.measurement == MeasurementSource::Known;
                    (
                        known.then(|| esc_core::objective::Field::target(&c.objective)),
                        c.controller.law.dither_period(),
                    )
                };
                let (session, flavour, ns) = (self.session, self.flavour, self.ns.as_str());
                Some(Visualisation::declare(session, flavour, ns, target, dither_period, cfg.rate_hz).await?)
            }
            false => None,
        };
        let source = match robot.scenario.law.rest {
            esc_core::law::RestMode::Auto => {
                let key = esc_key(&self.ns, "source");
                let batched = Delivery::Batched;
                let publisher = RosPublisher::declare::<PoseWithCovarianceStamped>(
                    self.session,
                    self.flavour,
                    &key,
                    batched,
                )
                .await?;
                Some(SourcePublisher::new(publisher, cfg.rate_hz))
            }
            esc_core::law::RestMode::Off => None,
        };
        Ok((visualisation, source))
    }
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

/// The robot's control state as its configuration sets it up.
fn control_state(robot: &ValidRobot) -> RobotControl {
    let cfg = &robot.config;
    let mut state = RobotControl::new(&robot.scenario, cfg.measurement, cfg.stale_timeout, cfg.enabled);
    state.lead = cfg.loop_delay;
    if cfg.delay_compensation == DelayCompensation::Measured {
        let initial = robot.scenario.law.delay_compensation;
        state.measured_delay = Some(MeasuredDelay::new(cfg.rate_hz, initial));
    }
    state.stamp_window = (cfg.stamp_max_age > 0.0).then_some((cfg.stamp_max_age, cfg.stamp_max_future));
    state.second_source = cfg.second_source;
    state
}

/// The recording taps of the pose, the measurement (a default tap when J is known) and
/// cmd_vel, in that order, and the two input taps.
fn taps(cfg: &RobotConfig, pose: &str, measurement: &str, cmd_vel: &str) -> (Vec<Recorded>, Tap, Tap) {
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
    let pose_tap = recorded_as(pose, cfg.pose_source.message_type().ros_type);
    let m_tap = cfg
        .measurement
        .message_type()
        .map_or_else(Tap::default, |m| recorded_as(measurement, m.ros_type));
    recorded_as(cmd_vel, cfg.cmd_vel_type.message_type().ros_type);
    (recorded, pose_tap, m_tap)
}

impl RobotNode {
    /// Declares the robot's subscribers, publishers, queryables and liveliness tokens; its
    /// control state comes from the validated configuration, its time from `clock`.
    pub async fn declare(
        session: &zenoh::Session,
        flavour: Flavour,
        robot: &ValidRobot,
        clock: NodeClock,
    ) -> Result<Self, SessionError> {
        let cfg = &robot.config;
        let node = Declaring {
            session,
            flavour,
            ns: cfg.namespace.trim_matches('/').to_string(),
            control: Arc::new(Mutex::new(control_state(robot))),
            clock,
        };
        let ns = node.ns.as_str();
        let cmd_name = topic_name(ns, &cfg.cmd_vel_topic);
        let pose_name = topic_name(ns, cfg.pose_topic());
        let m_name = topic_name(ns, &cfg.measurement_topic);
        let (recorded, pose_tap, m_tap) = taps(cfg, &pose_name, &m_name, &cmd_name);
        let cmd_vel = node.cmd_vel(cfg.cmd_vel_type, &cmd_name).await?;
        let subscribers = node
            .subscribe_all(cfg, (&pose_name, pose_tap), (&m_name, m_tap))
            .await?;
        let (params, ros_parameters) = node.parameters(&robot.scenario).await?;
        let (visualisation, source) = node.extras(robot).await?;
        Ok(Self {
            visualisation,
            source,
            recorded,
            telemetry_tap: Tap::default(),
            telemetry: node.telemetry().await?,
            _alive: node.token(esc_key(ns, "alive")).await?,
            _graph: node.graph(cfg).await?,
            period: 1.0 / cfg.rate_hz,
            cmd_vel,
            cmd_vel_type: cfg.cmd_vel_type,
            sim_time: matches!(node.clock, NodeClock::Sim(..)),
            _subscribers: subscribers,
            _params: params,
            _ros_parameters: ros_parameters,
            namespace: node.ns,
            control: node.control,
        })
    }
}
