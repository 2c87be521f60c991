//! `esc tune` for the bounded law: a design from what a robot knows before it moves (its speed
//! and turn limits, its control rate, and the loop delay with its uncertainty), on any field.
//!
//! The normalised law needs no model of J: its drift has the speed `κ A π²/(16 ω) · cos ωτ`
//! whatever the field's scale or shape, so the design is a chain of limits, measured on
//! table1's quartic and quadratic fields, a Gaussian light dip and a Burger:
//!
//! 1. **Delay.** The drift scales with `cos ωτ`: ω is the largest with
//!    `ω τ_eff (1 + u) ≤ 0.72 rad` (`cos ≥ 0.75` at the longest delay the uncertainty u
//!    admits), at most 2π/ε_min and, when the loop is sampled, 25 samples a dither period. A
//!    continuous scenario becomes sampled at 100 samples a period, one integration step each.
//! 2. **Turn rate.** The heading must turn slowly against the dither and the drift must average
//!    over a turn: `Ω = min(5 rad/s, ω/20, robot.omega_max/2)`, on the robot's quantum.
//! 3. **Speed.** `A = min(0.2 m · Ω, 0.95 robot.v_max)`: the drift circles less than 0.2 m in a
//!    heading turn.
//! 4. **Gains.** `κ = 0.3 ω`, `T_g = 1.5/Ω`, no floor, and increments clipped at 4 G Δt so that
//!    a jump of held sensor noise cannot kick the phase.
//! 5. **Noisy readings** (a design with rest settings). Near the source the noise dominates G,
//!    the running mean of |ΔJ|/Δt, so the law's drift falls as `κ A² |∇J| / N` (N the noise's
//!    share of G): A is the robot's whole speed budget, `0.95 robot.v_max`, and `κ = 2 ω`.
//!    Measured on `burger-lamp` (3 seeds): A = 0.124 m/s and κ = 0.3 ω did not rest within
//!    200 s; A = 0.21 m/s rested at 114–117 s, with κ = 0.6 ω at 59.5–62.5 s, and with κ = 2 ω
//!    at 30.5 s (the supervisor's return to seeking on rising readings keeps the higher gain
//!    from resting behind the source). Readings without noise keep the design of step 4: on
//!    Table 1 at 100 kHz κ = 2 ω never rested.

use super::rest::standing_noise;
use super::tune::{set_output, Proposal, TuneError, TuneRequest};
use super::{effective_delay, initial_distance};
use crate::law::{BoundedLaw, Order};
use crate::scenario::{ControlMode, Scenario};
use crate::simulate::CONVERGENCE_TOLERANCE;
use serde::Serialize;
use std::f64::consts::PI;

/// The phase lag `ω τ` the longest admitted delay may cost, rad.
pub const PHASE_BUDGET: f64 = 0.72;
/// `A/Ω`: the radius the drift circles in a heading turn, m.
pub const DRIFT_RADIUS: f64 = 0.2;
/// The fastest turn rate the design uses, rad/s, and the least ω/Ω.
pub const MAX_TURN_RATE: f64 = 5.0;
pub const DITHER_TURN_RATIO: f64 = 20.0;
/// Control samples a dither period: the least on a given sampled loop, and the design's own.
pub const MIN_SAMPLES_PER_PERIOD: f64 = 25.0;
pub const DESIGN_SAMPLES_PER_PERIOD: f64 = 100.0;
/// c_clip of the design.
pub const INCREMENT_CLIP: f64 = 4.0;
/// κ/ω of the design, and of a design for noisy readings (rest mode).
pub const PHASE_GAIN: f64 = 0.3;
pub const NOISY_PHASE_GAIN: f64 = 2.0;

/// The bounded law's part of a [`Proposal`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BoundedDesign {
    /// Speed amplitude A, m/s.
    pub speed_amplitude: f64,
    /// Phase gain κ, rad per normalised change of J.
    pub phase_gain: f64,
    /// T_g, the time constant of the running mean G of |dJ/dt|, s.
    pub gradient_time: f64,
    /// c_clip: each ΔJ is clipped to `±c_clip · max(G, G_min) · Δt`.
    pub increment_clip: f64,
    /// Control rate, Hz.
    pub control_rate_hz: f64,
    /// `κ A π²/(16 ω) · cos ωτ_eff`, m/s, and `ω τ_eff (1 + u)`, rad.
    pub drift_speed: f64,
    /// `ω τ_eff (1 + u)`, rad: the phase lag at the longest admitted delay.
    pub worst_phase_lag: f64,
    /// u: the true delay may be anywhere in [(1 − u) τ, (1 + u) τ].
    pub delay_uncertainty: f64,
}

/// Proposes the bounded law for `base`'s robot and control loop.
pub(super) fn tune_bounded(base: &Scenario, request: &TuneRequest) -> Result<Proposal, TuneError> {
    let mut s = base.clone();
    s.law.order = Order::Bounded;
    s.law.kappa = 1;
    s.law.delay_compensation = 0.0;
    s.measurement.delay = request.delay;
    s.filter.enabled = false;
    let sampled_rate = (s.control.mode == ControlMode::Sampled).then_some(s.control.rate_hz);
    let (dither_frequency, mut limited_by) = dither_frequency(&s, request, sampled_rate);
    let epsilon = 2.0 * PI / dither_frequency;
    if sampled_rate.is_none() {
        s.control.mode = ControlMode::Sampled;
        s.control.rate_hz = DESIGN_SAMPLES_PER_PERIOD / epsilon;
        s.sim.step = Some(epsilon / DESIGN_SAMPLES_PER_PERIOD);
    }
    // A design with rest settings on readings the robot finds noisy standing still.
    let noisy = request
        .rest
        .is_some_and(|rest| standing_noise(&s, rest.stand).0 > 0.0);
    let (omega, amplitude, speed_limit) = turn_and_speed(&s, dither_frequency, noisy)?;
    limited_by = speed_limit.unwrap_or(limited_by);
    s.law.epsilon = epsilon;
    s.law.omega = omega;
    s.law.speed_amplitude = amplitude;
    s.law.phase_gain = if noisy { NOISY_PHASE_GAIN } else { PHASE_GAIN } * dither_frequency;
    s.law.gradient_time = 1.5 / omega;
    s.law.gradient_floor = 0.0;
    s.law.increment_clip = INCREMENT_CLIP;

    let tau = effective_delay(&s);
    let law: BoundedLaw = s.bounded_law();
    let drift_speed = law.normalised_drift_speed() * (dither_frequency * tau).cos();
    let d0 = initial_distance(&s);
    let predicted = d0 / drift_speed;
    let wanted = request.convergence_time;
    // Measured times run up to twice the drift's travel time (the last centimetres go slower).
    set_output(&mut s, epsilon, (4.0 * predicted).max(wanted));
    let decades = (d0 / CONVERGENCE_TOLERANCE).ln().max(1.0);
    Ok(Proposal {
        a: amplitude,
        c: 0.0,
        epsilon,
        omega,
        delay_compensation: 0.0,
        filter_e: None,
        rate: decades / predicted,
        predicted_time: Some(predicted),
        wanted_rate: decades / wanted,
        limited_by: (predicted > wanted).then_some(limited_by),
        effective_delay: tau,
        epsilon_min: sampled_rate.map_or(request.epsilon_min, |rate| {
            request.epsilon_min.max(MIN_SAMPLES_PER_PERIOD / rate)
        }),
        order: Order::Bounded,
        bounded: Some(BoundedDesign {
            speed_amplitude: amplitude,
            phase_gain: s.law.phase_gain,
            gradient_time: s.law.gradient_time,
            increment_clip: INCREMENT_CLIP,
            control_rate_hz: s.control.rate_hz,
            drift_speed,
            worst_phase_lag: dither_frequency * tau * (1.0 + request.delay_uncertainty),
            delay_uncertainty: request.delay_uncertainty,
        }),
        rest: None,
        scenario: s,
    })
}

/// ω: the largest the smallest dither period, the control rate and the delay's phase budget
/// admit, and which of them limits it.
fn dither_frequency(s: &Scenario, request: &TuneRequest, sampled_rate: Option<f64>) -> (f64, String) {
    let u = request.delay_uncertainty;
    let mut omega_max = 2.0 * PI / request.epsilon_min;
    let mut limited_by = format!("the smallest dither period ε_min = {:.4e} s", request.epsilon_min);
    let mut tighten = |bound: f64, why: String| {
        if bound < omega_max {
            omega_max = bound;
            limited_by = why;
        }
    };
    let budget = match sampled_rate {
        Some(rate) => {
            tighten(
                2.0 * PI * rate / MIN_SAMPLES_PER_PERIOD,
                format!("control.rate_hz = {rate} Hz"),
            );
            PHASE_BUDGET / (1.0 + u)
        }
        // The hold of the design's own sampling costs π/100 of phase.
        None => PHASE_BUDGET / (1.0 + u) - PI / DESIGN_SAMPLES_PER_PERIOD,
    };
    let tau = effective_delay(s);
    if tau > 0.0 {
        tighten(
            budget / tau,
            format!(
                "the delay: ω τ_eff (1 + {u}) ≤ {PHASE_BUDGET} rad at τ = {} s",
                request.delay
            ),
        );
    }
    (omega_max, limited_by)
}

/// Ω and A within the robot's turn and speed limits, and the limit that set A if one did; with
/// `noisy` readings A is the robot's whole speed budget.
fn turn_and_speed(
    s: &Scenario,
    dither_frequency: f64,
    noisy: bool,
) -> Result<(f64, f64, Option<String>), TuneError> {
    let mut omega = MAX_TURN_RATE.min(dither_frequency / DITHER_TURN_RATIO);
    if s.robot.omega_max.is_finite() {
        omega = omega.min(0.5 * s.robot.omega_max);
    }
    if s.robot.omega_quantum > 0.0 {
        omega = (omega / s.robot.omega_quantum).floor() * s.robot.omega_quantum;
    }
    let mut amplitude = DRIFT_RADIUS * omega;
    if noisy && s.robot.v_max.is_finite() {
        amplitude = amplitude.max(0.95 * s.robot.v_max);
    }
    let mut limited_by = None;
    if s.robot.v_max.is_finite() && 0.95 * s.robot.v_max < amplitude {
        amplitude = 0.95 * s.robot.v_max;
        limited_by = Some(format!("robot.v_max = {} m/s", s.robot.v_max));
    }
    if !(omega > 0.0 && amplitude > 10.0 * s.robot.v_quantum) {
        return Err(TuneError::Request(format!(
            "no bounded design fits: Ω = {omega} rad/s and A = {amplitude:.4e} m/s (it must exceed ten \
             speed quanta, 10 × {} m/s); raise robot.omega_max or robot.v_max, or shorten the delay",
            s.robot.v_quantum
        )));
    }
    Ok((omega, amplitude, limited_by))
}
