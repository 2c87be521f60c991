//! `<ns>/esc/telemetry`: one CBOR map per control step (t, x, y, J, J̃, h, v, omega, state,
//! the message counters, the pose age's median and 99th percentile over the last 500 poses,
//! the rest phase, lost, and the source estimate).

use crate::node::control::{Ages, Counters, Input, Step};
use serde::{Deserialize, Serialize};

/// A telemetry record as published (field names are the CBOR map keys): the step's own fields
/// (t, x, y, J, J_tilde, h, v, omega, state, rest, lost, source_x, source_y, source_radius)
/// and the robot's counters, pose ages and switches.
/// Decoding takes a record without the later fields (`stamp_rejected`, `delay_compensation`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Telemetry {
    /// The step.
    #[serde(flatten)]
    pub step: Step,
    /// Whether the controller is switched on (`<ns>/esc/enable`).
    pub enabled: bool,
    /// The message counters so far: `received`, `rejected`, `stale`, `stamp_rejected`.
    #[serde(flatten)]
    pub counters: Counters,
    /// Node clock − header stamp of the recent poses, s (None before a stamped pose).
    pub pose_age_median: Option<f64>,
    /// The 99th percentile of the same ages, s (None before a stamped pose).
    pub pose_age_p99: Option<f64>,
    /// The law's delay compensation τc, s (measured with `delay_compensation = "measured"`).
    #[serde(default)]
    pub delay_compensation: f64,
    /// A second publisher was seen on an input (rmw_zenoh): which input, else None.
    pub second_source: Option<Input>,
}

impl Telemetry {
    /// The record of `step` with the robot's counters and pose ages; `delay_compensation` is 0.
    pub fn new(
        step: &Step,
        counters: &Counters,
        ages: &Ages,
        enabled: bool,
        second_source: Option<Input>,
    ) -> Self {
        Self {
            step: *step,
            enabled,
            counters: *counters,
            pose_age_median: ages.summary().map(|s| s.0),
            pose_age_p99: ages.summary().map(|s| s.1),
            delay_compensation: 0.0,
            second_source,
        }
    }

    /// The record as a CBOR map.
    pub fn to_cbor(&self) -> Vec<u8> {
        cbor4ii::serde::to_vec(Vec::with_capacity(160), self).expect("a telemetry record always encodes")
    }

    /// Decodes a CBOR record.
    pub fn from_cbor(bytes: &[u8]) -> Result<Self, cbor4ii::serde::DecodeError<std::convert::Infallible>> {
        cbor4ii::serde::from_slice(bytes)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::node::control::State;
    use esc_core::law::RestPhase;

    #[test]
    fn round_trips_through_cbor() {
        let step = Step {
            t: 1.0,
            x: 1.6,
            y: -1.4,
            j: 0.26,
            j_tilde: 0.1,
            h: 0.16,
            v: 0.2,
            omega: 1.4,
            state: State::Running,
            rest: RestPhase::Settling,
            lost: false,
            source: Some(esc_core::estimate::SourceEstimate {
                x: 0.8,
                y: -2.2,
                radius: 0.05,
            }),
        };
        let c = Counters {
            received: 3,
            rejected: 1,
            stale: 0,
            stamp_rejected: 1,
        };
        let mut ages = Ages::default();
        ages.push(0.011);
        let t = Telemetry::new(&step, &c, &ages, true, None);
        assert_eq!(t.pose_age_p99, Some(0.011));
        assert_eq!(Telemetry::from_cbor(&t.to_cbor()).unwrap(), t);
        let json: serde_json::Value = serde_json::to_value(&t).unwrap();
        let expected = serde_json::json!({
            "t": 1.0, "x": 1.6, "y": -1.4, "J": 0.26, "J_tilde": 0.1, "h": 0.16, "v": 0.2,
            "omega": 1.4, "state": "running", "rest": "settling", "lost": false,
            "source_x": 0.8, "source_y": -2.2, "source_radius": 0.05,
            "enabled": true, "received": 3, "rejected": 1, "stale": 0, "stamp_rejected": 1,
            "pose_age_median": 0.011, "pose_age_p99": 0.011, "delay_compensation": 0.0,
            "second_source": null,
        });
        assert_eq!(json, expected);
        let conflict = Telemetry::new(
            &Step { source: None, ..step },
            &c,
            &ages,
            true,
            Some(Input::Clock),
        );
        let json = serde_json::to_value(&conflict).unwrap();
        assert_eq!(
            (&json["second_source"], &json["source_x"]),
            (&serde_json::json!("clock"), &serde_json::Value::Null)
        );
    }
}
