//! Dithers and velocity laws (paper section 2, conditions C1 and C3).
//!
//! Both laws have the form `v = g1(J̃) u1 + g2 u2` with `g1 = c·J̃`, `g2 = a`. Writing
//! `ω = 2πκ/ε` (the dither frequency):
//!
//! * third order (C3): `v = 2 ω^(3/4) (3 c J̃ sin(3ωt) + a cos(ωt))`
//! * first order (C1): `v = sqrt(2ω) (c J̃ cos(ωt) + a sin(ωt))`, i.e. `2 sqrt(κπ/ε) (…)`.
//!
//! A measurement that arrives τ late carries the response to the dither of τ ago, shifted by
//! `2πτ/ε` of phase (half a period reverses the drift). Delay compensation τc evaluates the
//! feedback harmonic at `t − τc` (`sin 3ω(t − τc)`, `cos ω(t − τc)`), which restores the
//! phase for τc = τ whatever τ/ε is.

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

pub mod bounded;
pub mod rest;
pub use bounded::{BoundedLaw, BoundedState};
pub use rest::{noise_variance, RestMode, RestPhase, RestState, RestSupervisor};

/// Which Lie bracket the dithers excite.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Order {
    /// Condition C1, the "traditional" design of Dürr et al. (2013).
    First,
    /// Condition C3, the paper's exponentially convergent design.
    Third,
    /// Beyond the paper: the bounded, normalised first-order law `v = A sin(ωt + φ)` of
    /// [`bounded`], whose phase integrates ΔJ normalised by its running size.
    Bounded,
}

impl Order {
    /// The highest harmonic of the dither frequency the law contains.
    pub fn highest_harmonic(self) -> u32 {
        match self {
            Order::First | Order::Bounded => 1,
            Order::Third => 3,
        }
    }

    /// The name `law.order` takes.
    pub fn name(self) -> &'static str {
        match self {
            Order::First => "first",
            Order::Third => "third",
            Order::Bounded => "bounded",
        }
    }
}

/// Cosine and sine of the dither phase `ωt` and of its third harmonic.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DitherPhase {
    /// cos ωt.
    pub cos1: f64,
    /// sin ωt.
    pub sin1: f64,
    /// cos 3ωt.
    pub cos3: f64,
    /// sin 3ωt.
    pub sin3: f64,
}

impl DitherPhase {
    /// The phase at `t` computed with sin/cos (the integrator advances it by rotations instead).
    pub fn at(dither_frequency: f64, t: f64) -> Self {
        let (sin1, cos1) = (dither_frequency * t).sin_cos();
        Self::from_unit(cos1, sin1)
    }

    /// The phase from `cos ωt` and `sin ωt`: `sin 3ωt = 3 sin ωt − 4 sin³ ωt`,
    /// `cos 3ωt = 4 cos³ ωt − 3 cos ωt`.
    #[inline(always)]
    pub fn from_unit(cos1: f64, sin1: f64) -> Self {
        Self {
            cos1,
            sin1,
            cos3: cos1 * (4.0 * cos1 * cos1 - 3.0),
            sin3: sin1 * (3.0 - 4.0 * sin1 * sin1),
        }
    }
}

/// The feedback harmonic at this phase, shifted by τc (`cs`, `sn`: cos and sin of the shift):
/// `sin 3ω(t − τc)` (C3), `cos ω(t − τc)` (C1), 0 (bounded).
#[inline(always)]
pub fn feedback_phase(order: Order, phase: &DitherPhase, cs: f64, sn: f64) -> f64 {
    match order {
        Order::Third => phase.sin3 * cs - phase.cos3 * sn,
        Order::First => phase.cos1 * cs + phase.sin1 * sn,
        Order::Bounded => 0.0,
    }
}

/// The dither's harmonic at this phase: `cos ωt` (C3), `sin ωt` (C1, bounded).
#[inline(always)]
pub fn dither_phase(order: Order, phase: &DitherPhase) -> f64 {
    match order {
        Order::Third => phase.cos1,
        Order::First | Order::Bounded => phase.sin1,
    }
}

/// A velocity law with its gains folded into two coefficients:
/// `v = feedback_coefficient(phase) · J̃ + dither_term(phase)`. For [`Order::Bounded`] this is
/// the law's stateless part, the dither `a sin ωt` with `a = A` (the phase φ lives in
/// [`BoundedState`], which the [`crate::Controller`] advances).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VelocityLaw {
    /// The law's order: condition C1, C3, or the bounded law.
    pub order: Order,
    /// `ω = 2πκ/ε`, rad/s.
    pub dither_frequency: f64,
    /// The amplitude in front of the bracket: `2 ω^(3/4)` (C3) or `sqrt(2ω)` (C1).
    pub amplitude: f64,
    /// Gain `c` of `g1 = c·J̃`.
    pub c: f64,
    /// Gain `a` of `g2 = a`.
    pub a: f64,
    /// Delay compensation τc, s: the feedback harmonic is evaluated at `t − τc`.
    pub delay_compensation: f64,
    /// cos and sin of the feedback harmonic's phase shift `k ω τc` (k = 3 or 1).
    compensation_cos: f64,
    compensation_sin: f64,
}

impl VelocityLaw {
    /// The law for dither period `epsilon` (the paper's ε) and integer frequency multiplier κ.
    pub fn new(order: Order, a: f64, c: f64, epsilon: f64, kappa: u32) -> Self {
        let dither_frequency = 2.0 * PI * f64::from(kappa) / epsilon;
        let amplitude = match order {
            Order::Third => 2.0 * dither_frequency.powf(0.75),
            Order::First => (2.0 * dither_frequency).sqrt(),
            Order::Bounded => 1.0,
        };
        Self {
            order,
            dither_frequency,
            amplitude,
            c,
            a,
            delay_compensation: 0.0,
            compensation_cos: 1.0,
            compensation_sin: 0.0,
        }
    }

    /// The law with its feedback harmonic evaluated τc earlier (see the module notes).
    pub fn with_delay_compensation(mut self, tau_c: f64) -> Self {
        let shift = f64::from(self.order.highest_harmonic()) * self.dither_frequency * tau_c;
        self.delay_compensation = tau_c;
        (self.compensation_sin, self.compensation_cos) =
            if tau_c == 0.0 { (0.0, 1.0) } else { shift.sin_cos() };
        self
    }

    /// The coefficient of J̃ at this phase: [`Self::feedback_gain`] times
    /// [`feedback_phase`].
    #[inline(always)]
    pub fn feedback_coefficient(&self, phase: &DitherPhase) -> f64 {
        let (cs, sn) = (self.compensation_cos, self.compensation_sin);
        self.feedback_gain() * feedback_phase(self.order, phase, cs, sn)
    }

    /// The part of v that does not depend on J̃: [`Self::dither_gain`] times
    /// [`dither_phase`].
    #[inline(always)]
    pub fn dither_term(&self, phase: &DitherPhase) -> f64 {
        self.dither_gain() * dither_phase(self.order, phase)
    }

    /// The constant factor of the feedback coefficient: `3 c · 2ω^(3/4)` (C3), `c · sqrt(2ω)`
    /// (C1), 0 (bounded).
    #[inline(always)]
    pub fn feedback_gain(&self) -> f64 {
        match self.order {
            Order::Third => 3.0 * self.c * self.amplitude,
            Order::First => self.c * self.amplitude,
            Order::Bounded => 0.0,
        }
    }

    /// The constant factor of the dither term, `a` times the amplitude.
    #[inline(always)]
    pub fn dither_gain(&self) -> f64 {
        self.a * self.amplitude
    }

    /// cos and sin of the feedback harmonic's phase shift for τc.
    pub fn compensation(&self) -> (f64, f64) {
        (self.compensation_cos, self.compensation_sin)
    }

    /// The commanded speed for the (filtered) measurement `j_tilde` at this phase.
    #[inline(always)]
    pub fn velocity(&self, j_tilde: f64, phase: &DitherPhase) -> f64 {
        self.feedback_coefficient(phase) * j_tilde + self.dither_term(phase)
    }

    /// The speed at `t` (sin/cos evaluated directly; the controller's path).
    pub fn velocity_at(&self, t: f64, j_tilde: f64) -> f64 {
        self.velocity(j_tilde, &DitherPhase::at(self.dither_frequency, t))
    }

    /// The dither period `2π/ω` (ε/κ), s.
    pub fn dither_period(&self) -> f64 {
        2.0 * PI / self.dither_frequency
    }

    /// Peak speed of the dither alone: `2 ω^(3/4) a` (C3) or `sqrt(2ω) a` (C1).
    pub fn dither_speed_amplitude(&self) -> f64 {
        self.amplitude * self.a
    }

    /// Peak speed of the J̃ term alone at a given J̃.
    pub fn feedback_speed_amplitude(&self, j_tilde: f64) -> f64 {
        let harmonic_gain = match self.order {
            Order::Third => 3.0,
            Order::First => 1.0,
            Order::Bounded => 0.0,
        };
        harmonic_gain * self.c * self.amplitude * j_tilde.abs()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn initial_speeds_match_the_paper() {
        // Table 1, 2, 3: v(0) = 2 (2π/ε)^(3/4) a since sin(0) = 0.
        let cases = [(0.5, 0.5, 0.001, 705.724), (0.01121, 10.0, 0.2992, 0.2199)];
        for (a, c, eps, v0) in cases {
            let law = VelocityLaw::new(Order::Third, a, c, eps, 1);
            assert!(
                (law.velocity_at(0.0, 1.0) - v0).abs() < 5e-4,
                "{}",
                law.velocity_at(0.0, 1.0)
            );
        }
        let law = VelocityLaw::new(Order::Third, 0.1, 0.5, 0.075, 1);
        assert!((law.velocity_at(0.0, 0.2592) - 5.5382).abs() < 1e-4);
    }

    #[test]
    fn third_harmonic_identity() {
        for k in 0..50 {
            let t = 0.013 * f64::from(k);
            let p = DitherPhase::at(7.0, t);
            assert!((p.sin3 - (21.0 * t).sin()).abs() < 1e-12);
            assert!((p.cos3 - (21.0 * t).cos()).abs() < 1e-12);
        }
    }

    #[test]
    fn compensation_shifts_only_the_feedback_harmonic() {
        let (eps, tau, t, j) = (0.001, 0.00037, 0.0123, 0.7);
        let w = 2.0 * PI / eps;
        for order in [Order::Third, Order::First] {
            let law = VelocityLaw::new(order, 0.5, 0.5, eps, 1).with_delay_compensation(tau);
            let expected = match order {
                Order::Third => {
                    law.amplitude * (3.0 * 0.5 * j * (3.0 * w * (t - tau)).sin() + 0.5 * (w * t).cos())
                }
                Order::First | Order::Bounded => {
                    law.amplitude * (0.5 * j * (w * (t - tau)).cos() + 0.5 * (w * t).sin())
                }
            };
            assert!((law.velocity_at(t, j) - expected).abs() < 1e-9);
        }
    }

    #[test]
    fn first_order_law_is_the_spec_formula() {
        let (a, c, eps, j, t) = (0.3, 0.7, 0.01, 2.5, 0.0123);
        let law = VelocityLaw::new(Order::First, a, c, eps, 1);
        let w = 2.0 * PI / eps;
        let expected = 2.0 * (PI / eps).sqrt() * (c * j * (w * t).cos() + a * (w * t).sin());
        assert!((law.velocity_at(t, j) - expected).abs() < 1e-9);
    }
}
