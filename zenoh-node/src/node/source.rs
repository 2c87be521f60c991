//! `<ns>/esc/source` (`geometry_msgs/PoseWithCovarianceStamped`, frame `odom`): where the
//! controller says the source is, once a second while it has an estimate (`law.rest =
//! "auto"`). The position's covariance is r²/9.21 on x and y (r the 99 % radius of the
//! telemetry's `source_radius`); the height and the orientation are not estimated, so their
//! variances are [`NOT_ESTIMATED`].

use crate::cdr::{
    Covariance, Header, Message, Pose, PoseWithCovariance, PoseWithCovarianceStamped, Quaternion, Time,
    Vector3,
};
use crate::node::control::Step;
use crate::transport::publisher::RosPublisher;
use esc_core::estimate::{SourceEstimate, CHI2_2_99};
use std::sync::atomic::{AtomicU64, Ordering};

/// The variance of what the estimate does not say (z, roll, pitch, yaw).
pub const NOT_ESTIMATED: f64 = 1e6;
const FRAME: &str = "odom";

/// The source publisher of one robot.
pub struct SourcePublisher {
    publisher: RosPublisher,
    second_steps: u64,
    steps: AtomicU64,
}

impl SourcePublisher {
    /// The source publisher `<ns>/esc/source` (`publisher`) of a node running at `rate_hz`.
    pub fn new(publisher: RosPublisher, rate_hz: f64) -> Self {
        Self {
            publisher,
            second_steps: (rate_hz.round() as u64).max(1),
            steps: AtomicU64::new(0),
        }
    }

    /// After each step: the estimate, once a second, stamped `stamp`.
    pub fn publish(&self, step: &Step, stamp: Time) {
        let n = self.steps.fetch_add(1, Ordering::Relaxed);
        if let (Some(estimate), 0) = (step.source, n % self.second_steps) {
            self.publisher.put(message(estimate, stamp).to_cdr());
        }
    }
}

/// The message of an estimate.
pub fn message(estimate: SourceEstimate, stamp: Time) -> PoseWithCovarianceStamped {
    let mut covariance = Covariance([0.0; 36]);
    let position = estimate.radius * estimate.radius / CHI2_2_99;
    for (i, variance) in [
        position,
        position,
        NOT_ESTIMATED,
        NOT_ESTIMATED,
        NOT_ESTIMATED,
        NOT_ESTIMATED,
    ]
    .into_iter()
    .enumerate()
    {
        covariance.0[7 * i] = variance;
    }
    PoseWithCovarianceStamped {
        header: Header::new(stamp, FRAME),
        pose: PoseWithCovariance {
            pose: Pose {
                position: Vector3 {
                    x: estimate.x,
                    y: estimate.y,
                    z: 0.0,
                },
                orientation: Quaternion::default(),
            },
            covariance,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_radius_is_the_99_percent_circle_of_the_position_covariance() {
        let m = message(
            SourceEstimate {
                x: 0.8,
                y: -2.2,
                radius: 0.06,
            },
            Time::from_seconds(3.0),
        );
        let c = m.pose.covariance.0;
        assert!(((9.21 * c[0]).sqrt() - 0.06).abs() < 1e-12 && c[0] == c[7] && c[1] == 0.0);
        assert_eq!(c[35], NOT_ESTIMATED);
        let back = PoseWithCovarianceStamped::from_cdr(&m.to_cdr()).unwrap();
        assert_eq!(back, m);
    }
}
