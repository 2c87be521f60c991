//! The run list: the product of every dimension of `esc sweep` (grids, ranges, random draws,
//! seeds, rings of starting points), in a fixed order, so that a run's index fixes its
//! parameters and seed on every machine.

use super::dimension::{ring_dimension, seeds_dimension, uniform_dimension, Grid};
use super::SweepArgs;
use anyhow::{anyhow, bail, Context, Result};
use esc_core::Scenario;

/// One value of a dimension: what the CSV shows and what it sets.
#[derive(Clone)]
pub(super) struct Point {
    pub(super) labels: Vec<String>,
    pub(super) assignments: Vec<(String, toml::Value)>,
}

/// One dimension: its columns and its points, made from their index when due (a dimension of
/// 10⁵ seeds or range values holds none of them).
pub(super) struct Dimension {
    pub(super) columns: Vec<String>,
    pub(super) len: usize,
    pub(super) point: Box<dyn Fn(usize) -> Point + Send + Sync>,
}

impl Dimension {
    /// A dimension of points listed in full.
    pub(super) fn listed(columns: Vec<String>, points: Vec<Point>) -> Self {
        Self {
            columns,
            len: points.len(),
            point: Box::new(move |i| points[i].clone()),
        }
    }
}

/// The runs to do: the product of the dimensions, the last one varying fastest. A run is
/// made from its index when it is due, so the plan's size does not grow with the runs'.
pub(super) struct Plan {
    pub(super) columns: Vec<String>,
    dimensions: Vec<Dimension>,
    runs: usize,
}

impl Plan {
    /// The number of runs.
    pub(super) fn len(&self) -> usize {
        self.runs
    }

    /// Run `index`: each dimension's point, the labels and assignments in dimension order.
    pub(super) fn point(&self, index: usize) -> Point {
        let mut digits = vec![0; self.dimensions.len()];
        let mut rest = index;
        for (d, digit) in self.dimensions.iter().zip(&mut digits).rev() {
            *digit = rest % d.len;
            rest /= d.len;
        }
        let mut point = Point {
            labels: Vec::new(),
            assignments: Vec::new(),
        };
        for (d, &digit) in self.dimensions.iter().zip(&digits) {
            let p = (d.point)(digit);
            point.labels.extend(p.labels);
            point.assignments.extend(p.assignments);
        }
        point
    }
}

/// The plan of `args` over `base`: the dimensions in the order grids, ranges, draws, seeds,
/// rings; every run's values are checked before any runs, so a bad value is reported at once.
pub(super) fn plan(args: &SweepArgs, base: &Scenario) -> Result<Plan> {
    let mut dimensions: Vec<Dimension> = args.grid.iter().map(Grid::dimension).collect();
    dimensions.extend(args.range.iter().map(|range| range.dimension(base)));
    if !args.uniform.is_empty() {
        dimensions.push(uniform_dimension(&args.uniform, args.draws, args.draw_seed, base));
    }
    dimensions.extend(args.seeds.map(seeds_dimension));
    if !args.ic_ring.is_empty() {
        dimensions.push(ring_dimension(&args.ic_ring, base));
    }
    if dimensions.is_empty() {
        bail!("nothing to sweep: give --grid, --range, --uniform, --seeds or --ic-ring");
    }
    let runs = dimensions
        .iter()
        .try_fold(1usize, |runs, d| runs.checked_mul(d.len))
        .ok_or_else(|| anyhow!("the sweep's dimensions multiply to more runs than this machine can count"))?;
    let plan = Plan {
        columns: dimensions.iter().flat_map(|d| d.columns.clone()).collect(),
        dimensions,
        runs,
    };
    for i in 0..plan.len() {
        let run = plan.point(i);
        base.with_overrides(run.assignments)
            .with_context(|| format!("in the sweep's values ({})", run.labels.join(", ")))?;
    }
    Ok(plan)
}
