//! `esc tune`'s rest settings (`law.rest = "auto"`) from the noise a robot measures standing
//! still.
//!
//! The supervisor rests where the gradient is lost in the noise at full dither: about
//! `σ / (|∇J| d √(f τ))` from the source per axis, the lock-in bound (d = A/ω the dither
//! displacement, f the control rate, τ = `law.rest_window`). On `burger-lamp` and
//! `burger-lamp-noisy` (100 seeds each) 95 % of the robots rested within 4.4 and 6.1 times
//! that bound, so the design puts the bound at a sixth of the rest tolerance R:
//!
//! 1. The robot stands still for a while at its start; σ comes from its readings' second
//!    differences, as the supervisor estimates it while it runs, and is at least the rounding
//!    noise q/√12 of a reading in quanta q (a moving robot reads it).
//! 2. τ is the shortest window with `|∇J(R/6)| d √(f τ) ≥ σ`, where |∇J(R/6)| is the least
//!    gradient at R/6 from the source over 16 directions (the design tool knows the field; the
//!    supervisor needs none of it), and at least four dither periods, so that the lock-in sum
//!    averages whole dither turns.
//! 3. τ is also long enough that the supervisor sees the gradient clearly all the way out:
//!    `|∇J|² d² f τ / σ² ≥ 25` (z's mean, the supervisor's own threshold of a clear gradient)
//!    at the weakest gradient between the tolerance and twice the start's distance (the
//!    farthest start the design is verified from). A shorter window lets z dip below its
//!    settling threshold far out: `esc tune --preset burger-lamp-noisy` (τ = 4.67 s, z's mean
//!    12 at 1.7 m) rested 1.5–1.7 m from the lamp from 5 of 8 starts at 1.7 m.
//! 4. `T_d = 4ε`: the speed decays over four dither periods.
//!
//! Readings without noise (a simulation's) leave the supervisor no noise floor to average
//! against: τ = T_d = R / (κAπ²/16ω), the time the averaged robot takes to cross the
//! tolerance, and at least four dither periods. The window then follows the approach's own
//! time scale: Table 1's tuned design (1 ms dither, 0.185 m/s drift) rests 10.5 s into the
//! run 0.4 mm from the source, where the 2 s window it would otherwise keep rests at 39 s.

use super::{initial_distance, TuneError};
use crate::law::rest::SEEK_ABOVE;
use crate::law::{noise_variance, Order, RestMode};
use crate::objective::Field;
use crate::scenario::Scenario;
use crate::simulate::stand_still;
use serde::Serialize;
use std::f64::consts::TAU;

/// Rest tolerance over the lock-in bound the design aims at.
pub const LOCK_IN_MARGIN: f64 = 6.0;
/// The shortest window and the decay, in dither periods.
pub const WINDOW_PERIODS: f64 = 4.0;
/// The longest window the design proposes, s.
pub const MAX_WINDOW: f64 = 60.0;

/// What the rest design is asked for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RestRequest {
    /// How long the robot stands still to measure its noise, s.
    pub stand: f64,
    /// R: how far from the source the robot may rest, m.
    pub tolerance: f64,
}

/// The rest settings and the numbers behind them.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RestDesign {
    /// How long the robot stood still, s, and the readings it took.
    pub stood: f64,
    /// The readings taken standing still.
    pub readings: usize,
    /// σ of the readings, from their second differences.
    pub noise_sigma: f64,
    /// d = A/ω, m.
    pub dither_displacement: f64,
    /// The least |∇J| at R/6 from the source, per m.
    pub gradient: f64,
    /// τ = `law.rest_window`, s.
    pub window: f64,
    /// T_d = `law.rest_decay`, s.
    pub decay: f64,
    /// The lock-in bound at τ, m: where `|∇J| d √(f τ) = σ`, for a locally quadratic field.
    pub lock_in_bound: f64,
    /// The weakest |∇J| between the tolerance and twice the start's distance, per m, and where.
    pub approach_gradient: f64,
    /// Its distance from the source, m.
    pub approach_distance: f64,
    /// Why τ is longer than the noise needs, if it is.
    pub limited_by: Option<String>,
}

/// The rest settings for the bounded design `s`, from the readings of `request.stand` seconds
/// standing still at its start.
pub fn propose_rest(s: &Scenario, request: &RestRequest) -> Result<RestDesign, TuneError> {
    check_request(s, request)?;
    let (sigma, readings) = standing_noise(s, request.stand);
    let law = &s.law;
    let displacement = law.speed_amplitude / (TAU / law.epsilon);
    let bound_distance = request.tolerance / LOCK_IN_MARGIN;
    let gradient = least_gradient(s, bound_distance);
    let approach = weakest_approach(s, request.tolerance);
    let (window, decay, limited_by, lock_in_bound) = if sigma == 0.0 {
        let (window, why) = crossing_window(s, request.tolerance);
        let why = format!("readings without noise ({readings} alike): {why}");
        (window, window, Some(why), 0.0)
    } else {
        let lock_in = LockIn {
            sigma,
            displacement,
            rate: s.control.rate_hz,
        };
        let (window, why) = lock_in.window(law.epsilon, gradient, approach, request.tolerance);
        // H = |∇J(R/6)| / (R/6), the curvature of a locally quadratic field.
        let bound = lock_in.bound(gradient / bound_distance, window);
        (window, WINDOW_PERIODS * law.epsilon, why, bound)
    };
    Ok(RestDesign {
        stood: request.stand,
        readings,
        noise_sigma: sigma,
        dither_displacement: displacement,
        gradient,
        window,
        decay,
        lock_in_bound,
        approach_gradient: approach.1,
        approach_distance: approach.0,
        limited_by,
    })
}

/// On readings without noise: τ = T_d = the time the averaged robot takes to cross the
/// tolerance, at least [`WINDOW_PERIODS`] dither periods, and why.
fn crossing_window(s: &Scenario, tolerance: f64) -> (f64, String) {
    let shortest = WINDOW_PERIODS * s.law.epsilon;
    let crossing = tolerance / s.bounded_law().normalised_drift_speed();
    let raised = if crossing < shortest {
        format!(", raised to {WINDOW_PERIODS} dither periods")
    } else {
        String::new()
    };
    let why = format!(
        "τ = T_d = the {crossing:.4} s the averaged robot takes to cross the tolerance {tolerance} m{raised}"
    );
    (crossing.max(shortest), why)
}

/// The lock-in test on noisy readings: σ the readings' noise, d the dither displacement, f the
/// sample rate.
struct LockIn {
    sigma: f64,
    displacement: f64,
    rate: f64,
}

impl LockIn {
    /// The averaging time τ at which a gradient reaches the statistic z: `z (σ/(|∇J| d))² / f`.
    fn window_for(&self, gradient: f64, z: f64) -> f64 {
        z * (self.sigma / (gradient * self.displacement)).powi(2) / self.rate
    }

    /// The distance at which `|∇J| d √(f τ) = σ` on a field of curvature H.
    fn bound(&self, curvature: f64, window: f64) -> f64 {
        self.sigma / (curvature * self.displacement * (self.rate * window).sqrt())
    }

    /// τ: the gradient at the tolerance measurable, the weakest approach gradient
    /// `(distance, gradient)` clear of the noise, at least [`WINDOW_PERIODS`] dither periods
    /// `epsilon` and at most [`MAX_WINDOW`]; and what set it, if not the first.
    fn window(
        &self,
        epsilon: f64,
        gradient: f64,
        approach: (f64, f64),
        tolerance: f64,
    ) -> (f64, Option<String>) {
        let (approach_distance, approach_gradient) = approach;
        let shortest = WINDOW_PERIODS * epsilon;
        let needed = self.window_for(gradient, 1.0);
        let clear = self.window_for(approach_gradient, SEEK_ABOVE);
        let longest = needed.max(clear);
        if longest > MAX_WINDOW {
            let why = format!(
                "σ = {:.4e}: resting within {tolerance} m from {approach_distance:.3} m needs τ = {longest:.1} s; \
                 longer than {MAX_WINDOW} s (raise law.speed_amplitude, the control rate, or the tolerance)",
                self.sigma
            );
            (MAX_WINDOW, Some(why))
        } else if clear > needed.max(shortest) {
            let why = format!(
                "the gradient {approach_gradient:.4e} at {approach_distance:.3} m (the weakest between the \
                 tolerance and twice the start's distance) kept clear of the noise, z = {SEEK_ABOVE}"
            );
            (clear, Some(why))
        } else if needed < shortest {
            (shortest, Some(format!("{WINDOW_PERIODS} dither periods")))
        } else {
            (needed, None)
        }
    }
}

/// σ of the readings `s`'s robot takes standing still at its start for `stand` s (from their
/// second differences, as the supervisor measures it), and how many it took. Integer counts
/// hide a small noise from a robot standing still; moving, it reads their rounding, q/√12.
pub fn standing_noise(s: &Scenario, stand: f64) -> (f64, usize) {
    let readings = stand_still(s, stand);
    let sigma = noise_variance(&readings)
        .unwrap_or(0.0)
        .sqrt()
        .max(s.measurement.quantum / 12f64.sqrt());
    (sigma, readings.len())
}

/// `s` with the rest settings of `design`.
pub fn with_rest(s: &Scenario, design: &RestDesign) -> Scenario {
    let mut s = s.clone();
    s.law.rest = RestMode::Auto;
    s.law.rest_window = design.window;
    s.law.rest_decay = design.decay;
    s
}

fn check_request(s: &Scenario, request: &RestRequest) -> Result<(), TuneError> {
    if s.law.order != Order::Bounded {
        return Err(TuneError::Request(
            "--rest auto: the rest settings are designed for the bounded law (without --law third); \
             the paper's law rests with law.rest = \"auto\" set in its scenario (the default window)"
                .to_string(),
        ));
    }
    for (name, value) in [
        ("--stand", request.stand),
        ("--rest-tolerance", request.tolerance),
    ] {
        if !(value.is_finite() && value > 0.0) {
            return Err(TuneError::Request(format!(
                "{name} = {value}: must be a finite number > 0"
            )));
        }
    }
    if request.stand * s.control.rate_hz < 3.0 {
        return Err(TuneError::Request(format!(
            "--stand = {} s: at control.rate_hz = {} Hz that is fewer than the three readings a second \
             difference needs",
            request.stand, s.control.rate_hz
        )));
    }
    Ok(())
}

/// The weakest of the least gradients at 32 distances from the tolerance R out to twice the
/// start's distance (geometrically spaced), and where it is.
fn weakest_approach(s: &Scenario, tolerance: f64) -> (f64, f64) {
    let farthest = (2.0 * initial_distance(s)).max(tolerance);
    let ratio = farthest / tolerance;
    (0..=32)
        .map(|k| {
            let distance = tolerance * ratio.powf(f64::from(k) / 32.0);
            (distance, least_gradient(s, distance))
        })
        .fold((farthest, f64::INFINITY), |weakest, here| {
            if here.1 < weakest.1 {
                here
            } else {
                weakest
            }
        })
}

/// The least |∇J| at `distance` from the source over 16 directions.
fn least_gradient(s: &Scenario, distance: f64) -> f64 {
    let field = s.objective();
    let (xd, yd) = field.target();
    (0..16)
        .map(|k| {
            let angle = f64::from(k) * TAU / 16.0;
            let (gx, gy) = field.gradient(xd + distance * angle.cos(), yd + distance * angle.sin());
            gx.hypot(gy)
        })
        .fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests {
    use super::{propose_rest, RestRequest, LOCK_IN_MARGIN};
    use crate::law::noise_variance;
    use crate::measurement::NoiseSource;
    use crate::preset;
    use std::f64::consts::{PI, TAU};

    #[test]
    fn second_differences_give_the_variance_of_white_noise() {
        assert_eq!(noise_variance(&[1.0, 2.0]), None);
        // Second differences −2, 2, −2: mean square 4, over 6.
        assert_eq!(noise_variance(&[0.0, 1.0, 0.0, 1.0, 0.0]), Some(4.0 / 6.0));
        let mut noise = NoiseSource::new(7);
        let readings: Vec<f64> = (0..40_000)
            .map(|_| 1000.0 + 3.0 * noise.standard_normal())
            .collect();
        let variance = noise_variance(&readings).unwrap();
        assert!((variance / 9.0 - 1.0).abs() < 0.05, "{variance}");
    }

    #[test]
    fn the_window_puts_the_lock_in_bound_at_a_sixth_of_the_tolerance() {
        let mut s = preset("burger-lamp-noisy").unwrap();
        // A dither of 0.5 s (A/ω = 17 mm), where the noise, not four dither periods, sets τ;
        // a start 0.3 m from the lamp, whose gradient out to 0.6 m is no weaker than at the
        // tolerance (the window to see it 25 times above the noise is the shorter).
        s.law.epsilon = 0.5;
        s.robot.x0 = s.objective.xd + 0.3;
        s.robot.y0 = s.objective.yd;
        let request = RestRequest {
            stand: 60.0,
            tolerance: 0.05,
        };
        let design = propose_rest(&s, &request).unwrap();
        // docs/rest.md: the lamp's reading has H = 14 575 counts/m² at the lamp; σ = 30 counts.
        let d = s.law.speed_amplitude / (TAU / s.law.epsilon);
        let gradient = 14_575.0 * request.tolerance / LOCK_IN_MARGIN;
        let expected = (30.0 / (gradient * d)).powi(2) / s.control.rate_hz;
        assert!(
            (design.window / expected - 1.0).abs() < 0.1,
            "{} vs {expected}",
            design.window
        );
        assert!(
            (design.noise_sigma / 30.0 - 1.0).abs() < 0.05,
            "{}",
            design.noise_sigma
        );
        assert_eq!(design.readings, 3000);
    }

    #[test]
    fn readings_without_noise_get_the_time_to_cross_the_tolerance() {
        let mut s = preset("burger-lamp").unwrap();
        s.measurement.noise_variance = 0.0;
        s.measurement.quantum = 0.0;
        let law = &s.law;
        // κAπ²/(16ω), ω = 2π/ε, κ = 2ω, A = 0.21 m/s: 0.259 m/s.
        let drift = law.phase_gain * law.speed_amplitude * PI * PI / (16.0 * TAU / law.epsilon);
        assert!((drift - 0.259).abs() < 1e-3, "{drift}");
        for (tolerance, window) in [(0.05, 4.0 * law.epsilon), (1.0, 1.0 / drift)] {
            let request = RestRequest {
                stand: 5.0,
                tolerance,
            };
            let design = propose_rest(&s, &request).unwrap();
            assert_eq!(design.noise_sigma, 0.0);
            assert!(
                (design.window - window).abs() < 1e-9,
                "{} vs {window}",
                design.window
            );
            assert_eq!(design.decay, design.window);
            assert!(design.limited_by.unwrap().contains("without noise"));
        }
        let request = RestRequest {
            stand: 5.0,
            tolerance: 0.05,
        };
        s.measurement.quantum = 1.0;
        let design = propose_rest(&s, &request).unwrap();
        assert!(
            (design.noise_sigma - 1.0 / 12f64.sqrt()).abs() < 1e-12,
            "{}",
            design.noise_sigma
        );
    }
}
