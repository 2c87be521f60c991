//! Declaring one robot's node: its subscribers, publishers, queryables and liveliness tokens.

use super::robot::{Recorded, RobotNode, Tap};
use crate::cdr::{Float32, Float64, Message, Odometry, PoseStamped, Twist, TwistStamped, MAX_SAMPLE_BYTES};
use crate::clock::NodeClock;
use crate::config::{CmdVelType, MeasurementSource, PoseSource, ValidRobot};
use crate::control::{Input, RobotControl};
use crate::delay::{DelayCompensation, MeasuredDelay};
use crate::graph::{GraphNode, Role};
use crate::keys::{admits, esc_key, topic_key, topic_name, Attachment, Flavour};
use crate::params;
use crate::publisher::{Delivery, RosPublisher};
use crate::ros_params::{ParameterEvent, RosParameters, Service};
use crate::session::{declare_error, SessionError};
use crate::source::SourcePublisher;
use crate::sync::lock;
use crate::visualisation::Visualisation;
use esc_core::unicycle::Pose;
use std::sync::{Arc, Mutex};
use zenoh::liveliness::LivelinessToken;
use zenoh::pubsub::Subscriber;
use zenoh::qos::CongestionControl;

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
    /// Declares the robot's subscribers, publishers, queryables and liveliness tokens; its
    /// control state comes from the validated configuration, its time from `clock`.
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
        let source = if robot.scenario.law.rest == esc_core::law::RestMode::Auto {
            Some(SourcePublisher::declare(session, flavour, &ns, cfg.rate_hz).await?)
        } else {
            None
        };
        Ok(Self {
            visualisation,
            source,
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
}
