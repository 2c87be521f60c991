//! `<ns>/esc/telemetry`: one CBOR map per control step (t, x, y, J, J̃, h, v, omega, state,
//! the message counters, the pose age's median and 99th percentile over the last 500 poses,
//! the rest phase, lost, and the source estimate).

use crate::control::{Ages, Counters, Input, Step};
use esc_core::law::RestPhase;
use serde::{Deserialize, Serialize};

/// A telemetry record as published (field names are the CBOR map keys).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Telemetry {
    /// Node time of the step, s.
    pub t: f64,
    /// Pose x, m (NaN without a pose).
    pub x: f64,
    /// Pose y, m (NaN without a pose).
    pub y: f64,
    /// J of the step (NaN when stale).
    #[serde(rename = "J")]
    pub j: f64,
    /// J̃ of the controller's last update (J after the high-pass filter).
    #[serde(rename = "J_tilde")]
    pub j_tilde: f64,
    /// The controller's filter state h (0 without the filter).
    pub h: f64,
    /// Commanded forward speed, m/s.
    pub v: f64,
    /// Commanded turn rate, rad/s.
    pub omega: f64,
    /// What the step did: `waiting`, `running`, `disabled`, `stale` or `fault`.
    pub state: String,
    /// Whether the controller is switched on (`<ns>/esc/enable`).
    pub enabled: bool,
    /// Samples decoded and taken so far.
    pub received: u64,
    /// Samples rejected so far (undecodable, non-finite or a wrong attachment).
    pub rejected: u64,
    /// Steps so far that found their input stale.
    pub stale: u64,
    /// Of `rejected`, the poses whose header stamp was outside the window.
    #[serde(default)]
    pub stamp_rejected: u64,
    /// Node clock − header stamp of the recent poses, s (None before a stamped pose).
    #[serde(default)]
    pub pose_age_median: Option<f64>,
    /// The 99th percentile of the same ages, s (None before a stamped pose).
    #[serde(default)]
    pub pose_age_p99: Option<f64>,
    /// The law's delay compensation τc, s (measured with `delay_compensation = "measured"`).
    #[serde(default)]
    pub delay_compensation: f64,
    /// A second publisher was seen on an input (rmw_zenoh): which input, else None.
    #[serde(default)]
    pub second_source: Option<String>,
    /// The rest supervisor: `seeking`, `settling` or `resting` (`law.rest = "auto"`; always
    /// `seeking` without it).
    #[serde(default)]
    pub rest: String,
    /// The source gets away faster than the law follows.
    #[serde(default)]
    pub lost: bool,
    /// The source estimate's x, m (None before the robot settles).
    #[serde(default)]
    pub source_x: Option<f64>,
    /// The source estimate's y, m.
    #[serde(default)]
    pub source_y: Option<f64>,
    /// The radius around (source_x, source_y) that holds the source with 99 % confidence, m.
    #[serde(default)]
    pub source_radius: Option<f64>,
}

/// The telemetry's name of a rest phase.
pub fn rest_name(phase: RestPhase) -> &'static str {
    match phase {
        RestPhase::Seeking => "seeking",
        RestPhase::Settling => "settling",
        RestPhase::Resting => "resting",
    }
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
            t: step.t,
            x: step.x,
            y: step.y,
            j: step.j,
            j_tilde: step.j_tilde,
            h: step.h,
            v: step.v,
            omega: step.omega,
            state: step.state.name().to_string(),
            enabled,
            received: counters.received,
            rejected: counters.rejected,
            stale: counters.stale,
            stamp_rejected: counters.stamp_rejected,
            pose_age_median: ages.summary().map(|s| s.0),
            pose_age_p99: ages.summary().map(|s| s.1),
            delay_compensation: 0.0,
            second_source: second_source.map(|i| i.name().to_string()),
            rest: rest_name(step.rest).to_string(),
            lost: step.lost,
            source_x: step.source.map(|e| e.x),
            source_y: step.source.map(|e| e.y),
            source_radius: step.source.map(|e| e.radius),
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
    use crate::control::State;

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
        assert_eq!((t.rest.as_str(), t.source_radius), ("settling", Some(0.05)));
        assert_eq!(Telemetry::from_cbor(&t.to_cbor()).unwrap(), t);
    }
}
