//! `esc simulate --mcap FILE.mcap`: the run as the ROS 2 topics a robot running the controller
//! would carry, on simulated time, for Foxglove and rosbag2: `/odom` (the pose, the applied
//! speed and turn rate), `/cmd_vel`, `/esc/j` (J at the robot) and `/esc/j_measured` (what the
//! controller saw) at every output row, and at the end `/esc/path`, the dither-averaged path.

use anyhow::{Context, Result};
use esc_core::simulate::Sample;
use esc_ros::cdr::{
    Covariance, Float64, Header, Message, Odometry, Path as RosPath, Pose, PoseStamped, PoseWithCovariance,
    Quaternion, Time, Twist, TwistWithCovariance, Vector3,
};
use esc_ros::record::{Channel, Recorder};
use std::path::Path;

/// The averaged path keeps at most about this many poses.
const PATH_POSES: usize = 4000;

pub struct McapRun {
    recorder: Recorder,
    channels: [Channel; 4],
    path: Channel,
    turn_rate: f64,
    stride: usize,
    rows: usize,
    averaged: Vec<(f64, f64, f64)>,
    last: Option<(f64, f64, f64)>,
}

fn nanoseconds(t: f64) -> u64 {
    (t * 1e9).round() as u64
}

fn pose(x: f64, y: f64, theta: f64) -> Pose {
    Pose {
        position: Vector3 { x, y, z: 0.0 },
        orientation: Quaternion::from_yaw(theta),
    }
}

impl McapRun {
    /// A recording of a run with `rows` output rows and the executed turn rate `turn_rate`.
    pub fn create(path: &Path, rows: usize, turn_rate: f64) -> Result<Self> {
        let recorder = Recorder::create(path)?;
        let channel = |topic: &str, ros_type: &str| {
            recorder
                .ros_channel(topic, ros_type)
                .with_context(|| format!("{}: channel {topic}", path.display()))
        };
        let channels = [
            channel("odom", Odometry::ROS_TYPE)?,
            channel("cmd_vel", Twist::ROS_TYPE)?,
            channel("esc/j", Float64::ROS_TYPE)?,
            channel("esc/j_measured", Float64::ROS_TYPE)?,
        ];
        let path_channel = channel("esc/path", RosPath::ROS_TYPE)?;
        Ok(Self {
            recorder,
            channels,
            path: path_channel,
            turn_rate,
            stride: rows.div_ceil(PATH_POSES).max(1),
            rows: 0,
            averaged: Vec::new(),
            last: None,
        })
    }

    pub fn write(&mut self, row: &Sample) {
        let at = nanoseconds(row.time);
        let command = Twist::planar(row.v, self.turn_rate);
        let odom = Odometry {
            header: Header::new(Time::from_seconds(row.time), "odom"),
            child_frame_id: "base_footprint".into(),
            pose: PoseWithCovariance {
                pose: pose(row.x, row.y, row.theta),
                covariance: Covariance::default(),
            },
            twist: TwistWithCovariance {
                twist: command,
                covariance: Covariance::default(),
            },
        };
        let [odom_channel, cmd_vel, j, j_measured] = self.channels;
        self.recorder.write_at(odom_channel, &odom.to_cdr(), at);
        self.recorder.write_at(cmd_vel, &command.to_cdr(), at);
        self.recorder.write_at(j, &Float64 { data: row.j }.to_cdr(), at);
        self.recorder
            .write_at(j_measured, &Float64 { data: row.j_measured }.to_cdr(), at);
        let point = (row.time, row.x_avg, row.y_avg);
        if self.rows.is_multiple_of(self.stride) {
            self.averaged.push(point);
        }
        self.last = Some(point);
        self.rows += 1;
    }

    /// Writes the averaged path (its last point included) at the run's end and closes the file.
    pub fn finish(mut self) -> Result<()> {
        if let Some(last) = self.last.filter(|l| self.averaged.last() != Some(l)) {
            self.averaged.push(last);
        }
        if let Some(&(end, _, _)) = self.averaged.last() {
            let poses = self
                .averaged
                .iter()
                .map(|&(t, x, y)| PoseStamped {
                    header: Header::new(Time::from_seconds(t), "odom"),
                    pose: pose(x, y, 0.0),
                })
                .collect();
            let path = RosPath {
                header: Header::new(Time::from_seconds(end), "odom"),
                poses,
            };
            self.recorder
                .write_at(self.path, &path.to_cdr(), nanoseconds(end));
        }
        Ok(self.recorder.finish()?)
    }
}
