//! The bounded, normalised first-order law (beyond the paper, `law.order = "bounded"`).
//!
//! `v = A sin(ωt + φ)`, where the phase φ integrates the measured changes of J normalised by
//! their own running size:
//!
//! * warm-up, the first dither period: `φ = 0` and `G` = the mean of `|ΔJ/Δt|` so far;
//! * then, at each sample: `G ← G + (|ΔJ|/Δt − G) · min(Δt/T_g, 1)`,
//!   `φ ← φ + κ ΔJ / max(G, G_min)` (taken mod 2π), where ΔJ is first clipped to
//!   `±c_clip · max(G, G_min) · Δt` when c_clip > 0.
//!
//! With a constant gain k = κ/G this is the bounded-update-rate extremum seeker
//! (Scheinker & Krstić), a Lie bracket of the generating functions sin(kJ), cos(kJ)
//! (Grushkovskaya, Zuyev, Ebenbauer 2018): its averaged drift is `−(k A²/2ω) e eᵀ∇J`, a
//! gradient descent, and the speed never exceeds A whatever J is. The normalisation makes it
//! scale-free: while the dither moves the robot through the gradient, `G ≈ (4/π²) A |∇J|`, so
//! the drift has the constant speed `κ A π²/(16 ω)` toward the minimum on any field, quadratic,
//! quartic or a light profile (no J_min, offset or local shape needed: only ΔJ enters). Near
//! the minimum G falls to the floor G_min and the law becomes the plain bounded gradient
//! descent of gain κ/G_min. A delay τ on J scales the drift by cos ωτ: it holds for ωτ < π/2
//! without compensation.

use std::f64::consts::{PI, TAU};

/// The law's gains.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoundedLaw {
    /// ω = 2πκ_f/ε, rad/s.
    pub dither_frequency: f64,
    /// A, the speed amplitude, m/s: |v| ≤ A.
    pub speed_amplitude: f64,
    /// κ, rad per normalised change of J.
    pub phase_gain: f64,
    /// T_g, s: the time constant of the running mean G of |dJ/dt|.
    pub gradient_time: f64,
    /// G_min, J/s: the floor of G.
    pub gradient_floor: f64,
    /// c_clip: after the warm-up each ΔJ is clipped to `±c_clip · max(G, G_min) · Δt`
    /// (0: no clip).
    pub increment_clip: f64,
}

/// What the law remembers between samples.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct BoundedState {
    /// φ, rad.
    pub phase: f64,
    /// G, the running mean of |dJ/dt|.
    pub rate: f64,
    /// The first sample's time and the last sample (t, J).
    pub start: Option<f64>,
    /// The last sample (t, J).
    pub previous: Option<(f64, f64)>,
    /// Σ|ΔJ| over the warm-up.
    pub warmup_total: f64,
}

impl BoundedLaw {
    /// The speed at `t` for the measurement `j`, advancing the phase.
    pub fn update(&self, state: &mut BoundedState, t: f64, j: f64) -> f64 {
        let start = *state.start.get_or_insert(t);
        if let Some((t_previous, j_previous)) = state.previous {
            let (dj, dt) = (j - j_previous, t - t_previous);
            if t - start < self.warmup() {
                state.warmup_total += dj.abs();
                if t > start {
                    state.rate = state.warmup_total / (t - start);
                }
            } else if dt > 0.0 {
                let dj = self.clip(dj, state.rate, dt);
                let weight = (dt / self.gradient_time).min(1.0);
                state.rate += (dj.abs() / dt - state.rate) * weight;
                let normaliser = state.rate.max(self.gradient_floor).max(f64::MIN_POSITIVE);
                state.phase = (state.phase + self.phase_gain * dj / normaliser).rem_euclid(TAU);
            }
        }
        state.previous = Some((t, j));
        self.speed_amplitude * (self.dither_frequency * t + state.phase).sin()
    }

    /// `ΔJ` clipped to `±c_clip · max(G, G_min) · Δt`.
    fn clip(&self, dj: f64, rate: f64, dt: f64) -> f64 {
        if self.increment_clip > 0.0 {
            let bound = self.increment_clip * rate.max(self.gradient_floor) * dt;
            dj.clamp(-bound, bound)
        } else {
            dj
        }
    }

    /// One dither period.
    pub fn warmup(&self) -> f64 {
        TAU / self.dither_frequency
    }

    /// The averaged drift speed toward the minimum while G follows the gradient:
    /// `κ A π² / (16 ω)`, m/s.
    pub fn normalised_drift_speed(&self) -> f64 {
        self.phase_gain * self.speed_amplitude * PI * PI / (16.0 * self.dither_frequency)
    }

    /// The averaged model's gradient gain at the floor, `κ A² / (4 ω G_min)` (heading
    /// averaged): the exponential rate on J is this times the Hessian's eigenvalues.
    pub fn floor_gradient_gain(&self) -> Option<f64> {
        (self.gradient_floor > 0.0).then(|| {
            self.phase_gain * self.speed_amplitude.powi(2)
                / (4.0 * self.dither_frequency * self.gradient_floor)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn law() -> BoundedLaw {
        BoundedLaw {
            dither_frequency: 2.0 * PI / 0.5,
            speed_amplitude: 0.22,
            phase_gain: 7.54,
            gradient_time: 1.0,
            gradient_floor: 0.0,
            increment_clip: 0.0,
        }
    }

    #[test]
    fn the_speed_never_exceeds_the_amplitude_and_the_warm_up_is_a_pure_dither() {
        let law = law();
        let mut state = BoundedState::default();
        for k in 0..5000 {
            let t = k as f64 * 0.01;
            let j = 3000.0 - 2000.0 * (-(t * 0.3).sin().powi(2)).exp() + 1e3 * (t * 7.0).sin();
            let v = law.update(&mut state, t, j);
            assert!(v.abs() <= 0.22 + 1e-15, "{v}");
            if t < 0.5 {
                assert_eq!(state.phase, 0.0);
                assert!((v - 0.22 * (law.dither_frequency * t).sin()).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn the_phase_follows_the_formula_after_the_warm_up() {
        let law = law();
        let mut state = BoundedState::default();
        // J rising by 0.5 per 0.01 s: G is 50 after the warm-up and stays there.
        for k in 0..=60 {
            law.update(&mut state, k as f64 * 0.01, 0.5 * k as f64);
        }
        assert!((state.rate - 50.0).abs() < 1e-9, "{}", state.rate);
        // Eleven samples after the warm-up (t = 0.5 … 0.6), each adding κ · 0.5 / 50.
        let expected = (11.0 * 7.54 * 0.5 / 50.0f64).rem_euclid(TAU);
        assert!(
            (state.phase - expected).abs() < 1e-9,
            "{} {expected}",
            state.phase
        );
    }

    #[test]
    fn an_offset_on_j_changes_nothing() {
        let law = law();
        let (mut a, mut b) = (BoundedState::default(), BoundedState::default());
        for k in 0..3000 {
            let t = k as f64 * 0.01;
            let j = (t * 1.3).sin() * (t * 0.2).cos();
            assert!((law.update(&mut a, t, j) - law.update(&mut b, t, j + 2500.0)).abs() < 1e-9);
        }
    }
}
