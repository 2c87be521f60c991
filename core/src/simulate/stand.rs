//! The readings of a robot standing still at its start: what a robot can measure of its
//! sensor's noise before it moves (`esc tune` designs the rest settings from it).

use super::measure::measurement_chain;
use crate::objective::Field;
use crate::scenario::Scenario;

/// The readings the controller would get at `control.rate_hz` over `seconds` with the robot at
/// its start pose: the scenario's whole measurement chain (lag, sensor rate and age, noise,
/// quantisation) on a J that does not change.
pub fn stand_still(s: &Scenario, seconds: f64) -> Vec<f64> {
    let j = s.objective().value(s.robot.x0, s.robot.y0);
    let mut chain = measurement_chain(s, j);
    let samples = (seconds * s.control.rate_hz).floor() as usize;
    (1..=samples)
        .map(|k| {
            let t = k as f64 / s.control.rate_hz;
            chain.record(t, j);
            chain.measure(t, j)
        })
        .collect()
}
