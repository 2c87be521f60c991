//! The closed loop of a [`Scenario`]: objective → measurement → (filter) → law → limits →
//! unicycle, in `continuous` mode (the law inside a fixed-step RK4, the paper's simulations)
//! or `sampled` mode (the [`Controller`] at `rate_hz`, commands held between samples, the
//! unicycle's arcs integrated exactly).

use crate::controller::Controller;
use crate::filter::HighPass;
use crate::integrate::{Phasor, StepPlan};
use crate::law::{DitherPhase, VelocityLaw};
use crate::measurement::{HeldNoise, JitteredSampler, MeasurementChain, TransportDelay};
use crate::objective::{Field, Objective};
use crate::orbit::OrbitCentre;
use crate::scenario::{ControlMode, Scenario, ScenarioError};
use crate::unicycle::{Command, Limits, Pose};
use crate::with_field;
use nalgebra::Vector3;

/// The loop's state at one instant (a CSV row).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Sample {
    pub time: f64,
    pub x: f64,
    pub y: f64,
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
    pub y_avg: f64,
}

/// Why and when a run was stopped.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Divergence {
    pub time: f64,
    pub reason: DivergenceReason,
}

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
    fn progress(&self) -> &Progress;
    fn boxed_clone(&self) -> Box<dyn Engine>;
    /// Gains a and c, which may change between steps.
    fn set_gains(&mut self, a: f64, c: f64);
    /// The dynamic state (what a fresh engine of the same scenario lacks).
    fn save(&self) -> serde_json::Value;
    fn load(&mut self, state: serde_json::Value) -> Result<(), serde_json::Error>;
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
        let d2 = (x - self.xd).powi(2) + (y - self.yd).powi(2);
        (d2 > self.max_distance_squared).then_some(DivergenceReason::TooFar)
    }
}

/// The measurement path inside the integrator: ideal (J itself) or a [`MeasurementChain`].
trait Measure: Clone + Send + serde::Serialize + serde::de::DeserializeOwned + 'static {
    /// J passes unchanged: the integrator may then fold J's constant offset out of the chain.
    const IDEAL: bool;
    fn measure(&mut self, t: f64, j: f64) -> f64;
    fn record(&mut self, t: f64, j: f64);
}

#[derive(Clone, Copy, serde::Serialize, serde::Deserialize)]
struct Ideal;

impl Measure for Ideal {
    const IDEAL: bool = true;
    #[inline(always)]
    fn measure(&mut self, _t: f64, j: f64) -> f64 {
        j
    }
    #[inline(always)]
    fn record(&mut self, _t: f64, _j: f64) {}
}

impl Measure for MeasurementChain {
    const IDEAL: bool = false;
    #[inline(always)]
    fn measure(&mut self, t: f64, j: f64) -> f64 {
        MeasurementChain::measure(self, t, j)
    }
    #[inline(always)]
    fn record(&mut self, t: f64, j: f64) {
        MeasurementChain::record(self, t, j)
    }
}

fn measurement_chain(s: &Scenario, j0: f64) -> MeasurementChain {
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
    };
    chain.record(0.0, j0);
    chain
}

/// Sinusoids re-anchored with sin/cos every this many steps (rotations drift by ~1e-16 a step).
const ANCHOR_EVERY: u64 = 256;

/// Times within this fraction of a step of a grid point `n·h` are that grid point. The step
/// times are always `n·h` (one rounding, never accumulated), so the trajectory does not depend
/// on how often it is sampled.
const GRID_SNAP: f64 = 1e-6;

/// The continuous loop: state (x − xd, y − yd, h) under RK4, the heading θ0 + Ω t and the
/// dither advanced by rotations. Monomorphised per field, measurement path, filter and limits,
/// so the step has no dispatch and no branch on configuration.
#[derive(Clone)]
struct Continuous<F: Field, M: Measure, const FILTER: bool, const LIMITED: bool> {
    field: F,
    measure: M,
    law: VelocityLaw,
    limits: Limits,
    e: f64,
    guard: Guard,
    h: f64,
    run: Progress,
    grid_index: u64,
    state: Vector3<f64>,
    dither: Phasor,
    heading: Phasor,
    /// Over the centred position (relative to the target).
    orbit: OrbitCentre,
}

/// Cosine and sine of the dither phase and of the heading at one stage point.
#[derive(Clone, Copy)]
struct StageTrig {
    dither: DitherPhase,
    cos_theta: f64,
    sin_theta: f64,
}

impl<F: Field + Clone + Send + 'static, M: Measure, const FILTER: bool, const LIMITED: bool>
    Continuous<F, M, FILTER, LIMITED>
{
    fn new(s: &Scenario, field: F, measure: M, guard: Guard) -> Self {
        let guard = Guard {
            xd: 0.0,
            yd: 0.0,
            ..guard
        };
        let h = s.step();
        let law = s.velocity_law();
        let limits = s.limits();
        let turn_rate = Limits::limit(s.law.omega, limits.omega_max, limits.omega_quantum);
        let mut this = Self {
            field,
            measure,
            law,
            limits,
            e: s.filter.e,
            guard,
            h,
            run: Progress::default(),
            grid_index: 0,
            state: Vector3::new(
                s.robot.x0 - s.objective.xd,
                s.robot.y0 - s.objective.yd,
                if FILTER { s.filter.h0 } else { 0.0 },
            ),
            dither: Phasor::new(law.dither_frequency, 0.0, 0.5 * h),
            heading: Phasor::new(turn_rate, s.robot.theta0, 0.5 * h),
            orbit: OrbitCentre::new(law.dither_period(), h),
        };
        this.orbit.push(this.state[0], this.state[1]);
        this
    }

    /// A grid point reached: the orbit centre takes the position, and is checked.
    #[inline(always)]
    fn on_grid(&mut self) -> bool {
        if let Some(reason) = self
            .guard
            .track_centre(&mut self.orbit, self.state[0], self.state[1])
        {
            self.run.divergence = Some(Divergence {
                time: self.run.t,
                reason,
            });
            return false;
        }
        true
    }

    #[inline(always)]
    fn speed(limits: &Limits, v: f64) -> f64 {
        if LIMITED {
            Limits::limit(v, limits.v_max, limits.v_quantum)
        } else {
            v
        }
    }

    /// One stage: speed and ḣ at the centred position (x, y) and filter state h, for
    /// `v = feedback · J̃ + dither`.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn stage(&mut self, t: f64, x: f64, y: f64, h: f64, (feedback, dither): (f64, f64)) -> (f64, f64) {
        let shape = self.field.shape(x, y);
        let offset = self.field.offset();
        let measured = if M::IDEAL {
            shape
        } else {
            self.measure.measure(t, shape + offset)
        };
        let j_tilde = if FILTER {
            HighPass::output(self.e, h, measured)
        } else {
            measured
        };
        let v = Self::speed(&self.limits, feedback * j_tilde + dither);
        (v, if M::IDEAL { j_tilde + offset } else { j_tilde })
    }

    /// One RK4 step of length `dt` from `self.run.t`, given sin/cos at its start, middle and end.
    /// Written out for this system so that each stage's chain is position → J → v → position,
    /// every product of time-only factors computed beside it.
    #[inline(always)]
    fn step(&mut self, dt: f64, trig: [StageTrig; 3]) -> bool {
        let t = self.run.t;
        let offset = self.field.offset();
        let law = self.law;
        let coefficient = |p: &StageTrig| {
            let feedback = law.feedback_coefficient(&p.dither);
            let dither = law.dither_term(&p.dither);
            // With the ideal path J's offset enters v as feedback·offset: fold it in here.
            (
                feedback,
                if M::IDEAL {
                    dither + feedback * offset
                } else {
                    dither
                },
            )
        };
        // Written out, not `trig.map`: the map is not always inlined, which costs a call a step.
        let coefficients = [
            coefficient(&trig[0]),
            coefficient(&trig[1]),
            coefficient(&trig[2]),
        ];
        let (half, third, sixth) = (0.5 * dt, dt / 3.0, dt / 6.0);
        let [start, middle, end] = trig;
        let (x0, y0, h0) = (self.state[0], self.state[1], self.state[2]);
        let (v1, k1) = self.stage(t, x0, y0, h0, coefficients[0]);
        let (x1, y1) = (
            x0 + v1 * (start.cos_theta * half),
            y0 + v1 * (start.sin_theta * half),
        );
        let (v2, k2) = self.stage(t + half, x1, y1, h0 + k1 * half, coefficients[1]);
        let (x2, y2) = (
            x0 + v2 * (middle.cos_theta * half),
            y0 + v2 * (middle.sin_theta * half),
        );
        let (v3, k3) = self.stage(t + half, x2, y2, h0 + k2 * half, coefficients[1]);
        let (x3, y3) = (
            x0 + v3 * (middle.cos_theta * dt),
            y0 + v3 * (middle.sin_theta * dt),
        );
        let (v4, k4) = self.stage(t + dt, x3, y3, h0 + k3 * dt, coefficients[2]);
        let x = x0
            + v1 * (start.cos_theta * sixth)
            + (v2 + v3) * (middle.cos_theta * third)
            + v4 * (end.cos_theta * sixth);
        let y = y0
            + v1 * (start.sin_theta * sixth)
            + (v2 + v3) * (middle.sin_theta * third)
            + v4 * (end.sin_theta * sixth);
        let h = if FILTER {
            h0 + (k1 + 2.0 * (k2 + k3) + k4) * sixth
        } else {
            h0
        };
        self.run.max_abs_v = self.run.max_abs_v.max(v1.abs());
        let t_next = t + dt;
        if let Some(reason) = self.guard.check(x, y, h) {
            self.run.divergence = Some(Divergence { time: t_next, reason });
            return false;
        }
        self.state = Vector3::new(x, y, h);
        if !M::IDEAL {
            self.measure.record(t_next, self.field.shape(x, y) + offset);
        }
        self.run.steps += 1;
        true
    }

    /// A step of its own length from `self.run.t` to `stop`, sin/cos evaluated directly.
    fn partial_step(&mut self, stop: f64) -> bool {
        let dt = stop - self.run.t;
        let trig = [
            self.trig_at(self.run.t),
            self.trig_at(self.run.t + 0.5 * dt),
            self.trig_at(stop),
        ];
        if !self.step(dt, trig) {
            return false;
        }
        self.run.t = stop;
        true
    }

    fn trig_at(&self, t: f64) -> StageTrig {
        let (sin_theta, cos_theta) = (self.heading.phase0 + self.heading.frequency * t).sin_cos();
        StageTrig {
            dither: DitherPhase::at(self.law.dither_frequency, t),
            cos_theta,
            sin_theta,
        }
    }
}

impl<F: Field + Clone + Send + 'static, M: Measure, const FILTER: bool, const LIMITED: bool> Engine
    for Continuous<F, M, FILTER, LIMITED>
{
    fn advance_to(&mut self, t_target: f64) {
        let snap = GRID_SNAP * self.h;
        if self.run.divergence.is_some() || t_target <= self.run.t + snap {
            return;
        }
        // Off the grid after a split step: first back onto it (or to the target).
        let next_grid = (self.grid_index + 1) as f64 * self.h;
        if self.run.t > self.grid_index as f64 * self.h + snap {
            let stop = if next_grid <= t_target + snap {
                next_grid
            } else {
                t_target
            };
            if !self.partial_step(stop) {
                return;
            }
            if stop == next_grid {
                self.grid_index += 1;
                if !self.on_grid() {
                    return;
                }
            }
        }
        // Whole steps on the grid t = n·h, the sinusoids advanced by rotations.
        let last = ((t_target + snap) / self.h).floor() as u64;
        while self.grid_index < last {
            let grid_time = self.grid_index as f64 * self.h;
            self.dither.anchor(grid_time);
            self.heading.anchor(grid_time);
            let (mut dc, mut ds) = (self.dither.cos, self.dither.sin);
            let (mut hc, mut hs) = (self.heading.cos, self.heading.sin);
            let block_end = last.min(self.grid_index + ANCHOR_EVERY);
            while self.grid_index < block_end {
                let (dmc, dms) = self.dither.rotate_half(dc, ds);
                let (dec, des) = self.dither.rotate_half(dmc, dms);
                let (hmc, hms) = self.heading.rotate_half(hc, hs);
                let (hec, hes) = self.heading.rotate_half(hmc, hms);
                let trig = [
                    StageTrig {
                        dither: DitherPhase::from_unit(dc, ds),
                        cos_theta: hc,
                        sin_theta: hs,
                    },
                    StageTrig {
                        dither: DitherPhase::from_unit(dmc, dms),
                        cos_theta: hmc,
                        sin_theta: hms,
                    },
                    StageTrig {
                        dither: DitherPhase::from_unit(dec, des),
                        cos_theta: hec,
                        sin_theta: hes,
                    },
                ];
                if !self.step(self.h, trig) {
                    return;
                }
                self.grid_index += 1;
                self.run.t = self.grid_index as f64 * self.h;
                if !self.on_grid() {
                    return;
                }
                (dc, ds, hc, hs) = (dec, des, hec, hes);
            }
        }
        // A target between grid points: a split step onto it.
        if t_target > self.run.t + snap {
            self.partial_step(t_target);
        } else if self.run.divergence.is_none() {
            self.run.t = t_target;
        }
    }

    fn sample(&mut self) -> Sample {
        let s = self.state;
        let (xd, yd) = self.field.target();
        let j = self.field.shape(s[0], s[1]) + self.field.offset();
        let j_measured = self.measure.measure(self.run.t, j);
        let j_tilde = if FILTER {
            HighPass::output(self.e, s[2], j_measured)
        } else {
            j_measured
        };
        let dither = self.trig_at(self.run.t).dither;
        let (cx, cy) = self.orbit.centre().unwrap_or((s[0], s[1]));
        Sample {
            time: self.run.t,
            x: s[0] + xd,
            y: s[1] + yd,
            x_avg: cx + xd,
            y_avg: cy + yd,
            theta: self.heading.phase0 + self.heading.frequency * self.run.t,
            j,
            j_measured,
            v: Self::speed(&self.limits, self.law.velocity(j_tilde, &dither)),
            h: s[2],
        }
    }

    fn progress(&self) -> &Progress {
        &self.run
    }
    fn boxed_clone(&self) -> Box<dyn Engine> {
        Box::new(self.clone())
    }
    fn set_gains(&mut self, a: f64, c: f64) {
        self.law.a = a;
        self.law.c = c;
    }
    fn save(&self) -> serde_json::Value {
        serde_json::json!({
            "run": self.run, "grid_index": self.grid_index, "state": [self.state[0], self.state[1], self.state[2]],
            "measure": self.measure, "a": self.law.a, "c": self.law.c, "orbit": self.orbit,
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
        self.run = saved.run;
        self.grid_index = saved.grid_index;
        self.state = Vector3::from(saved.state);
        self.measure = saved.measure;
        self.orbit = saved.orbit;
        self.set_gains(saved.a, saved.c);
        Ok(())
    }
}

/// The sampled-data loop: the controller at `k·T`, commands held, the plant advanced along a
/// grid of `T/n` (where the delay line records J) by exact arcs.
#[derive(Clone)]
struct Sampled {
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
}

impl Sampled {
    fn new(s: &Scenario, objective: Objective, guard: Guard) -> Self {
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
        };
        this.orbit.push(pose.x, pose.y);
        this.grid_event();
        this
    }

    fn grid_time(&self, n: u64) -> f64 {
        n as f64 * self.grid_step
    }

    /// At a grid point: record J for the delay line and, every `n`-th point, sample.
    fn grid_event(&mut self) {
        let t = self.grid_time(self.next_grid);
        let j = self.objective.value(self.pose.x, self.pose.y);
        if self.next_grid > 0 {
            self.measure.record(t, j);
        }
        if self.next_grid.is_multiple_of(self.grid_per_sample) {
            self.last_measured = self.measure.measure(t, j);
            self.command = self
                .controller
                .update(t, self.last_measured)
                .unwrap_or(Command::STOP);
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
            if let Some(reason) = self.guard.check(pose.x, pose.y, self.controller.filter_state()) {
                self.run.divergence = Some(Divergence { time: next, reason });
                return;
            }
            self.pose = pose;
            self.run.t = next;
            self.run.steps += 1;
            if let Some(reason) = self.guard.track_centre(&mut self.orbit, pose.x, pose.y) {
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
            j: self.objective.value(pose.x, pose.y),
            j_measured: self.last_measured,
            v: self.command.v,
            h: self.controller.filter_state(),
        }
    }

    fn progress(&self) -> &Progress {
        &self.run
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
        }
        let saved: Saved = serde_json::from_value(v)?;
        self.orbit = saved.orbit;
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

fn continuous<F: Field + Clone + Send + 'static>(s: &Scenario, field: F, guard: Guard) -> Box<dyn Engine> {
    let j0 = field.value(s.robot.x0, s.robot.y0);
    let chain = measurement_chain(s, j0);
    let limited = s.limits() != Limits::NONE;
    macro_rules! build {
        ($m:expr, $filter:literal, $limited:literal) => {
            Box::new(Continuous::<F, _, $filter, $limited>::new(
                s, field, $m, guard,
            ))
        };
    }
    match (chain.is_ideal(), s.filter.enabled, limited) {
        (true, false, false) => build!(Ideal, false, false),
        (true, false, true) => build!(Ideal, false, true),
        (true, true, false) => build!(Ideal, true, false),
        (true, true, true) => build!(Ideal, true, true),
        (false, false, false) => build!(chain, false, false),
        (false, false, true) => build!(chain, false, true),
        (false, true, false) => build!(chain, true, false),
        (false, true, true) => build!(chain, true, true),
    }
}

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
    pub fn new(s: &Scenario) -> Result<Self, ScenarioError> {
        s.validate()?;
        let objective = s.objective();
        let guard = Guard::new(s, &objective);
        let engine = match s.control.mode {
            ControlMode::Continuous => with_field!(objective, f => continuous(s, f, guard)),
            ControlMode::Sampled => Box::new(Sampled::new(s, objective, guard)) as Box<dyn Engine>,
        };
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

    pub fn divergence(&self) -> Option<Divergence> {
        self.engine.progress().divergence
    }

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

/// A run's outcome, as `summary.json` reports it. Distances and `time_to_0.01` are of the
/// orbit centre (the position averaged over the last dither period, what the averaged model
/// describes); the `_instantaneous` fields are of the robot's own position, which also swings
/// with the dither. `final_x`, `final_y` are the robot's final position.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Summary {
    pub diverged: bool,
    pub divergence: Option<Divergence>,
    pub final_time: f64,
    pub final_x: f64,
    pub final_y: f64,
    pub final_x_avg: f64,
    pub final_y_avg: f64,
    pub final_distance: f64,
    /// First output time after which the orbit centre stays within [`CONVERGENCE_TOLERANCE`].
    #[serde(rename = "time_to_0.01")]
    pub time_to_tolerance: Option<f64>,
    pub final_distance_instantaneous: f64,
    #[serde(rename = "time_to_0.01_instantaneous")]
    pub time_to_tolerance_instantaneous: Option<f64>,
    pub max_abs_v: f64,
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

    pub fn add(&mut self, s: &Sample) {
        self.centre_inside.add(s.time, self.distance(s.x_avg, s.y_avg));
        self.robot_inside.add(s.time, self.distance(s.x, s.y));
        self.last = Some(*s);
    }

    pub fn finish(&self, sim: &Simulation) -> Summary {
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
        let divergence = sim.divergence();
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
            max_abs_v: sim.max_abs_v(),
            steps: sim.steps(),
        }
    }
}

/// Runs a scenario to `sim.t_end`, handing each output row (every `sim.output_interval`, the
/// first at t = 0, a last one at `t_end`) to `on_row`.
pub fn run(s: &Scenario, mut on_row: impl FnMut(&Sample)) -> Result<Summary, ScenarioError> {
    let mut sim = Simulation::new(s)?;
    let mut summary = SummaryBuilder::new(sim.target());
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
