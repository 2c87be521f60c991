//! The robot's command limits: the dither's and the J-term's speed, the speed quantum, the turn rate.

use crate::law::VelocityLaw;
use crate::scenario::Scenario;
use crate::tuning::{condition, Condition, Status};
use crate::unicycle::Quantisation;
use serde_json::json;

/// The bounded law's speed: `|v| ≤ A`, whatever J is.
pub(super) fn bounded_speed_conditions(s: &Scenario) -> [Condition; 2] {
    let (amplitude, v_max) = (s.law.speed_amplitude, s.robot.v_max);
    let values = json!({"amplitude": amplitude, "v_max": v_max});
    let dither = if amplitude > v_max {
        condition(
            "dither_speed",
            Status::Fail,
            format!(
                "law.speed_amplitude A = {amplitude} m/s exceeds v_max = {v_max} m/s: the dither is clipped; \
                 lower law.speed_amplitude to at most {v_max}"
            ),
            values.clone(),
        )
    } else {
        condition(
            "dither_speed",
            Status::Pass,
            format!("law.speed_amplitude A = {amplitude} m/s is within v_max = {v_max} m/s"),
            values.clone(),
        )
    };
    let feedback = condition(
        "feedback_speed",
        Status::Pass,
        "the bounded law has no J-term: |v| ≤ A whatever J is".to_string(),
        values,
    );
    [dither, feedback]
}

/// The dither's and the J-term's speed against `robot.v_max` (paper laws).
pub(super) fn speed_conditions(s: &Scenario, law: &VelocityLaw, j0: f64) -> [Condition; 2] {
    let v_max = s.robot.v_max;
    let dither = law.dither_speed_amplitude();
    let feedback = law.feedback_speed_amplitude(j0);
    let harmonic = s.law.order.highest_harmonic();
    let dither_condition = if dither > v_max {
        condition(
            "dither_speed",
            Status::Fail,
            format!(
                "the dither's speed amplitude 2 ω^(3/4) a = {dither:.4} m/s exceeds v_max = {v_max} m/s: \
                 the bracket is not realised; lower law.a to at most {:.4e} or raise law.epsilon",
                law.a * v_max / dither
            ),
            json!({"amplitude": dither, "v_max": v_max}),
        )
    } else {
        condition(
            "dither_speed",
            Status::Pass,
            format!(
                "the dither's speed amplitude 2 ω^(3/4) a = {dither:.4} m/s is within v_max = {v_max} m/s"
            ),
            json!({"amplitude": dither, "v_max": v_max}),
        )
    };

    let peak = dither + feedback;
    let values = json!({"j_tilde_0": j0, "amplitude": feedback, "peak": peak, "v_max": v_max});
    let feedback_condition = if peak > v_max {
        condition(
            "feedback_speed",
            Status::Warn,
            format!(
                "the J-term saturates: {h} c J̃(0) 2 ω^(3/4) = {feedback:.4} m/s at J̃(0) = {j0:.4}, plus \
                 the dither {dither:.4} m/s, against v_max = {v_max} m/s; the robot starts saturated \
                 (the paper's experiments did) and may stall or drift; lower law.c, start closer, or \
                 let `esc tune` split a and c",
                h = if harmonic == 3 { "3" } else { "" }
            ),
            values,
        )
    } else {
        condition(
            "feedback_speed",
            Status::Pass,
            format!(
                "the J-term's amplitude {feedback:.4} m/s at J̃(0) = {j0:.4}, plus the dither, peaks at \
                 {peak:.4} m/s, within v_max = {v_max} m/s"
            ),
            values,
        )
    };
    [dither_condition, feedback_condition]
}
pub(super) fn quantum_condition(s: &Scenario, dither: f64) -> Condition {
    let q = s.robot.v_quantum;
    let ratio = q / dither;
    let values = json!({"v_quantum": q, "dither_amplitude": dither, "ratio": ratio});
    if q == 0.0 {
        condition(
            "command_quantum",
            Status::Pass,
            "speed commands are not quantised".to_string(),
            values,
        )
    } else if ratio >= 1.0 {
        condition(
            "command_quantum",
            Status::Fail,
            format!(
                "the speed quantum {q} m/s is not below the dither amplitude {dither:.4} m/s: truncation \
                 removes the dither; raise law.a"
            ),
            values,
        )
    } else if ratio > 0.1 {
        condition(
            "command_quantum",
            Status::Warn,
            format!(
                "the speed quantum {q} m/s is {:.1}% of the dither amplitude {dither:.4} m/s: truncation \
                 distorts the dither; keep it below 10%",
                100.0 * ratio
            ),
            values,
        )
    } else if s.control.quantisation == Quantisation::Truncate {
        condition(
            "command_quantum",
            Status::Warn,
            format!(
                "the speed quantum {q} m/s is {:.1}% of the dither amplitude {dither:.4} m/s, but truncation \
                 drops the J-term once it is below {q} m/s near the target; with sampled control set control.quantisation = \
                 \"error-feedback\" to pass it on average",
                100.0 * ratio
            ),
            values,
        )
    } else {
        condition(
            "command_quantum",
            Status::Pass,
            format!(
                "the speed quantum {q} m/s is {:.1}% of the dither amplitude {dither:.4} m/s; error feedback \
                 passes the J-term below it on average",
                100.0 * ratio
            ),
            values,
        )
    }
}

pub(super) fn turn_rate_condition(s: &Scenario, omega: f64) -> Condition {
    let values = json!({"omega": s.law.omega, "executed": omega, "omega_max": s.robot.omega_max});
    if (omega - s.law.omega).abs() > 1e-12 * s.law.omega.abs().max(1.0) {
        condition(
            "turn_rate",
            Status::Warn,
            format!(
                "the robot executes Ω = {omega} rad/s, not law.omega = {} (robot.omega_max {}, quantum \
                 {}); the conditions use {omega}",
                s.law.omega, s.robot.omega_max, s.robot.omega_quantum
            ),
            values,
        )
    } else {
        condition(
            "turn_rate",
            Status::Pass,
            format!("the robot executes Ω = {omega} rad/s as commanded"),
            values,
        )
    }
}
