//! What a run reports: the final state, divergence, and the time to the tolerance of the
//! orbit centre and of the robot.

use super::{Divergence, Progress, Sample, Simulation};
use crate::estimate::SourceEstimate;
use crate::law::RestPhase;
use crate::objective::Field;
use crate::objective::MotionKind;
use crate::scenario::Scenario;

/// A run's outcome, as `summary.json` reports it. Distances and `time_to_0.01` are of the
/// orbit centre (the position averaged over the last dither period, what the averaged model
/// describes); the `_instantaneous` fields are of the robot's own position, which also swings
/// with the dither. `final_x`, `final_y` are the robot's final position.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Summary {
    /// The run was stopped as diverged.
    pub diverged: bool,
    /// When and why it was stopped, if it was.
    pub divergence: Option<Divergence>,
    /// Time of the last output row, s.
    pub final_time: f64,
    /// The robot's final x, m.
    pub final_x: f64,
    /// The robot's final y, m.
    pub final_y: f64,
    /// The orbit centre's final x, m.
    pub final_x_avg: f64,
    /// The orbit centre's final y, m.
    pub final_y_avg: f64,
    /// The orbit centre's final distance to the target, m.
    pub final_distance: f64,
    /// First output time after which the orbit centre stays within [`CONVERGENCE_TOLERANCE`].
    #[serde(rename = "time_to_0.01")]
    pub time_to_tolerance: Option<f64>,
    /// The robot's final distance to the target, m.
    pub final_distance_instantaneous: f64,
    /// First output time after which the robot stays within [`CONVERGENCE_TOLERANCE`], s.
    #[serde(rename = "time_to_0.01_instantaneous")]
    pub time_to_tolerance_instantaneous: Option<f64>,
    /// The largest |v| commanded at any step start, m/s.
    pub max_abs_v: f64,
    /// Integrator steps taken.
    pub steps: u64,
    /// The first output time at which the controller was at rest (`law.rest = "auto"`), s.
    pub time_to_rest: Option<f64>,
    /// The robot's largest distance to the source over the rows at rest in the last
    /// [`REST_WINDOW`] s of the run (none at rest there: absent), m.
    pub rest_distance: Option<f64>,
    /// The mean speed over the last [`REST_WINDOW`] s (the distance travelled over the time), m/s.
    pub rest_speed: f64,
    /// The robot's path over the last [`REST_WINDOW`] s, per minute, m/min.
    pub path_at_rest: f64,
    /// After the source stopped moving (`objective.motion`): how long until the robot was at
    /// rest again, having left rest after the motion began, s.
    pub reacquire_time: Option<f64>,
    /// Where the run says the source is, once it has come to rest.
    pub source_estimate: Option<SourceEstimate>,
    /// The share of the time since `time_to_rest` that the controller spent at rest (absent
    /// before it first rests).
    pub rest_fraction: Option<f64>,
    /// The first output time at which the controller reported the source lost: getting away
    /// faster than the law follows (`law.rest = "auto"`), s.
    pub time_lost: Option<f64>,
}

/// The window over which `rest_speed`, `path_at_rest` and `rest_distance` are judged, s.
pub const REST_WINDOW: f64 = 60.0;

/// The distance (m) `time_to_0.01` refers to.
pub const CONVERGENCE_TOLERANCE: f64 = 0.01;

/// The first time after which a distance stays below [`CONVERGENCE_TOLERANCE`].
#[derive(Debug, Clone, Copy, Default)]
struct InsideSince(Option<f64>);

impl InsideSince {
    fn add(&mut self, time: f64, distance: f64) {
        if distance < CONVERGENCE_TOLERANCE {
            self.0.get_or_insert(time);
        } else {
            self.0 = None;
        }
    }
}

/// Accumulates a [`Summary`] from the output samples of a run.
#[derive(Debug, Clone)]
pub struct SummaryBuilder {
    target: (f64, f64),
    centre_inside: InsideSince,
    robot_inside: InsideSince,
    last: Option<Sample>,
    rows: std::collections::VecDeque<Sample>,
    first_rest: Option<f64>,
    motion: Option<(f64, f64)>,
    left_rest_after_motion: bool,
    reacquired: Option<f64>,
    /// Time at rest since the first rest, s.
    resting_time: f64,
    first_lost: Option<f64>,
}

impl SummaryBuilder {
    /// A builder measuring distances to `target` (xd, yd).
    pub fn new(target: (f64, f64)) -> Self {
        Self {
            target,
            centre_inside: InsideSince::default(),
            robot_inside: InsideSince::default(),
            last: None,
            rows: std::collections::VecDeque::new(),
            first_rest: None,
            motion: None,
            left_rest_after_motion: false,
            reacquired: None,
            resting_time: 0.0,
            first_lost: None,
        }
    }

    /// The builder for a run of `s`: distances to its source, and the re-acquisition timed
    /// after the source's motion ends.
    pub fn for_scenario(s: &Scenario) -> Self {
        let motion = s.motion();
        let end = match motion.kind {
            MotionKind::Ramp => motion.end,
            _ => motion.start,
        };
        Self {
            motion: motion.moves().then_some((motion.start, end)),
            ..Self::new(s.objective().target())
        }
    }

    fn distance(&self, x: f64, y: f64) -> f64 {
        (x - self.target.0).hypot(y - self.target.1)
    }

    /// Adds an output row.
    pub fn add(&mut self, s: &Sample) {
        // The source's place at this row: it may move.
        self.target = s.source;
        self.centre_inside.add(s.time, self.distance(s.x_avg, s.y_avg));
        self.robot_inside.add(s.time, self.distance(s.x, s.y));
        self.track_rest(s);
        self.last = Some(*s);
        self.rows.push_back(*s);
        while self.rows.front().is_some_and(|r| r.time < s.time - REST_WINDOW) {
            self.rows.pop_front();
        }
    }

    fn track_rest(&mut self, s: &Sample) {
        let resting = s.rest == RestPhase::Resting;
        if let Some(last) = self.last.filter(|last| last.rest == RestPhase::Resting) {
            self.resting_time += s.time - last.time;
        }
        if s.lost {
            self.first_lost.get_or_insert(s.time);
        }
        if resting {
            self.first_rest.get_or_insert(s.time);
        }
        if let Some((start, end)) = self.motion {
            if s.time >= start && !resting {
                self.left_rest_after_motion = true;
            }
            if resting && self.left_rest_after_motion && s.time >= end && self.reacquired.is_none() {
                self.reacquired = Some(s.time - end);
            }
        }
    }

    /// `rest_distance`, `rest_speed` and `path_at_rest` over the last rows.
    fn rest_figures(&self) -> (Option<f64>, f64, f64) {
        let rows = &self.rows;
        let distance = rows
            .iter()
            .filter(|r| r.rest == RestPhase::Resting)
            .map(|r| (r.x - r.source.0).hypot(r.y - r.source.1))
            .reduce(f64::max);
        // The distance travelled between the first and last row, on the engine's grid: rows a
        // dither period or more apart (Table 1's 1 ms dither, 10 ms rows) see neither the
        // path nor the mean speed.
        match (rows.front(), rows.back()) {
            (Some(a), Some(b)) if b.time > a.time => {
                let speed = (b.path - a.path) / (b.time - a.time);
                (distance, speed, speed * 60.0)
            }
            _ => (distance, rows.back().map_or(0.0, |r| r.v.abs()), 0.0),
        }
    }

    /// The summary of the rows added and of the run `sim`.
    pub fn finish(&self, sim: &Simulation) -> Summary {
        self.finish_run(&sim.engine.progress())
    }

    /// The summary of the rows added and of the run that made `progress`.
    pub(super) fn finish_run(&self, progress: &Progress) -> Summary {
        let last = self.last.unwrap_or(Sample {
            time: 0.0,
            x: f64::NAN,
            y: f64::NAN,
            theta: 0.0,
            j: 0.0,
            j_measured: 0.0,
            v: 0.0,
            h: 0.0,
            x_avg: f64::NAN,
            y_avg: f64::NAN,
            rest: RestPhase::Seeking,
            lost: false,
            source: self.target,
            estimate: None,
            path: 0.0,
        });
        let (rest_distance, rest_speed, path_at_rest) = self.rest_figures();
        let divergence = progress.divergence;
        let converged = |inside: InsideSince| if divergence.is_some() { None } else { inside.0 };
        Summary {
            diverged: divergence.is_some(),
            divergence,
            final_time: last.time,
            final_x: last.x,
            final_y: last.y,
            final_x_avg: last.x_avg,
            final_y_avg: last.y_avg,
            final_distance: self.distance(last.x_avg, last.y_avg),
            time_to_tolerance: converged(self.centre_inside),
            final_distance_instantaneous: self.distance(last.x, last.y),
            time_to_tolerance_instantaneous: converged(self.robot_inside),
            max_abs_v: progress.max_abs_v,
            steps: progress.steps,
            time_to_rest: self.first_rest,
            rest_distance,
            rest_speed,
            path_at_rest,
            reacquire_time: self.reacquired,
            source_estimate: (last.rest == RestPhase::Resting)
                .then_some(last.estimate)
                .flatten(),
            rest_fraction: self
                .first_rest
                .filter(|&first| last.time > first)
                .map(|first| self.resting_time / (last.time - first)),
            time_lost: self.first_lost,
        }
    }
}
