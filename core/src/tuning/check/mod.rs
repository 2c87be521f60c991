//! `esc check`: every condition the paper states or implies, and the ones measured beyond it.

mod delay;
mod signal;
mod speed;
mod stability;

use crate::law::Order;
use crate::scenario::Scenario;
use crate::tuning::{executed_turn_rate, initial_j_tilde, CheckReport, Status};
use delay::{composed_loop_condition, delay_condition};
pub use delay::{largest_master_step, MASTER_DELAY_STEPS};
use signal::{filter_condition, sampling_condition};
use speed::{bounded_speed_conditions, quantum_condition, speed_conditions, turn_rate_condition};
use stability::{rate_condition, theorem1_condition};

/// Checks every condition the paper states or implies.
pub fn check(s: &Scenario) -> CheckReport {
    check_composed(s, None)
}

/// [`check`], with the scenario's loop composed of FMUs by a fixed-step master: with
/// `master_step`, the `composed_loop` condition judges that communication step; without, it
/// states the largest step that keeps the delay condition passing.
pub fn check_composed(s: &Scenario, master_step: Option<f64>) -> CheckReport {
    let law = s.velocity_law();
    let omega = executed_turn_rate(s);
    let dither = law.dither_speed_amplitude();
    let j0 = initial_j_tilde(s);
    let harmonic = s.law.order.highest_harmonic();
    let mut conditions = vec![theorem1_condition(s, omega)];
    if s.law.order == Order::Bounded {
        conditions.extend(bounded_speed_conditions(s));
    } else {
        conditions.extend(speed_conditions(s, &law, j0));
    }
    conditions.push(sampling_condition(s, harmonic));
    conditions.push(quantum_condition(s, dither));
    conditions.push(turn_rate_condition(s, omega));
    conditions.push(delay_condition(s));
    conditions.push(composed_loop_condition(s, master_step));
    if s.filter.enabled {
        conditions.push(filter_condition(s, law.dither_frequency));
    }
    conditions.push(rate_condition(s, omega));

    let status = conditions.iter().map(|c| c.status).max().unwrap_or(Status::Pass);
    CheckReport { status, conditions }
}
