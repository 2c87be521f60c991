//! The continuous engine: the law inside a fixed-step RK4, the paper's simulations, for one
//! run or for `N` runs in lock step ([`build`] makes them and connects them to the engine
//! traits).

use super::measure::Measure;
use super::{Divergence, DivergenceReason, Guard, Progress, Sample, ANCHOR_EVERY, GRID_SNAP};
use crate::filter::HighPass;
use crate::integrate::Phasor;
use crate::law::{dither_phase, feedback_phase, Order};
use crate::law::{DitherPhase, RestPhase, VelocityLaw};
use crate::objective::Variant;
use crate::orbit::OrbitLanes;
use crate::unicycle::Limits;

mod build;

pub(super) use build::{lanes_of, single};

/// The continuous loop of `N` runs that share the time grid, the dither frequency, the
/// law's order and the heading: each run's state (x − xd, y − yd, h) under RK4, the heading
/// θ0 + Ω t and the dither advanced by rotations once for all. Each lane does exactly the
/// operations of the run alone (N = 1) in the same order: lanes only interleave independent
/// chains, so their results are bit-identical to the single run's. What differs between
/// lanes is stored lane by lane (`[f64; N]`), so the arithmetic vectorises. Monomorphised per
/// field, measurement path, filter, limits and lane count, so the step has no dispatch and
/// no branch on configuration.
#[derive(Clone)]
#[repr(align(4096))]
struct Continuous<F: Variant, M: Measure, const FILTER: bool, const LIMITED: bool, const N: usize> {
    fields: F::Lanes<N>,
    offset: [f64; N],
    target: [(f64, f64); N],
    measure: M::Lanes<N>,
    order: Order,
    laws: [VelocityLaw; N],
    /// Each law's [`VelocityLaw::feedback_gain`], [`VelocityLaw::dither_gain`] and cos, sin
    /// of its delay compensation.
    feedback_gain: [f64; N],
    dither_gain: [f64; N],
    compensation_cos: [f64; N],
    compensation_sin: [f64; N],
    v_max: [f64; N],
    v_quantum: [f64; N],
    e: [f64; N],
    guards: [Guard; N],
    /// Each lane's time and divergence (its steps and largest |v| are kept beside).
    runs: [Progress; N],
    steps: [u64; N],
    max_abs_v: [f64; N],
    /// Over the centred positions (relative to the target).
    orbits: OrbitLanes<N>,
    /// The lanes not stopped by divergence.
    live: [bool; N],
    /// A stopped lane's state when it stopped (its measurement path goes on with the others).
    stopped: [Option<Sample>; N],
    x: [f64; N],
    y: [f64; N],
    filter_state: [f64; N],
    step: f64,
    /// The time of every live lane (a lane's own `runs[l].t` is brought up to it after each
    /// advance, and stays where the lane stopped).
    clock: f64,
    grid_index: u64,
    dither: Phasor,
    heading: Phasor,
}

/// Cosine and sine of the dither phase and of the heading at one stage point.
#[derive(Clone, Copy)]
struct StageTrig {
    dither: DitherPhase,
    cos_theta: f64,
    sin_theta: f64,
}

/// `[f(0), …, f(N − 1)]`: one value per lane (a loop: `array::from_fn` is not always
/// inlined, which costs a call a stage).
#[inline(always)]
fn lanes<T: Copy + Default, const N: usize>(mut f: impl FnMut(usize) -> T) -> [T; N] {
    let mut out = [T::default(); N];
    for (l, value) in out.iter_mut().enumerate() {
        *value = f(l);
    }
    out
}

impl<F: Variant, M: Measure, const FILTER: bool, const LIMITED: bool, const N: usize>
    Continuous<F, M, FILTER, LIMITED, N>
{
    /// Brings lane `l`'s gains in line with its law (after a change of a or c).
    fn refresh_gains(&mut self, l: usize) {
        self.feedback_gain[l] = self.laws[l].feedback_gain();
        self.dither_gain[l] = self.laws[l].dither_gain();
    }

    /// A grid point reached: the orbit centres take the positions, and are checked each time
    /// a period completes (a stopped lane's window is not used again).
    #[inline(always)]
    fn on_grid(&mut self) -> bool {
        if !self.orbits.push(&self.x, &self.y) {
            return true;
        }
        let mut any = false;
        for l in 0..N {
            if !self.live[l] {
                continue;
            }
            let too_far = self
                .orbits
                .centre(l)
                .and_then(|(x, y)| self.guards[l].centre_too_far(x, y));
            match too_far {
                Some(reason) => self.stop(l, self.clock, self.clock, reason),
                None => any = true,
            }
        }
        any
    }

    /// Lane `l`'s progress.
    fn progress_of(&self, l: usize) -> Progress {
        Progress {
            steps: self.steps[l],
            max_abs_v: self.max_abs_v[l],
            ..self.runs[l]
        }
    }

    /// Lane `l` stops at `time` (its state that of its last accepted time `at`), for `reason`.
    #[cold]
    fn stop(&mut self, l: usize, at: f64, time: f64, reason: DivergenceReason) {
        self.live[l] = false;
        self.runs[l].t = at;
        self.runs[l].divergence = Some(Divergence { time, reason });
        self.stopped[l] = Some(self.state_of(l));
    }

    #[inline(always)]
    fn speed(&self, l: usize, v: f64) -> f64 {
        if LIMITED {
            Limits::limit(v, self.v_max[l], self.v_quantum[l])
        } else {
            v
        }
    }

    /// The feedback coefficient and dither term of each lane at a stage point; with the ideal
    /// path J's offset enters v as feedback·offset, folded in here.
    #[inline(always)]
    fn coefficients(&self, p: &StageTrig) -> ([f64; N], [f64; N]) {
        let order = self.order;
        let harmonic = dither_phase(order, &p.dither);
        let feedback = lanes(|l| {
            let phase = feedback_phase(
                order,
                &p.dither,
                self.compensation_cos[l],
                self.compensation_sin[l],
            );
            self.feedback_gain[l] * phase
        });
        let dither = lanes(|l| {
            let dither = self.dither_gain[l] * harmonic;
            if M::IDEAL {
                dither + feedback[l] * self.offset[l]
            } else {
                dither
            }
        });
        (feedback, dither)
    }

    /// One stage of every lane: speed and ḣ at the centred positions (x, y) and filter states
    /// h, for `v = feedback · J̃ + dither`.
    #[inline(always)]
    fn stage(
        &mut self,
        t: f64,
        (x, y, h): (&[f64; N], &[f64; N], &[f64; N]),
        (feedback, dither): &([f64; N], [f64; N]),
    ) -> ([f64; N], [f64; N]) {
        let shape = F::shapes(&self.fields, x, y);
        let measured = if M::IDEAL {
            shape
        } else {
            let j = lanes::<f64, N>(|l| shape[l] + self.offset[l]);
            M::measure_lanes(&mut self.measure, t, &j)
        };
        let j_tilde = if FILTER {
            lanes(|l| HighPass::output(self.e[l], h[l], measured[l]))
        } else {
            measured
        };
        let v = lanes(|l| self.speed(l, feedback[l] * j_tilde[l] + dither[l]));
        let k = if M::IDEAL {
            lanes(|l| j_tilde[l] + self.offset[l])
        } else {
            j_tilde
        };
        (v, k)
    }

    /// One RK4 step of length `dt` from the clock, given sin/cos at its start, middle and end;
    /// false when no lane is left. Written out for this system so that each stage's chain is
    /// position → J → v → position, every product of time-only factors computed beside it.
    #[inline(always)]
    fn rk4_step(&mut self, dt: f64, trig: [StageTrig; 3]) -> bool {
        let t = self.clock;
        // Written out, not `trig.map`: the map is not always inlined, which costs a call a step.
        let coefficients = [
            self.coefficients(&trig[0]),
            self.coefficients(&trig[1]),
            self.coefficients(&trig[2]),
        ];
        let (half, third, sixth) = (0.5 * dt, dt / 3.0, dt / 6.0);
        let [start, middle, end] = trig;
        let (x0, y0, h0) = (self.x, self.y, self.filter_state);
        let (v1, k1) = self.stage(t, (&x0, &y0, &h0), &coefficients[0]);
        let x1 = lanes::<f64, N>(|l| x0[l] + v1[l] * (start.cos_theta * half));
        let y1 = lanes::<f64, N>(|l| y0[l] + v1[l] * (start.sin_theta * half));
        let h1 = lanes::<f64, N>(|l| h0[l] + k1[l] * half);
        let (v2, k2) = self.stage(t + half, (&x1, &y1, &h1), &coefficients[1]);
        let x2 = lanes::<f64, N>(|l| x0[l] + v2[l] * (middle.cos_theta * half));
        let y2 = lanes::<f64, N>(|l| y0[l] + v2[l] * (middle.sin_theta * half));
        let h2 = lanes::<f64, N>(|l| h0[l] + k2[l] * half);
        let (v3, k3) = self.stage(t + half, (&x2, &y2, &h2), &coefficients[1]);
        let x3 = lanes::<f64, N>(|l| x0[l] + v3[l] * (middle.cos_theta * dt));
        let y3 = lanes::<f64, N>(|l| y0[l] + v3[l] * (middle.sin_theta * dt));
        let h3 = lanes::<f64, N>(|l| h0[l] + k3[l] * dt);
        let (v4, k4) = self.stage(t + dt, (&x3, &y3, &h3), &coefficients[2]);
        let x = lanes::<f64, N>(|l| {
            x0[l]
                + v1[l] * (start.cos_theta * sixth)
                + (v2[l] + v3[l]) * (middle.cos_theta * third)
                + v4[l] * (end.cos_theta * sixth)
        });
        let y = lanes::<f64, N>(|l| {
            y0[l]
                + v1[l] * (start.sin_theta * sixth)
                + (v2[l] + v3[l]) * (middle.sin_theta * third)
                + v4[l] * (end.sin_theta * sixth)
        });
        let h = if FILTER {
            lanes::<f64, N>(|l| h0[l] + (k1[l] + 2.0 * (k2[l] + k3[l]) + k4[l]) * sixth)
        } else {
            h0
        };
        self.commit(t, t + dt, &v1, (&x, &y, &h))
    }

    /// Takes each live lane's step to `t_next` (or stops the lane it takes out of bounds);
    /// false when no lane is left. All lanes live and in bounds, the common case, is one
    /// branch; a lane stopped or stopping goes lane by lane.
    #[allow(clippy::needless_range_loop)] // a lane indexes several arrays at once
    #[inline(always)]
    fn commit(
        &mut self,
        t: f64,
        t_next: f64,
        v1: &[f64; N],
        (x, y, h): (&[f64; N], &[f64; N], &[f64; N]),
    ) -> bool {
        let recorded = if M::RECORDS {
            F::shapes(&self.fields, x, y)
        } else {
            [0.0; N]
        };
        let mut inside = true;
        for l in 0..N {
            inside &= self.live[l] & self.guards[l].check(x[l], y[l], h[l]).is_none();
        }
        if inside {
            for l in 0..N {
                self.max_abs_v[l] = self.max_abs_v[l].max(v1[l].abs());
                self.steps[l] += 1;
            }
            (self.x, self.y, self.filter_state) = (*x, *y, *h);
            if M::RECORDS {
                for l in 0..N {
                    M::lane_mut(&mut self.measure, l).record(t_next, recorded[l] + self.offset[l]);
                }
            }
            return true;
        }
        self.commit_lane_by_lane(t, t_next, v1, (x, y, h), &recorded)
    }

    #[cold]
    #[inline(never)]
    fn commit_lane_by_lane(
        &mut self,
        t: f64,
        t_next: f64,
        v1: &[f64; N],
        (x, y, h): (&[f64; N], &[f64; N], &[f64; N]),
        recorded: &[f64; N],
    ) -> bool {
        let mut any = false;
        for l in 0..N {
            if !self.live[l] {
                continue;
            }
            self.max_abs_v[l] = self.max_abs_v[l].max(v1[l].abs());
            if let Some(reason) = self.guards[l].check(x[l], y[l], h[l]) {
                self.stop(l, t, t_next, reason);
                continue;
            }
            (self.x[l], self.y[l], self.filter_state[l]) = (x[l], y[l], h[l]);
            if M::RECORDS {
                M::lane_mut(&mut self.measure, l).record(t_next, recorded[l] + self.offset[l]);
            }
            self.steps[l] += 1;
            any = true;
        }
        any
    }

    /// A step of its own length from the clock to `stop`, sin/cos evaluated directly.
    fn partial_step(&mut self, stop: f64) -> bool {
        let dt = stop - self.clock;
        let trig = [
            self.trig_at(self.clock),
            self.trig_at(self.clock + 0.5 * dt),
            self.trig_at(stop),
        ];
        if !self.rk4_step(dt, trig) {
            return false;
        }
        self.clock = stop;
        true
    }

    fn trig_at(&self, t: f64) -> StageTrig {
        let (sin_theta, cos_theta) = (self.heading.phase0 + self.heading.frequency * t).sin_cos();
        StageTrig {
            dither: DitherPhase::at(self.dither.frequency, t),
            cos_theta,
            sin_theta,
        }
    }

    /// Integrates every live lane up to `t_target`; a lane stops early, at the step that
    /// failed, on divergence.
    fn advance_to(&mut self, t_target: f64) {
        self.advance(t_target);
        for l in 0..N {
            if self.live[l] {
                self.runs[l].t = self.clock;
            }
        }
    }

    fn advance(&mut self, t_target: f64) {
        let snap = GRID_SNAP * self.step;
        if !self.live.contains(&true) || t_target <= self.clock + snap {
            return;
        }
        // Off the grid after a split step: first back onto it (or to the target).
        let next_grid = (self.grid_index + 1) as f64 * self.step;
        if self.clock > self.grid_index as f64 * self.step + snap {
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
        let last = ((t_target + snap) / self.step).floor() as u64;
        while self.grid_index < last {
            let block_end = last.min(self.grid_index + ANCHOR_EVERY);
            if !self.steps_on_grid(block_end) {
                return;
            }
        }
        // A target between grid points: a split step onto it.
        if t_target > self.clock + snap {
            self.partial_step(t_target);
        } else {
            self.clock = t_target;
        }
    }

    /// Whole steps from the grid point `grid_index` to `block_end`, the sinusoids anchored at
    /// the first and advanced by rotations; false when no lane is left. A function of its own
    /// (called once per [`ANCHOR_EVERY`] steps), so that the hot loop is compiled the same
    /// wherever the engine is used.
    #[inline(never)]
    fn steps_on_grid(&mut self, block_end: u64) -> bool {
        let grid_time = self.grid_index as f64 * self.step;
        self.dither.anchor(grid_time);
        self.heading.anchor(grid_time);
        let (mut dc, mut ds) = (self.dither.cos, self.dither.sin);
        let (mut hc, mut hs) = (self.heading.cos, self.heading.sin);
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
            if !self.rk4_step(self.step, trig) {
                return false;
            }
            self.grid_index += 1;
            self.clock = self.grid_index as f64 * self.step;
            if !self.on_grid() {
                return false;
            }
            (dc, ds, hc, hs) = (dec, des, hec, hes);
        }
        true
    }

    /// Lane `l`'s state now, or when it stopped.
    fn sample_lane(&mut self, l: usize) -> Sample {
        match self.stopped[l] {
            Some(sample) => sample,
            None => self.state_of(l),
        }
    }

    /// Lane `l`'s state at its time `runs[l].t` (what the controller sees is measured now).
    fn state_of(&mut self, l: usize) -> Sample {
        let t = self.runs[l].t;
        let dither = self.trig_at(t).dither;
        let (x, y, h) = (self.x[l], self.y[l], self.filter_state[l]);
        let (xd, yd) = self.target[l];
        let j = F::shapes(&self.fields, &self.x, &self.y)[l] + self.offset[l];
        let j_measured = M::lane_mut(&mut self.measure, l).measure(t, j);
        let j_tilde = if FILTER {
            HighPass::output(self.e[l], h, j_measured)
        } else {
            j_measured
        };
        let (cx, cy) = self.orbits.centre(l).unwrap_or((x, y));
        Sample {
            time: t,
            x: x + xd,
            y: y + yd,
            x_avg: cx + xd,
            y_avg: cy + yd,
            theta: self.heading.phase0 + self.heading.frequency * t,
            j,
            j_measured,
            v: self.speed(l, self.laws[l].velocity(j_tilde, &dither)),
            h,
            rest: RestPhase::Seeking,
            lost: false,
            source: (xd, yd),
            estimate: None,
            path: self.orbits.path(l),
        }
    }
}
