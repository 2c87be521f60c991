//! `<ns>/esc/telemetry`: one CBOR map per control step (t, x, y, J, J̃, h, v, omega, state
//! and the message counters).

use crate::control::{Counters, Step};
use serde::{Deserialize, Serialize};

/// A telemetry record as published (field names are the CBOR map keys).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Telemetry {
    pub t: f64,
    pub x: f64,
    pub y: f64,
    #[serde(rename = "J")]
    pub j: f64,
    #[serde(rename = "J_tilde")]
    pub j_tilde: f64,
    pub h: f64,
    pub v: f64,
    pub omega: f64,
    pub state: String,
    pub enabled: bool,
    pub received: u64,
    pub rejected: u64,
    pub stale: u64,
}

impl Telemetry {
    pub fn new(step: &Step, counters: &Counters, enabled: bool) -> Self {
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
        }
    }

    pub fn to_cbor(&self) -> Vec<u8> {
        cbor4ii::serde::to_vec(Vec::with_capacity(160), self).expect("a telemetry record always encodes")
    }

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
        };
        let c = Counters {
            received: 3,
            rejected: 1,
            stale: 0,
        };
        let t = Telemetry::new(&step, &c, true);
        assert_eq!(Telemetry::from_cbor(&t.to_cbor()).unwrap(), t);
    }
}
