//! Coming to rest at the source, model-free (`law.rest = "auto"`), and restarting when the
//! readings say the source moved.
//!
//! The supervisor scales the law's speed by `s ∈ [0, 1]` from what the controller knows: the
//! readings J and the commands it sent. Over the last interval the robot moved
//! `u = v Δt (cos ψ, sin ψ)` (ψ the integral of the sent turn rate), so `ΔJ ≈ ∇J · u + noise`.
//! The lock-in sum `b = EMA_τ(ΔJ u)` estimates `M ∇J` (M the dither's second moment); its
//! noise covariance is `σ² D`, where `D` collects the weights the differenced noise
//! `n_k − n_{k−1}` gets, and σ² comes from the readings' own second differences
//! (`E[(Δ²J)²] = 6σ²` for white noise). `z = bᵀ D⁻¹ b / σ²` is then χ² with two degrees of
//! freedom (mean 2) where there is no gradient, and grows as `|∇J|² d² f τ / σ²` (d the dither
//! displacement) away from the source: a signal-to-noise ratio with no unit, no J_min, no
//! offset and no gain of the field in it.
//!
//! * **Seeking** (`s = 1`): the law as it is. Once `z < 6` has held for τ/2, the gradient is lost
//!   in the noise at the full dither: **settling**. With a resolution ρ (`law.rest_resolution`)
//!   the robot also settles once `z < ρ² z_peak` has held for τ/2, z_peak the largest z of this
//!   search: the gradient is measured and has fallen to ρ of the steepest the search met. On
//!   readings with little noise the noise floor lies far inside any use (0.2 mm on
//!   `burger-light-gaussian`) and the last millimetres cost the most time.
//! * **Settling**: `s` decays as `exp(−t/T_d)`. The averaged model of the bounded law is then
//!   `ż = −s(t) · κAπ²/(16ω) · ∇J/|∇J|` (drift speed ∝ s), so the robot closes the remaining
//!   noise-limited gap while its own dither shrinks to nothing; `z` scales as s² and falls
//!   further unless a gradient far above the noise appears (`z > 25`: back to seeking). Below
//!   `s = 0.02` the robot is **resting**.
//! * **Resting** (`s = 0`, the command is STOP): the mean reading over the first τ is the
//!   baseline; afterwards, at every reading, a mean fading over τ/4 (the noise of a mean over
//!   τ/2) is compared with it. A change beyond `6 σ √(Σw²/(Σw)² + 1/n_b)` — six standard
//!   errors of the difference of the two means, with the σ the readings showed while the
//!   robot moved — means the field moved under the robot (a source moved, the robot was
//!   pushed): seeking again, at full amplitude (the bounded law keeps its phase and, on noisy
//!   readings, its G: no warm-up).
//!   At rest J is constant but for noise, so a false restart needs a 6σ Gaussian event (none
//!   in 100 seeds × 900 s on `burger-lamp` and `burger-lamp-noisy`). Tested at every reading,
//!   a source leaving at 3 cm/s is noticed 2.0 s after it starts (a mean tested once a τ/2
//!   window completes waits up to a window longer).
//!
//! * **Lost**: while it seeks, the mean reading over each τ is compared with the last one. When
//!   it has risen by more than three standard errors in three windows in a row, the robot is
//!   falling behind (a source moving faster than the law's drift speed): the state says so
//!   until a window's mean falls again or the robot settles. The law keeps seeking.
//!
//! It rests where the gradient is below the noise floor at full dither: per axis about
//! `σ / (d H √(f τ))` from the source on a field of curvature H, the lock-in bound.

use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// `law.rest`: whether the law comes to rest at the source.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RestMode {
    /// The law dithers forever (the paper's behaviour).
    #[default]
    Off,
    /// The supervisor of this module.
    Auto,
}

/// Where the supervisor is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum RestPhase {
    /// The law at full amplitude.
    #[default]
    Seeking,
    /// The speed decaying toward rest.
    Settling,
    /// Stopped, watching the readings.
    Resting,
}

/// z below which the gradient counts as lost in the noise.
const SETTLE_BELOW: f64 = 6.0;
/// z above which a settling robot seeks again: a gradient clear of the noise.
pub const SEEK_ABOVE: f64 = 25.0;
/// The scale below which the robot stops.
const STOP_SCALE: f64 = 0.02;
/// Standard errors of the change of the mean reading that restart a resting robot.
const RESTART_SIGMAS: f64 = 6.0;
/// Standard errors of a rise of the mean reading over one window that count as falling behind.
const RISE_SIGMAS: f64 = 3.0;
/// Windows of rising readings in a row that make the source lost.
const RISES_TO_LOSE: u32 = 3;
/// Windows apart of the two means whose fall says the robot is still descending.
const DESCENT_WINDOWS: usize = 3;

/// The supervisor's settings (`law.rest_window`, `law.rest_decay`, `law.rest_resolution`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RestSupervisor {
    /// τ, s: the averaging time of the gradient test and of the rest baseline.
    pub window: f64,
    /// T_d, s: the time constant of the decay to rest.
    pub decay: f64,
    /// ρ: the share of the steepest gradient of the search below which the robot settles
    /// (0: only when the gradient is lost in the noise).
    pub resolution: f64,
}

/// A running mean.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
struct Mean {
    sum: f64,
    count: f64,
}

impl Mean {
    fn push(&mut self, x: f64) {
        self.sum += x;
        self.count += 1.0;
    }

    fn value(&self) -> f64 {
        self.sum / self.count.max(1.0)
    }
}

/// An exponentially weighted mean of time constant T, normalised from its first sample: the
/// mean of every reading so far, the newest weighted most. Its noise is exact for white noise
/// of variance σ²: `σ² · Σw²/(Σw)²`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
struct FadingMean {
    sum: f64,
    weight: f64,
    weight_squared: f64,
}

impl FadingMean {
    fn push(&mut self, x: f64, dt: f64, time_constant: f64) {
        let alpha = if self.weight == 0.0 {
            1.0
        } else {
            (dt / time_constant).min(1.0)
        };
        let keep = 1.0 - alpha;
        self.sum = keep * self.sum + alpha * x;
        self.weight = keep * self.weight + alpha;
        self.weight_squared = keep * keep * self.weight_squared + alpha * alpha;
    }

    fn value(&self) -> f64 {
        self.sum / self.weight
    }

    /// The variance of the mean in units of the readings' σ².
    fn variance_share(&self) -> f64 {
        self.weight_squared / (self.weight * self.weight)
    }
}

/// What the supervisor remembers between samples.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct RestState {
    /// Where it is.
    pub phase: RestPhase,
    /// The speed scale s of the last sample.
    pub scale: f64,
    /// The last z (0 until known).
    pub z: f64,
    /// When the phase began, s.
    pub since: f64,
    heading: f64,
    previous: Option<(f64, f64)>,
    previous_difference: Option<f64>,
    u_previous: [f64; 2],
    moment: [f64; 2],
    noise_weights: [f64; 3],
    noise_variance: f64,
    noise_weight: f64,
    quiet_since: Option<f64>,
    baseline: Mean,
    #[serde(default)]
    watch: FadingMean,
    /// The source is getting away from a seeking robot.
    #[serde(default)]
    pub lost: bool,
    #[serde(default)]
    trend: Mean,
    #[serde(default)]
    trend_start: f64,
    #[serde(default)]
    trend_previous: Option<Mean>,
    #[serde(default)]
    rises: u32,
    /// The means of the last [`DESCENT_WINDOWS`] + 1 windows of a seeking robot, newest last.
    #[serde(default)]
    window_means: [f64; DESCENT_WINDOWS + 1],
    #[serde(default)]
    windows_seen: usize,
    /// The largest z of this search at full dither.
    #[serde(default)]
    peak_z: f64,
}

impl RestState {
    /// σ², the variance of the readings' noise the supervisor measured while the robot moved.
    pub fn noise_variance(&self) -> f64 {
        self.noise_variance
    }
}

impl RestSupervisor {
    /// The speed scale for reading `j` at `t`, after the command `(v, Ω)` was held since the
    /// previous sample; `true` in the second place when the robot has just left rest (the law
    /// should then start afresh, e.g. the bounded law's warm-up).
    pub fn update(&self, state: &mut RestState, t: f64, j: f64, sent: (f64, f64)) -> (f64, bool) {
        let Some((t_previous, j_previous)) = state.previous else {
            *state = RestState {
                scale: 1.0,
                previous: Some((t, j)),
                since: t,
                ..RestState::default()
            };
            return (1.0, false);
        };
        let dt = t - t_previous;
        state.previous = Some((t, j));
        if dt <= 0.0 {
            return (state.scale, false);
        }
        let dj = j - j_previous;
        if state.phase != RestPhase::Resting {
            // At rest σ stays what the moving robot's readings showed: on readings without
            // noise the rest's own second differences are zero, and a σ decaying to nothing
            // would turn the last delayed reading of the stop into a "change".
            self.track_noise(state, dt, dj);
        }
        let mut restarted = false;
        match state.phase {
            RestPhase::Seeking | RestPhase::Settling => {
                self.track_gradient(state, dt, dj, sent);
                self.judge_motion(state, t, dt);
                self.track_trend(state, t, j);
                if state.phase == RestPhase::Settling && self.readings_rose(state, t, dt, j) {
                    seek_again(state, t);
                }
            }
            RestPhase::Resting => {
                if self.readings_changed(state, t, dt, j) {
                    *state = RestState {
                        phase: RestPhase::Seeking,
                        scale: 1.0,
                        since: t,
                        previous: state.previous,
                        noise_variance: state.noise_variance,
                        noise_weight: state.noise_weight,
                        ..RestState::default()
                    };
                    restarted = true;
                }
            }
        }
        (state.scale, restarted)
    }

    /// σ² from the readings' second differences, averaged over 5τ.
    fn track_noise(&self, state: &mut RestState, dt: f64, dj: f64) {
        if let Some(previous) = state.previous_difference {
            let second = dj - previous;
            let alpha = (dt / (5.0 * self.window)).min(1.0);
            // The mean starts as the plain average of the first samples (weight → 1/n).
            state.noise_weight = state.noise_weight * (1.0 - alpha) + alpha;
            let weight = alpha / state.noise_weight;
            state.noise_variance += (second * second / 6.0 - state.noise_variance) * weight;
        }
        state.previous_difference = Some(dj);
    }

    /// The lock-in sum b and the noise weights D of the last τ.
    fn track_gradient(&self, state: &mut RestState, dt: f64, dj: f64, (v, omega): (f64, f64)) {
        let u = [v * dt * state.heading.cos(), v * dt * state.heading.sin()];
        state.heading = (state.heading + omega * dt).rem_euclid(TAU);
        let alpha = (dt / self.window).min(1.0);
        let keep = 1.0 - alpha;
        let du = [u[0] - state.u_previous[0], u[1] - state.u_previous[1]];
        for (m, ui) in state.moment.iter_mut().zip(u) {
            *m = keep * *m + alpha * dj * ui;
        }
        let w = &mut state.noise_weights;
        let a2 = alpha * alpha;
        w[0] = keep * keep * w[0] + a2 * du[0] * du[0];
        w[1] = keep * keep * w[1] + a2 * du[0] * du[1];
        w[2] = keep * keep * w[2] + a2 * du[1] * du[1];
        state.u_previous = u;
        // The newest sample's noise is not yet differenced against the next one.
        let (p, q, r) = (
            w[0] + a2 * u[0] * u[0],
            w[1] + a2 * u[0] * u[1],
            w[2] + a2 * u[1] * u[1],
        );
        let det = p * r - q * q;
        let [b0, b1] = state.moment;
        state.z = if det > 0.0 && state.noise_variance > 0.0 {
            (r * b0 * b0 - 2.0 * q * b0 * b1 + p * b1 * b1) / det / state.noise_variance
        } else if b0 != 0.0 || b1 != 0.0 {
            // Noise-free readings: any gradient at all is a certain one.
            f64::INFINITY
        } else {
            0.0
        };
    }

    /// The z below which a seeking robot settles, and whether that is the resolution's (a
    /// measured gradient) rather than the noise floor (where a weak gradient may hide).
    fn settle_below(&self, state: &RestState) -> (f64, bool) {
        let relative = self.resolution * self.resolution * state.peak_z;
        if relative > SETTLE_BELOW {
            (relative, true)
        } else {
            (SETTLE_BELOW, false)
        }
    }

    /// Seeking → settling → resting, and back to seeking on a clear gradient.
    fn judge_motion(&self, state: &mut RestState, t: f64, dt: f64) {
        let warm = t - state.since >= self.window;
        let (settle_below, resolved) = self.settle_below(state);
        match state.phase {
            RestPhase::Seeking => {
                state.scale = 1.0;
                if warm && state.z.is_finite() {
                    state.peak_z = state.peak_z.max(state.z);
                }
                if warm && state.z < settle_below {
                    let since = *state.quiet_since.get_or_insert(t);
                    if t - since >= 0.5 * self.window && (resolved || !self.descending(state)) {
                        state.phase = RestPhase::Settling;
                        state.since = t;
                        state.baseline = Mean::default();
                        state.watch = FadingMean::default();
                    }
                } else {
                    state.quiet_since = None;
                }
            }
            RestPhase::Settling => {
                if state.z > SEEK_ABOVE / SETTLE_BELOW * settle_below {
                    seek_again(state, t);
                    return;
                }
                state.scale *= (-dt / self.decay).exp();
                if state.scale < STOP_SCALE {
                    state.phase = RestPhase::Resting;
                    state.scale = 0.0;
                    state.since = t;
                    state.baseline = Mean::default();
                    state.watch = FadingMean::default();
                }
            }
            RestPhase::Resting => {}
        }
    }

    /// Whether a seeking robot's readings keep rising, window after window.
    fn track_trend(&self, state: &mut RestState, t: f64, j: f64) {
        if state.phase != RestPhase::Seeking {
            (state.lost, state.rises, state.trend_previous) = (false, 0, None);
            state.windows_seen = 0;
            state.trend = Mean::default();
            return;
        }
        if state.trend.count == 0.0 {
            state.trend_start = t;
        }
        state.trend.push(j);
        if t - state.trend_start < self.window {
            return;
        }
        let window = std::mem::take(&mut state.trend);
        state.window_means.rotate_left(1);
        state.window_means[DESCENT_WINDOWS] = window.value();
        state.windows_seen += 1;
        if let Some(previous) = state.trend_previous {
            let error = state.noise_variance.sqrt() * (1.0 / window.count + 1.0 / previous.count).sqrt();
            let change = window.value() - previous.value();
            if change > RISE_SIGMAS * error {
                state.rises += 1;
            } else {
                state.rises = 0;
                if change < -RISE_SIGMAS * error {
                    state.lost = false;
                }
            }
            state.lost |= state.rises >= RISES_TO_LOSE;
        }
        state.trend_previous = Some(window);
    }

    /// Whether the readings still fall: the last window's mean below the one
    /// [`DESCENT_WINDOWS`] windows before by more than [`RISE_SIGMAS`] standard errors (or too
    /// few windows seen to tell). Far from the source a weak gradient can hide in the noise of
    /// the gradient test while the readings keep falling; the robot must not rest there.
    fn descending(&self, state: &RestState) -> bool {
        if state.windows_seen <= DESCENT_WINDOWS {
            return true;
        }
        let samples = state.trend_previous.map_or(1.0, |m| m.count);
        let error = (state.noise_variance * 2.0 / samples).sqrt();
        state.window_means[0] - state.window_means[DESCENT_WINDOWS] > RISE_SIGMAS * error
    }

    /// At rest: the baseline over the first τ, then the fading mean against it.
    fn readings_changed(&self, state: &mut RestState, t: f64, dt: f64, j: f64) -> bool {
        self.change_from_baseline(state, t, dt, j, self.window)
            .is_some_and(|(change, bound)| change.abs() > bound)
    }

    /// Settling: the readings' fading mean above the mean of the first τ/2. A robot
    /// that settled 6 cm behind a lamp moving at 0.03 m/s (the gradient test dips below its
    /// threshold now and then while it follows) would otherwise rest there and watch the lamp
    /// leave: 0.35 m away before the rest test restarted it.
    fn readings_rose(&self, state: &mut RestState, t: f64, dt: f64, j: f64) -> bool {
        self.change_from_baseline(state, t, dt, j, 0.5 * self.window)
            .is_some_and(|(change, bound)| change > bound)
    }

    /// After a baseline of `baseline` s from the phase's start, at every reading: the change
    /// from the baseline's mean of a mean fading over τ/4 (the noise of a τ/2 window's mean,
    /// with no wait for a window to complete), and [`RESTART_SIGMAS`] standard errors of the
    /// difference of the two means.
    fn change_from_baseline(
        &self,
        state: &mut RestState,
        t: f64,
        dt: f64,
        j: f64,
        baseline: f64,
    ) -> Option<(f64, f64)> {
        if t - state.since < baseline {
            state.baseline.push(j);
            return None;
        }
        state.watch.push(j, dt, 0.25 * self.window);
        let share = state.watch.variance_share() + 1.0 / state.baseline.count.max(1.0);
        let change = state.watch.value() - state.baseline.value();
        let bound = RESTART_SIGMAS * (state.noise_variance * share).sqrt();
        Some((change, bound))
    }
}

/// A settling robot back to seeking at full speed from `t` (the law goes on where it was).
fn seek_again(state: &mut RestState, t: f64) {
    state.phase = RestPhase::Seeking;
    state.scale = 1.0;
    state.since = t;
    state.quiet_since = None;
}

/// σ² of readings taken standing still, from their second differences as the supervisor
/// estimates it while it runs (`E[(Δ²J)²] = 6σ²` for white noise): `None` for fewer than three.
pub fn noise_variance(readings: &[f64]) -> Option<f64> {
    let count = readings.len().checked_sub(2).filter(|&n| n > 0)?;
    let sum: f64 = readings
        .windows(3)
        .map(|w| (w[2] - 2.0 * w[1] + w[0]).powi(2))
        .sum();
    Some(sum / (6.0 * count as f64))
}

#[cfg(test)]
mod tests {
    use super::*;

    const SUPERVISOR: RestSupervisor = RestSupervisor {
        window: 2.0,
        decay: 2.0,
        resolution: 0.0,
    };

    /// A dithering robot on J = H |p − p*|²/2 + noise, the supervisor's scale on its speed.
    fn run(noise: f64, distance: f64, seconds: f64) -> RestState {
        run_on(&SUPERVISOR, noise, distance, seconds, |_| 1.0)
    }

    /// [`run`] with `supervisor`, the field's curvature H scaled by `fade(t)`.
    fn run_on(
        supervisor: &RestSupervisor,
        noise: f64,
        distance: f64,
        seconds: f64,
        fade: impl Fn(f64) -> f64,
    ) -> RestState {
        let mut state = RestState::default();
        let mut rng = crate::measurement::NoiseSource::new(7);
        let (omega_d, turn, a, h, f) = (2.0 * std::f64::consts::PI / 0.5, 1.0, 0.21, 14575.0, 50.0);
        let (mut x, mut y, mut theta, mut sent) = (distance, 0.0, 0.0f64, (0.0, turn));
        for k in 0..(seconds * f) as usize {
            let t = k as f64 / f;
            let j = 1000.0 + 0.5 * h * fade(t) * (x * x + y * y) + noise * rng.standard_normal();
            let scale = supervisor.update(&mut state, t, j, sent).0;
            let omega = if state.phase == RestPhase::Resting {
                0.0
            } else {
                turn
            };
            // A cosine dither keeps the orbit centred on the start.
            sent = (scale * a * (omega_d * t).cos(), omega);
            x += sent.0 * theta.cos() / f;
            y += sent.0 * theta.sin() / f;
            theta += omega / f;
        }
        state
    }

    #[test]
    fn a_dither_over_the_source_settles_and_rests() {
        let state = run(10.0, 0.0, 30.0);
        assert_eq!(state.phase, RestPhase::Resting, "{state:?}");
        assert!(
            (state.noise_variance.sqrt() - 10.0).abs() < 1.5,
            "{}",
            state.noise_variance
        );
    }

    #[test]
    fn a_dither_half_a_metre_from_the_source_keeps_seeking() {
        let state = run(10.0, 0.5, 30.0);
        assert_eq!(state.phase, RestPhase::Seeking, "{state:?}");
        assert!(state.z > 1e3, "{}", state.z);
    }

    #[test]
    fn a_resolution_settles_on_a_measured_gradient_the_noise_floor_would_not() {
        // 5 cm out, σ = 0.01: the gradient falls to 2 % of the one first met, still well
        // above the noise.
        let fade = |t: f64| if t < 10.0 { 1.0 } else { 0.02 };
        let at_noise_floor = run_on(&SUPERVISOR, 0.01, 0.05, 40.0, fade);
        assert_eq!(at_noise_floor.phase, RestPhase::Seeking, "{at_noise_floor:?}");
        assert!(at_noise_floor.z > SEEK_ABOVE, "{}", at_noise_floor.z);
        let resolved = RestSupervisor {
            resolution: 0.03,
            ..SUPERVISOR
        };
        let state = run_on(&resolved, 0.01, 0.05, 40.0, fade);
        assert_eq!(state.phase, RestPhase::Resting, "{state:?}");
        // Unfaded, the gradient is the steepest met: it keeps seeking.
        let steady = run_on(&resolved, 0.01, 0.05, 40.0, |_| 1.0);
        assert_eq!(steady.phase, RestPhase::Seeking, "{steady:?}");
    }

    #[test]
    fn a_robot_resting_on_readings_without_noise_does_not_restart_on_its_last_delayed_reading() {
        let mut state = run(10.0, 0.0, 30.0);
        assert_eq!(state.phase, RestPhase::Resting);
        // One reading of the stop's last move, then the same reading for twenty minutes.
        for k in 0..(1200.0 * 50.0) as usize {
            let t = 30.0 + k as f64 / 50.0;
            let j = if k == 0 { 1000.001 } else { 1000.0 };
            let (scale, restarted) = SUPERVISOR.update(&mut state, t, j, (0.0, 0.0));
            assert!(!restarted && scale == 0.0, "restart at {t}");
        }
    }

    #[test]
    fn a_robot_whose_readings_keep_falling_does_not_settle() {
        // No gradient the lock-in sum can see (J does not depend on the pose), but the readings
        // fall 1.5 counts/s: a robot far from the lamp drifting toward it.
        let mut state = RestState::default();
        let mut rng = crate::measurement::NoiseSource::new(5);
        for k in 0..(60.0 * 50.0) as usize {
            let t = k as f64 / 50.0;
            let j = 3000.0 - 1.5 * t + 10.0 * rng.standard_normal();
            SUPERVISOR.update(
                &mut state,
                t,
                j,
                (0.21 * (4.0 * std::f64::consts::PI * t).cos(), 1.0),
            );
        }
        assert_eq!(state.phase, RestPhase::Seeking, "{state:?}");
        assert!(
            state.z < 25.0,
            "the gradient test alone would settle: z = {}",
            state.z
        );
    }

    #[test]
    fn a_resting_robot_notices_a_source_leaving_it_as_soon_as_the_mean_can_tell() {
        // A lamp of curvature 8100 counts/m² leaving at 3 cm/s: J rises 4.05 t² counts. The
        // fading mean crosses six standard errors (10.5 counts) at t ≈ 2.0 s; a mean tested
        // only when a τ/2 window completes waits up to a window longer.
        let mut times: Vec<f64> = (1..=16)
            .map(|seed| {
                let mut state = run(10.0, 0.0, 30.0);
                assert_eq!(state.phase, RestPhase::Resting);
                let mut rng = crate::measurement::NoiseSource::new(seed);
                (0..(10.0 * 50.0) as usize)
                    .map(|k| k as f64 / 50.0)
                    .find(|&t| {
                        let j = 1000.0 + 4.05 * t * t + 10.0 * rng.standard_normal();
                        SUPERVISOR.update(&mut state, 30.0 + t, j, (0.0, 0.0)).1
                    })
                    .unwrap_or(f64::INFINITY)
            })
            .collect();
        times.sort_by(f64::total_cmp);
        assert!(times[0] > 1.4 && times[15] < 2.4, "{times:?}");
    }

    #[test]
    fn a_resting_robot_restarts_when_the_reading_jumps_and_not_before() {
        let mut state = run(10.0, 0.0, 30.0);
        let mut rng = crate::measurement::NoiseSource::new(3);
        let resting_from = state.since;
        for k in 0..(300.0 * 50.0) as usize {
            let t = 30.0 + k as f64 / 50.0;
            let j = 1000.0 + 10.0 * rng.standard_normal();
            let (scale, restarted) = SUPERVISOR.update(&mut state, t, j, (0.0, 0.0));
            assert!(
                !restarted && scale == 0.0,
                "false restart at {t} ({resting_from})"
            );
        }
        let t = 330.0;
        let mut restarted = false;
        for k in 0..100 {
            restarted |= SUPERVISOR
                .update(&mut state, t + k as f64 / 50.0, 1030.0, (0.0, 0.0))
                .1;
        }
        assert!(restarted && state.phase == RestPhase::Seeking);
    }
}
