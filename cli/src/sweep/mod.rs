//! `esc sweep`: many runs of a scenario over grids, ranges, random draws, seeds and rings of
//! starting points, in parallel.
//!
//! * [`plan`]: the run list, the product of every dimension; the run index fixes each run.
//! * [`record`]: a finished run and its `sweep.csv` row (written and read back).
//! * [`columnar`]: the same table as `sweep.parquet` (`--format parquet`).
//! * [`plot`]: the sweep's SVGs.
//! * [`shard`]: `--shard K/N` parts and `esc sweep merge`.

mod columnar;
mod plan;
mod plot;
mod record;
mod shard;

use crate::progress::Bars;
use crate::source::ScenarioSource;
use anyhow::{anyhow, bail, Context, Result};
use esc_core::law::Order;
use esc_core::lbs::{floquet_rate, quartic_gains};
use esc_core::objective::EvenPower;
use esc_core::scenario::ObjectiveKind;
use esc_core::tuning::{delay_design, effective_delay, executed_turn_rate, fitted_rate, theorem1_rate};
use esc_core::Scenario;
use plan::{plan, Plan, Point};
use rayon::prelude::*;
use record::{csv_row, write_csv};
pub use record::{Record, SWEEP_CSV};
use shard::{parse_shard, Manifest, MergeArgs, Part, Shard};
use std::fmt::Write as _;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

/// Run a scenario many times over varied keys, in parallel, and tabulate and plot the results.
///
/// Every option below adds a dimension; the runs are all combinations (the product). Writes, in
/// DIR: sweep.csv (one row per run: the varied values, then diverged, divergence_reason,
/// divergence_time, final_time, final_x, final_y, final_distance, time_to_0.01 (these two of
/// the position averaged over a dither period), max_abs_v,
/// steps, measured_rate (the fitted exponential rate of the distance from min(0.3 m, d0/2) down
/// to 1 mm), averaged_rate and theorem1_rate (the averaged model's, for the third-order law on
/// a quartic), final_distance_instantaneous, time_to_0.01_instantaneous (of the robot itself)),
/// and plots against the first varied key: time_to_0.01.svg,
/// final_distance.svg, success_rate.svg, rate.svg, and ic_map.svg for --ic-ring.
/// The results do not depend on the number of threads.
#[derive(clap::Args)]
#[command(verbatim_doc_comment)]
pub struct SweepArgs {
    #[command(flatten)]
    pub source: ScenarioSource,

    /// A key over listed values, e.g. `--grid law.epsilon=0.001,0.002`; repeatable
    #[arg(long, value_name = "KEY=V1,V2,...")]
    pub grid: Vec<String>,

    /// A key over N evenly spaced values from START to STOP, both included, e.g.
    /// `--range measurement.delay=0:0.25:51`; repeatable
    #[arg(long, value_name = "KEY=START:STOP:N")]
    pub range: Vec<String>,

    /// A key drawn uniformly from [LOW, HIGH] in each of --draws runs, e.g.
    /// `--uniform measurement.delay=0:0.25`; repeatable (all keys drawn together)
    #[arg(long, value_name = "KEY=LOW:HIGH")]
    pub uniform: Vec<String>,

    /// Number of random draws of the --uniform keys
    #[arg(long, value_name = "N", default_value_t = 100)]
    pub draws: usize,

    /// Seed of the --uniform draws
    #[arg(long, value_name = "SEED", default_value_t = 1)]
    pub draw_seed: u64,

    /// Runs with measurement.seed = 1..N (the noise)
    #[arg(long, value_name = "N")]
    pub seeds: Option<u64>,

    /// Starting points on a circle around the target: `radius=0.85,n=16`; repeatable, one
    /// ring each
    #[arg(long, value_name = "radius=R,n=N")]
    pub ic_ring: Vec<String>,

    /// Replace each run's ε and law.delay_compensation by `esc tune`'s delay rule for its
    /// effective delay (ε = 2τ/k ≥ the run's ε, τc = τ), keeping the gains
    #[arg(long)]
    pub delay_aware: bool,

    /// Worker threads [default: all cores]
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,

    /// Also run the sweep on one thread, check that the results are identical, and print the
    /// speed-up
    #[arg(long)]
    pub compare_threads: bool,

    /// The results table: `csv` (sweep.csv), `parquet` (sweep.parquet: the same columns, typed,
    /// an empty cell a null; for sweeps of 10^5 runs and more) or `both`
    #[arg(long, value_enum, default_value_t = Format::Csv)]
    pub format: Format,

    /// Output directory [default: sweeps/<preset name, or the scenario file's stem>]
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,

    /// Run only the K-th of N equal slices of the run list (e.g. 2/3), appending each finished
    /// run's row to DIR/sweep.part-K-of-N.csv; the same command again resumes it. `esc sweep
    /// merge` joins the parts into sweep.csv and the plots
    #[arg(long, value_name = "K/N", value_parser = parse_shard)]
    pub shard: Option<Shard>,

    #[command(subcommand)]
    pub command: Option<SweepCommand>,
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    Csv,
    Parquet,
    Both,
}

#[derive(clap::Subcommand)]
pub enum SweepCommand {
    /// Join the parts of a sharded sweep into exactly the sweep.csv and plots the unsharded
    /// sweep writes
    Merge(MergeArgs),
}

pub fn run(args: SweepArgs) -> Result<()> {
    if let Some(SweepCommand::Merge(merge)) = args.command {
        return shard::merge(merge);
    }
    let (name, base) = args.source.resolve()?;
    let plan = plan(&args, &base)?;
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| Path::new("sweeps").join(&name));
    std::fs::create_dir_all(&dir).with_context(|| format!("creating output directory {}", dir.display()))?;
    let threads = args.threads.unwrap_or_else(num_threads);
    if threads == 0 {
        bail!("--threads 0: must be at least 1");
    }
    if let Some(shard) = args.shard {
        if args.compare_threads {
            bail!("--compare-threads runs the whole sweep twice; it does not combine with --shard");
        }
        if args.format != Format::Csv {
            bail!(
                "--format parquet or both does not combine with --shard: shards write CSV parts, \
                 which `esc sweep merge` joins into sweep.csv"
            );
        }
        let manifest = Manifest {
            name: name.clone(),
            scenario: base.to_toml(),
            columns: plan.columns.clone(),
            rings: !args.ic_ring.is_empty(),
            runs: plan.runs.len(),
            shard: shard.index,
            shards: shard.count,
        };
        return run_shard(&plan, &base, &manifest, &dir, args.delay_aware, threads);
    }
    let bars = Bars::for_stdout();
    let mut text = String::new();
    let (records, wall) = execute(&plan, &base, args.delay_aware, threads, &bars, &name)?;
    let steps: u64 = records.iter().map(|r| r.summary.steps).sum();
    writeln!(
        text,
        "{name}: {} runs on {threads} thread{} in {wall:.2} s: {:.2} runs/s, {:.1} M steps/s",
        records.len(),
        if threads == 1 { "" } else { "s" },
        records.len() as f64 / wall,
        steps as f64 / wall / 1e6
    )?;
    if args.compare_threads {
        let (single, single_wall) = execute(&plan, &base, args.delay_aware, 1, &bars, &name)?;
        let identical = single == records;
        writeln!(
            text,
            "  1 thread: {single_wall:.2} s ({:.2} runs/s); {threads} threads: {:.2}× the 1-thread throughput; \
             results {}",
            single.len() as f64 / single_wall,
            single_wall / wall,
            if identical { "identical" } else { "DIFFER" }
        )?;
        if !identical {
            bail!("the sweep's results differ between 1 and {threads} threads");
        }
    }
    let converged = records
        .iter()
        .filter(|r| r.summary.time_to_tolerance.is_some())
        .count();
    let diverged = records.iter().filter(|r| r.summary.diverged).count();
    writeln!(
        text,
        "  converged (time_to_0.01 not null): {converged}/{n} ({:.1}%); diverged: {diverged}/{n}",
        100.0 * converged as f64 / records.len() as f64,
        n = records.len()
    )?;
    let mut tables = Vec::new();
    if args.format != Format::Parquet {
        write_csv(&dir.join(SWEEP_CSV), &plan.columns, &records)?;
        tables.push(SWEEP_CSV);
    }
    if args.format != Format::Csv {
        columnar::write_parquet(&dir.join(columnar::SWEEP_PARQUET), &plan.columns, &records)?;
        tables.push(columnar::SWEEP_PARQUET);
    }
    let plots = plot::write_all(
        &dir,
        &name,
        &plan.columns,
        &records,
        !args.ic_ring.is_empty(),
        &base,
    )?;
    writeln!(
        text,
        "  wrote {}: {}, {}",
        dir.display(),
        tables.join(", "),
        plots.join(", ")
    )?;
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())?;
    out.flush()?;
    Ok(())
}

/// Runs the shard's runs that its part does not hold yet, appending each row when it is done.
fn run_shard(
    plan: &Plan,
    base: &Scenario,
    manifest: &Manifest,
    dir: &Path,
    delay_aware: bool,
    threads: usize,
) -> Result<()> {
    let shard = Shard {
        index: manifest.shard,
        count: manifest.shards,
    };
    let range = shard.range(plan.runs.len());
    let part = Part::open(dir, manifest)?;
    let todo: Vec<usize> = range.clone().filter(|i| !part.done.contains(i)).collect();
    let resumed = range.len() - todo.len();
    let part = Mutex::new(part);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .context("starting the worker threads")?;
    let bars = Bars::for_stdout();
    let progress = bars.count_progress(
        &format!("{} shard {}/{}", manifest.name, shard.index, shard.count),
        todo.len() as u64,
    );
    let started = Instant::now();
    pool.install(|| {
        todo.par_iter().try_for_each(|&i| -> Result<()> {
            let row = csv_row(i, &run_one(base, &plan.runs[i], delay_aware)?);
            part.lock()
                .map_err(|_| anyhow!("a worker panicked"))?
                .append(&row)?;
            progress.inc(1);
            Ok(())
        })
    })?;
    progress.finish_and_clear();
    println!(
        "{}: shard {}/{}: runs {}..{} of {}; {resumed} already done, {} run in {:.2} s; wrote {}",
        manifest.name,
        shard.index,
        shard.count,
        range.start,
        range.end,
        plan.runs.len(),
        todo.len(),
        started.elapsed().as_secs_f64(),
        dir.join(format!("sweep.part-{}-of-{}.csv", shard.index, shard.count))
            .display()
    );
    Ok(())
}

fn num_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

fn execute(
    plan: &Plan,
    base: &Scenario,
    delay_aware: bool,
    threads: usize,
    bars: &Bars,
    name: &str,
) -> Result<(Vec<Record>, f64)> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .context("starting the worker threads")?;
    let progress = bars.count_progress(&format!("{name} ({threads} thr)"), plan.runs.len() as u64);
    let started = Instant::now();
    let records: Result<Vec<Record>> = pool.install(|| {
        plan.runs
            .par_iter()
            .map(|point| {
                let record = run_one(base, point, delay_aware);
                progress.inc(1);
                record
            })
            .collect()
    });
    let wall = started.elapsed().as_secs_f64();
    progress.finish_and_clear();
    Ok((records?, wall))
}

fn run_one(base: &Scenario, point: &Point, delay_aware: bool) -> Result<Record> {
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
    let (xd, yd) = (s.objective.xd, s.objective.yd);
    let mut distances = Vec::new();
    let summary = esc_core::run(&s, |row| {
        distances.push((row.time, (row.x_avg - xd).hypot(row.y_avg - yd)))
    })?;
    let d0 = distances.first().map_or(0.0, |d| d.1);
    let measured_rate = fitted_rate(&distances, 0.3f64.min(0.5 * d0), 1e-3);
    let quartic = s.objective.kind == ObjectiveKind::Quartic
        || (s.objective.kind == ObjectiveKind::Power && s.objective.power == 4);
    let (averaged_rate, theorem1) = if quartic && s.law.order == Order::Third {
        let q = EvenPower::<4> {
            c1: s.objective.c1,
            c2: s.objective.c2,
            xd,
            yd,
            offset: 0.0,
        };
        let (c1, c2) = quartic_gains(s.law.a, s.law.c, &q);
        let omega = executed_turn_rate(&s);
        (Some(floquet_rate(c1, c2, omega)), theorem1_rate(c1, c2, omega))
    } else {
        (None, None)
    };
    Ok(Record {
        labels: point.labels.clone(),
        x0: s.robot.x0,
        y0: s.robot.y0,
        summary,
        measured_rate,
        averaged_rate,
        theorem1_rate: theorem1,
    })
}
