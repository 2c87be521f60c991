//! Fixed-step classical Runge–Kutta (RK4) and the rotating phasors that give the integrator
//! sin/cos of the dither and heading at every stage without calling sin or cos.

use nalgebra::SVector;

/// Where in a step a stage is evaluated: RK4 needs t, t + h/2 (twice) and t + h.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StagePoint {
    /// At t (k1).
    Start,
    /// At t + h/2 (k2 and k3).
    Middle,
    /// At t + h (k4).
    End,
}

impl StagePoint {
    /// The point's time after the step start for a step `h`: 0, h/2 or h.
    pub fn offset(self, h: f64) -> f64 {
        match self {
            StagePoint::Start => 0.0,
            StagePoint::Middle => 0.5 * h,
            StagePoint::End => h,
        }
    }
}

/// One RK4 step of `ẏ = f(point, y)` from `y` with step `h`; `f` knows the time of each point.
#[inline(always)]
pub fn rk4_step<const N: usize, F>(y: &SVector<f64, N>, h: f64, mut f: F) -> SVector<f64, N>
where
    F: FnMut(StagePoint, &SVector<f64, N>) -> SVector<f64, N>,
{
    let k1 = f(StagePoint::Start, y);
    let k2 = f(StagePoint::Middle, &(y + k1 * (0.5 * h)));
    let k3 = f(StagePoint::Middle, &(y + k2 * (0.5 * h)));
    let k4 = f(StagePoint::End, &(y + k3 * h));
    y + (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0)
}

/// Integrates `ẏ = f(t, y)` from `t0` to `t1` in steps of at most `h`, the last one split
/// exactly so that it lands on `t1`. Returns the state at `t1` and the number of steps.
pub fn rk4_integrate<const N: usize, F>(
    mut f: F,
    t0: f64,
    y0: SVector<f64, N>,
    t1: f64,
    h: f64,
) -> (SVector<f64, N>, u64)
where
    F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
{
    let plan = StepPlan::new(t0, t1, h);
    let mut y = y0;
    for k in 0..plan.steps() {
        let (t, dt) = plan.step(k);
        y = rk4_step(&y, dt, |p, y| f(t + p.offset(dt), y));
    }
    (y, plan.steps())
}

/// Splits `[t0, t1]` into whole steps of `h` and one shorter last step for the remainder.
/// Step times are `t0 + k·h`, never accumulated, so no rounding drift builds up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepPlan {
    /// Start time t0.
    pub t0: f64,
    /// End time t1.
    pub t1: f64,
    /// Length h of a whole step.
    pub h: f64,
    /// Number of whole steps of h.
    pub whole: u64,
    /// Length of the shorter last step (0: none).
    pub remainder: f64,
}

impl StepPlan {
    /// A remainder shorter than this fraction of a step is absorbed into the last whole step.
    const SNAP: f64 = 1e-9;

    /// The plan for `[t0, t1]` in steps of `h` (no steps for an empty span).
    pub fn new(t0: f64, t1: f64, h: f64) -> Self {
        let span = (t1 - t0).max(0.0);
        let ratio = span / h;
        let mut whole = ratio.floor();
        if ratio - whole > 1.0 - Self::SNAP {
            whole += 1.0;
        }
        let remainder = span - whole * h;
        let remainder = if remainder.abs() <= Self::SNAP * h {
            0.0
        } else {
            remainder
        };
        Self {
            t0,
            t1,
            h,
            whole: whole as u64,
            remainder,
        }
    }

    /// Number of steps, the shorter last one included.
    pub fn steps(&self) -> u64 {
        self.whole + u64::from(self.remainder > 0.0)
    }

    /// Start time and length of step `k`; the last step ends exactly at `t1`.
    pub fn step(&self, k: u64) -> (f64, f64) {
        let t = self.t0 + k as f64 * self.h;
        if k + 1 >= self.steps() {
            (t, self.t1 - t)
        } else {
            (t, self.h)
        }
    }
}

/// `e^{iφ(t)}` for a linear phase `φ(t) = φ0 + w t`, advanced by exact half-step rotations.
/// Re-anchor with [`Phasor::anchor`] every few hundred steps to keep rounding at 1e-15.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Phasor {
    /// Angular frequency w of the phase, rad/s.
    pub frequency: f64,
    /// Phase φ0 at t = 0, rad.
    pub phase0: f64,
    /// cos φ at the current point.
    pub cos: f64,
    /// sin φ at the current point.
    pub sin: f64,
    half_cos: f64,
    half_sin: f64,
}

impl Phasor {
    /// The phasor of `φ0 + w t` anchored at t = 0, rotating by `half_step` (s) at a time.
    pub fn new(frequency: f64, phase0: f64, half_step: f64) -> Self {
        let (half_sin, half_cos) = (frequency * half_step).sin_cos();
        let mut p = Self {
            frequency,
            phase0,
            cos: 1.0,
            sin: 0.0,
            half_cos,
            half_sin,
        };
        p.anchor(0.0);
        p
    }

    /// Sets the phasor to its exact value at `t`.
    pub fn anchor(&mut self, t: f64) {
        let (s, c) = (self.phase0 + self.frequency * t).sin_cos();
        self.cos = c;
        self.sin = s;
    }

    /// The phasor half a step ahead of `(cos, sin)`.
    #[inline(always)]
    pub fn rotate_half(&self, cos: f64, sin: f64) -> (f64, f64) {
        (
            cos * self.half_cos - sin * self.half_sin,
            sin * self.half_cos + cos * self.half_sin,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2, Vector2};

    #[test]
    fn rk4_matches_the_exact_solution_of_a_damped_oscillator() {
        // ẏ = A y with A = [[0, 1], [−4, −0.4]]; exact solution from the eigen-decomposition.
        let a = Matrix2::new(0.0, 1.0, -4.0, -0.4);
        let y0 = Vector2::new(1.0, 0.0);
        let exact = |t: f64| {
            // y1 = e^{−0.2t}(cos βt + 0.2/β sin βt), β = sqrt(4 − 0.04)
            let b = (4.0f64 - 0.04).sqrt();
            let e = (-0.2 * t).exp();
            let y1 = e * ((b * t).cos() + 0.2 / b * (b * t).sin());
            let y2 = e * (-(0.04 + b * b) / b) * (b * t).sin();
            Vector2::new(y1, y2)
        };
        let mut previous_error = f64::INFINITY;
        for h in [0.1, 0.05, 0.025] {
            let (y, _) = rk4_integrate(|_, y| a * y, 0.0, y0, 10.0, h);
            let err = (y - exact(10.0)).norm();
            // Fourth order: halving h divides the error by about 16.
            assert!(err < previous_error / 12.0, "h={h} err={err}");
            previous_error = err;
        }
        assert!(previous_error < 1e-6);
    }

    #[test]
    fn time_dependent_system_and_exact_last_step() {
        // ẏ = cos t, y(0) = 0 on [0, 1.2345] with h = 0.1: the last step is split.
        let (y, steps) = rk4_integrate(
            |t, _| nalgebra::Vector1::new(t.cos()),
            0.0,
            nalgebra::Vector1::new(0.0),
            1.2345,
            0.1,
        );
        assert_eq!(steps, 13);
        // RK4 on a quadrature is Simpson's rule: error ≈ h⁴/2880 · T · max|f⁗| ≈ 4e-8.
        assert!((y[0] - 1.2345f64.sin()).abs() < 1e-7);
    }

    #[test]
    fn step_plan_snaps_and_splits() {
        let p = StepPlan::new(0.0, 0.01, 1e-5);
        assert_eq!((p.steps(), p.remainder), (1000, 0.0));
        assert_eq!(p.step(999).0 + p.step(999).1, 0.01);
        let q = StepPlan::new(0.0, 1.05, 0.1);
        assert_eq!(q.steps(), 11);
        assert!((q.step(10).1 - 0.05).abs() < 1e-12);
    }

    #[test]
    fn phasor_rotation_tracks_sin_cos() {
        let h = 1e-5;
        let p = Phasor::new(6283.185307179586, 0.3, 0.5 * h);
        let (mut c, mut s) = (p.cos, p.sin);
        for k in 1..=2000 {
            (c, s) = p.rotate_half(c, s);
            let t = 0.5 * h * f64::from(k);
            assert!((c - (0.3 + p.frequency * t).cos()).abs() < 1e-12);
            assert!((s - (0.3 + p.frequency * t).sin()).abs() < 1e-12);
        }
    }
}
