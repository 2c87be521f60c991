//! Runs in lock step on one core: a sweep's runs that share the time grid, the dither and the
//! heading advance together, [`LANES`] at a time, each lane its own field, gains, limits,
//! noise and start. A single run's RK4 chain waits on the floating-point latency at every
//! operation; lanes fill those waits with the other runs' independent chains. Each lane does
//! exactly what the run alone does, so [`run_lanes`] gives bit for bit what [`super::run`]
//! gives for each scenario.

use super::continuous;
use super::measure::MeasurePath;
use super::{output_times, LaneEngine, Sample, Summary, SummaryBuilder};
use crate::objective::Objective;
use crate::scenario::{ControlMode, Scenario, ScenarioError};
use crate::unicycle::Limits;
use crate::with_field;

/// Runs advanced together by [`run_lanes`].
pub const LANES: usize = 16;

/// What runs must share to advance in one group: control mode continuous, the same step,
/// dither frequency, executed turn rate, θ0, end time and output interval, the same field
/// type and law order, and the same structure (filter, limits, measurement path: ideal, noise alone or
/// a chain). Runs with equal keys
/// may run together; `lane_key` is `None` for a run that runs alone (sampled mode).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct LaneKey {
    step: u64,
    dither_frequency: u64,
    turn_rate: u64,
    theta0: u64,
    t_end: u64,
    output_interval: u64,
    field: u8,
    order: crate::law::Order,
    filter: bool,
    limited: bool,
    measure: MeasurePath,
}

impl LaneKey {
    /// The first part in which `other` differs, as the scenario keys that set it.
    fn difference(&self, other: &LaneKey) -> Option<&'static str> {
        [
            (self.step != other.step, "sim.step (or law.epsilon)"),
            (
                self.dither_frequency != other.dither_frequency,
                "law.epsilon / law.kappa",
            ),
            (
                self.turn_rate != other.turn_rate,
                "law.omega / robot.omega_max / robot.omega_quantum",
            ),
            (self.theta0 != other.theta0, "robot.theta0"),
            (self.t_end != other.t_end, "sim.t_end"),
            (
                self.output_interval != other.output_interval,
                "sim.output_interval",
            ),
            (self.field != other.field, "objective.kind"),
            (self.order != other.order, "law.order"),
            (self.filter != other.filter, "filter.enabled"),
            (
                self.limited != other.limited,
                "robot.v_max / robot.v_quantum (limits on or off)",
            ),
            (
                self.measure != other.measure,
                "measurement path (ideal, noise alone, or delay/quantum/sampler)",
            ),
        ]
        .into_iter()
        .find_map(|(differs, keys)| differs.then_some(keys))
    }
}

/// The lane key of a valid scenario; `None` when it runs alone (sampled mode).
pub fn lane_key(s: &Scenario) -> Option<LaneKey> {
    if s.control.mode != ControlMode::Continuous {
        return None;
    }
    let objective = s.objective();
    let limits = s.limits();
    let field = match objective {
        Objective::Quadratic(_) => 0,
        Objective::Quartic(_) => 1,
        Objective::Sextic(_) => 2,
        Objective::Octic(_) => 3,
        Objective::Light(_) => 4,
    };
    Some(LaneKey {
        step: s.step().to_bits(),
        dither_frequency: s.velocity_law().dither_frequency.to_bits(),
        turn_rate: Limits::limit(s.law.omega, limits.omega_max, limits.omega_quantum).to_bits(),
        theta0: s.robot.theta0.to_bits(),
        t_end: s.sim.t_end.to_bits(),
        output_interval: s.sim.output_interval.to_bits(),
        field,
        order: s.law.order,
        filter: s.filter.enabled,
        limited: limits != Limits::NONE,
        measure: MeasurePath::of(s),
    })
}

/// Why a group of runs cannot run in lock step.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LaneError {
    /// A run's scenario is invalid.
    #[error("run {run} of the group: {source}")]
    Scenario {
        /// Its place in the group.
        run: usize,
        /// What is wrong with it.
        source: ScenarioError,
    },
    /// A run does not share what lanes must share with the group's first.
    #[error(
        "run {run} of the group cannot run in lock step with the first: its {keys} differ; group runs by \
         `lane_key`, or run it alone"
    )]
    Incompatible {
        /// Its place in the group.
        run: usize,
        /// The scenario keys that differ.
        keys: &'static str,
    },
    /// A run in sampled mode, which runs alone.
    #[error("run {run} of the group is in control.mode = \"sampled\", which runs alone (`esc_core::run`)")]
    Sampled {
        /// Its place in the group.
        run: usize,
    },
    /// No runs, or more than [`LANES`].
    #[error("a group of {0} runs: lanes take 1 to {LANES}")]
    Size(usize),
}

/// Runs up to [`LANES`] scenarios with equal [`lane_key`]s in lock step, handing each output
/// row to `on_row` with the run's place in `scenarios`; returns their summaries, each equal
/// to what [`super::run`] returns for that scenario. A run that diverges stops in its lane
/// (the others go on).
pub fn run_lanes(
    scenarios: &[Scenario],
    mut on_row: impl FnMut(usize, &Sample),
) -> Result<Vec<Summary>, LaneError> {
    let n = scenarios.len();
    if n == 0 || n > LANES {
        return Err(LaneError::Size(n));
    }
    let mut first_key = None;
    for (run, s) in scenarios.iter().enumerate() {
        s.validate()
            .map_err(|source| LaneError::Scenario { run, source })?;
        let key = lane_key(s).ok_or(LaneError::Sampled { run })?;
        let first = *first_key.get_or_insert(key);
        if let Some(keys) = first.difference(&key) {
            return Err(LaneError::Incompatible { run, keys });
        }
    }
    // A short group fills its lanes with copies of its last run, whose rows are not reported.
    let group: [&Scenario; LANES] = std::array::from_fn(|l| &scenarios[l.min(n - 1)]);
    let mut engine = lane_engine(&group).ok_or(LaneError::Incompatible {
        run: 0,
        keys: "objective.kind",
    })?;
    let mut summaries: Vec<SummaryBuilder> = scenarios.iter().map(SummaryBuilder::for_scenario).collect();
    let mut running = vec![true; n];
    let first = &scenarios[0];
    for t in output_times(first.sim.t_end, first.sim.output_interval) {
        engine.advance_to(t);
        for (l, summary) in summaries.iter_mut().enumerate() {
            if !running[l] {
                continue;
            }
            let row = engine.sample(l);
            summary.add(&row);
            on_row(l, &row);
            running[l] = engine.progress(l).divergence.is_none();
        }
        if !running.contains(&true) {
            break;
        }
    }
    Ok(summaries
        .iter()
        .enumerate()
        .map(|(l, summary)| summary.finish_run(&engine.progress(l)))
        .collect())
}

/// The lane engine of `group`. Not generic, so that the engine is compiled in this crate
/// (`codegen-units = 1`) rather than in each crate that calls [`run_lanes`], where it ran at
/// half the speed.
fn lane_engine(group: &[&Scenario; LANES]) -> Option<Box<dyn LaneEngine>> {
    with_field!(group[0].objective(), f => lanes_of(f, group))
}

/// The lane engine of `group`, whose fields are `field`'s type.
fn lanes_of<F: crate::objective::Variant>(
    _field: F,
    group: &[&Scenario; LANES],
) -> Option<Box<dyn LaneEngine>> {
    continuous::lanes_of::<F, LANES>(group)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::presets::preset;
    use crate::simulate::run;

    fn scenario(name: &str, set: &[&str]) -> Scenario {
        preset(name).unwrap().with_assignments(set).unwrap()
    }

    /// Every row and the summary of each lane equal the run alone, bit for bit.
    fn assert_lanes_equal_runs_alone(group: &[Scenario]) {
        let mut rows: Vec<Vec<Sample>> = vec![Vec::new(); group.len()];
        let summaries = run_lanes(group, |l, row| rows[l].push(*row)).unwrap();
        for (l, s) in group.iter().enumerate() {
            let mut alone = Vec::new();
            let summary = run(s, |row| alone.push(*row)).unwrap();
            assert_eq!(summaries[l], summary, "lane {l}");
            assert_eq!(rows[l].len(), alone.len(), "lane {l}");
            for (a, b) in rows[l].iter().zip(&alone) {
                let bits = |r: &Sample| {
                    [
                        r.time,
                        r.x,
                        r.y,
                        r.theta,
                        r.j,
                        r.j_measured,
                        r.v,
                        r.h,
                        r.x_avg,
                        r.y_avg,
                    ]
                    .map(f64::to_bits)
                };
                assert_eq!(bits(a), bits(b), "lane {l} at t = {}", b.time);
            }
        }
    }

    #[test]
    fn noisy_runs_in_lanes_equal_the_runs_alone() {
        let group: Vec<Scenario> = (1..=4)
            .map(|seed| scenario("noise-low", &["sim.t_end=3", &format!("measurement.seed={seed}")]))
            .collect();
        assert_lanes_equal_runs_alone(&group);
    }

    #[test]
    fn lanes_with_their_own_gains_starts_fields_and_delays_equal_the_runs_alone() {
        let group = [
            scenario("table1", &["sim.t_end=2", "measurement.delay=0.0123"]),
            scenario(
                "table1",
                &[
                    "sim.t_end=2",
                    "law.a=0.3",
                    "robot.x0=0.2",
                    "measurement.noise_variance=0.02",
                    "measurement.delay=0.01",
                ],
            ),
            scenario(
                "table1",
                &[
                    "sim.t_end=2",
                    "law.c=0.9",
                    "objective.c1=2",
                    "measurement.quantum=0.01",
                ],
            ),
            scenario(
                "table1",
                &["sim.t_end=2", "objective.offset=3", "measurement.delay=0.002"],
            ),
        ];
        assert_lanes_equal_runs_alone(&group);
    }

    #[test]
    fn filtered_limited_and_light_lanes_equal_the_runs_alone() {
        let filtered: Vec<Scenario> = ["0.5", "0.7", "1.1"]
            .iter()
            .map(|a| {
                scenario(
                    "table1",
                    &[
                        "sim.t_end=2",
                        "filter.enabled=true",
                        "robot.v_max=40",
                        &format!("law.a={a}"),
                    ],
                )
            })
            .collect();
        assert_lanes_equal_runs_alone(&filtered);
        let light: Vec<Scenario> = ["1.0", "1.2"]
            .iter()
            .map(|x| {
                scenario(
                    "table1",
                    &[
                        "objective.kind=\"light\"",
                        "sim.t_end=2",
                        &format!("robot.x0={x}"),
                    ],
                )
            })
            .collect();
        assert_lanes_equal_runs_alone(&light);
    }

    #[test]
    fn a_lane_that_diverges_stops_and_the_others_go_on() {
        let group = [
            scenario("table1", &["sim.t_end=40", "measurement.delay=0.0005"]),
            scenario("table1", &["sim.t_end=40", "measurement.delay=0.00001"]),
        ];
        let summaries = run_lanes(&group, |_, _| {}).unwrap();
        assert!(summaries[0].diverged && !summaries[1].diverged);
        assert_lanes_equal_runs_alone(&group);
    }

    #[test]
    fn runs_that_cannot_share_lanes_are_refused_by_key() {
        let a = scenario("table1", &["sim.t_end=1"]);
        let b = scenario("table1", &["sim.t_end=1", "law.epsilon=0.002"]);
        assert_ne!(lane_key(&a), lane_key(&b));
        let err = run_lanes(&[a.clone(), b], |_, _| {}).unwrap_err();
        assert!(
            matches!(err, LaneError::Incompatible { run: 1, keys } if keys.contains("law.epsilon")),
            "{err}"
        );
        let sampled = scenario("table2", &[]);
        assert_eq!(lane_key(&sampled), None);
        assert_eq!(
            run_lanes(&[a.clone(), sampled], |_, _| {}).unwrap_err(),
            LaneError::Sampled { run: 1 }
        );
        assert_eq!(run_lanes(&[], |_, _| {}).unwrap_err(), LaneError::Size(0));
        let five = vec![a; LANES + 1];
        assert_eq!(
            run_lanes(&five, |_, _| {}).unwrap_err(),
            LaneError::Size(LANES + 1)
        );
    }
}
