//! `esc tune`: the third-order design for a quartic, a known delay and a wanted time.

use super::bounded::{tune_bounded, BoundedDesign};
use super::rest::{propose_rest, with_rest, RestDesign, RestRequest};
use super::{
    delay_design, effective_delay, initial_distance, initial_j_tilde, predicted_time, quartic, DESIGN_SAMPLES,
};
use crate::averaged::{floquet_rate, theorem1};
use crate::law::Order;
use crate::objective::{EvenPower, Field};
use crate::scenario::{ControlMode, Scenario};
use crate::simulate::CONVERGENCE_TOLERANCE;
use serde::Serialize;
use std::f64::consts::PI;

/// What `esc tune` is asked for, besides the base scenario (robot, objective, control loop).
#[derive(Debug, Clone, PartialEq)]
pub struct TuneRequest {
    /// The loop delay τ on J, s.
    pub delay: f64,
    /// Wanted time to within [`CONVERGENCE_TOLERANCE`] of the target, s.
    pub convergence_time: f64,
    /// The smallest dither period the hardware admits (continuous mode: the wanted ε).
    pub epsilon_min: f64,
    /// u: the true delay may be anywhere in [(1 − u) τ, (1 + u) τ].
    pub delay_uncertainty: f64,
    /// The law to design; `None`: the bounded law, whose design needs neither the shape of J,
    /// nor the start's distance, nor the exact delay (`Some(Order::Third)`: the paper's law).
    pub law: Option<Order>,
    /// Rest settings to propose from the noise the robot measures standing still (`None`: the
    /// base scenario's own).
    pub rest: Option<RestRequest>,
}

/// Rest windows added to a verifying run's horizon with rest settings.
const REST_HORIZON_WINDOWS: f64 = 40.0;

/// `esc tune`'s proposal and the numbers behind it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Proposal {
    /// The base scenario with the proposed law, filter, delay and output interval.
    #[serde(skip)]
    pub scenario: Scenario,
    /// Dither gain a (A for the bounded law).
    pub a: f64,
    /// Feedback gain c (0 for the bounded law).
    pub c: f64,
    /// Dither period ε, s.
    pub epsilon: f64,
    /// Turn rate Ω, rad/s.
    pub omega: f64,
    /// Delay compensation τc, s.
    pub delay_compensation: f64,
    /// High-pass filter constant e, rad/s (`None`: no filter).
    pub filter_e: Option<f64>,
    /// The averaged model's rate and the time it predicts.
    pub rate: f64,
    /// Predicted time to within [`CONVERGENCE_TOLERANCE`] of the target, s.
    pub predicted_time: Option<f64>,
    /// The rate the wanted time needs.
    pub wanted_rate: f64,
    /// Why the proposal is slower than wanted, if it is.
    pub limited_by: Option<String>,
    /// Mean delay the law sees, τ_eff, s.
    pub effective_delay: f64,
    /// Smallest dither period admitted, s: the request's, raised for a sampled loop.
    pub epsilon_min: f64,
    /// The law designed, and for the bounded law its gains.
    pub order: Order,
    /// The bounded law's gains (`None` for the third-order law).
    pub bounded: Option<BoundedDesign>,
    /// The rest settings proposed, and the noise they were designed for.
    pub rest: Option<RestDesign>,
}

/// Why a request has no proposal.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TuneError {
    /// The third-order design needs a quartic objective.
    #[error("`esc tune --law third` designs the third-order law on a quartic objective (objective.kind = quartic; \
             --law bounded designs for any field); {0}")]
    Objective(String),
    /// A request value is out of range, or no design fits.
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
    let u = request.delay_uncertainty;
    if !(0.0..1.0).contains(&u) {
        return Err(TuneError::Request(format!(
            "--delay-uncertainty = {u}: must be a fraction in [0, 1)"
        )));
    }
    let mut proposal = match request.law.unwrap_or(Order::Bounded) {
        Order::Bounded => tune_bounded(base, request),
        Order::Third if u > 0.0 => Err(TuneError::Request(format!(
            "--law third --delay-uncertainty {u}: the third-order law needs the delay to a fraction \
             of a percent of ε (5 µs more than a tuned 0.0777 s diverges); use --law bounded"
        ))),
        Order::Third => tune_third(base, request),
        Order::First => Err(TuneError::Request(
            "--law first: `esc tune` designs the third-order or the bounded law".to_string(),
        )),
    }?;
    if let Some(rest) = &request.rest {
        let design = propose_rest(&proposal.scenario, rest)?;
        let mut s = with_rest(&proposal.scenario, &design);
        // Settling and the gradient tests take windows: measured, `burger-lamp` rests 29–37 τ
        // into the run.
        let horizon = s.sim.t_end + REST_HORIZON_WINDOWS * design.window;
        set_output(&mut s, proposal.epsilon, horizon);
        proposal.scenario = s;
        proposal.rest = Some(design);
    }
    Ok(proposal)
}

/// The third-order design (the module notes of [`super`]).
fn tune_third(base: &Scenario, request: &TuneRequest) -> Result<Proposal, TuneError> {
    let q = quartic(base).ok_or_else(|| TuneError::Objective(format!("got {:?}", base.objective.kind)))?;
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
    let gains = third_gains(&s, &q, epsilon, request.convergence_time)?;
    let omega = on_turn_quantum(&s, gains.ratio * gains.k);
    let rate = floquet_rate(gains.k * q.c1, gains.k * q.c2, omega);
    let predicted = predicted_time(rate, initial_distance(&s));
    s.law.a = gains.a;
    s.law.c = gains.k / (24.0 * gains.a.powi(3));
    s.law.epsilon = epsilon;
    s.law.omega = omega;
    s.law.delay_compensation = tau_c;
    let filter_e = third_filter(&mut s, &q, epsilon);
    let wanted = request.convergence_time;
    set_output(
        &mut s,
        epsilon,
        2.0 * predicted.unwrap_or(wanted).clamp(wanted, 10.0 * wanted),
    );
    let limited_by = gains.limited_by.or_else(|| {
        predicted
            .is_some_and(|t| t > wanted * 1.05)
            .then(|| "Theorem 1's ratio bound".to_string())
    });
    Ok(Proposal {
        a: s.law.a,
        c: s.law.c,
        epsilon,
        omega,
        delay_compensation: tau_c,
        filter_e,
        rate,
        predicted_time: predicted,
        wanted_rate: gains.wanted_rate,
        limited_by,
        effective_delay: tau,
        epsilon_min,
        order: Order::Third,
        bounded: None,
        rest: None,
        scenario: s,
    })
}

/// k = 24 c a³ and a of the third-order design, and the best Ω/k.
struct ThirdGains {
    k: f64,
    a: f64,
    ratio: f64,
    wanted_rate: f64,
    limited_by: Option<String>,
}

/// The rate the wanted time needs, reduced where Ω, the peak speed or the speed quantum limit it.
fn third_gains(s: &Scenario, q: &EvenPower<4>, epsilon: f64, time: f64) -> Result<ThirdGains, TuneError> {
    let amplitude = 2.0 * (2.0 * PI / epsilon).powf(0.75);
    // Rates scale with k = 24 c a³: rate(k C1, k C2, Ω) = k · rate(C1, C2, Ω/k).
    let (ratio, unit_rate) = best_turn_ratio(q.c1, q.c2);
    let wanted_rate = (initial_distance(s) / CONVERGENCE_TOLERANCE).ln().max(1.0) / time;
    let mut k = wanted_rate / unit_rate;
    let mut limited_by = None;
    if ratio * k > s.robot.omega_max {
        // Ω at the robot's limit: the largest k with Ω/k still at the best ratio.
        k = s.robot.omega_max / ratio;
        limited_by = Some(format!("robot.omega_max = {} rad/s", s.robot.omega_max));
    }
    let j0 = {
        let mut start = s.clone();
        start.filter.enabled = false;
        initial_j_tilde(&start) - q.offset
    };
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
    Ok(ThirdGains {
        k,
        a,
        ratio,
        wanted_rate,
        limited_by,
    })
}

/// `omega` on the robot's quantum (else to 1 mrad/s), rounded up: away from Theorem 1's bound.
fn on_turn_quantum(s: &Scenario, omega: f64) -> f64 {
    let step = if s.robot.omega_quantum > 0.0 {
        s.robot.omega_quantum
    } else {
        1e-3
    };
    let rounded = (omega / step).ceil() * step;
    if rounded > s.robot.omega_max {
        rounded - step
    } else {
        rounded
    }
}

/// The high-pass filter for a J with an offset, started at the first reading (J̃(0) = 0 from
/// it): e = ω/20.
fn third_filter(s: &mut Scenario, q: &EvenPower<4>, epsilon: f64) -> Option<f64> {
    let filter_e = (q.offset != 0.0).then_some(2.0 * PI / epsilon / 20.0);
    match filter_e {
        Some(e) => {
            s.filter.enabled = true;
            s.filter.e = e;
            s.filter.h0 = s.objective().value(s.robot.x0, s.robot.y0) / e;
        }
        None => s.filter.enabled = false,
    }
    filter_e
}

/// Output rows at whole dither periods (they see the average position, not the dither's
/// excursion), the last one too, up to `horizon`.
pub(super) fn set_output(s: &mut Scenario, epsilon: f64, horizon: f64) {
    s.sim.output_interval = epsilon * (CONVERGENCE_TOLERANCE / epsilon).round().max(1.0);
    s.sim.t_end = s.sim.output_interval * (horizon / s.sim.output_interval).ceil();
}
