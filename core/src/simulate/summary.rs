//! What a run reports: the final state, divergence, and the time to the tolerance of the
//! orbit centre and of the robot.

use super::*;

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
}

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
}

impl SummaryBuilder {
    /// A builder measuring distances to `target` (xd, yd).
    pub fn new(target: (f64, f64)) -> Self {
        Self {
            target,
            centre_inside: InsideSince::default(),
            robot_inside: InsideSince::default(),
            last: None,
        }
    }

    fn distance(&self, x: f64, y: f64) -> f64 {
        (x - self.target.0).hypot(y - self.target.1)
    }

    /// Adds an output row.
    pub fn add(&mut self, s: &Sample) {
        self.centre_inside.add(s.time, self.distance(s.x_avg, s.y_avg));
        self.robot_inside.add(s.time, self.distance(s.x, s.y));
        self.last = Some(*s);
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
        });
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
        }
    }
}
