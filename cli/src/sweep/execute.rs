//! Doing a sweep's runs: in blocks of run indices; in each block, runs with equal
//! [`lane_key`]s in groups of up to [`LANES`] that advance in lock step on one core
//! ([`run_lanes`], bit-identical to each run alone), the groups spread over the worker threads.
//! A block's records are handed on in run order (or, for shards, as each group ends), so what
//! is held at once is one block, however many runs the sweep has.

use super::plan::{Plan, Point};
use super::record::Record;
use anyhow::{anyhow, Context, Result};
use esc_core::averaged::{floquet_rate, quartic_gains};
use esc_core::law::Order;
use esc_core::objective::EvenPower;
use esc_core::scenario::ObjectiveKind;
use esc_core::simulate::{lane_key, run_lanes, LaneKey, Sample, LANES};
use esc_core::tuning::{delay_design, effective_delay, executed_turn_rate, fitted_rate, theorem1_rate};
use esc_core::{Scenario, Summary};
use indicatif::ProgressBar;
use rayon::prelude::*;
use std::collections::HashMap;

/// Runs prepared at once: enough to fill every thread's lanes many times over.
const BLOCK: usize = 4096;

/// A group of fewer runs than this runs each alone: the lanes of a group take the time of a
/// full one.
const FEWEST_IN_LANES: usize = LANES / 2;

/// How a sweep's runs are done.
pub(super) struct Runner<'a> {
    pub(super) plan: &'a Plan,
    pub(super) base: &'a Scenario,
    pub(super) delay_aware: bool,
    /// Runs per lane group (1: each alone).
    pub(super) lanes: usize,
    pub(super) pool: rayon::ThreadPool,
}

/// A run ready to go: its index, point and scenario.
struct Prepared {
    index: usize,
    point: Point,
    scenario: Scenario,
}

impl Runner<'_> {
    /// Does the runs `indices`, handing each finished run to `sink` in the order of `indices`.
    pub(super) fn run_in_order(
        &self,
        indices: &[usize],
        progress: &ProgressBar,
        mut sink: impl FnMut(usize, Record) -> Result<()>,
    ) -> Result<()> {
        for block in indices.chunks(BLOCK) {
            let prepared = self.prepare(block)?;
            let groups = self.groups(&prepared);
            let done: Vec<Vec<(usize, Record)>> = self.pool.install(|| {
                groups
                    .par_iter()
                    .map(|group| self.run_group(&prepared, group, progress))
                    .collect::<Result<_>>()
            })?;
            let mut done: Vec<(usize, Record)> = done.into_iter().flatten().collect();
            done.sort_by_key(|(position, _)| *position);
            for (position, record) in done {
                sink(prepared[position].index, record)?;
            }
        }
        Ok(())
    }

    /// Does the runs `indices`, handing each group's runs to `sink` as soon as it ends.
    pub(super) fn run_as_done(
        &self,
        indices: &[usize],
        progress: &ProgressBar,
        sink: &(dyn Fn(usize, Record) -> Result<()> + Sync),
    ) -> Result<()> {
        for block in indices.chunks(BLOCK) {
            let prepared = self.prepare(block)?;
            let groups = self.groups(&prepared);
            self.pool.install(|| {
                groups.par_iter().try_for_each(|group| -> Result<()> {
                    for (position, record) in self.run_group(&prepared, group, progress)? {
                        sink(prepared[position].index, record)?;
                    }
                    Ok(())
                })
            })?;
        }
        Ok(())
    }

    fn prepare(&self, block: &[usize]) -> Result<Vec<Prepared>> {
        self.pool.install(|| {
            block
                .par_iter()
                .map(|&index| {
                    let point = self.plan.point(index);
                    let scenario = prepare(self.base, &point, self.delay_aware)?;
                    Ok(Prepared {
                        index,
                        point,
                        scenario,
                    })
                })
                .collect()
        })
    }

    /// The block's runs (positions in it) in lane groups, in order of their first run.
    fn groups(&self, prepared: &[Prepared]) -> Vec<Vec<usize>> {
        let mut groups: Vec<Vec<usize>> = Vec::new();
        let mut open: HashMap<LaneKey, usize> = HashMap::new();
        for (position, run) in prepared.iter().enumerate() {
            let key = if self.lanes > 1 {
                lane_key(&run.scenario)
            } else {
                None
            };
            let Some(key) = key else {
                groups.push(vec![position]);
                continue;
            };
            match open.get(&key) {
                Some(&g) if groups[g].len() < self.lanes => groups[g].push(position),
                _ => {
                    open.insert(key, groups.len());
                    groups.push(vec![position]);
                }
            }
        }
        // Short groups run each alone.
        groups
            .into_iter()
            .flat_map(|group| {
                if group.len() < FEWEST_IN_LANES.min(self.lanes) {
                    group.into_iter().map(|p| vec![p]).collect()
                } else {
                    vec![group]
                }
            })
            .collect()
    }

    fn run_group(
        &self,
        prepared: &[Prepared],
        group: &[usize],
        progress: &ProgressBar,
    ) -> Result<Vec<(usize, Record)>> {
        let mut distances: Vec<Vec<(f64, f64)>> = vec![Vec::new(); group.len()];
        let targets: Vec<(f64, f64)> = group
            .iter()
            .map(|&p| {
                (
                    prepared[p].scenario.objective.xd,
                    prepared[p].scenario.objective.yd,
                )
            })
            .collect();
        let mut on_row = |l: usize, row: &Sample| {
            let (xd, yd) = targets[l];
            distances[l].push((row.time, (row.x_avg - xd).hypot(row.y_avg - yd)));
        };
        let summaries: Vec<Summary> = if let [p] = group {
            let s = &prepared[*p].scenario;
            vec![esc_core::run(s, |row| on_row(0, row)).with_context(|| label(&prepared[*p]))?]
        } else {
            let scenarios: Vec<Scenario> = group.iter().map(|&p| prepared[p].scenario.clone()).collect();
            run_lanes(&scenarios, on_row).map_err(|e| anyhow!("runs {}: {e}", prepared[group[0]].index))?
        };
        progress.inc(group.len() as u64);
        Ok(group
            .iter()
            .zip(summaries)
            .zip(&distances)
            .map(|((&p, summary), distances)| (p, record(&prepared[p], summary, distances)))
            .collect())
    }
}

fn label(run: &Prepared) -> String {
    format!("run {} ({})", run.index, run.point.labels.join(", "))
}

/// The scenario of one run: the base with the point's values, and with `delay_aware`
/// `esc tune`'s delay rule for its effective delay.
fn prepare(base: &Scenario, point: &Point, delay_aware: bool) -> Result<Scenario> {
    let mut s = base
        .with_overrides(point.assignments.clone())
        .with_context(|| format!("run {}", point.labels.join(", ")))?;
    if delay_aware {
        let (epsilon, tau_c) = delay_design(effective_delay(&s), s.law.epsilon);
        let rows_per_period = (s.sim.output_interval / s.law.epsilon).round().max(1.0);
        s.law.epsilon = epsilon;
        s.law.delay_compensation = tau_c;
        s.sim.output_interval = rows_per_period * epsilon;
        // Rows, the last at t_end included, at whole dither periods see the average position.
        s.sim.t_end = s.sim.output_interval * (s.sim.t_end / s.sim.output_interval).round().max(1.0);
    }
    Ok(s)
}

/// A finished run's record: its summary, the rate fitted to its distances (time, orbit
/// centre's distance) and the averaged model's rates.
fn record(run: &Prepared, summary: Summary, distances: &[(f64, f64)]) -> Record {
    let s = &run.scenario;
    let d0 = distances.first().map_or(0.0, |d| d.1);
    let measured_rate = fitted_rate(distances, 0.3f64.min(0.5 * d0), 1e-3);
    let quartic = s.objective.kind == ObjectiveKind::Quartic
        || (s.objective.kind == ObjectiveKind::Power && s.objective.power == 4);
    let (averaged_rate, theorem1) = if quartic && s.law.order == Order::Third {
        let q = EvenPower::<4> {
            c1: s.objective.c1,
            c2: s.objective.c2,
            xd: s.objective.xd,
            yd: s.objective.yd,
            offset: 0.0,
        };
        let (c1, c2) = quartic_gains(s.law.a, s.law.c, &q);
        let omega = executed_turn_rate(s);
        (Some(floquet_rate(c1, c2, omega)), theorem1_rate(c1, c2, omega))
    } else {
        (None, None)
    };
    Record {
        labels: run.point.labels.clone(),
        x0: s.robot.x0,
        y0: s.robot.y0,
        summary,
        measured_rate,
        averaged_rate,
        theorem1_rate: theorem1,
    }
}
