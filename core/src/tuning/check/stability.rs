//! The averaged model: Theorem 1 and the predicted rate of convergence.

use crate::averaged::{floquet_rate, quartic_gains, theorem1, Theorem1Case};
use crate::law::Order;
use crate::objective::LightProfile;
use crate::scenario::{ObjectiveKind, Scenario};
use crate::simulate::CONVERGENCE_TOLERANCE;
use crate::tuning::{condition, initial_distance, predicted_time, quartic, theorem1_rate, Condition, Status};
use serde_json::json;

/// Theorem 1 for the scenario's law and objective at turn rate `omega`.
pub(super) fn theorem1_condition(s: &Scenario, omega: f64) -> Condition {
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
        return non_quartic_condition(s);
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

/// Theorem 1 on an objective that is not the quartic: it fails on one that is quadratic near
/// its minimum and is only a warning on the others.
fn non_quartic_condition(s: &Scenario) -> Condition {
    let o = &s.objective;
    let locally_quadratic = o.kind == ObjectiveKind::Quadratic
        || (o.kind == ObjectiveKind::Power && o.power == 2)
        || (o.kind == ObjectiveKind::Light && o.profile == LightProfile::Gaussian);
    if locally_quadratic {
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
    }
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

pub(super) fn rate_condition(s: &Scenario, omega: f64) -> Condition {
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
