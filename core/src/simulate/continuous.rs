//! The continuous engine: the law inside a fixed-step RK4, the paper's simulations.

use super::*;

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
pub(super) fn continuous<F: Field + Clone + Send + 'static>(
    s: &Scenario,
    field: F,
    guard: Guard,
) -> Box<dyn Engine> {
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
