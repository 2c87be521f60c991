//! Where the source is, from the readings taken while the robot settles onto it.
//!
//! Near a smooth minimum the field is locally quadratic, `J ≈ β₀ + β₁x + β₂y + β₃(x² + y²)`
//! (an isotropic curvature 2β₃, a model of the neighbourhood only: no gain, offset or shape
//! of the whole field is assumed). Least squares over the settling robot's (pose, reading)
//! pairs, whose shrinking dither excites every term, gives the minimiser
//! `p* = −(β₁, β₂)/(2β₃)`. Its covariance follows by the delta method from the weighted fit's
//! exact covariance `σ² (XᵀWX)⁻¹ XᵀW²X (XᵀWX)⁻¹` (σ² the residual variance), and the reported
//! radius is that of the 99 % circle of the largest principal axis, `√(9.21 λ_max)`.

use crate::law::RestPhase;
use crate::scenario::Scenario;
use serde::{Deserialize, Serialize};

/// The source's estimated position and the radius that should hold it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SourceEstimate {
    /// x, m.
    pub x: f64,
    /// y, m.
    pub y: f64,
    /// The radius around (x, y) within which the source lies with 99 % confidence, m.
    pub radius: f64,
}

/// χ²₂'s 99 % quantile: the delta method underrates the spread when the curvature is poorly
/// resolved, and the 95 % quantile held the minimum in only 93 % of such fits (Fieller's
/// interval, exact for the ratio, gave no estimate in most of them); on the lamp the 95 %
/// circle held it in 70–93 of 100 seeds, the 99 % largest axis in 96–100.
pub const CHI2_2_99: f64 = 9.21;

/// The locator's memory in rest windows τ: 1.5 τ held the lamp's source within the radius in
/// 100 of 100 seeds of `burger-lamp`, 1 τ left the curvature unresolved (radii up to 4 m), and
/// 2 τ reached back into the approach, where the field is not quadratic (78 of 100).
const MEMORY_WINDOWS: f64 = 1.5;

/// The running least-squares sums of the fit, each pair weighted by how recent it is.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct SourceFit {
    origin: Option<(f64, f64, f64)>,
    normal: [[f64; 4]; 4],
    moment: [f64; 4],
    squares: f64,
    /// Σw and Σw² of the weights.
    count: f64,
    #[serde(default)]
    square_weights: f64,
    /// XᵀW²X, for the weighted fit's covariance.
    #[serde(default)]
    square_normal: [[f64; 4]; 4],
}

impl SourceFit {
    /// Adds the reading `j` taken at (x, y), with full weight.
    pub fn add(&mut self, x: f64, y: f64, j: f64) {
        self.add_forgetting(x, y, j, 1.0);
    }

    /// Adds the reading `j` taken at (x, y) after scaling the earlier pairs' weights by `keep`
    /// (≤ 1: exponential forgetting).
    pub fn add_forgetting(&mut self, x: f64, y: f64, j: f64, keep: f64) {
        // Coordinates and readings relative to the first pair keep the sums well conditioned.
        let (x0, y0, j0) = *self.origin.get_or_insert((x, y, j));
        let (dx, dy, dj) = (x - x0, y - y0, j - j0);
        let features = [1.0, dx, dy, dx * dx + dy * dy];
        for ((row, square_row), a) in self.normal.iter_mut().zip(&mut self.square_normal).zip(features) {
            for ((cell, square), b) in row.iter_mut().zip(square_row).zip(features) {
                *cell = keep * *cell + a * b;
                *square = keep * keep * *square + a * b;
            }
        }
        for (m, a) in self.moment.iter_mut().zip(features) {
            *m = keep * *m + a * dj;
        }
        self.squares = keep * self.squares + dj * dj;
        self.count = keep * self.count + 1.0;
        self.square_weights = keep * keep * self.square_weights + 1.0;
    }

    /// An empty fit whose coordinates and readings are relative to `origin` (x, y, J), so that
    /// fits of the same origin can be [absorbed](Self::absorb) into one another.
    pub fn with_origin(origin: (f64, f64, f64)) -> Self {
        Self {
            origin: Some(origin),
            ..Self::default()
        }
    }

    /// The same fit with coordinates and readings relative to `origin` (x, y, J). The sums are
    /// exact in any origin, but far from it the features `1, dx, dy, dx² + dy²` of a small
    /// dither are nearly collinear: 1 m from the start, a 0.16 mm dither (Table 1's) left the
    /// normal matrix singular to rounding and the minimiser 0.2 m off. Moved along with the
    /// robot, the origin keeps each step of the move short.
    pub fn recentred(&self, origin: (f64, f64, f64)) -> Self {
        let Some((x0, y0, j0)) = self.origin else {
            return Self::with_origin(origin);
        };
        let (a, b, c) = (origin.0 - x0, origin.1 - y0, origin.2 - j0);
        // The new features are T times the old ones.
        let t = [
            [1.0, 0.0, 0.0, 0.0],
            [-a, 1.0, 0.0, 0.0],
            [-b, 0.0, 1.0, 0.0],
            [a * a + b * b, -2.0 * a, -2.0 * b, 1.0],
        ];
        let congruent = |m: &[[f64; 4]; 4]| {
            let mut out = [[0.0; 4]; 4];
            for (i, row) in out.iter_mut().enumerate() {
                for (k, cell) in row.iter_mut().enumerate() {
                    *cell = (0..4)
                        .map(|p| (0..4).map(|q| t[i][p] * m[p][q] * t[k][q]).sum::<f64>())
                        .sum();
                }
            }
            out
        };
        let shifted: Vec<f64> = (0..4).map(|p| self.moment[p] - c * self.normal[p][0]).collect();
        let mut moment = [0.0; 4];
        for (i, m) in moment.iter_mut().enumerate() {
            *m = (0..4).map(|p| t[i][p] * shifted[p]).sum();
        }
        Self {
            origin: Some(origin),
            normal: congruent(&self.normal),
            square_normal: congruent(&self.square_normal),
            moment,
            squares: self.squares - 2.0 * c * self.moment[0] + c * c * self.normal[0][0],
            ..*self
        }
    }

    /// The root-mean-square distance of the fit's (weighted) positions from (x, y).
    pub fn rms_distance(&self, x: f64, y: f64) -> Option<f64> {
        let (x0, y0, _) = self.origin?;
        let n = self.normal;
        if n[0][0] <= 0.0 {
            return None;
        }
        let (a, b) = (x - x0, y - y0);
        // Σw|p − (a, b)|² = Σw r² − 2aΣw dx − 2bΣw dy + (a² + b²)Σw.
        let total = n[0][3] - 2.0 * a * n[0][1] - 2.0 * b * n[0][2] + (a * a + b * b) * n[0][0];
        Some((total / n[0][0]).max(0.0).sqrt())
    }

    /// Adds the pairs of `older` (a fit of the same origin that ended earlier), their weights
    /// scaled by `keep` as if they had been added to this fit before its own pairs.
    pub fn absorb(&mut self, older: &SourceFit, keep: f64) {
        debug_assert_eq!(self.origin, older.origin);
        let square_keep = keep * keep;
        for (row, older_row) in self.normal.iter_mut().zip(&older.normal) {
            for (cell, older_cell) in row.iter_mut().zip(older_row) {
                *cell += keep * older_cell;
            }
        }
        for (row, older_row) in self.square_normal.iter_mut().zip(&older.square_normal) {
            for (cell, older_cell) in row.iter_mut().zip(older_row) {
                *cell += square_keep * older_cell;
            }
        }
        for (m, older_m) in self.moment.iter_mut().zip(older.moment) {
            *m += keep * older_m;
        }
        self.squares += keep * older.squares;
        self.count += keep * older.count;
        self.square_weights += square_keep * older.square_weights;
    }

    /// The estimate, once the readings show a minimum (β₃ > 0 and enough of them).
    pub fn estimate(&self) -> Option<SourceEstimate> {
        self.fitted().map(|(estimate, _)| estimate)
    }

    /// The estimate and the residual variance of the fit behind it.
    fn fitted(&self) -> Option<(SourceEstimate, f64)> {
        let (x0, y0, _) = self.origin?;
        if self.count < 20.0 {
            return None;
        }
        let inverse = invert(self.normal)?;
        let beta: Vec<f64> = inverse
            .iter()
            .map(|row| row.iter().zip(self.moment).map(|(a, b)| a * b).sum())
            .collect();
        if beta[3] <= 0.0 {
            return None;
        }
        let fitted: f64 = beta.iter().zip(self.moment).map(|(b, m)| b * m).sum();
        // Weighted least squares with noise of variance σ² on every reading:
        // Cov β = σ² (XᵀWX)⁻¹ XᵀW²X (XᵀWX)⁻¹ and E[RSS_w] = σ² (Σw − tr((XᵀWX)⁻¹ XᵀW²X)).
        // (The approximation XᵀW²X ≈ XᵀWX Σw²/Σw, exact for equal weights only, overrated the
        // spread threefold: the faded readings of the wider dither resolve the curvature.)
        let mut spread = [[0.0; 4]; 4];
        for (i, row) in spread.iter_mut().enumerate() {
            for (k, cell) in row.iter_mut().enumerate() {
                *cell = (0..4)
                    .map(|a| {
                        (0..4)
                            .map(|b| inverse[i][a] * self.square_normal[a][b] * inverse[b][k])
                            .sum::<f64>()
                    })
                    .sum();
            }
        }
        let leverage: f64 = (0..4)
            .map(|i| {
                (0..4)
                    .map(|k| inverse[i][k] * self.square_normal[k][i])
                    .sum::<f64>()
            })
            .sum();
        let residual = ((self.squares - fitted) / (self.count - leverage)).max(0.0);
        let (xs, ys) = (-beta[1] / (2.0 * beta[3]), -beta[2] / (2.0 * beta[3]));
        // ∂p*/∂β for β₁, β₂, β₃ (β₀ does not enter).
        let jx = [0.0, -1.0 / (2.0 * beta[3]), 0.0, -xs / beta[3]];
        let jy = [0.0, 0.0, -1.0 / (2.0 * beta[3]), -ys / beta[3]];
        let quad = |a: &[f64; 4], b: &[f64; 4]| -> f64 {
            (0..4)
                .map(|i| (0..4).map(|k| a[i] * spread[i][k] * b[k]).sum::<f64>())
                .sum::<f64>()
                * residual
        };
        let (sxx, sxy, syy) = (quad(&jx, &jx), quad(&jx, &jy), quad(&jy, &jy));
        let largest = 0.5 * (sxx + syy) + (0.25 * (sxx - syy).powi(2) + sxy * sxy).sqrt();
        let radius = (CHI2_2_99 * largest).sqrt();
        let estimate = SourceEstimate {
            x: x0 + xs,
            y: y0 + ys,
            radius,
        };
        radius.is_finite().then_some((estimate, residual))
    }
}

/// The fits a rest-mode controller keeps, each pair weighted `exp(−age/memory)`: the readings
/// taken since the robot began to settle and in the [`LOOKBACK_WINDOWS`] before (the recent
/// fit), and the earlier readings in blocks of one window each. The estimate is the recent
/// fit joined by every earlier block whose readings lie near where the robot is
/// ([`NEAR_DITHERS`]): the wider orbits of the search near the source resolve the curvature
/// the shrinking dither cannot, and the approach from afar, where the field is not quadratic,
/// stays out of the fit (it has the leverage of its distance, the curvature term growing as
/// r⁴, even at a small weight: a robot that arrived within 20 s had its estimate 0.1 m from
/// the lamp). At rest the robot stands still and the fits are kept as they were.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct SourceLocator {
    memory: f64,
    last: Option<f64>,
    phase: RestPhase,
    /// The readings since the robot began to settle and in the [`LOOKBACK_WINDOWS`] before.
    #[serde(default)]
    recent: SourceFit,
    /// While it seeks: the readings of the current block and of the one before.
    #[serde(default)]
    blocks: [Block; 2],
    /// The blocks before those, newest at `history_next − 1` (a ring).
    #[serde(default)]
    history: [Block; HISTORY],
    #[serde(default)]
    history_next: usize,
    /// The last position observed.
    #[serde(default)]
    position: Option<(f64, f64)>,
    /// How near the robot an earlier block's readings must lie to join the fit, m.
    #[serde(default)]
    near: f64,
}

/// Blocks of readings kept before the last two: 16 windows τ.
const HISTORY: usize = 16;

/// How near the robot's position, in dither displacements A/ω, the readings of an earlier
/// block must lie to join the fit: on `burger-lamp` (A/ω = 25 mm) readings farther than
/// 0.15–0.2 m, where the lamp's field is no longer quadratic in counts, misplaced the
/// minimum; 4 A/ω held the lamp inside the radius in 100 and 99 of 100 seeds at σ = 10 and
/// 30 counts, 2 A/ω in 100 and 94.
pub const NEAR_DITHERS: f64 = 4.0;

/// The fading of earlier blocks, in memories: an age of 3 τ weighs e⁻¹.
const HISTORY_MEMORIES: f64 = 2.0;

/// The readings of one stretch of time.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
struct Block {
    fit: SourceFit,
    start: f64,
    last: Option<f64>,
}

/// How far back, in rest windows τ, the fit reaches before the robot settles: every reading of
/// the last block of this length and of the one being filled.
const LOOKBACK_WINDOWS: f64 = 1.0;

impl SourceLocator {
    /// The locator of a supervisor whose window is τ = `window` s, joining earlier readings
    /// within `near` m of the robot.
    pub fn new(window: f64, near: f64) -> Self {
        Self {
            memory: MEMORY_WINDOWS * window,
            near,
            ..Self::default()
        }
    }

    /// The locator of the run `s`: its rest window, and [`NEAR_DITHERS`] of its dither
    /// displacement A/ω.
    pub fn for_scenario(s: &Scenario) -> Self {
        let law = s.bounded_law();
        Self::new(
            s.law.rest_window,
            NEAR_DITHERS * law.speed_amplitude / law.dither_frequency,
        )
    }

    /// Forgets every reading (a controller that starts afresh).
    pub fn reset(&mut self) {
        *self = Self::new(self.memory / MEMORY_WINDOWS, self.near);
    }

    /// The reading `j` at (x, y) at time `t`, in the supervisor's `phase`.
    pub fn observe(&mut self, t: f64, phase: RestPhase, x: f64, y: f64, j: f64) {
        let was = std::mem::replace(&mut self.phase, phase);
        if phase == RestPhase::Resting {
            return;
        }
        let keep = self.last.map_or(1.0, |last| self.fading(t - last));
        self.last = Some(t);
        self.position = Some((x, y));
        match (was, phase) {
            (_, RestPhase::Seeking) => {
                if was != RestPhase::Seeking {
                    self.blocks = [Block::default(); 2];
                    self.history = [Block::default(); HISTORY];
                }
                self.observe_seeking(t, x, y, j);
            }
            (RestPhase::Seeking, _) => {
                self.observe_seeking(t, x, y, j);
                let [older, newer] = self.blocks;
                self.recent = newer.fit;
                if let (Some(older_last), Some(newer_last)) = (older.last, newer.last) {
                    self.recent
                        .absorb(&older.fit, self.fading(newer_last - older_last));
                }
            }
            _ => self.recent.add_forgetting(x, y, j, keep),
        }
    }

    fn observe_seeking(&mut self, t: f64, x: f64, y: f64, j: f64) {
        let newer = &self.blocks[1];
        let lookback = self.memory * LOOKBACK_WINDOWS / MEMORY_WINDOWS;
        if newer.last.is_none() || t - newer.start >= lookback {
            // The fits move their origin to where the robot is at each block's start.
            let origin = (x, y, j);
            if self.blocks[0].last.is_some() {
                self.history[self.history_next] = self.blocks[0];
                self.history_next = (self.history_next + 1) % HISTORY;
            }
            self.blocks[0] = Block {
                fit: self.blocks[1].fit.recentred(origin),
                ..self.blocks[1]
            };
            self.blocks[1] = Block {
                fit: SourceFit::with_origin(origin),
                start: t,
                last: None,
            };
        }
        let keep = self.blocks[1].last.map_or(1.0, |last| self.fading(t - last));
        let newer = &mut self.blocks[1];
        newer.last = Some(t);
        newer.fit.add_forgetting(x, y, j, keep);
    }

    /// The weight left to a reading `age` s old.
    fn fading(&self, age: f64) -> f64 {
        (-age.max(0.0) / self.memory).exp()
    }

    /// The estimate once the robot settles or rests (while it seeks, the fit describes the
    /// field around a moving robot, not the source).
    pub fn estimate(&self) -> Option<SourceEstimate> {
        if self.phase == RestPhase::Seeking {
            return None;
        }
        self.nearby()
            .and_then(|fit| fit.fitted())
            .or_else(|| self.recent.fitted())
            .map(|(estimate, _)| estimate)
    }

    /// The recent fit with every earlier block whose readings lie within `near` of where the
    /// robot is (root mean square), each faded by its age over
    /// [`HISTORY_MEMORIES`] memories.
    fn nearby(&self) -> Option<SourceFit> {
        let ((x, y), now, origin) = (self.position?, self.last?, self.recent.origin?);
        let mut fit = self.recent;
        for block in &self.history {
            let (Some(last), Some(distance)) = (block.last, block.fit.rms_distance(x, y)) else {
                continue;
            };
            if distance <= self.near {
                let keep = (-(now - last).max(0.0) / (HISTORY_MEMORIES * self.memory)).exp();
                fit.absorb(&block.fit.recentred(origin), keep);
            }
        }
        Some(fit)
    }
}

/// The inverse of a symmetric positive semi-definite 4×4 matrix (`None` when it is singular):
/// Gauss–Jordan elimination with partial pivoting on the matrix scaled to a unit diagonal. The
/// features differ by many orders of magnitude (1 against `dx² + dy²` ≈ 1e-10 m² inside Table
/// 1's dither), so only a test on the scaled matrix tells a singular one from a small one.
fn invert(a: [[f64; 4]; 4]) -> Option<[[f64; 4]; 4]> {
    let scale: Vec<f64> = (0..4).map(|i| a[i][i].sqrt()).collect();
    if scale.iter().any(|s| !(s.is_finite() && *s > 0.0)) {
        return None;
    }
    let mut m = [[0.0; 4]; 4];
    let mut inverse = [[0.0; 4]; 4];
    for i in 0..4 {
        for k in 0..4 {
            m[i][k] = a[i][k] / (scale[i] * scale[k]);
        }
        inverse[i][i] = 1.0;
    }
    for column in 0..4 {
        let pivot = (column..4).max_by(|&i, &k| m[i][column].abs().total_cmp(&m[k][column].abs()))?;
        if m[pivot][column].abs() <= 1e-12 {
            return None;
        }
        m.swap(column, pivot);
        inverse.swap(column, pivot);
        let p = m[column][column];
        for k in 0..4 {
            m[column][k] /= p;
            inverse[column][k] /= p;
        }
        for row in 0..4 {
            if row != column {
                let f = m[row][column];
                for k in 0..4 {
                    m[row][k] -= f * m[column][k];
                    inverse[row][k] -= f * inverse[column][k];
                }
            }
        }
    }
    for (i, row) in inverse.iter_mut().enumerate() {
        for (k, cell) in row.iter_mut().enumerate() {
            *cell /= scale[i] * scale[k];
        }
    }
    Some(inverse)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::measurement::NoiseSource;
    use std::f64::consts::TAU;

    #[test]
    fn noisy_readings_of_a_quadratic_around_a_dither_give_its_minimum_within_the_radius() {
        let (mut inside, mut radii) = (0, Vec::new());
        for seed in 0..200 {
            let mut rng = NoiseSource::new(seed);
            let mut fit = SourceFit::default();
            let (xs, ys) = (0.8, -2.2);
            for k in 0..400 {
                let t = k as f64 * 0.02;
                let (x, y) = (
                    0.81 + 0.017 * (12.6 * t).cos() * t.cos(),
                    -2.19 + 0.017 * (12.6 * t).cos() * t.sin(),
                );
                let j =
                    1000.0 + 7287.0 * ((x - xs).powi(2) + (y - ys).powi(2)) + 10.0 * rng.standard_normal();
                fit.add(x, y, j);
            }
            // A fit that sees no minimum reports none: counted as a miss.
            let Some(e) = fit.estimate() else { continue };
            radii.push(e.radius);
            inside += usize::from((e.x - xs).hypot(e.y - ys) <= e.radius);
        }
        // 2 counts of curvature under 10 of noise: a few fits see no minimum; of those that
        // do, at least 95 % hold it within their radius.
        radii.sort_by(f64::total_cmp);
        let fits = radii.len();
        assert!(fits >= 180 && inside * 100 >= 95 * fits, "{inside}/{fits} of 200");
        assert!(radii[fits / 2] < 0.05, "median radius {}", radii[fits / 2]);
    }

    /// Readings faded as the locator fades them (3 s memory) from a robot that circles the
    /// minimum at 0.1 m for 8 s, then at 0.02 m for 8 s, then settles for 8 s while its dither
    /// decays as exp(−t/2): the older, wider orbits resolve the curvature at a small weight.
    fn settling_fit(seed: u64) -> SourceFit {
        let mut rng = NoiseSource::new(seed);
        let mut fit = SourceFit::default();
        let keep = (-0.02f64 / 3.0).exp();
        for k in 0..1200 {
            let t = k as f64 * 0.02;
            let orbit = if t < 8.0 { 0.1 } else { 0.02 };
            let s = if t < 16.0 { 1.0 } else { (-(t - 16.0) / 2.0).exp() };
            let phase = 0.8 * t + seed as f64;
            let d = 0.017 * s * (12.6 * t).cos();
            let x = 0.8 + orbit * phase.cos() + d * (phase + 1.2).cos();
            let y = -2.2 + orbit * phase.sin() + d * (phase + 1.2).sin();
            let j = 1000.0 + 7287.0 * ((x - 0.8).powi(2) + (y + 2.2).powi(2)) + 10.0 * rng.standard_normal();
            fit.add_forgetting(x, y, j, keep);
        }
        fit
    }

    #[test]
    fn faded_readings_give_a_radius_that_holds_the_minimum_and_is_no_wider_than_needed() {
        let draws = 400;
        let (mut inside, mut radii, mut errors) = (0, Vec::new(), Vec::new());
        for seed in 0..draws {
            let Some(e) = settling_fit(seed).estimate() else {
                continue;
            };
            let error = (e.x - 0.8).hypot(e.y + 2.2);
            inside += usize::from(error <= e.radius);
            radii.push(e.radius);
            errors.push(error);
        }
        radii.sort_by(f64::total_cmp);
        errors.sort_by(f64::total_cmp);
        let (median, e95) = (radii[radii.len() / 2], errors[errors.len() * 95 / 100]);
        // At least 95 in 100 inside (a fit that sees no minimum counts as a miss), and the
        // median radius at most 1.45 times the error's own 95th percentile (a calibrated 99 %
        // circle is √(9.21/5.99) = 1.24 times the 95 % one). The approximate covariance
        // XᵀW²X ≈ XᵀWX Σw²/Σw gave 1.63 times.
        assert!(inside * 100 >= 95 * draws as usize, "{inside} of {draws} inside");
        assert!(
            median >= e95 && median <= 1.45 * e95,
            "median radius {median}, the error's 95th percentile {e95}"
        );
    }

    /// Table 1's scales: a robot that drove 0.85 m to the minimum in 5 s, then settles there
    /// with a dither of 0.16 mm (1 kHz, sampled at 100 kHz) while the readings vary by 1e-7 of
    /// the first one.
    #[test]
    fn a_dither_far_smaller_than_the_approach_still_places_the_minimum() {
        let mut locator = SourceLocator::new(0.27, 6.4e-4);
        let field = |x: f64, y: f64| 0.3 * ((x - 1.0).powi(2) + (y + 2.0).powi(2));
        let dt = 1e-5;
        for k in 0..1_000_000 {
            let t = k as f64 * dt;
            let (phase, approach) = if t < 5.0 {
                (RestPhase::Seeking, 1.0 - t / 5.0)
            } else {
                (RestPhase::Settling, 0.0)
            };
            let d = 1.6e-4 * (TAU * 1000.0 * t).cos();
            let x = 1.0 + 0.6 * approach + d * (5.0 * t).cos();
            let y = -2.0 + 0.6 * approach + d * (5.0 * t).sin();
            locator.observe(t, phase, x, y, field(x, y));
        }
        let e = locator.estimate().expect("an estimate");
        assert!((e.x - 1.0).hypot(e.y + 2.0) < 1e-6, "{e:?}");
    }

    #[test]
    fn recentring_keeps_the_fit() {
        let fit = settling_fit(3);
        let moved = fit.recentred((0.81, -2.19, 1001.0));
        let (a, b) = (fit.estimate().unwrap(), moved.estimate().unwrap());
        assert!(
            (a.x - b.x).abs() < 1e-9 && (a.y - b.y).abs() < 1e-9,
            "{a:?} {b:?}"
        );
        assert!((a.radius / b.radius - 1.0).abs() < 1e-6, "{a:?} {b:?}");
    }

    #[test]
    fn no_estimate_without_a_minimum_in_the_readings() {
        let mut fit = SourceFit::default();
        for k in 0..100 {
            let x = 0.01 * k as f64;
            fit.add(x, 0.5 * x, 3.0 - x);
        }
        assert_eq!(fit.estimate(), None);
    }
}
