//! The loop delay: the measurement's and the hold's, and a composing master's communication steps.

use crate::law::Order;
use crate::scenario::{ControlMode, Scenario};
use crate::tuning::{
    bounded, condition, delay_phase, delay_phase_at, effective_delay, Condition, DelayPhase, Status,
};
use serde_json::json;
use std::f64::consts::PI;

pub(super) fn delay_condition(s: &Scenario) -> Condition {
    let tau = effective_delay(s);
    let p = delay_phase(s);
    let values = serde_json::to_value(p).expect("plain numbers");
    let mut values = values;
    values["effective_delay"] = json!(tau);
    values["delay_compensation"] = json!(s.law.delay_compensation);
    let describe = format!(
        "effective delay {tau:.4e} s{} = {:.4} dither periods ({:.1}° of dither phase); \
         law.delay_compensation = {} s leaves a feedback-harmonic phase error of {:.1}°",
        match (s.control.mode, s.measurement.sample_rate_hz > 0.0) {
            (ControlMode::Sampled, false) => " (with half a control period)",
            (ControlMode::Sampled, true) => {
                " (with half a control period, half a sensor period and the mean jitter)"
            }
            _ => "",
        },
        p.fraction,
        360.0 * p.fraction.rem_euclid(1.0),
        s.law.delay_compensation,
        p.phase_error_degrees
    );
    let advice = if s.law.order == Order::Bounded {
        format!(
            "`esc tune --law bounded --delay {}` picks ω with ω τ_eff (1 + u) ≤ {} rad",
            s.measurement.delay,
            bounded::PHASE_BUDGET
        )
    } else {
        format!(
            "`esc tune --delay {}` picks ε = 2τ/k with law.delay_compensation = τ",
            s.measurement.delay
        )
    };
    if tau == 0.0 {
        return condition("delay", Status::Pass, "no delay".to_string(), values);
    }
    let status = delay_status(s, &p);
    let message = match status {
        Status::Pass => format!("{describe}: inside a convergence window"),
        Status::Warn => format!("{describe}: near the edge of a convergence window; {advice}"),
        Status::Fail => format!("{describe}: outside the convergence windows, the drift reverses; {advice}"),
    };
    condition("delay", status, message, values)
}

/// The delay condition's verdict on `p`, the delay phase of `s` (a non-zero effective delay).
fn delay_status(s: &Scenario, p: &DelayPhase) -> Status {
    match s.law.order {
        Order::Third => {
            let (u, m) = (p.window_position, p.compensation_error.abs());
            let near = |x: f64, y: f64| (x - y).abs() <= 0.01;
            // The strong term ∝ sin 3ωτ vanishes, and the one ∝ sin 2ωτ does not reverse the drift.
            let balanced =
                (near(u, 0.0) || near(u, 1.0) || near(u, 0.5)) && (4.0 * PI * p.fraction).sin() >= -0.05;
            let short_and_descending = u > 0.0 && u < 0.49 && p.fraction <= 1.0 / 6.0;
            if m > 1.0 / 12.0 || (u > 0.51 && u < 0.99) {
                Status::Fail
            } else if (balanced && m <= 1.0 / 48.0) || (short_and_descending && m <= 1.0 / 24.0) {
                Status::Pass
            } else {
                Status::Warn
            }
        }
        // The bounded law's drift scales with cos ωτ: the tuned designs spend up to 0.72 rad.
        Order::Bounded => match p.phase_error_degrees.abs().to_radians() {
            lag if lag <= bounded::PHASE_BUDGET + 1e-9 => Status::Pass,
            lag if lag <= 75f64.to_radians() => Status::Warn,
            _ => Status::Fail,
        },
        Order::First => match p.phase_error_degrees.abs() {
            e if e <= 30.0 => Status::Pass,
            e if e <= 60.0 => Status::Warn,
            _ => Status::Fail,
        },
    }
}

/// A fixed-step master couples EscController, Unicycle and Objective with up to this many
/// communication steps of delay around the loop (J to the controller, v and Ω to the robot).
pub const MASTER_DELAY_STEPS: f64 = 2.0;

/// Scan resolution for the largest step: this many steps up to half a dither period.
const MASTER_STEP_SCAN: u32 = 1000;

/// The effective delay with a master's steps of `step` added, and the delay condition's
/// verdict on it.
fn master_step_status(s: &Scenario, step: f64) -> (f64, DelayPhase, Status) {
    let tau = effective_delay(s) + MASTER_DELAY_STEPS * step;
    let phase = delay_phase_at(s, tau);
    let status = if tau == 0.0 {
        Status::Pass
    } else {
        delay_status(s, &phase)
    };
    (tau, phase, status)
}

/// The largest communication step up to which every step keeps the delay condition passing;
/// 0 when it fails without a master.
pub fn largest_master_step(s: &Scenario) -> f64 {
    let period = s.law.epsilon / f64::from(s.law.kappa);
    let step = |k: u32| period * f64::from(k) / (2.0 * f64::from(MASTER_STEP_SCAN));
    (0..=MASTER_STEP_SCAN)
        .take_while(|&k| master_step_status(s, step(k)).2 == Status::Pass)
        .last()
        .map_or(0.0, step)
}

pub(super) fn composed_loop_condition(s: &Scenario, master_step: Option<f64>) -> Condition {
    let largest = largest_master_step(s);
    let limit = if largest > 0.0 {
        format!("steps up to {largest:.3e} s keep the delay condition passing")
    } else {
        "the delay condition fails even without a master's delay".to_string()
    };
    let Some(step) = master_step else {
        return condition(
            "composed_loop",
            Status::Pass,
            format!(
                "a fixed-step master coupling EscController, Unicycle and Objective (EscLoop.ssp) \
                 delays the loop by up to two communication steps: {limit} (`--master-step` judges one)"
            ),
            json!({"largest_step": largest}),
        );
    };
    let added = MASTER_DELAY_STEPS * step;
    let (tau, phase, status) = master_step_status(s, step);
    let fraction = phase.fraction;
    let verdict = match status {
        Status::Pass => "inside a convergence window".to_string(),
        Status::Warn => format!("near the edge of a convergence window; {limit}"),
        Status::Fail => {
            format!("outside the convergence windows, the composed loop does not converge; {limit}")
        }
    };
    condition(
        "composed_loop",
        status,
        format!(
            "a fixed-step master at {step:.3e} s adds up to {added:.3e} s of loop delay (effective \
             {tau:.4e} s = {fraction:.4} dither periods): {verdict}"
        ),
        json!({"master_step": step, "added_delay": added, "effective_delay": tau, "largest_step": largest}),
    )
}
