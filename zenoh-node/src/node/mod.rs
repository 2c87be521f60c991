//! `esc-node`: for each robot, subscribers that keep the latest pose and measurement, a fixed-
//! rate loop that runs the core controller and publishes cmd_vel, telemetry, the enable switch,
//! the parameter queryable and the liveliness token.
//!
//! * [`clock`]: wall time or the clock topic; [`run`] and [`ClockDriven`]: the loops on each;
//!   [`realtime`]: SCHED_FIFO for the wall-clock loop.
//! * [`watchdog`], [`control`]: one robot's step, failing safe to zero velocity; [`delay`]:
//!   the pose age and the delay compensation measured from it.
//! * [`telemetry`], [`visualisation`], [`source`]: what each step tells (CBOR telemetry; J,
//!   J̃, the averaged path and the target for rviz2 and Foxglove; the source estimate).

pub mod clock;
pub mod control;
mod declare;
pub mod delay;
mod loops;
pub mod realtime;
mod robot_node;
pub mod source;
pub mod telemetry;
pub mod visualisation;
pub mod watchdog;

pub use declare::parse_enable;
pub use loops::{run, ClockDriven, LoopStats};
pub use robot_node::RobotNode;

use crate::cdr::Float64;
use crate::config::MeasurementSource;
use crate::transport::keys::{esc_key, topic_key, topic_name, Flavour};

/// The keys a robot uses, one per line (`esc-node --check`).
pub fn describe_keys(flavour: Flavour, robot: &crate::config::ValidRobot) -> String {
    let cfg = &robot.config;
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
    if robot.scenario.law.rest == esc_core::law::RestMode::Auto {
        let source = topic_key::<crate::cdr::PoseWithCovarianceStamped>(flavour, &esc_key(ns, "source"));
        lines.push(format!("source     {source}"));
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
