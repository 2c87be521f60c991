//! The dither's signal path: the sampling of its fastest harmonic and the high-pass filter.

use crate::scenario::{ControlMode, Scenario};
use crate::tuning::{condition, Condition, Status, DESIGN_SAMPLES, GOOD_SAMPLES, MIN_SAMPLES};
use serde_json::json;

pub(super) fn sampling_condition(s: &Scenario, harmonic: u32) -> Condition {
    let fastest_period = s.law.epsilon / f64::from(s.law.kappa * harmonic);
    let (what, per_period) = match s.control.mode {
        ControlMode::Sampled => ("control samples", fastest_period * s.control.rate_hz),
        ControlMode::Continuous => ("integration steps", fastest_period / s.step()),
    };
    let values = json!({"samples_per_period": per_period, "fastest_period": fastest_period,
                        "harmonic": harmonic});
    let fastest = format!("the fastest harmonic {harmonic}ω (period {fastest_period:.4e} s)");
    let minimum = fastest_period.recip();
    if per_period <= 2.0 {
        condition(
            "sampling",
            Status::Fail,
            format!(
                "{fastest} gets {per_period:.2} {what} per period: above the Nyquist frequency; raise \
                 control.rate_hz above {:.4} Hz or law.epsilon",
                DESIGN_SAMPLES * minimum
            ),
            values,
        )
    } else if per_period < MIN_SAMPLES {
        condition(
            "sampling",
            Status::Fail,
            format!(
                "{fastest} gets {per_period:.2} {what} per period, fewer than {MIN_SAMPLES}; raise \
                 control.rate_hz to {:.4} Hz (10 samples) or law.epsilon",
                DESIGN_SAMPLES * minimum
            ),
            values,
        )
    } else if per_period < GOOD_SAMPLES {
        condition(
            "sampling",
            Status::Warn,
            format!(
                "{fastest} gets {per_period:.2} {what} per period, fewer than {GOOD_SAMPLES}: the hold's \
                 lag and the staircase distort it; raise control.rate_hz to {:.4} Hz",
                DESIGN_SAMPLES * minimum
            ),
            values,
        )
    } else {
        condition(
            "sampling",
            Status::Pass,
            format!("{fastest} gets {per_period:.1} {what} per period"),
            values,
        )
    }
}
pub(super) fn filter_condition(s: &Scenario, dither_frequency: f64) -> Condition {
    let ratio = s.filter.e / dither_frequency;
    let lead = ratio.atan().to_degrees();
    let values = json!({"e": s.filter.e, "dither_frequency": dither_frequency, "ratio": ratio});
    let status = match ratio {
        r if r <= 0.2 => Status::Pass,
        r if r <= 0.5 => Status::Warn,
        _ => Status::Fail,
    };
    condition(
        "filter",
        status,
        format!(
            "filter.e = {} rad/s is {ratio:.3} of ω = {dither_frequency:.4} rad/s: {lead:.1}° of phase \
             lead at ω{}",
            s.filter.e,
            if status == Status::Pass {
                ""
            } else {
                "; keep filter.e below ω/5"
            }
        ),
        values,
    )
}
