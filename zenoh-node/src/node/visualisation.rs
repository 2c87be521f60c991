//! What rviz2 and Foxglove show without plugins (`visualisation = true`): `<ns>/esc/j` and
//! `<ns>/esc/j_tilde` (`std_msgs/Float64`, every step), the robot's dither-averaged path
//! `<ns>/esc/path` (`nav_msgs/Path`: one point per dither period, the last
//! [`PATH_POINTS`]) and, when J comes from the known field, its target `<ns>/esc/target`
//! (`geometry_msgs/PointStamped`), both once a second, in the frame `odom`.

use crate::cdr::{
    Float64, Header, Message, Path, PointStamped, Pose, PoseStamped, Quaternion, Time, Vector3,
};
use crate::node::control::Step;
use crate::transport::keys::{esc_key, Flavour};
use crate::transport::publisher::{Delivery, RosPublisher};
use crate::transport::session::SessionError;
use std::collections::VecDeque;
use std::sync::Mutex;

/// The points a published path keeps.
pub const PATH_POINTS: usize = 1000;
const FRAME: &str = "odom";

struct Averaging {
    /// Positions of the current dither period.
    sum: (f64, f64),
    count: usize,
    path: VecDeque<(f64, f64, f64)>,
    steps: u64,
}

/// The visualisation publishers of one robot, with its averaged path.
pub struct Visualisation {
    j: RosPublisher,
    j_tilde: RosPublisher,
    path: RosPublisher,
    target: Option<(RosPublisher, (f64, f64))>,
    /// Steps per dither period and per second.
    period_steps: usize,
    second_steps: u64,
    state: Mutex<Averaging>,
}

impl Visualisation {
    /// Publishers under `<ns>/esc/`; `target` when J comes from a known field; `dither_period`
    /// and `rate_hz` set how many steps one path point and one path message take.
    pub async fn declare(
        session: &zenoh::Session,
        flavour: Flavour,
        ns: &str,
        target: Option<(f64, f64)>,
        dither_period: f64,
        rate_hz: f64,
    ) -> Result<Self, SessionError> {
        let key = |leaf: &str| esc_key(ns, leaf);
        let batched = Delivery::Batched;
        let target = match target {
            Some(at) => Some((
                RosPublisher::declare::<PointStamped>(session, flavour, &key("target"), batched).await?,
                at,
            )),
            None => None,
        };
        Ok(Self {
            j: RosPublisher::declare::<Float64>(session, flavour, &key("j"), batched).await?,
            j_tilde: RosPublisher::declare::<Float64>(session, flavour, &key("j_tilde"), batched).await?,
            path: RosPublisher::declare::<Path>(session, flavour, &key("path"), batched).await?,
            target,
            period_steps: ((dither_period * rate_hz).round() as usize).max(1),
            second_steps: (rate_hz.round() as u64).max(1),
            state: Mutex::new(Averaging {
                sum: (0.0, 0.0),
                count: 0,
                path: VecDeque::new(),
                steps: 0,
            }),
        })
    }

    /// After each step: J and J̃; a path point per dither period; path and target each second.
    pub fn publish(&self, step: &Step) {
        self.j.put(Float64 { data: step.j }.to_cdr());
        self.j_tilde.put(Float64 { data: step.j_tilde }.to_cdr());
        let mut a = crate::sync::lock(&self.state);
        if step.x.is_finite() && step.y.is_finite() {
            a.sum = (a.sum.0 + step.x, a.sum.1 + step.y);
            a.count += 1;
        }
        if a.count == self.period_steps {
            let n = a.count as f64;
            let point = (step.t, a.sum.0 / n, a.sum.1 / n);
            if a.path.len() == PATH_POINTS {
                a.path.pop_front();
            }
            a.path.push_back(point);
            (a.sum, a.count) = ((0.0, 0.0), 0);
        }
        a.steps += 1;
        if a.steps % self.second_steps != 1 % self.second_steps {
            return;
        }
        let header = Header::new(Time::from_seconds(step.t), FRAME);
        let poses = a
            .path
            .iter()
            .map(|&(t, x, y)| PoseStamped {
                header: Header::new(Time::from_seconds(t), FRAME),
                pose: Pose {
                    position: Vector3 { x, y, z: 0.0 },
                    orientation: Quaternion::default(),
                },
            })
            .collect();
        drop(a);
        self.path.put(
            Path {
                header: header.clone(),
                poses,
            }
            .to_cdr(),
        );
        if let Some((publisher, (x, y))) = &self.target {
            let point = Vector3 { x: *x, y: *y, z: 0.0 };
            publisher.put(PointStamped { header, point }.to_cdr());
        }
    }
}
