//! The closed loop of a [`Scenario`]: objective → measurement → (filter) → law → limits →
//! unicycle, in `continuous` mode (the law inside a fixed-step RK4, the paper's simulations)
//! or `sampled` mode (the [`Controller`](crate::Controller) at `rate_hz`, commands held between samples, the
//! unicycle's arcs integrated exactly).
//!
//! [`continuous`] holds the fused RK4 engine (its stage chain is written out: the `table1`
//! benchmark measured the generic loop slower), for one run or several in lock step,
//! [`lanes`] runs such groups ([`run_lanes`]), [`sampled`] is the sampled-data engine, and
//! [`summary`] what a run reports.

use crate::integrate::StepPlan;
use crate::law::RestPhase;
use crate::objective::{Field, Objective};
use crate::orbit::OrbitCentre;
use crate::scenario::{ControlMode, Scenario, ScenarioError};
use crate::with_field;

mod continuous;
mod lanes;
mod measure;
mod preflight;
mod sampled;
mod stand;
mod summary;

pub use crate::estimate::SourceEstimate;
pub use lanes::{lane_key, run_lanes, LaneError, LaneKey, LANES};
pub use preflight::preflight;
use sampled::Sampled;
pub use stand::stand_still;
pub use summary::{Summary, SummaryBuilder, CONVERGENCE_TOLERANCE, REST_WINDOW};

/// The loop's state at one instant (a CSV row).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Sample {
    /// Time t, s.
    pub time: f64,
    /// Position x, m.
    pub x: f64,
    /// Position y, m.
    pub y: f64,
    /// Heading θ, rad.
    pub theta: f64,
    /// The true objective at (x, y).
    #[serde(rename = "J")]
    pub j: f64,
    /// What the controller sees: delayed, noisy, quantised J.
    #[serde(rename = "J_measured")]
    pub j_measured: f64,
    /// The speed applied to the robot.
    pub v: f64,
    /// The high-pass filter's state (0 without the filter).
    pub h: f64,
    /// The centre of the dither orbit: the position averaged over the last dither period.
    pub x_avg: f64,
    /// The orbit centre's y (`x_avg` is its x), m.
    pub y_avg: f64,
    /// Where the rest supervisor is (seeking without `law.rest = "auto"`); not a CSV column.
    #[serde(skip)]
    pub rest: RestPhase,
    /// The rest supervisor's verdict that the source is getting away; not a CSV column.
    #[serde(skip)]
    pub lost: bool,
    /// Where the source is at this time (it may move); not a CSV column.
    #[serde(skip)]
    pub source: (f64, f64),
    /// The run's estimate of the source while settling or at rest ([`crate::estimate`]); not a
    /// CSV column.
    #[serde(skip)]
    pub estimate: Option<SourceEstimate>,
    /// The distance the robot has travelled since the start, through the orbit window's grid
    /// positions (m); not a CSV column.
    #[serde(skip)]
    pub path: f64,
}

/// Why and when a run was stopped.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Divergence {
    /// Time the run was stopped, s.
    pub time: f64,
    /// Why it was stopped.
    pub reason: DivergenceReason,
}

/// Why a run was stopped as diverged.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DivergenceReason {
    /// The state stopped being a finite number.
    NonFinite,
    /// The centre of the dither orbit went farther from the target than
    /// [`Scenario::divergence_bound`], or the robot itself farther than `sim.divergence_distance`.
    TooFar,
}

/// Where a run is: its time, the steps taken, the largest |v| commanded, and how it stopped.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
struct Progress {
    t: f64,
    steps: u64,
    max_abs_v: f64,
    divergence: Option<Divergence>,
}

/// What every closed-loop engine offers; one per control mode, chosen once per run.
trait Engine: Send {
    fn advance_to(&mut self, t: f64);
    fn sample(&mut self) -> Sample;
    fn progress(&self) -> Progress;
    fn boxed_clone(&self) -> Box<dyn Engine>;
    /// Gains a and c, which may change between steps.
    fn set_gains(&mut self, a: f64, c: f64);
    /// The dynamic state (what a fresh engine of the same scenario lacks).
    fn save(&self) -> serde_json::Value;
    fn load(&mut self, state: serde_json::Value) -> Result<(), serde_json::Error>;
}

/// Several runs advanced in lock step (lanes), each sampled on its own.
trait LaneEngine: Send {
    fn advance_to(&mut self, t: f64);
    fn sample(&mut self, lane: usize) -> Sample;
    fn progress(&self, lane: usize) -> Progress;
}

/// Stops a run that left the finite numbers or the allowed disc around the target. The disc
/// of [`Scenario::divergence_bound`] applies to the orbit centre (the dither swings the robot
/// itself far within a period); the robot's own position only has to stay within
/// `sim.divergence_distance`, which catches a finite-time escape inside one period.
#[derive(Debug, Clone, Copy)]
struct Guard {
    xd: f64,
    yd: f64,
    max_distance_squared: f64,
    escape_distance_squared: f64,
}

impl Guard {
    fn new(s: &Scenario, objective: &Objective) -> Self {
        let (xd, yd) = objective.target();
        Self {
            xd,
            yd,
            max_distance_squared: s.divergence_bound().powi(2),
            escape_distance_squared: s.sim.divergence_distance.powi(2),
        }
    }

    /// The guard around a source moved by (dx, dy).
    fn moved_by(&self, (dx, dy): (f64, f64)) -> Self {
        Self {
            xd: self.xd + dx,
            yd: self.yd + dy,
            ..*self
        }
    }

    #[inline(always)]
    fn check(&self, x: f64, y: f64, h: f64) -> Option<DivergenceReason> {
        let d2 = (x - self.xd).powi(2) + (y - self.yd).powi(2);
        if !(d2.is_finite() && h.is_finite()) {
            Some(DivergenceReason::NonFinite)
        } else if d2 > self.escape_distance_squared {
            Some(DivergenceReason::TooFar)
        } else {
            None
        }
    }

    /// Adds a grid position to the orbit and, each time a period completes, checks the
    /// period's mean against the divergence bound.
    #[inline(always)]
    fn track_centre(&self, orbit: &mut OrbitCentre, x: f64, y: f64) -> Option<DivergenceReason> {
        if !orbit.push(x, y) {
            return None;
        }
        let (x, y) = orbit.centre()?;
        self.centre_too_far(x, y)
    }

    /// Whether an orbit centre is beyond the divergence bound.
    #[inline(always)]
    fn centre_too_far(&self, x: f64, y: f64) -> Option<DivergenceReason> {
        let d2 = (x - self.xd).powi(2) + (y - self.yd).powi(2);
        (d2 > self.max_distance_squared).then_some(DivergenceReason::TooFar)
    }
}

/// The continuous engine of `s`, whose field is `field`'s type.
fn single_of<F: crate::objective::Variant>(_field: F, s: &Scenario) -> Option<Box<dyn Engine>> {
    continuous::single::<F>(s)
}

/// Sinusoids re-anchored with sin/cos every this many steps (rotations drift by ~1e-16 a step).
const ANCHOR_EVERY: u64 = 256;

/// Times within this fraction of a step of a grid point `n·h` are that grid point. The step
/// times are always `n·h` (one rounding, never accumulated), so the trajectory does not depend
/// on how often it is sampled.
const GRID_SNAP: f64 = 1e-6;
/// A closed-loop run in progress.
pub struct Simulation {
    engine: Box<dyn Engine>,
    target: (f64, f64),
}

impl Clone for Simulation {
    fn clone(&self) -> Self {
        Self {
            engine: self.engine.boxed_clone(),
            target: self.target,
        }
    }
}

impl Simulation {
    /// Validates the scenario and starts its run at t = 0.
    pub fn new(s: &Scenario) -> Result<Self, ScenarioError> {
        s.validate()?;
        let objective = s.objective();
        let guard = Guard::new(s, &objective);
        let engine = match s.control.mode {
            ControlMode::Continuous => with_field!(objective, f => single_of(f, s)),
            ControlMode::Sampled => Some(Box::new(Sampled::new(s, objective, guard)) as Box<dyn Engine>),
        }
        .ok_or_else(|| ScenarioError::Syntax("the objective changed while it was built".into()))?;
        Ok(Self {
            engine,
            target: objective.target(),
        })
    }

    /// Integrates up to `t` (stops early, at the step that failed, on divergence).
    pub fn advance_to(&mut self, t: f64) {
        self.engine.advance_to(t)
    }

    /// The state now; never contains a non-finite number (a diverged run keeps its last
    /// finite state).
    pub fn sample(&mut self) -> Sample {
        self.engine.sample()
    }

    /// The current time, s.
    pub fn time(&self) -> f64 {
        self.engine.progress().t
    }

    /// Integrator steps taken (RK4 steps, or plant grid steps in sampled mode).
    pub fn steps(&self) -> u64 {
        self.engine.progress().steps
    }

    /// The largest |v| commanded at any step start.
    pub fn max_abs_v(&self) -> f64 {
        self.engine.progress().max_abs_v
    }

    /// When and why the run was stopped, if it diverged.
    pub fn divergence(&self) -> Option<Divergence> {
        self.engine.progress().divergence
    }

    /// The objective's minimiser (xd, yd), m.
    pub fn target(&self) -> (f64, f64) {
        self.target
    }

    /// Changes the gains a and c from now on (the tunable parameters of a running loop).
    pub fn set_gains(&mut self, a: f64, c: f64) {
        self.engine.set_gains(a, c)
    }

    /// The run's dynamic state as bytes: restoring them into a simulation of the same scenario
    /// continues bit-identically. A magic tag, a version and a checksum guard the payload.
    pub fn save_state(&self) -> Vec<u8> {
        crate::snapshot::seal(&self.engine.save())
    }

    /// Restores bytes from [`Simulation::save_state`]; corrupt bytes are an error and leave the
    /// simulation as it was.
    pub fn restore_state(&mut self, bytes: &[u8]) -> Result<(), crate::snapshot::SnapshotError> {
        let value = crate::snapshot::open(bytes)?;
        let mut engine = self.engine.boxed_clone();
        engine
            .load(value)
            .map_err(|e| crate::snapshot::SnapshotError::Mismatch(e.to_string()))?;
        self.engine = engine;
        Ok(())
    }
}

/// Runs a scenario to `sim.t_end`, handing each output row (every `sim.output_interval`, the
/// first at t = 0, a last one at `t_end`) to `on_row`.
pub fn run(s: &Scenario, mut on_row: impl FnMut(&Sample)) -> Result<Summary, ScenarioError> {
    preflight(s)?;
    let mut sim = Simulation::new(s)?;
    let mut summary = SummaryBuilder::for_scenario(s);
    for t in output_times(s.sim.t_end, s.sim.output_interval) {
        sim.advance_to(t);
        let row = sim.sample();
        summary.add(&row);
        on_row(&row);
        if sim.divergence().is_some() {
            break;
        }
    }
    Ok(summary.finish(&sim))
}

/// `0, Δ, 2Δ, …` up to `t_end`, and `t_end` itself when it is not on that grid.
pub fn output_times(t_end: f64, interval: f64) -> impl Iterator<Item = f64> {
    let plan = StepPlan::new(0.0, t_end, interval);
    let last = plan.steps();
    // For intervals like 0.01 (a whole number of rows per second) k / 100 is the double
    // nearest to the decimal time, where k · 0.01 would print as 7.6000000000000005.
    let per_second = 1.0 / interval;
    let whole_per_second = (per_second - per_second.round()).abs() < 1e-9 * per_second;
    (0..=last).map(move |k| match k {
        _ if k == last => t_end,
        _ if whole_per_second => k as f64 / per_second.round(),
        _ => k as f64 * interval,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::law::VelocityLaw;
    use crate::scenario::presets::preset;

    fn scenario(name: &str, set: &[&str]) -> Scenario {
        preset(name).unwrap().with_assignments(set).unwrap()
    }

    #[test]
    fn saved_state_continues_bit_identically() {
        for s in [
            scenario(
                "table1",
                &["measurement.delay=0.0123", "measurement.noise_variance=0.01"],
            ),
            scenario("table2", &["measurement.delay=0.05"]),
            scenario("table1", &["filter.enabled=true", "robot.v_max=500"]),
        ] {
            let mut a = Simulation::new(&s).unwrap();
            a.advance_to(0.37);
            let bytes = a.save_state();
            a.advance_to(1.0);
            let mut b = Simulation::new(&s).unwrap();
            b.restore_state(&bytes).unwrap();
            b.advance_to(1.0);
            assert_eq!(a.sample(), b.sample());
            assert_eq!(a.steps(), b.steps());
        }
    }

    #[test]
    fn corrupt_state_is_rejected_and_changes_nothing() {
        let s = scenario("table1", &[]);
        let mut a = Simulation::new(&s).unwrap();
        a.advance_to(0.1);
        let mut bytes = a.save_state();
        let before = a.sample();
        let last = bytes.len() - 3;
        bytes[last] ^= 0x01;
        assert!(a.restore_state(&bytes).is_err());
        assert!(a.restore_state(b"ESC").is_err());
        assert_eq!(a.sample(), before);
        let other = Simulation::new(&scenario("table2", &[])).unwrap().save_state();
        assert!(a.restore_state(&other).is_err());
    }

    #[test]
    fn output_sampling_does_not_change_the_trajectory() {
        let s = scenario("delay-0.05", &["sim.t_end=2", "filter.enabled=true"]);
        let mut a = Simulation::new(&s).unwrap();
        let mut b = Simulation::new(&s).unwrap();
        for t in output_times(2.0, 0.013) {
            a.advance_to(t);
        }
        b.advance_to(2.0);
        let (sa, sb) = (a.sample(), b.sample());
        assert!(
            (sa.x - sb.x).abs() < 1e-9 && (sa.y - sb.y).abs() < 1e-9,
            "{sa:?} {sb:?}"
        );
    }

    #[test]
    fn sampled_trajectory_does_not_depend_on_the_output_times() {
        let s = scenario("table2", &["measurement.delay=0.031"]);
        let mut a = Simulation::new(&s).unwrap();
        let mut b = Simulation::new(&s).unwrap();
        for t in output_times(30.0, 0.013) {
            a.advance_to(t);
            a.sample();
        }
        b.advance_to(30.0);
        let (sa, sb) = (a.sample(), b.sample());
        assert_eq!((sa.x, sa.y, sa.v, sa.h), (sb.x, sb.y, sb.v, sb.h));
    }

    #[test]
    fn divergence_keeps_the_last_finite_state() {
        let s = scenario("table1", &["measurement.delay=0.0005", "sim.t_end=40"]);
        let mut rows = Vec::new();
        let summary = run(&s, |r| rows.push(*r)).unwrap();
        assert!(summary.diverged && summary.time_to_tolerance.is_none());
        assert!(rows
            .iter()
            .all(|r| [r.x, r.y, r.theta, r.j, r.j_measured, r.v, r.h]
                .iter()
                .all(|v| v.is_finite())));
    }

    #[test]
    fn without_the_filter_h_stays_zero() {
        let mut sim = Simulation::new(&scenario("table1", &[])).unwrap();
        sim.advance_to(0.5);
        assert_eq!(sim.sample().h, 0.0);
        let mut filtered = Simulation::new(&scenario("table1", &["filter.enabled=true"])).unwrap();
        filtered.advance_to(0.5);
        assert!(filtered.sample().h > 0.0);
    }

    #[test]
    fn gains_can_change_between_steps() {
        let s = scenario("table1", &["sim.t_end=1"]);
        let mut a = Simulation::new(&s).unwrap();
        a.advance_to(0.5);
        a.set_gains(0.25, 0.5);
        a.advance_to(0.5 + 1e-9);
        // The dither term halves: v at a dither-period boundary is 2 ω^(3/4) a.
        let v = a.sample().v;
        let law = VelocityLaw::new(crate::law::Order::Third, 0.25, 0.5, 0.001, 1);
        assert!((v - law.dither_speed_amplitude()).abs() < 1.0, "{v}");
    }
}
