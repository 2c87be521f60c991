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

use crate::law::Order;
use crate::lbs::{floquet_rate, quartic_gains, theorem1, Theorem1Case};
use crate::objective::{EvenPower, Field, LightProfile};
use crate::scenario::{ControlMode, ObjectiveKind, Scenario};
use crate::simulate::CONVERGENCE_TOLERANCE;
use crate::unicycle::{Limits, Quantisation};
use serde::Serialize;
use serde_json::{json, Value};
use std::f64::consts::PI;

/// The outcome of one condition.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    Pass,
    Warn,
    Fail,
}

/// One condition of the paper (or implied by it), with the numbers it was judged on.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Condition {
    pub name: &'static str,
    pub status: Status,
    /// One sentence with the numbers; for a warning or failure, what to change.
    pub message: String,
    pub values: Value,
}

/// Every condition of a scenario.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CheckReport {
    pub status: Status,
    pub conditions: Vec<Condition>,
}

impl CheckReport {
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
pub const GOOD_SAMPLES: f64 = 8.0;
pub const DESIGN_SAMPLES: f64 = 10.0;

/// The delay the law sees: the measurement delay plus, in sampled mode, half a control period
/// (the zero-order hold).
pub fn effective_delay(s: &Scenario) -> f64 {
    s.measurement.delay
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

pub fn delay_phase(s: &Scenario) -> DelayPhase {
    let period = s.law.epsilon / f64::from(s.law.kappa);
    let harmonic = f64::from(s.law.order.highest_harmonic());
    let tau = effective_delay(s);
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

/// Checks every condition the paper states or implies.
pub fn check(s: &Scenario) -> CheckReport {
    let law = s.velocity_law();
    let omega = executed_turn_rate(s);
    let v_max = s.robot.v_max;
    let dither = law.dither_speed_amplitude();
    let j0 = initial_j_tilde(s);
    let feedback = law.feedback_speed_amplitude(j0);
    let harmonic = s.law.order.highest_harmonic();
    let mut conditions = vec![theorem1_condition(s, omega)];

    conditions.push(if dither > v_max {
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
    });

    let peak = dither + feedback;
    let values = json!({"j_tilde_0": j0, "amplitude": feedback, "peak": peak, "v_max": v_max});
    conditions.push(if peak > v_max {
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
    });

    conditions.push(sampling_condition(s, harmonic));
    conditions.push(quantum_condition(s, dither));
    conditions.push(turn_rate_condition(s, omega));
    conditions.push(delay_condition(s));
    if s.filter.enabled {
        conditions.push(filter_condition(s, law.dither_frequency));
    }
    conditions.push(rate_condition(s, omega));

    let status = conditions.iter().map(|c| c.status).max().unwrap_or(Status::Pass);
    CheckReport { status, conditions }
}

fn theorem1_condition(s: &Scenario, omega: f64) -> Condition {
    if s.law.order == Order::First {
        return condition(
            "theorem1",
            Status::Warn,
            "law.order = first: Theorem 1 is for the third-order law; the first-order law is gradient \
             descent with only polynomial decay on a quartic"
                .to_string(),
            json!({}),
        );
    }
    let Some(q) = quartic(s) else {
        let o = &s.objective;
        let locally_quadratic = o.kind == ObjectiveKind::Quadratic
            || (o.kind == ObjectiveKind::Power && o.power == 2)
            || (o.kind == ObjectiveKind::Light && o.profile == LightProfile::Gaussian);
        return if locally_quadratic {
            condition(
                "theorem1",
                Status::Fail,
                "the objective is quadratic near its minimum: the third-order law's drift points away \
                 inside r ≈ √3 σ and the robot circles; use law.order = first"
                    .to_string(),
                json!({}),
            )
        } else {
            condition(
                "theorem1",
                Status::Warn,
                "Theorem 1 is stated for the quartic; this objective must behave like a quartic near \
                 its minimum (a flat-top light does) for the third-order law to converge"
                    .to_string(),
                json!({}),
            )
        };
    };
    let (c1, c2) = quartic_gains(s.law.a, s.law.c, &q);
    let t = theorem1(c1, c2, omega);
    let values = json!({"c1": c1, "c2": c2, "omega": omega, "omega_bound": t.omega_bound,
                        "case": t.case.map(|c| match c { Theorem1Case::I => "i", Theorem1Case::II => "ii" })});
    match (t.case, t.omega_bound) {
        (Some(case), Some(bound)) if t.holds => condition(
            "theorem1",
            Status::Pass,
            format!(
                "case {}: c1 = {c1:.6}, c2 = {c2:.6}, Ω = {omega} > {bound:.6}: the averaged model is \
                 exponentially stable",
                if case == Theorem1Case::I { "i" } else { "ii" }
            ),
            values,
        ),
        (Some(_), Some(bound)) => condition(
            "theorem1",
            Status::Fail,
            format!(
                "c1 = {c1:.6}, c2 = {c2:.6}: Ω = {omega} must exceed {bound:.6}; raise law.omega or lower \
                 law.c or law.a"
            ),
            values,
        ),
        _ => condition(
            "theorem1",
            Status::Warn,
            format!(
                "c1 = {c1:.6}, c2 = {c2:.6}: the ratio c1/c2 is outside (3/5, 5/3), so Theorem 1's \
                 sufficient conditions do not apply; the averaged rate below decides"
            ),
            values,
        ),
    }
}

fn sampling_condition(s: &Scenario, harmonic: u32) -> Condition {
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

fn quantum_condition(s: &Scenario, dither: f64) -> Condition {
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

fn turn_rate_condition(s: &Scenario, omega: f64) -> Condition {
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

fn delay_condition(s: &Scenario) -> Condition {
    let tau = effective_delay(s);
    let p = delay_phase(s);
    let values = serde_json::to_value(p).expect("plain numbers");
    let mut values = values;
    values["effective_delay"] = json!(tau);
    values["delay_compensation"] = json!(s.law.delay_compensation);
    let describe = format!(
        "effective delay {tau:.4e} s{} = {:.4} dither periods ({:.1}° of dither phase); \
         law.delay_compensation = {} s leaves a feedback-harmonic phase error of {:.1}°",
        if s.control.mode == ControlMode::Sampled {
            " (with half a control period)"
        } else {
            ""
        },
        p.fraction,
        360.0 * p.fraction.rem_euclid(1.0),
        s.law.delay_compensation,
        p.phase_error_degrees
    );
    let advice = format!(
        "`esc tune --delay {}` picks ε = 2τ/k with law.delay_compensation = τ",
        s.measurement.delay
    );
    if tau == 0.0 {
        return condition("delay", Status::Pass, "no delay".to_string(), values);
    }
    let status = match s.law.order {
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
        // The bounded law's drift scales with cos ωτ.
        Order::First | Order::Bounded => match p.phase_error_degrees.abs() {
            e if e <= 30.0 => Status::Pass,
            e if e <= 60.0 => Status::Warn,
            _ => Status::Fail,
        },
    };
    let message = match status {
        Status::Pass => format!("{describe}: inside a convergence window"),
        Status::Warn => format!("{describe}: near the edge of a convergence window; {advice}"),
        Status::Fail => format!("{describe}: outside the convergence windows, the drift reverses; {advice}"),
    };
    condition("delay", status, message, values)
}

fn filter_condition(s: &Scenario, dither_frequency: f64) -> Condition {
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

/// The bounded law's averaged model: the normalised drift's speed and the time it takes.
fn bounded_rate_condition(s: &Scenario) -> Condition {
    let law = s.bounded_law();
    let speed = law.normalised_drift_speed();
    let d0 = initial_distance(s);
    let floor = law.floor_gradient_gain();
    let values = json!({"normalised_drift_speed": speed, "initial_distance": d0,
                        "predicted_time_to_tolerance": d0 / speed, "floor_gradient_gain": floor});
    condition(
        "averaged_rate",
        Status::Pass,
        format!(
            "bounded law: the averaged model drifts toward the minimum at κAπ²/(16ω) = {speed:.4} m/s \
             while the dither sees the gradient (from {d0:.3} m in about {:.1} s), on any field shape; \
             {}",
            d0 / speed,
            floor.map_or(
                "no gradient floor (law.gradient_floor = 0): the normalisation follows the \
                          gradient down to the dither's own scale"
                    .to_string(),
                |g| format!(
                    "at the floor law.gradient_floor a gradient descent of gain κA²/(4ωG_min) = {g:.4e}"
                )
            )
        ),
        values,
    )
}

fn rate_condition(s: &Scenario, omega: f64) -> Condition {
    if s.law.order == Order::Bounded {
        return bounded_rate_condition(s);
    }
    let Some(q) = quartic(s).filter(|_| s.law.order == Order::Third) else {
        return condition(
            "averaged_rate",
            Status::Pass,
            "no exponential rate is predicted for this law and objective (the third-order law on a \
             quartic has one)"
                .to_string(),
            json!({}),
        );
    };
    let (c1, c2) = quartic_gains(s.law.a, s.law.c, &q);
    let rate = floquet_rate(c1, c2, omega);
    let guaranteed = theorem1_rate(c1, c2, omega);
    let d0 = initial_distance(s);
    let time = predicted_time(rate, d0);
    let values = json!({"rate": rate, "theorem1_rate": guaranteed, "initial_distance": d0,
                        "predicted_time_to_tolerance": time});
    match time {
        Some(t) => condition(
            "averaged_rate",
            Status::Pass,
            format!(
                "the averaged model decays at {rate:.4} /s (Theorem 1's proof guarantees {}): from {d0:.3} m \
                 to {CONVERGENCE_TOLERANCE} m in about {t:.1} s",
                guaranteed.map_or("no rate".to_string(), |g| format!("{g:.4} /s"))
            ),
            values,
        ),
        None => condition(
            "averaged_rate",
            Status::Fail,
            format!("the averaged model does not decay (rate {rate:.4} /s); raise law.omega"),
            values,
        ),
    }
}

/// What `esc tune` is asked for, besides the base scenario (robot, objective, control loop).
#[derive(Debug, Clone, PartialEq)]
pub struct TuneRequest {
    /// The loop delay τ on J, s.
    pub delay: f64,
    /// Wanted time to within [`CONVERGENCE_TOLERANCE`] of the target, s.
    pub convergence_time: f64,
    /// The smallest dither period the hardware admits (continuous mode: the wanted ε).
    pub epsilon_min: f64,
}

/// `esc tune`'s proposal and the numbers behind it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Proposal {
    /// The base scenario with the proposed law, filter, delay and output interval.
    #[serde(skip)]
    pub scenario: Scenario,
    pub a: f64,
    pub c: f64,
    pub epsilon: f64,
    pub omega: f64,
    pub delay_compensation: f64,
    pub filter_e: Option<f64>,
    /// The averaged model's rate and the time it predicts.
    pub rate: f64,
    pub predicted_time: Option<f64>,
    /// The rate the wanted time needs.
    pub wanted_rate: f64,
    /// Why the proposal is slower than wanted, if it is.
    pub limited_by: Option<String>,
    pub effective_delay: f64,
    pub epsilon_min: f64,
}

/// Why a request has no proposal.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TuneError {
    #[error("`esc tune` designs the third-order law on a quartic objective (objective.kind = quartic); {0}")]
    Objective(String),
    #[error("{0}")]
    Request(String),
}

/// `Ω/k` (k = 24 c a³) at which the averaged rate per unit k is largest, with Theorem 1 holding.
fn best_turn_ratio(c1: f64, c2: f64) -> (f64, f64) {
    let bound = theorem1(c1, c2, 0.0).omega_bound.unwrap_or(0.0);
    (1..=400)
        .map(|i| bound * 1.05 + 0.0125 * f64::from(i))
        .map(|r| (r, floquet_rate(c1, c2, r)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .expect("a non-empty scan")
}

/// Proposes a design for `base`'s robot, objective and control loop.
pub fn tune(base: &Scenario, request: &TuneRequest) -> Result<Proposal, TuneError> {
    let q = quartic(base).ok_or_else(|| TuneError::Objective(format!("got {:?}", base.objective.kind)))?;
    for (name, value) in [
        ("--delay", request.delay),
        ("--time", request.convergence_time),
        ("--epsilon", request.epsilon_min),
    ] {
        if !value.is_finite() || value < 0.0 || (value == 0.0 && name != "--delay") {
            return Err(TuneError::Request(format!(
                "{name} = {value}: must be a finite number > 0"
            )));
        }
    }
    let mut s = base.clone();
    s.law.order = Order::Third;
    s.law.kappa = 1;
    s.measurement.delay = request.delay;
    let sampled_epsilon_min = match s.control.mode {
        ControlMode::Sampled => 3.0 * DESIGN_SAMPLES / s.control.rate_hz,
        ControlMode::Continuous => 0.0,
    };
    let epsilon_min = request.epsilon_min.max(sampled_epsilon_min);
    let tau = effective_delay(&s);
    let (epsilon, tau_c) = delay_design(tau, epsilon_min);
    let dither_frequency = 2.0 * PI / epsilon;
    let amplitude = 2.0 * dither_frequency.powf(0.75);

    // Rates scale with k = 24 c a³: rate(k C1, k C2, Ω) = k · rate(C1, C2, Ω/k).
    let (ratio, unit_rate) = best_turn_ratio(q.c1, q.c2);
    let d0 = initial_distance(&s);
    let wanted_rate = (d0 / CONVERGENCE_TOLERANCE).ln().max(1.0) / request.convergence_time;
    let mut k = wanted_rate / unit_rate;
    let mut limited_by = None;

    let omega_cap = s.robot.omega_max;
    if ratio * k > omega_cap {
        // Ω at the robot's limit: the largest k with Ω/k still at the best ratio.
        k = omega_cap / ratio;
        limited_by = Some(format!("robot.omega_max = {} rad/s", s.robot.omega_max));
    }

    let j0 = {
        let mut start = s.clone();
        start.filter.enabled = false;
        initial_j_tilde(&start) - q.offset
    };
    // The offset is removed by the filter, started at the first reading (J̃(0) = 0 from it).
    let filter_e = (q.offset != 0.0).then_some(dither_frequency / 20.0);
    let v_budget = 0.95 * s.robot.v_max;
    let peak_speed = |a: f64, k: f64| amplitude * (a + j0 * k / (8.0 * a.powi(3)));
    let best_a = |k: f64| (3.0 * j0 * k / 8.0).powf(0.25);
    if j0 > 0.0 && peak_speed(best_a(k), k) > v_budget {
        // At the best split the peak is (4/3) A a; solve it for k.
        let a = 0.75 * v_budget / amplitude;
        k = 8.0 * a.powi(4) / (3.0 * j0);
        limited_by = Some(format!(
            "robot.v_max = {} m/s: at J(0) = {j0:.4} a faster design saturates",
            s.robot.v_max
        ));
    }
    let mut a = if j0 > 0.0 { best_a(k) } else { (k / 24.0).cbrt() };
    // Keep the speed quantum below a tenth of the dither amplitude.
    let a_for_quantum = 10.0 * s.robot.v_quantum / amplitude;
    if a < a_for_quantum {
        a = a_for_quantum;
        if peak_speed(a, k) > v_budget {
            k = (v_budget / amplitude - a) * 8.0 * a.powi(3) / j0;
            limited_by = Some(format!(
                "robot.v_quantum = {} m/s needs a ≥ {a:.4e}, leaving less of robot.v_max for the J-term",
                s.robot.v_quantum
            ));
        }
    }
    if !(k > 0.0 && a > 0.0 && a * amplitude < s.robot.v_max) {
        return Err(TuneError::Request(format!(
            "no design fits: the dither alone needs 2 ω^(3/4) a = {:.4} m/s for the speed quantum {} m/s, \
             above robot.v_max = {} m/s; raise --epsilon",
            a * amplitude,
            s.robot.v_quantum,
            s.robot.v_max
        )));
    }
    let c = k / (24.0 * a.powi(3));
    // Ω on the robot's quantum (else to 1 mrad/s), rounded up: away from Theorem 1's bound.
    let omega_step = if s.robot.omega_quantum > 0.0 {
        s.robot.omega_quantum
    } else {
        1e-3
    };
    let mut omega = (ratio * k / omega_step).ceil() * omega_step;
    if omega > s.robot.omega_max {
        omega -= omega_step;
    }
    let (c1, c2) = (k * q.c1, k * q.c2);
    let rate = floquet_rate(c1, c2, omega);
    let predicted = predicted_time(rate, d0);

    s.law.a = a;
    s.law.c = c;
    s.law.epsilon = epsilon;
    s.law.omega = omega;
    s.law.delay_compensation = tau_c;
    match filter_e {
        Some(e) => {
            s.filter.enabled = true;
            s.filter.e = e;
            s.filter.h0 = s.objective().value(s.robot.x0, s.robot.y0) / e;
        }
        None => s.filter.enabled = false,
    }
    // Rows at whole dither periods see the average position, not the dither's excursion.
    s.sim.output_interval = epsilon * (CONVERGENCE_TOLERANCE / epsilon).round().max(1.0);
    let wanted = request.convergence_time;
    let horizon = 2.0 * predicted.unwrap_or(wanted).clamp(wanted, 10.0 * wanted);
    // So is the last row (at t_end).
    s.sim.t_end = s.sim.output_interval * (horizon / s.sim.output_interval).ceil();
    if limited_by.is_none() && predicted.is_some_and(|t| t > request.convergence_time * 1.05) {
        limited_by = Some("Theorem 1's ratio bound".to_string());
    }
    Ok(Proposal {
        scenario: s,
        a,
        c,
        epsilon,
        omega,
        delay_compensation: tau_c,
        filter_e,
        rate,
        predicted_time: predicted,
        wanted_rate,
        limited_by,
        effective_delay: tau,
        epsilon_min,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::preset;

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
        };
        let p = tune(&base, &request).unwrap();
        assert!(p.predicted_time.unwrap() <= 10.0 + 1e-6, "{p:?}");
        // At the best split the J-term at J(0) is a third of the dither.
        let law = p.scenario.velocity_law();
        let ratio = law.feedback_speed_amplitude(0.2592) / law.dither_speed_amplitude();
        assert!((ratio - 1.0 / 3.0).abs() < 1e-9, "{ratio}");
        assert!(theorem1(24.0 * p.c * p.a.powi(3), 24.0 * p.c * p.a.powi(3), p.omega).holds);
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
