//! The sampled engine: the [`Controller`] at `control.rate_hz`, commands held between samples,
//! the unicycle's arcs integrated exactly.

use super::measure::measurement_chain;
use super::{Divergence, Engine, Guard, Progress, Sample, GRID_SNAP};
use crate::controller::Controller;
use crate::estimate::SourceLocator;
use crate::measurement::MeasurementChain;
use crate::objective::Motion;
use crate::objective::{Field, Objective};
use crate::orbit::OrbitCentre;
use crate::scenario::Scenario;
use crate::unicycle::{Command, Pose};

/// The sampled-data loop: the controller at `k·T`, commands held, the plant advanced along a
/// grid of `T/n` (where the delay line records J) by exact arcs.
#[derive(Clone)]
pub(super) struct Sampled {
    objective: Objective,
    measure: MeasurementChain,
    controller: Controller,
    guard: Guard,
    pose: Pose,
    command: Command,
    run: Progress,
    grid_step: f64,
    grid_per_sample: u64,
    next_grid: u64,
    last_measured: f64,
    orbit: OrbitCentre,
    motion: Motion,
    locator: SourceLocator,
}

impl Sampled {
    pub(super) fn new(s: &Scenario, objective: Objective, guard: Guard) -> Self {
        let period = 1.0 / s.control.rate_hz;
        let grid_per_sample = ((period / s.step()) - 1e-9).ceil().max(1.0) as u64;
        let grid_step = period / grid_per_sample as f64;
        let pose = Pose {
            x: s.robot.x0,
            y: s.robot.y0,
            theta: s.robot.theta0,
        };
        let j0 = objective.value(pose.x, pose.y);
        let mut this = Self {
            objective,
            measure: measurement_chain(s, j0),
            controller: Controller::from_scenario(s),
            guard,
            pose,
            command: Command::STOP,
            run: Progress::default(),
            grid_step,
            grid_per_sample,
            next_grid: 0,
            last_measured: j0,
            orbit: OrbitCentre::new(s.velocity_law().dither_period(), grid_step),
            motion: s.motion(),
            locator: SourceLocator::for_scenario(s),
        };
        this.orbit.push(pose.x, pose.y);
        this.grid_event();
        this
    }

    /// Where the source is at `t`.
    fn source_at(&self, t: f64) -> (f64, f64) {
        let (xd, yd) = self.objective.target();
        let (dx, dy) = self.motion.displacement(t);
        (xd + dx, yd + dy)
    }

    /// J at `pose` at time `t`: the field moved with its source.
    fn value_at(&self, t: f64, pose: Pose) -> f64 {
        let (dx, dy) = self.motion.displacement(t);
        self.objective.value(pose.x - dx, pose.y - dy)
    }

    fn grid_time(&self, n: u64) -> f64 {
        n as f64 * self.grid_step
    }

    /// At a grid point: record J for the delay line and, every `n`-th point, sample.
    fn grid_event(&mut self) {
        let t = self.grid_time(self.next_grid);
        let j = self.value_at(t, self.pose);
        if self.next_grid > 0 {
            self.measure.record(t, j);
        }
        if self.next_grid.is_multiple_of(self.grid_per_sample) {
            self.last_measured = self.measure.measure(t, j);
            self.command = self
                .controller
                .update(t, self.last_measured)
                .unwrap_or(Command::STOP);
            let phase = self.controller.rest_state().phase;
            self.locator
                .observe(t, phase, self.pose.x, self.pose.y, self.last_measured);
            self.run.max_abs_v = self.run.max_abs_v.max(self.command.v.abs());
        }
        self.next_grid += 1;
    }

    /// The pose now: the last grid point's pose carried along the held command's arc. The
    /// state itself only ever moves from grid point to grid point, so the trajectory does not
    /// depend on when it is sampled.
    fn pose_now(&self) -> Pose {
        let since = self.run.t - self.grid_time(self.next_grid - 1);
        if since > 0.0 {
            self.pose.advanced(self.command, since)
        } else {
            self.pose
        }
    }
}

impl Engine for Sampled {
    fn advance_to(&mut self, t_target: f64) {
        let snap = GRID_SNAP * self.grid_step;
        while self.run.divergence.is_none() {
            let next = self.grid_time(self.next_grid);
            if next > t_target + snap {
                break;
            }
            // The arc spans t(n) − t(n−1), as a master stepping from t_k to t_k+1 computes it.
            let pose = self
                .pose
                .advanced(self.command, next - self.grid_time(self.next_grid - 1));
            // Divergence is judged from where the source is now.
            let guard = self.guard.moved_by(self.motion.displacement(next));
            if let Some(reason) = guard.check(pose.x, pose.y, self.controller.filter_state()) {
                self.run.divergence = Some(Divergence { time: next, reason });
                return;
            }
            self.pose = pose;
            self.run.t = next;
            self.run.steps += 1;
            if let Some(reason) = guard.track_centre(&mut self.orbit, pose.x, pose.y) {
                self.run.divergence = Some(Divergence { time: next, reason });
                return;
            }
            self.grid_event();
        }
        if self.run.divergence.is_none() && t_target > self.run.t - snap {
            self.run.t = t_target;
        }
    }

    fn sample(&mut self) -> Sample {
        let pose = self.pose_now();
        let (x_avg, y_avg) = self.orbit.centre().unwrap_or((pose.x, pose.y));
        Sample {
            time: self.run.t,
            x: pose.x,
            y: pose.y,
            x_avg,
            y_avg,
            theta: pose.theta,
            j: self.value_at(self.run.t, pose),
            j_measured: self.last_measured,
            v: self.command.v,
            h: self.controller.filter_state(),
            rest: self.controller.rest_state().phase,
            lost: self.controller.rest_state().lost,
            source: self.source_at(self.run.t),
            estimate: self.locator.estimate(),
            path: self.orbit.path(),
        }
    }

    fn progress(&self) -> Progress {
        self.run
    }
    fn boxed_clone(&self) -> Box<dyn Engine> {
        Box::new(self.clone())
    }
    fn set_gains(&mut self, a: f64, c: f64) {
        self.controller.law.a = a;
        self.controller.law.c = c;
    }
    fn save(&self) -> serde_json::Value {
        serde_json::json!({
            "run": self.run, "pose": self.pose, "command": self.command, "next_grid": self.next_grid,
            "controller": self.controller.state(), "measure": self.measure, "last_measured": self.last_measured,
            "a": self.controller.law.a, "c": self.controller.law.c, "orbit": self.orbit,
            "locator": self.locator,
        })
    }
    fn load(&mut self, v: serde_json::Value) -> Result<(), serde_json::Error> {
        #[derive(serde::Deserialize)]
        struct Saved {
            run: Progress,
            pose: Pose,
            command: Command,
            next_grid: u64,
            controller: crate::controller::ControllerState,
            measure: MeasurementChain,
            last_measured: f64,
            a: f64,
            c: f64,
            orbit: OrbitCentre,
            #[serde(default)]
            locator: SourceLocator,
        }
        let saved: Saved = serde_json::from_value(v)?;
        self.orbit = saved.orbit;
        self.locator = saved.locator;
        self.run = saved.run;
        self.pose = saved.pose;
        self.command = saved.command;
        self.next_grid = saved.next_grid;
        self.controller.set_state(saved.controller);
        self.measure = saved.measure;
        self.last_measured = saved.last_measured;
        self.set_gains(saved.a, saved.c);
        Ok(())
    }
}
