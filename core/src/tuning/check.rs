//! `esc check`: every condition the paper states or implies, and the ones measured beyond it.

use super::*;
use crate::law::VelocityLaw;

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

/// The bounded law's speed: `|v| ≤ A`, whatever J is.
fn bounded_speed_conditions(s: &Scenario) -> [Condition; 2] {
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
fn speed_conditions(s: &Scenario, law: &VelocityLaw, j0: f64) -> [Condition; 2] {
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

fn theorem1_condition(s: &Scenario, omega: f64) -> Condition {
    if s.law.order == Order::Bounded {
        return condition(
            "theorem1",
            Status::Pass,
            "law.order = bounded: Theorem 1 is for the third-order law; the bounded law's averaged \
             model is a normalised gradient descent (averaged_rate below)"
                .to_string(),
            json!({}),
        );
    }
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

fn composed_loop_condition(s: &Scenario, master_step: Option<f64>) -> Condition {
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
