//! What the controller sees of J: transport delay, additive Gaussian noise, quantisation,
//! applied in that order (the paper's Simulink Transport Delay and Random Number blocks).

use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

/// A seeded xoshiro256++ generator with Box–Muller normals: the same seed gives the same
/// noise on every platform and build.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NoiseSource {
    state: [u64; 4],
    spare: Option<f64>,
}

impl NoiseSource {
    /// A generator seeded with `seed` (expanded by SplitMix64).
    pub fn new(seed: u64) -> Self {
        let mut s = seed;
        let mut split_mix = || {
            s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = s;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^ (z >> 31)
        };
        Self {
            state: [split_mix(), split_mix(), split_mix(), split_mix()],
            spare: None,
        }
    }

    fn next_u64(&mut self) -> u64 {
        let s = &mut self.state;
        let result = s[0].wrapping_add(s[3]).rotate_left(23).wrapping_add(s[0]);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// Uniform in (0, 1].
    pub fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) + 1) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A standard normal draw.
    pub fn standard_normal(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let radius = (-2.0 * self.uniform().ln()).sqrt();
        let (s, c) = (std::f64::consts::TAU * self.uniform()).sin_cos();
        self.spare = Some(radius * s);
        radius * c
    }
}

/// Zero-mean Gaussian noise of a given variance, each draw held over `sample_time` seconds
/// (draw k covers `[k·Ts, (k+1)·Ts)`), so the sequence does not depend on the integrator step.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct HeldNoise {
    std_dev: f64,
    sample_time: f64,
    source: NoiseSource,
    index: i64,
    value: f64,
    /// The earliest time at which `⌊t/Ts⌋` passes `index` (0 until known): below it the held
    /// value stands, a comparison where the integrator's four stages a step would divide and
    /// round. Derived, so not saved.
    #[serde(skip)]
    next_draw: f64,
}

impl PartialEq for HeldNoise {
    fn eq(&self, other: &Self) -> bool {
        (
            self.std_dev,
            self.sample_time,
            &self.source,
            self.index,
            self.value,
        ) == (
            other.std_dev,
            other.sample_time,
            &other.source,
            other.index,
            other.value,
        )
    }
}

impl HeldNoise {
    /// Noise of `variance`, each draw held `sample_time` s, drawn from `seed`.
    pub fn new(variance: f64, sample_time: f64, seed: u64) -> Self {
        Self {
            std_dev: variance.sqrt(),
            sample_time,
            source: NoiseSource::new(seed),
            index: -1,
            value: 0.0,
            next_draw: 0.0,
        }
    }

    /// The noise at time `t ≥ 0`: draw `⌊t/Ts⌋`; times must not go back past the current
    /// sample.
    #[inline(always)]
    pub fn at(&mut self, t: f64) -> f64 {
        if self.sample_time == 0.0 {
            // A new draw at every call: the sampled mode's one measurement per sample.
            self.value = self.std_dev * self.source.standard_normal();
            self.index += 1;
            return self.value;
        }
        if t >= self.next_draw {
            self.draw_to(t);
        }
        self.value
    }

    /// The earliest time at which the held value may change (0 until the first draw).
    pub fn next_change(&self) -> f64 {
        self.next_draw
    }

    #[cold]
    #[inline(never)]
    fn draw_to(&mut self, t: f64) {
        let k = (t / self.sample_time).floor() as i64;
        while self.index < k {
            self.value = self.std_dev * self.source.standard_normal();
            self.index += 1;
        }
        // The smallest time whose draw is past `index`: ⌊t/Ts⌋ is monotone in t, so the
        // boundary is found from (index + 1)·Ts within a few ulps, exactly as `at` rounds.
        let passes = |t: f64| (t / self.sample_time).floor() as i64 > self.index;
        let mut boundary = (self.index + 1) as f64 * self.sample_time;
        while !passes(boundary) {
            boundary = boundary.next_up();
        }
        while passes(boundary.next_down()) {
            boundary = boundary.next_down();
        }
        self.next_draw = boundary;
    }
}

/// A transport delay of any τ ≥ 0 on a signal recorded at increasing times, with linear
/// interpolation between records and the initial value before τ (as Simulink's block).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TransportDelay {
    delay: f64,
    initial: f64,
    /// Time of the very first record: before it is τ old the output is `initial`.
    first: Option<f64>,
    history: VecDeque<(f64, f64)>,
}

impl TransportDelay {
    /// A delay line that outputs `initial` until the first record is τ old.
    pub fn new(delay: f64, initial: f64) -> Self {
        Self {
            delay,
            initial,
            first: None,
            history: VecDeque::with_capacity(1024),
        }
    }

    /// Records the signal's value at `t` (after the last record).
    pub fn record(&mut self, t: f64, value: f64) {
        self.first.get_or_insert(t);
        self.history.push_back((t, value));
    }

    /// The delayed signal at `t`, where `current` is the signal's value at `t` itself (used when
    /// τ is shorter than the spacing of the records). Queries must not go back in time: records
    /// older than the one before `t − τ` are dropped.
    pub fn output(&mut self, t: f64, current: f64) -> f64 {
        self.at(t - self.delay, t, current)
    }

    /// The signal at `s ≤ t` (`current` its value at `t`), the initial value before the first
    /// record; records older than the one before `s` are dropped.
    pub fn at(&mut self, s: f64, t: f64, current: f64) -> f64 {
        match self.first {
            Some(first) if s >= first => {}
            _ => return self.initial,
        }
        while self.history.len() > 1 && self.history[1].0 <= s {
            self.history.pop_front();
        }
        let (t0, v0) = self.history[0];
        // A query a rounding error before the oldest kept record (the same instant computed
        // two ways) gets that record, not the initial value.
        if s <= t0 {
            return v0;
        }
        let (t1, v1) = self.history.get(1).copied().unwrap_or((t, current));
        if t1 <= t0 {
            return v0;
        }
        v0 + (v1 - v0) * ((s - t0) / (t1 - t0))
    }
}

/// A sensor that delivers samples at a fixed rate, each showing the signal as it was a random
/// age ago (a pose `delay + U(0, jitter)` old, as odometry arrives over a network), held until
/// the next sample. Sample k is taken at `k / rate`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JitteredSampler {
    period: f64,
    delay: f64,
    jitter: f64,
    source: NoiseSource,
    next: u64,
    held: f64,
}

impl JitteredSampler {
    /// Samples at `rate_hz`, each `delay + U(0, jitter)` s old, the ages drawn from `seed`.
    pub fn new(rate_hz: f64, delay: f64, jitter: f64, seed: u64) -> Self {
        Self {
            period: 1.0 / rate_hz,
            delay,
            jitter,
            // A stream of its own, so that adding jitter leaves the noise draws unchanged.
            source: NoiseSource::new(seed ^ 0x6A09_E667_F3BC_C908),
            next: 0,
            held: f64::NAN,
        }
    }

    /// The oldest age a sample can have.
    pub fn max_age(&self) -> f64 {
        self.delay + self.jitter
    }

    /// The held sample at `t`, taking the samples due by then from `history` (which records
    /// the signal; `current` is its value at `t`).
    pub fn sample(&mut self, history: &mut TransportDelay, t: f64, current: f64) -> f64 {
        while self.next as f64 * self.period <= t + 1e-9 * self.period {
            let taken = self.next as f64 * self.period;
            let age = self.delay + self.jitter * self.source.uniform();
            self.held = history.at((taken - age).min(t), t, current);
            self.next += 1;
        }
        self.held
    }
}

/// Rounds to the nearest multiple of `quantum` (0 disables).
#[inline]
pub fn quantise(value: f64, quantum: f64) -> f64 {
    if quantum > 0.0 {
        (value / quantum).round() * quantum
    } else {
        value
    }
}

/// A sensor's first-order lag `ẏ = (J − y)/T`, advanced exactly over each interval with J
/// held at its new value (a photoresistor's rise and fall, 20–30 ms for a GL5528).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SensorLag {
    time_constant: f64,
    value: f64,
    time: f64,
}

impl SensorLag {
    /// A lag of time constant `time_constant` (s), settled at `initial`.
    pub fn new(time_constant: f64, initial: f64) -> Self {
        Self {
            time_constant,
            value: initial,
            time: 0.0,
        }
    }

    /// The lagged value at `t` for the true value `j` at `t` (times must not go back).
    pub fn advance(&mut self, t: f64, j: f64) -> f64 {
        if t > self.time {
            self.value += (j - self.value) * -(-(t - self.time) / self.time_constant).exp_m1();
            self.time = t;
        }
        self.value
    }
}

/// The measurement path from the true J to the controller's input.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeasurementChain {
    /// The transport delay line (also the sampler's history).
    pub delay: Option<TransportDelay>,
    /// Additive held Gaussian noise.
    pub noise: Option<HeldNoise>,
    /// J is rounded to a multiple of this (0: off).
    pub quantum: f64,
    /// A sensor sampled at its own rate with a random age (the delay line is its history).
    #[serde(default)]
    pub sampler: Option<JitteredSampler>,
    /// The sensor's first-order lag, before everything else.
    #[serde(default)]
    pub lag: Option<SensorLag>,
}

impl MeasurementChain {
    /// The measured J at `t` for the true value `j` at `t`.
    pub fn measure(&mut self, t: f64, j: f64) -> f64 {
        let j = self.lagged(t, j);
        let delayed = match (&mut self.delay, &mut self.sampler) {
            (Some(d), Some(sampler)) => sampler.sample(d, t, j),
            (Some(d), None) => d.output(t, j),
            (None, _) => j,
        };
        let noisy = match &mut self.noise {
            Some(n) => delayed + n.at(t),
            None => delayed,
        };
        quantise(noisy, self.quantum)
    }

    /// Records the true J at an accepted time point (feeds the delay line).
    pub fn record(&mut self, t: f64, j: f64) {
        let j = self.lagged(t, j);
        if let Some(d) = &mut self.delay {
            d.record(t, j);
        }
    }

    /// Whether J passes unchanged: no delay, noise, quantisation, sampler or lag.
    pub fn is_ideal(&self) -> bool {
        self.delay.is_none()
            && self.noise.is_none()
            && self.quantum == 0.0
            && self.sampler.is_none()
            && self.lag.is_none()
    }

    fn lagged(&mut self, t: f64, j: f64) -> f64 {
        match &mut self.lag {
            Some(lag) => lag.advance(t, j),
            None => j,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn noise_has_the_requested_variance_and_is_reproducible() {
        let mut n = HeldNoise::new(0.02, 1.0, 7);
        let draws: Vec<f64> = (0..200_000).map(|k| n.at(f64::from(k))).collect();
        let mean = draws.iter().sum::<f64>() / draws.len() as f64;
        let var = draws.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / draws.len() as f64;
        assert!(mean.abs() < 1e-3, "{mean}");
        assert!((var - 0.02).abs() < 5e-4, "{var}");
        let mut again = HeldNoise::new(0.02, 1.0, 7);
        assert_eq!(again.at(0.0), draws[0]);
        assert_ne!(HeldNoise::new(0.02, 1.0, 8).at(0.0), draws[0]);
    }

    #[test]
    fn noise_is_held_over_its_sample_time() {
        let mut n = HeldNoise::new(1.0, 0.1, 1);
        let a = n.at(0.0);
        assert_eq!(n.at(0.0999), a);
        assert_ne!(n.at(0.1), a);
    }

    #[test]
    fn held_noise_changes_exactly_where_the_time_over_its_sample_time_passes_an_integer() {
        for sample_time in [0.01, 0.1, 1.0 / 3.0, 1e-5] {
            let mut source = NoiseSource::new(5);
            let draws: Vec<f64> = (0..=1000).map(|_| 0.3 * source.standard_normal()).collect();
            let mut times: Vec<f64> = Vec::new();
            for k in 0..1000 {
                let mut t = k as f64 * sample_time;
                for _ in 0..3 {
                    t = t.next_down();
                }
                for _ in 0..7 {
                    times.push(t.max(0.0));
                    t = t.next_up();
                }
            }
            let mut noise = HeldNoise::new(0.09, sample_time, 5);
            for t in times {
                let k = (t / sample_time).floor() as usize;
                assert_eq!(
                    noise.at(t).to_bits(),
                    draws[k].to_bits(),
                    "Ts = {sample_time}, t = {t:e}"
                );
            }
        }
    }

    #[test]
    fn delay_interpolates_and_holds_the_initial_value() {
        // Signal sin(t) recorded every 0.01 s, delayed by 0.123 s (not a multiple of 0.01).
        let mut d = TransportDelay::new(0.123, 5.0);
        assert_eq!(d.output(0.0, 0.0), 5.0);
        for k in 0..=100 {
            let t = 0.01 * f64::from(k);
            d.record(t, t.sin());
            let out = d.output(t, t.sin());
            if t >= 0.123 {
                assert!((out - (t - 0.123).sin()).abs() < 2e-5, "{t}");
            } else {
                assert_eq!(out, 5.0);
            }
        }
    }

    #[test]
    fn delay_shorter_than_the_record_spacing_uses_the_current_value() {
        let mut d = TransportDelay::new(0.25, 0.0);
        d.record(0.0, 0.0);
        d.record(1.0, 1.0);
        // Between records at 1.0 (value 1) and the current time 2.0 (value 3).
        assert!((d.output(2.0, 3.0) - 2.5).abs() < 1e-12);
    }

    #[test]
    fn a_query_a_rounding_error_back_keeps_the_signal() {
        let mut d = TransportDelay::new(0.05, -1.0);
        for k in 0..=20 {
            d.record(0.01 * f64::from(k), f64::from(k));
        }
        assert!((d.output(0.12, 12.0) - 7.0).abs() < 1e-9);
        // The same instant again, one rounding error earlier.
        assert!((d.output(0.12 - 1e-17 - f64::EPSILON * 0.12, 12.0) - 7.0).abs() < 1e-9);
        assert_eq!(d.output(0.0499, 0.0), -1.0);
    }

    #[test]
    fn a_jittered_sampler_holds_each_sample_at_its_random_age() {
        // The signal s(t) = t recorded every 1 ms; samples at 50 Hz, 5–25 ms old.
        let mut sampler = JitteredSampler::new(50.0, 0.005, 0.02, 3);
        let mut history = TransportDelay::new(sampler.max_age(), 0.0);
        let mut ages = Vec::new();
        for k in 0..=10_000 {
            let t = k as f64 * 1e-3;
            history.record(t, t);
            let held = sampler.sample(&mut history, t, t);
            let taken = (t * 50.0 + 1e-9).floor() / 50.0;
            if taken >= 0.03 {
                let age = taken - held;
                assert!(
                    (0.005 - 1e-12..=0.025 + 1e-12).contains(&age),
                    "t = {t}: age {age}"
                );
                if (t - taken).abs() < 1e-12 {
                    ages.push(age);
                }
            }
        }
        let mean = ages.iter().sum::<f64>() / ages.len() as f64;
        assert!((mean - 0.015).abs() < 5e-4, "{mean}");
        assert!(ages.iter().any(|a| *a < 0.007) && ages.iter().any(|a| *a > 0.023));
    }

    #[test]
    fn quantisation_rounds() {
        assert_eq!(quantise(0.123, 0.05), 0.1);
        assert_eq!(quantise(0.126, 0.0), 0.126);
    }
}
