//! The measurement path as the integrator sees it: ideal (J itself), additive noise alone
//! (its one stage inlined), or the whole [`MeasurementChain`]; and `N` paths side by side for
//! lanes.

use crate::measurement::{HeldNoise, JitteredSampler, MeasurementChain, SensorLag, TransportDelay};
use crate::objective::Field;
use crate::scenario::Scenario;

/// The measurement path inside the integrator: ideal (J itself), noise alone, or a
/// [`MeasurementChain`]; and `N` of them side by side for lanes.
pub(super) trait Measure:
    Clone + Send + serde::Serialize + serde::de::DeserializeOwned + 'static
{
    /// J passes unchanged: the integrator may then fold J's constant offset out of the chain.
    const IDEAL: bool;
    /// `record` feeds a delay line (otherwise it does nothing).
    const RECORDS: bool;
    /// `N` paths, one per lane.
    type Lanes<const N: usize>: Clone + Send + 'static;
    fn measure(&mut self, t: f64, j: f64) -> f64;
    fn record(&mut self, t: f64, j: f64);
    fn side_by_side<const N: usize>(paths: [Self; N]) -> Self::Lanes<N>;
    fn lane<const N: usize>(lanes: &Self::Lanes<N>, l: usize) -> &Self;
    fn lane_mut<const N: usize>(lanes: &mut Self::Lanes<N>, l: usize) -> &mut Self;
    /// Every lane's `measure(t, j[l])`.
    fn measure_lanes<const N: usize>(lanes: &mut Self::Lanes<N>, t: f64, j: &[f64; N]) -> [f64; N];
}

/// The lanes of a path with no lane-wide shortcut: one path per lane.
macro_rules! lane_by_lane {
    () => {
        type Lanes<const N: usize> = [Self; N];
        fn side_by_side<const N: usize>(paths: [Self; N]) -> [Self; N] {
            paths
        }
        fn lane<const N: usize>(lanes: &[Self; N], l: usize) -> &Self {
            &lanes[l]
        }
        fn lane_mut<const N: usize>(lanes: &mut [Self; N], l: usize) -> &mut Self {
            &mut lanes[l]
        }
        #[inline(always)]
        fn measure_lanes<const N: usize>(lanes: &mut [Self; N], t: f64, j: &[f64; N]) -> [f64; N] {
            let mut measured = [0.0; N];
            for l in 0..N {
                measured[l] = lanes[l].measure(t, j[l]);
            }
            measured
        }
    };
}

#[derive(Clone, Copy, serde::Serialize, serde::Deserialize)]
pub(super) struct Ideal;

impl Measure for Ideal {
    const IDEAL: bool = true;
    const RECORDS: bool = false;
    #[inline(always)]
    fn measure(&mut self, _t: f64, j: f64) -> f64 {
        j
    }
    #[inline(always)]
    fn record(&mut self, _t: f64, _j: f64) {}
    lane_by_lane!();
}

impl Measure for MeasurementChain {
    const IDEAL: bool = false;
    const RECORDS: bool = true;
    #[inline(always)]
    fn measure(&mut self, t: f64, j: f64) -> f64 {
        MeasurementChain::measure(self, t, j)
    }
    #[inline(always)]
    fn record(&mut self, t: f64, j: f64) {
        MeasurementChain::record(self, t, j)
    }
    lane_by_lane!();
}

/// A [`MeasurementChain`] of additive noise alone, its one stage inlined into the integrator's
/// (saved as the chain it is).
#[derive(Clone, serde::Serialize, serde::Deserialize)]
#[serde(into = "MeasurementChain", try_from = "MeasurementChain")]
pub(super) struct Noisy(HeldNoise);

impl Noisy {
    /// The chain's noise, if noise is all it has.
    pub(super) fn of(chain: &MeasurementChain) -> Option<Self> {
        let noise_only = chain.delay.is_none() && chain.sampler.is_none() && chain.quantum == 0.0;
        noise_only.then(|| chain.noise.clone().map(Noisy)).flatten()
    }
}

impl From<Noisy> for MeasurementChain {
    fn from(noisy: Noisy) -> Self {
        MeasurementChain {
            delay: None,
            noise: Some(noisy.0),
            quantum: 0.0,
            sampler: None,
            lag: None,
        }
    }
}

impl TryFrom<MeasurementChain> for Noisy {
    type Error = &'static str;
    fn try_from(chain: MeasurementChain) -> Result<Self, Self::Error> {
        Noisy::of(&chain).ok_or("a measurement chain with more than noise")
    }
}

impl Measure for Noisy {
    const IDEAL: bool = false;
    const RECORDS: bool = false;
    type Lanes<const N: usize> = NoisyLanes<N>;
    /// As the chain: `j + noise(t)`, quantisation off.
    #[inline(always)]
    fn measure(&mut self, t: f64, j: f64) -> f64 {
        j + self.0.at(t)
    }
    #[inline(always)]
    fn record(&mut self, _t: f64, _j: f64) {}
    fn side_by_side<const N: usize>(paths: [Self; N]) -> NoisyLanes<N> {
        NoisyLanes {
            paths,
            value: [0.0; N],
            next_change: f64::NEG_INFINITY,
        }
    }
    fn lane<const N: usize>(lanes: &NoisyLanes<N>, l: usize) -> &Self {
        &lanes.paths[l]
    }
    fn lane_mut<const N: usize>(lanes: &mut NoisyLanes<N>, l: usize) -> &mut Self {
        // The lane may draw ahead of the held values: take them afresh at the next step.
        lanes.next_change = f64::NEG_INFINITY;
        &mut lanes.paths[l]
    }
    #[inline(always)]
    fn measure_lanes<const N: usize>(lanes: &mut NoisyLanes<N>, t: f64, j: &[f64; N]) -> [f64; N] {
        if t >= lanes.next_change {
            lanes.refresh(t);
        }
        let mut measured = [0.0; N];
        for l in 0..N {
            measured[l] = j[l] + lanes.value[l];
        }
        measured
    }
}

/// Noise of `N` lanes: each lane's held value, and the first time any of them changes, so
/// that a stage adds the values with one comparison for all lanes.
#[derive(Clone)]
pub(super) struct NoisyLanes<const N: usize> {
    paths: [Noisy; N],
    value: [f64; N],
    next_change: f64,
}

impl<const N: usize> NoisyLanes<N> {
    #[cold]
    #[inline(never)]
    fn refresh(&mut self, t: f64) {
        for l in 0..N {
            self.value[l] = self.paths[l].0.at(t);
        }
        self.next_change = self
            .paths
            .iter()
            .map(|p| p.0.next_change())
            .fold(f64::INFINITY, f64::min);
    }
}

/// Which measurement path the integrator is compiled for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(super) enum MeasurePath {
    Ideal,
    NoiseOnly,
    Chain,
}

impl MeasurePath {
    pub(super) fn of(s: &Scenario) -> Self {
        let j0 = s.objective().value(s.robot.x0, s.robot.y0);
        let chain = measurement_chain(s, j0);
        if chain.is_ideal() {
            MeasurePath::Ideal
        } else if Noisy::of(&chain).is_some() {
            MeasurePath::NoiseOnly
        } else {
            MeasurePath::Chain
        }
    }
}

pub(super) fn measurement_chain(s: &Scenario, j0: f64) -> MeasurementChain {
    let m = &s.measurement;
    let sampler = (m.sample_rate_hz > 0.0)
        .then(|| JitteredSampler::new(m.sample_rate_hz, m.delay, m.delay_jitter, m.seed));
    let history = sampler.as_ref().map_or(m.delay, JitteredSampler::max_age);
    let mut chain = MeasurementChain {
        delay: (m.delay > 0.0 || sampler.is_some()).then(|| TransportDelay::new(history, j0)),
        noise: (m.noise_variance > 0.0)
            .then(|| HeldNoise::new(m.noise_variance, m.noise_sample_time, m.seed)),
        quantum: m.quantum,
        sampler,
        lag: (m.lag > 0.0).then(|| SensorLag::new(m.lag, j0)),
    };
    chain.record(0.0, j0);
    chain
}
