//! Building continuous engines from scenarios, and the engine traits they serve: [`Engine`]
//! (one run, with gains and snapshots) and [`LaneEngine`] (lanes).

use super::Continuous;
use crate::integrate::Phasor;
use crate::law::VelocityLaw;
use crate::measurement::MeasurementChain;
use crate::objective::Variant;
use crate::orbit::{OrbitCentre, OrbitLanes};
use crate::scenario::Scenario;
use crate::simulate::measure::{measurement_chain, Ideal, Measure, MeasurePath, Noisy};
use crate::simulate::{Engine, Guard, LaneEngine, Progress, Sample};
use crate::unicycle::Limits;

/// The measurement path of a run starting at J = `j0`, if the run's path is of this type.
trait MeasureOf: Measure {
    fn of(s: &Scenario, j0: f64) -> Option<Self>;
}

impl MeasureOf for Ideal {
    fn of(s: &Scenario, j0: f64) -> Option<Self> {
        measurement_chain(s, j0).is_ideal().then_some(Ideal)
    }
}

impl MeasureOf for Noisy {
    fn of(s: &Scenario, j0: f64) -> Option<Self> {
        Noisy::of(&measurement_chain(s, j0))
    }
}

impl MeasureOf for MeasurementChain {
    fn of(s: &Scenario, j0: f64) -> Option<Self> {
        Some(measurement_chain(s, j0))
    }
}

/// A `Vec` of exactly `N` items as an array.
fn exactly<T, const N: usize>(items: Vec<T>) -> Option<[T; N]> {
    items.try_into().ok()
}

/// The engine of `N` lane-compatible scenarios: `None` if one's field or measurement path is
/// not of the engine's type (the caller checked their [`super::super::LaneKey`]s).
fn assemble<F, M, const FILTER: bool, const LIMITED: bool, const N: usize>(
    scenarios: &[&Scenario; N],
) -> Option<Continuous<F, M, FILTER, LIMITED, N>>
where
    F: Variant,
    M: MeasureOf,
{
    let first = scenarios[0];
    let (mut fields, mut measures, mut guards) = (Vec::new(), Vec::new(), Vec::new());
    for s in scenarios {
        let objective = s.objective();
        let field = F::of(&objective)?;
        measures.push(M::of(s, field.value(s.robot.x0, s.robot.y0))?);
        fields.push(field);
        guards.push(Guard {
            xd: 0.0,
            yd: 0.0,
            ..Guard::new(s, &objective)
        });
    }
    let fields: [F; N] = exactly(fields)?;
    let laws: [VelocityLaw; N] = scenarios.map(Scenario::velocity_law);
    let limits = first.limits();
    let step = first.step();
    let turn_rate = Limits::limit(first.law.omega, limits.omega_max, limits.omega_quantum);
    let mut engine = Continuous {
        fields: F::side_by_side(&fields),
        offset: fields.map(|f| f.offset()),
        target: fields.map(|f| f.target()),
        measure: M::side_by_side(exactly(measures)?),
        order: laws[0].order,
        laws,
        feedback_gain: [0.0; N],
        dither_gain: [0.0; N],
        compensation_cos: laws.map(|law| law.compensation().0),
        compensation_sin: laws.map(|law| law.compensation().1),
        v_max: scenarios.map(|s| s.robot.v_max),
        v_quantum: scenarios.map(|s| s.robot.v_quantum),
        e: scenarios.map(|s| s.filter.e),
        guards: exactly(guards)?,
        runs: [Progress::default(); N],
        steps: [0; N],
        max_abs_v: [0.0; N],
        orbits: OrbitLanes::new(laws[0].dither_period(), step),
        live: [true; N],
        stopped: [None; N],
        x: scenarios.map(|s| s.robot.x0 - s.objective.xd),
        y: scenarios.map(|s| s.robot.y0 - s.objective.yd),
        filter_state: scenarios.map(|s| if FILTER { s.filter.h0 } else { 0.0 }),
        step,
        clock: 0.0,
        grid_index: 0,
        dither: Phasor::new(laws[0].dither_frequency, 0.0, 0.5 * step),
        heading: Phasor::new(turn_rate, first.robot.theta0, 0.5 * step),
    };
    for l in 0..N {
        engine.refresh_gains(l);
    }
    engine.orbits.push(&engine.x, &engine.y);
    Some(engine)
}

/// Calls `$build!(measurement path, FILTER, LIMITED)` for the configuration of `$s` (the
/// configuration every lane of a group shares).
macro_rules! by_configuration {
    ($s:expr, $build:ident) => {{
        let s: &Scenario = $s;
        macro_rules! by_limits {
            ($m:ty, $filter:literal) => {
                if s.limits() != Limits::NONE {
                    $build!($m, $filter, true)
                } else {
                    $build!($m, $filter, false)
                }
            };
        }
        macro_rules! by_filter {
            ($m:ty) => {
                if s.filter.enabled {
                    by_limits!($m, true)
                } else {
                    by_limits!($m, false)
                }
            };
        }
        match MeasurePath::of(s) {
            MeasurePath::Ideal => by_filter!(Ideal),
            MeasurePath::NoiseOnly => by_filter!(Noisy),
            MeasurePath::Chain => by_filter!(MeasurementChain),
        }
    }};
}

/// The engine of one run whose field is of type `F` (`None` if it is not).
pub(in crate::simulate) fn single<F: Variant>(s: &Scenario) -> Option<Box<dyn Engine>> {
    macro_rules! build {
        ($m:ty, $filter:literal, $limited:literal) => {
            assemble::<F, $m, $filter, $limited, 1>(&[s]).map(|e| Box::new(e) as Box<dyn Engine>)
        };
    }
    by_configuration!(s, build)
}

/// The engine of `N` lane-compatible runs whose fields are of type `F` (`None` if one is not).
pub(in crate::simulate) fn lanes_of<F: Variant, const N: usize>(
    scenarios: &[&Scenario; N],
) -> Option<Box<dyn LaneEngine>> {
    macro_rules! build {
        ($m:ty, $filter:literal, $limited:literal) => {
            assemble::<F, $m, $filter, $limited, N>(scenarios).map(|e| Box::new(e) as Box<dyn LaneEngine>)
        };
    }
    by_configuration!(scenarios[0], build)
}

impl<F: Variant, M: Measure, const FILTER: bool, const LIMITED: bool, const N: usize> LaneEngine
    for Continuous<F, M, FILTER, LIMITED, N>
{
    fn advance_to(&mut self, t: f64) {
        Continuous::advance_to(self, t)
    }
    fn sample(&mut self, lane: usize) -> Sample {
        self.sample_lane(lane)
    }
    fn progress(&self, lane: usize) -> Progress {
        self.progress_of(lane)
    }
}

impl<F: Variant, M: Measure, const FILTER: bool, const LIMITED: bool> Engine
    for Continuous<F, M, FILTER, LIMITED, 1>
{
    fn advance_to(&mut self, t: f64) {
        Continuous::advance_to(self, t)
    }
    fn sample(&mut self) -> Sample {
        self.sample_lane(0)
    }
    fn progress(&self) -> Progress {
        self.progress_of(0)
    }
    fn boxed_clone(&self) -> Box<dyn Engine> {
        Box::new(self.clone())
    }
    fn set_gains(&mut self, a: f64, c: f64) {
        self.laws[0].a = a;
        self.laws[0].c = c;
        self.refresh_gains(0);
    }
    fn save(&self) -> serde_json::Value {
        serde_json::json!({
            "run": self.progress_of(0), "grid_index": self.grid_index,
            "state": [self.x[0], self.y[0], self.filter_state[0]],
            "measure": M::lane(&self.measure, 0), "a": self.laws[0].a, "c": self.laws[0].c,
            "orbit": self.orbits.lane(0),
        })
    }
    fn load(&mut self, v: serde_json::Value) -> Result<(), serde_json::Error> {
        #[derive(serde::Deserialize)]
        struct Saved<M> {
            run: Progress,
            grid_index: u64,
            state: [f64; 3],
            measure: M,
            a: f64,
            c: f64,
            orbit: OrbitCentre,
        }
        let saved: Saved<M> = serde_json::from_value(v)?;
        self.clock = saved.run.t;
        self.live = [saved.run.divergence.is_none()];
        self.stopped = [None];
        self.grid_index = saved.grid_index;
        [self.x[0], self.y[0], self.filter_state[0]] = saved.state;
        self.runs = [saved.run];
        self.steps = [saved.run.steps];
        self.max_abs_v = [saved.run.max_abs_v];
        self.measure = M::side_by_side([saved.measure]);
        self.orbits = OrbitLanes::from(&saved.orbit);
        self.set_gains(saved.a, saved.c);
        Ok(())
    }
}
