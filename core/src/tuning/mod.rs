//! Design tools: the conditions a scenario must meet (`esc check`), the design rule for a loop
//! delay, and a method that proposes `a`, `c`, `ε`, `Ω` and the filter for a robot (`esc tune`).
//!
//! The rules beyond the paper were measured on Table 1 (third-order law):
//!
//! * **Delay.** A measurement τ late adds averaged terms the paper's analysis lacks. One,
//!   `−6 c² √ω J ∇J sin 3ωτ` along the heading, comes from the J-term feeding on its own delayed
//!   response: it grows with √ω, is a strong descent for `frac(3τ/ε) ∈ (0, 1/2)` and an ascent
//!   (divergence) for `(1/2, 1)`, and, delayed by τ, makes a loop with a long τ oscillate. A
//!   second one, measured to follow `sin 2ωτ`, reverses the drift at τ/ε = 1/3 and 5/6 even
//!   with compensation. Compensation τc = τ restores the bracket's own term. So for a loop delay
//!   τ the tuned design picks `ε = 2τ/k` (both sines vanish) and `law.delay_compensation = τ`.
//! * **Sampling.** The zero-order hold of a sampled loop adds half a control period of delay.
//! * **Speed budget.** With `k = 24 c a³` fixed by the wanted rate, the peak commanded speed
//!   `2 ω^(3/4) (a + 3 c J̃(0))` is smallest at `a⁴ = 3 J̃(0) k / 8`, where the J-term is a third
//!   of the dither.

use crate::objective::{EvenPower, Field};
use crate::scenario::{ControlMode, ObjectiveKind, Scenario};
use crate::simulate::CONVERGENCE_TOLERANCE;
use crate::unicycle::Limits;
use serde::Serialize;
use serde_json::Value;

mod bounded;
mod check;
mod rest;
mod tune;
pub use bounded::BoundedDesign;
pub use check::{check, check_composed, largest_master_step, MASTER_DELAY_STEPS};
pub use rest::{propose_rest, with_rest, RestDesign, RestRequest, LOCK_IN_MARGIN, WINDOW_PERIODS};
pub use tune::{tune, Proposal, TuneError, TuneRequest};

/// The outcome of one condition.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    /// The condition holds.
    Pass,
    /// Marginal; the message says what to change.
    Warn,
    /// Violated; the message says what to change.
    Fail,
}

/// One condition of the paper (or implied by it), with the numbers it was judged on.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Condition {
    /// Short identifier, e.g. `delay` or `filter`.
    pub name: &'static str,
    /// The verdict.
    pub status: Status,
    /// One sentence with the numbers; for a warning or failure, what to change.
    pub message: String,
    /// The numbers judged, as JSON.
    pub values: Value,
}

/// Every condition of a scenario.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CheckReport {
    /// The worst status of the conditions.
    pub status: Status,
    /// Every condition, in check order.
    pub conditions: Vec<Condition>,
}

impl CheckReport {
    /// The condition named `name`, if it was checked.
    pub fn condition(&self, name: &str) -> Option<&Condition> {
        self.conditions.iter().find(|c| c.name == name)
    }
}

fn condition(name: &'static str, status: Status, message: String, values: Value) -> Condition {
    Condition {
        name,
        status,
        message,
        values,
    }
}

/// Samples per period of the fastest harmonic below which the loop fails, below which it warns
/// (Table 2 at 100 Hz has 9.97 and converges, at 50 Hz 4.99 and wanders), and that `esc tune`
/// designs for.
pub const MIN_SAMPLES: f64 = 4.0;
/// Samples per period of the fastest harmonic below which the loop warns.
pub const GOOD_SAMPLES: f64 = 8.0;
/// Samples per period of the fastest harmonic that `esc tune` designs for.
pub const DESIGN_SAMPLES: f64 = 10.0;

/// The mean delay the law sees: the measurement delay plus, in sampled mode, half a control
/// period (the zero-order hold), and with a sensor rate, half a sensor period and the mean
/// jitter (each sample is held until the next, `delay + U(0, jitter)` old).
pub fn effective_delay(s: &Scenario) -> f64 {
    let m = &s.measurement;
    let sensor = if m.sample_rate_hz > 0.0 {
        0.5 / m.sample_rate_hz + 0.5 * m.delay_jitter
    } else {
        0.0
    };
    m.delay
        + sensor
        + match s.control.mode {
            ControlMode::Sampled => 0.5 / s.control.rate_hz,
            ControlMode::Continuous => 0.0,
        }
}

/// The turn rate the robot executes: Ω saturated and truncated to the robot's quantum.
pub fn executed_turn_rate(s: &Scenario) -> f64 {
    Limits::limit(s.law.omega, s.robot.omega_max, s.robot.omega_quantum)
}

/// The quartic's coefficients when the objective is one (`quartic`, or `power` with m = 4).
fn quartic(s: &Scenario) -> Option<EvenPower<4>> {
    let o = &s.objective;
    let is_quartic = o.kind == ObjectiveKind::Quartic || (o.kind == ObjectiveKind::Power && o.power == 4);
    is_quartic.then_some(EvenPower {
        c1: o.c1,
        c2: o.c2,
        xd: o.xd,
        yd: o.yd,
        offset: o.offset,
    })
}

fn initial_distance(s: &Scenario) -> f64 {
    (s.robot.x0 - s.objective.xd).hypot(s.robot.y0 - s.objective.yd)
}

/// J̃ at the start: J(x0, y0), less `e·h0` with the filter.
pub fn initial_j_tilde(s: &Scenario) -> f64 {
    let j = s.objective().value(s.robot.x0, s.robot.y0);
    if s.filter.enabled {
        j - s.filter.e * s.filter.h0
    } else {
        j
    }
}

/// Time for a distance decaying at `rate` to fall from `from` to [`CONVERGENCE_TOLERANCE`].
pub fn predicted_time(rate: f64, from: f64) -> Option<f64> {
    (rate > 0.0).then(|| (from / CONVERGENCE_TOLERANCE).ln().max(0.0) / rate)
}

/// The decay rate of the distance that Theorem 1's proof guarantees: `μ/(1+γ)` with μ the
/// smallest eigenvalue of `[[α1, −α12/2], [−α12/2, α2]]`, maximised over γ. The constants are
/// the proof's as printed (`α2 = γ(Ω + k2)`); `None` where no γ makes the bound negative.
pub fn theorem1_rate(c1: f64, c2: f64, omega: f64) -> Option<f64> {
    let k11 = 0.5 * c1.min(c2);
    let k12 = c1.max(c2);
    let k2 = 0.25 * (c1 - c2).abs() + 0.125 * (c1 + c2);
    let gamma_max = 1.0f64.min(k11 / omega);
    const STEPS: u32 = 4000;
    (1..STEPS)
        .map(|i| {
            let gamma = gamma_max * f64::from(i) / f64::from(STEPS);
            let (a1, a2, a12) = (k11 - gamma * omega, gamma * (omega + k2), gamma * k12 + k2);
            let mean = 0.5 * (a1 + a2);
            let mu = mean - (0.25 * (a1 - a2).powi(2) + 0.25 * a12 * a12).sqrt();
            mu / (1.0 + gamma)
        })
        .filter(|r| *r > 0.0)
        .max_by(f64::total_cmp)
}

/// The exponential rate of a decaying distance: the least-squares slope of `−ln d` against t
/// over the rows from the first with `d ≤ upper` to the last before `d` first falls below
/// `lower`. `None` with fewer than 10 such rows.
pub fn fitted_rate(rows: &[(f64, f64)], upper: f64, lower: f64) -> Option<f64> {
    let start = rows.iter().position(|&(_, d)| d <= upper)?;
    let window: Vec<(f64, f64)> = rows[start..]
        .iter()
        .take_while(|&&(_, d)| d >= lower)
        .map(|&(t, d)| (t, d.ln()))
        .collect();
    if window.len() < 10 {
        return None;
    }
    let n = window.len() as f64;
    let (mt, ml) = window
        .iter()
        .fold((0.0, 0.0), |(a, b), &(t, l)| (a + t / n, b + l / n));
    let (num, den) = window.iter().fold((0.0, 0.0), |(num, den), &(t, l)| {
        (num + (t - mt) * (l - ml), den + (t - mt).powi(2))
    });
    (den > 0.0).then(|| -num / den)
}

/// Where a delay falls in the measured windows of the third-order law (see the module notes).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DelayPhase {
    /// τ_eff / (dither period).
    pub fraction: f64,
    /// `frac(3 τ_eff / period)`: the loop converges for about [0, 1/2].
    pub window_position: f64,
    /// (τ_eff − τc) / period, wrapped to the feedback harmonic's period.
    pub compensation_error: f64,
    /// The feedback harmonic's phase error, degrees.
    pub phase_error_degrees: f64,
}

/// Where the scenario's own effective delay ([`effective_delay`]) falls.
pub fn delay_phase(s: &Scenario) -> DelayPhase {
    delay_phase_at(s, effective_delay(s))
}

/// [`delay_phase`] for an effective loop delay `tau` instead of the scenario's own.
pub fn delay_phase_at(s: &Scenario, tau: f64) -> DelayPhase {
    let period = s.law.epsilon / f64::from(s.law.kappa);
    let harmonic = f64::from(s.law.order.highest_harmonic());
    let fraction = tau / period;
    let wrap = 1.0 / harmonic;
    let raw = (tau - s.law.delay_compensation) / period;
    let compensation_error = raw - wrap * (raw / wrap).round();
    DelayPhase {
        fraction,
        window_position: (harmonic * fraction).rem_euclid(1.0),
        compensation_error,
        phase_error_degrees: 360.0 * harmonic * compensation_error,
    }
}

/// The delay rule of the tuned design: `(ε, τc)` for an effective loop delay τ and the smallest
/// admissible ε: `ε = 2τ/k` (the smallest such ε ≥ ε_min) and τc = τ, which zeroes both
/// `sin 3ωτ` and `sin 2ωτ`; for τ < ε_min/2, `ε = 6τ` (τ/ε = 1/6), or ε_min when τ ≤ ε_min/6.
pub fn delay_design(tau: f64, epsilon_min: f64) -> (f64, f64) {
    if tau <= 0.0 {
        (epsilon_min, 0.0)
    } else if 2.0 * tau >= epsilon_min {
        (2.0 * tau / (2.0 * tau / epsilon_min).floor(), tau)
    } else if 6.0 * tau >= epsilon_min {
        (6.0 * tau, tau)
    } else {
        (epsilon_min, tau)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::averaged::theorem1;
    use crate::law::Order;
    use crate::preset;
    use std::f64::consts::PI;

    #[test]
    fn table1_passes_theorem1_with_the_papers_numbers() {
        let r = check(&preset("table1").unwrap());
        let t = r.condition("theorem1").unwrap();
        assert_eq!(t.status, Status::Pass);
        assert_eq!(
            (t.values["c1"].as_f64(), t.values["c2"].as_f64()),
            (Some(1.5), Some(1.5))
        );
        // c1 = c2 = c: the bound is c/3.
        assert!((t.values["omega_bound"].as_f64().unwrap() - 0.5).abs() < 1e-12);
        assert_eq!(r.status, Status::Pass, "{r:#?}");
    }

    #[test]
    fn table2_warns_that_the_j_term_saturates() {
        let r = check(&preset("table2").unwrap());
        let f = r.condition("feedback_speed").unwrap();
        assert_eq!(f.status, Status::Warn);
        // 3 c J(0) 2 (2π/ε)^(3/4) with c = 10, J(0) = 0.6⁴ + 0.6⁴, ε = 0.2992.
        let expected = 3.0 * 10.0 * 0.2592 * 2.0 * (2.0 * PI / 0.2992).powf(0.75);
        assert!((f.values["amplitude"].as_f64().unwrap() - expected).abs() < 1e-9 * expected);
        let d = r.condition("dither_speed").unwrap();
        assert_eq!(d.status, Status::Pass);
        assert!((d.values["amplitude"].as_f64().unwrap() - 0.2199).abs() < 1e-4);
        assert_eq!(r.condition("sampling").unwrap().status, Status::Pass);
        let at_50 = check(
            &preset("table2")
                .unwrap()
                .with_assignments(&["control.rate_hz=50"])
                .unwrap(),
        );
        assert_eq!(at_50.condition("sampling").unwrap().status, Status::Warn);
    }

    #[test]
    fn truncation_warns_and_error_feedback_passes() {
        let quantised = |how: &str| {
            let s = preset("table2")
                .unwrap()
                .with_assignments(&[
                    "robot.v_quantum=0.01",
                    "robot.omega_quantum=0.01",
                    &format!("control.quantisation={how}"),
                ])
                .unwrap();
            check(&s).condition("command_quantum").unwrap().clone()
        };
        let truncated = quantised("truncate");
        assert_eq!(truncated.status, Status::Warn);
        assert!(
            truncated.message.contains("error-feedback"),
            "{}",
            truncated.message
        );
        // 0.01 against the 0.2199 m/s dither: 4.5 %.
        assert!((truncated.values["ratio"].as_f64().unwrap() - 0.01 / 0.2199).abs() < 1e-3);
        assert_eq!(quantised("error-feedback").status, Status::Pass);
    }

    #[test]
    fn half_period_delay_fails_and_the_tuned_delay_passes() {
        let plain = preset("table1")
            .unwrap()
            .with_assignments(&["measurement.delay=0.0005"])
            .unwrap();
        assert_eq!(check(&plain).condition("delay").unwrap().status, Status::Fail);
        let request = TuneRequest {
            delay: 0.0005,
            convergence_time: 20.0,
            epsilon_min: 0.001,
            delay_uncertainty: 0.0,
            law: Some(Order::Third),
            rest: None,
        };
        let p = tune(&preset("table1").unwrap(), &request).unwrap();
        // 2τ/ε_min = 1: ε = 2τ, the delay is half a period and compensated.
        assert!((p.epsilon - 0.001).abs() < 1e-15 && p.delay_compensation == 0.0005);
        assert_eq!(
            check(&p.scenario).condition("delay").unwrap().status,
            Status::Pass
        );
        assert_eq!(
            check(&p.scenario).status,
            Status::Pass,
            "{:#?}",
            check(&p.scenario)
        );
    }

    #[test]
    fn tuned_gains_meet_the_wanted_rate_and_the_speed_split() {
        let base = preset("table1").unwrap();
        let request = TuneRequest {
            delay: 0.0,
            convergence_time: 10.0,
            epsilon_min: 0.001,
            delay_uncertainty: 0.0,
            law: Some(Order::Third),
            rest: None,
        };
        let p = tune(&base, &request).unwrap();
        assert!(p.predicted_time.unwrap() <= 10.0 + 1e-6, "{p:?}");
        // At the best split the J-term at J(0) is a third of the dither.
        let law = p.scenario.velocity_law();
        let ratio = law.feedback_speed_amplitude(0.2592) / law.dither_speed_amplitude();
        assert!((ratio - 1.0 / 3.0).abs() < 1e-9, "{ratio}");
        assert!(theorem1(24.0 * p.c * p.a.powi(3), 24.0 * p.c * p.a.powi(3), p.omega).holds);
    }

    /// libcosim runs of EscLoop.ssp (see `fmu/src/ssp.rs`): table1 ends 7 mm from the source at
    /// 20 s with a 2e-5 s step, 0.3 m with 4e-5 s, and diverges with 1e-4 s; table2 ends 0.10 m
    /// from it at 1200 s with 2 ms and 0.70 m with 10 ms.
    #[test]
    fn the_composed_loop_condition_follows_libcosims_steps() {
        let judged = |name: &str, step: f64| {
            let report = check_composed(&preset(name).unwrap(), Some(step));
            report.condition("composed_loop").unwrap().status
        };
        assert_eq!(judged("table1", 2e-5), Status::Pass);
        assert_eq!(judged("table1", 4e-5), Status::Warn);
        assert_eq!(judged("table1", 1e-4), Status::Fail);
        assert_eq!(judged("table2", 0.002), Status::Pass);
        assert_eq!(judged("table2", 0.01), Status::Fail);
        let largest = largest_master_step(&preset("table1").unwrap());
        assert!((2e-5..4e-5).contains(&largest), "{largest}");
        let stated = check(&preset("table1").unwrap());
        let c = stated.condition("composed_loop").unwrap();
        assert_eq!(c.status, Status::Pass);
        assert!(c.message.contains(&format!("{largest:.3e} s")), "{}", c.message);
    }

    #[test]
    fn delay_design_zeroes_the_delay_terms() {
        for tau in [0.0003, 0.0005, 0.0137, 0.2] {
            let (eps, tc) = delay_design(tau, 0.001);
            assert!(eps >= 0.001 && tc == tau, "τ = {tau}: ε = {eps}");
            let w = 2.0 * PI / eps;
            assert!((3.0 * w * tau).sin().abs() < 1e-9, "τ = {tau}: sin 3ωτ");
            assert!((2.0 * w * tau).sin() > -1e-9, "τ = {tau}: sin 2ωτ");
        }
        assert_eq!(delay_design(0.0005, 0.001), (0.001, 0.0005));
        assert_eq!(delay_design(0.00005, 0.001), (0.001, 0.00005));
        assert_eq!(delay_design(0.0, 0.001), (0.001, 0.0));
    }

    #[test]
    fn theorem1_rate_is_a_positive_rate_where_the_theorem_holds() {
        assert!(theorem1_rate(1.5, 1.5, 1.4).is_some_and(|r| r > 0.0));
        assert!(theorem1_rate(1.5, 1.5, 0.45).is_none());
    }

    #[test]
    fn fitted_rate_recovers_an_exponential() {
        let rows: Vec<(f64, f64)> = (0..1000)
            .map(|i| (0.01 * i as f64, 2.0 * (-0.7 * 0.01 * i as f64).exp()))
            .collect();
        assert!((fitted_rate(&rows, 1.0, 1e-3).unwrap() - 0.7).abs() < 1e-9);
    }
}
