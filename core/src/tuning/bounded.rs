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

use super::*;
use crate::law::BoundedLaw;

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
    let u = request.delay_uncertainty;
    let mut s = base.clone();
    s.law.order = Order::Bounded;
    s.law.kappa = 1;
    s.law.delay_compensation = 0.0;
    s.measurement.delay = request.delay;
    s.filter.enabled = false;
    let sampled_rate = (s.control.mode == ControlMode::Sampled).then_some(s.control.rate_hz);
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
    let tau = effective_delay(&s);
    if tau > 0.0 {
        tighten(
            budget / tau,
            format!(
                "the delay: ω τ_eff (1 + {u}) ≤ {PHASE_BUDGET} rad at τ = {} s",
                request.delay
            ),
        );
    }
    let dither_frequency = omega_max;
    let epsilon = 2.0 * PI / dither_frequency;
    if sampled_rate.is_none() {
        s.control.mode = ControlMode::Sampled;
        s.control.rate_hz = DESIGN_SAMPLES_PER_PERIOD / epsilon;
        s.sim.step = Some(epsilon / DESIGN_SAMPLES_PER_PERIOD);
    }

    let mut omega = MAX_TURN_RATE.min(dither_frequency / DITHER_TURN_RATIO);
    if s.robot.omega_max.is_finite() {
        omega = omega.min(0.5 * s.robot.omega_max);
    }
    if s.robot.omega_quantum > 0.0 {
        omega = (omega / s.robot.omega_quantum).floor() * s.robot.omega_quantum;
    }
    let mut amplitude = DRIFT_RADIUS * omega;
    if s.robot.v_max.is_finite() && 0.95 * s.robot.v_max < amplitude {
        amplitude = 0.95 * s.robot.v_max;
        limited_by = format!("robot.v_max = {} m/s", s.robot.v_max);
    }
    if !(omega > 0.0 && amplitude > 10.0 * s.robot.v_quantum) {
        return Err(TuneError::Request(format!(
            "no bounded design fits: Ω = {omega} rad/s and A = {amplitude:.4e} m/s (it must exceed ten \
             speed quanta, 10 × {} m/s); raise robot.omega_max or robot.v_max, or shorten the delay",
            s.robot.v_quantum
        )));
    }
    s.law.epsilon = epsilon;
    s.law.omega = omega;
    s.law.speed_amplitude = amplitude;
    s.law.phase_gain = 0.3 * dither_frequency;
    s.law.gradient_time = 1.5 / omega;
    s.law.gradient_floor = 0.0;
    s.law.increment_clip = INCREMENT_CLIP;

    let tau = effective_delay(&s);
    let law: BoundedLaw = s.bounded_law();
    let drift_speed = law.normalised_drift_speed() * (dither_frequency * tau).cos();
    let d0 = initial_distance(&s);
    let predicted = d0 / drift_speed;
    let wanted = request.convergence_time;
    s.sim.output_interval = epsilon * (CONVERGENCE_TOLERANCE / epsilon).round().max(1.0);
    // Measured times run up to twice the drift's travel time (the last centimetres go slower).
    let horizon = (4.0 * predicted).max(wanted);
    s.sim.t_end = s.sim.output_interval * (horizon / s.sim.output_interval).ceil();
    Ok(Proposal {
        a: amplitude,
        c: 0.0,
        epsilon,
        omega,
        delay_compensation: 0.0,
        filter_e: None,
        rate: (d0 / CONVERGENCE_TOLERANCE).ln().max(1.0) / predicted,
        predicted_time: Some(predicted),
        wanted_rate: (d0 / CONVERGENCE_TOLERANCE).ln().max(1.0) / wanted,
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
            worst_phase_lag: dither_frequency * tau * (1.0 + u),
            delay_uncertainty: u,
        }),
        scenario: s,
    })
}
