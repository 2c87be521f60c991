//! `esc sweep`: many runs of a scenario over grids, ranges, random draws, seeds and rings of
//! starting points, in parallel.
//!
//! * [`dimension`]: the flags that make the dimensions, as types clap parses.
//! * [`plan`]: the run list, the product of every dimension; the run index fixes each run.
//! * [`record`]: a finished run and its `sweep.csv` row (written and read back).
//! * [`columnar`]: the same table as `sweep.parquet` (`--format parquet`).
//! * [`plot`]: the sweep's SVGs.
//! * [`shard`]: `--shard K/N` parts and `esc sweep merge`.

mod columnar;
mod dimension;
mod execute;
mod plan;
mod plot;
mod record;
mod shard;

use crate::progress::Bars;
use crate::source::ScenarioSource;
use anyhow::{anyhow, bail, Context, Result};
use dimension::parse_count;
use esc_core::simulate::LANES;
use esc_core::Scenario;
use execute::Runner;
use plan::{plan, Plan};
use record::{csv_header, csv_row};
pub use record::{Record, SWEEP_CSV};
use shard::{parse_shard, Manifest, MergeArgs, Part, Shard};
use std::fmt::Write as _;
use std::hash::{DefaultHasher, Hasher};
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
    pub grid: Vec<dimension::Grid>,

    /// A key over N evenly spaced values from START to STOP, both included, e.g.
    /// `--range measurement.delay=0:0.25:51`; repeatable
    #[arg(long, value_name = "KEY=START:STOP:N")]
    pub range: Vec<dimension::Range>,

    /// A key drawn uniformly from [LOW, HIGH] in each of --draws runs, e.g.
    /// `--uniform measurement.delay=0:0.25`; repeatable (all keys drawn together)
    #[arg(long, value_name = "KEY=LOW:HIGH")]
    pub uniform: Vec<dimension::Uniform>,

    /// Number of random draws of the --uniform keys
    #[arg(long, value_name = "N", default_value_t = 100, value_parser = parse_count)]
    pub draws: usize,

    /// Seed of the --uniform draws
    #[arg(long, value_name = "SEED", default_value_t = 1)]
    pub draw_seed: u64,

    /// Runs with measurement.seed = 1..N (the noise)
    #[arg(long, value_name = "N", value_parser = parse_count)]
    pub seeds: Option<usize>,

    /// Starting points on a circle around the target: `radius=0.85,n=16`; repeatable, one
    /// ring each
    #[arg(long, value_name = "radius=R,n=N")]
    pub ic_ring: Vec<dimension::Ring>,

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

    /// Runs advanced together on one core, in lock step (runs that share the step, dither,
    /// law order, turn rate, θ0, t_end, output interval, field type and measurement path);
    /// 1 runs each alone. The results are the same bit for bit
    #[arg(long, value_name = "N", default_value_t = LANES)]
    pub lanes: usize,

    /// Also run the sweep with each run alone (--lanes 1), check that the results are
    /// identical, and print the speed-up
    #[arg(long)]
    pub compare_lanes: bool,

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
    let threads = threads_of(&args)?;
    let runner = |threads: usize, lanes: usize| -> Result<Runner> {
        Ok(Runner {
            plan: &plan,
            base: &base,
            delay_aware: args.delay_aware,
            lanes,
            pool: rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .context("starting the worker threads")?,
        })
    };
    if let Some(shard) = args.shard {
        let manifest = shard_manifest(&args, shard, &name, &base, &plan)?;
        return run_shard(&runner(threads, args.lanes)?, &manifest, &dir);
    }
    let bars = Bars::for_stdout();
    let mut text = String::new();
    let output = Output {
        dir: &dir,
        columns: &plan.columns,
        format: Some(args.format),
    };
    let label = format!("{name} ({threads} thr)");
    let (tally, wall) = stream(&runner(threads, args.lanes)?, output, &bars, &label)?;
    write_throughput(&mut text, &name, (threads, args.lanes), &tally, wall)?;
    let quiet = Output {
        format: None,
        ..output
    };
    if args.compare_threads {
        let rerun = Rerun {
            label: format!("{name} (1 thr)"),
            theirs: "1 thread".to_string(),
            ours: format!("{threads} threads"),
            unit: "the 1-thread throughput",
        };
        rerun.compare(&mut text, &runner(1, args.lanes)?, quiet, &bars, (&tally, wall))?;
    }
    if args.compare_lanes {
        let rerun = Rerun {
            label: format!("{name} (alone)"),
            theirs: "each run alone".to_string(),
            ours: format!("{} lanes", args.lanes),
            unit: "the throughput",
        };
        rerun.compare(&mut text, &runner(threads, 1)?, quiet, &bars, (&tally, wall))?;
    }
    writeln!(
        text,
        "  converged (time_to_0.01 not null): {}/{n} ({:.1}%); diverged: {}/{n}",
        tally.converged,
        100.0 * tally.converged as f64 / tally.runs as f64,
        tally.diverged,
        n = tally.runs
    )?;
    write_plots(&mut text, &args, &dir, &name, &plan, &tally, &base)?;
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())?;
    out.flush()?;
    Ok(())
}

/// The worker threads of `args` (`--threads`, else every core), once `--threads` and
/// `--lanes` are checked.
fn threads_of(args: &SweepArgs) -> Result<usize> {
    let threads = args.threads.unwrap_or_else(num_threads);
    if threads == 0 {
        bail!("--threads 0: must be at least 1");
    }
    if !(1..=LANES).contains(&args.lanes) {
        bail!("--lanes {}: must be 1 (each run alone) to {LANES}", args.lanes);
    }
    Ok(threads)
}

/// The sweep's first report line: its runs, threads and lanes, and their throughput.
fn write_throughput(
    text: &mut String,
    name: &str,
    (threads, lanes): (usize, usize),
    tally: &Tally,
    wall: f64,
) -> Result<()> {
    writeln!(
        text,
        "{name}: {} runs on {threads} thread{}, {lanes} lane{} in {wall:.2} s: {:.2} runs/s, {:.1} M steps/s",
        tally.runs,
        if threads == 1 { "" } else { "s" },
        if lanes == 1 { "" } else { "s" },
        tally.runs as f64 / wall,
        tally.steps as f64 / wall / 1e6
    )?;
    Ok(())
}

/// Where a sweep's table goes (`format` `None`: nowhere, a comparison run).
#[derive(Clone, Copy)]
struct Output<'a> {
    dir: &'a Path,
    columns: &'a [String],
    format: Option<Format>,
}

/// What a sweep keeps of its runs as they stream to disk: counts, a digest of every row (to
/// compare two runs of the sweep), and the runs the plots show.
struct Tally {
    runs: usize,
    steps: u64,
    converged: usize,
    diverged: usize,
    digest: u64,
    plotted: Vec<Record>,
}

/// Draws the plots and says which files the sweep wrote.
fn write_plots(
    text: &mut String,
    args: &SweepArgs,
    dir: &Path,
    name: &str,
    plan: &Plan,
    tally: &Tally,
    base: &Scenario,
) -> Result<()> {
    let mut tables = Vec::new();
    if args.format != Format::Parquet {
        tables.push(SWEEP_CSV);
    }
    if args.format != Format::Csv {
        tables.push(columnar::SWEEP_PARQUET);
    }
    let plots = plot::write_all(
        dir,
        name,
        &plan.columns,
        &tally.plotted,
        !args.ic_ring.is_empty(),
        base,
    )?;
    writeln!(
        text,
        "  wrote {}: {}, {}",
        dir.display(),
        tables.join(", "),
        plots.join(", ")
    )?;
    Ok(())
}

/// The manifest of shard `shard` of the sweep; the options a shard cannot take are refused.
fn shard_manifest(
    args: &SweepArgs,
    shard: Shard,
    name: &str,
    base: &Scenario,
    plan: &Plan,
) -> Result<Manifest> {
    if args.compare_threads || args.compare_lanes {
        bail!("--compare-threads and --compare-lanes run the whole sweep twice; they do not combine with --shard");
    }
    if args.format != Format::Csv {
        bail!(
            "--format parquet or both does not combine with --shard: shards write CSV parts, \
             which `esc sweep merge` joins into sweep.csv"
        );
    }
    Ok(Manifest {
        name: name.to_string(),
        scenario: base.to_toml(),
        columns: plan.columns.clone(),
        rings: !args.ic_ring.is_empty(),
        runs: plan.len(),
        shard: shard.index,
        shards: shard.count,
    })
}

/// The sweep run once more another way (`--compare-threads`, `--compare-lanes`).
struct Rerun {
    label: String,
    /// The other way, e.g. "1 thread".
    theirs: String,
    /// This run's way, e.g. "2 threads".
    ours: String,
    /// What the speed-up is of.
    unit: &'static str,
}

impl Rerun {
    /// Reruns the sweep, writes the speed-up and fails when the results differ.
    fn compare(
        &self,
        text: &mut String,
        runner: &Runner,
        output: Output,
        bars: &Bars,
        (ours, wall): (&Tally, f64),
    ) -> Result<()> {
        let (theirs, their_wall) = stream(runner, output, bars, &self.label)?;
        let identical = theirs.digest == ours.digest;
        writeln!(
            text,
            "  {}: {their_wall:.2} s ({:.2} runs/s); {}: {:.2}× {}; results {}",
            self.theirs,
            theirs.runs as f64 / their_wall,
            self.ours,
            their_wall / wall,
            self.unit,
            if identical { "identical" } else { "DIFFER" }
        )?;
        if !identical {
            bail!(
                "the sweep's results differ between {} and {}",
                self.theirs,
                self.ours
            );
        }
        Ok(())
    }
}

/// Does every run of the runner's plan, writing each row as it comes; returns the tally and
/// the wall time.
fn stream(runner: &Runner, output: Output, bars: &Bars, label: &str) -> Result<(Tally, f64)> {
    let runs = runner.plan.len();
    let stride = plot::stride(runs);
    let format = output.format;
    let csv_path = output.dir.join(SWEEP_CSV);
    let mut csv = match format {
        Some(Format::Csv | Format::Both) => {
            let file = std::fs::File::create(&csv_path)
                .with_context(|| format!("creating {}", csv_path.display()))?;
            let mut csv = std::io::BufWriter::new(file);
            csv.write_all(csv_header(output.columns).as_bytes())?;
            Some(csv)
        }
        _ => None,
    };
    let mut parquet = match format {
        Some(Format::Parquet | Format::Both) => Some(columnar::ParquetSink::create(
            &output.dir.join(columnar::SWEEP_PARQUET),
            output.columns,
        )?),
        _ => None,
    };
    let mut tally = Tally {
        runs: 0,
        steps: 0,
        converged: 0,
        diverged: 0,
        digest: 0,
        plotted: Vec::new(),
    };
    let mut digest = DefaultHasher::new();
    let progress = bars.count_progress(label, runs as u64);
    let started = Instant::now();
    let indices: Vec<usize> = (0..runs).collect();
    runner.run_in_order(&indices, &progress, |i, record| {
        let row = csv_row(i, &record);
        digest.write(row.as_bytes());
        if let Some(csv) = &mut csv {
            csv.write_all(row.as_bytes())
                .with_context(|| format!("writing {}", csv_path.display()))?;
        }
        tally.runs += 1;
        tally.steps += record.summary.steps;
        tally.converged += usize::from(record.summary.time_to_tolerance.is_some());
        tally.diverged += usize::from(record.summary.diverged);
        if i % stride == 0 {
            tally.plotted.push(record.clone());
        }
        if let Some(parquet) = &mut parquet {
            parquet.push(record)?;
        }
        Ok(())
    })?;
    let wall = started.elapsed().as_secs_f64();
    progress.finish_and_clear();
    if let Some(mut csv) = csv {
        csv.flush()
            .with_context(|| format!("writing {}", csv_path.display()))?;
    }
    if let Some(parquet) = parquet {
        parquet.finish()?;
    }
    tally.digest = digest.finish();
    Ok((tally, wall))
}

/// Runs the shard's runs that its part does not hold yet, appending each row when it is done.
fn run_shard(runner: &Runner, manifest: &Manifest, dir: &Path) -> Result<()> {
    let shard = Shard {
        index: manifest.shard,
        count: manifest.shards,
    };
    let range = shard.range(runner.plan.len());
    let part = Part::open(dir, manifest)?;
    let todo: Vec<usize> = range.clone().filter(|i| !part.done.contains(i)).collect();
    let resumed = range.len() - todo.len();
    let part = Mutex::new(part);
    let bars = Bars::for_stdout();
    let progress = bars.count_progress(
        &format!("{} shard {}/{}", manifest.name, shard.index, shard.count),
        todo.len() as u64,
    );
    let started = Instant::now();
    runner.run_as_done(&todo, &progress, &|i, record| {
        part.lock()
            .map_err(|_| anyhow!("a worker panicked"))?
            .append(&csv_row(i, &record))
    })?;
    progress.finish_and_clear();
    println!(
        "{}: shard {}/{}: runs {}..{} of {}; {resumed} already done, {} run in {:.2} s; wrote {}",
        manifest.name,
        shard.index,
        shard.count,
        range.start,
        range.end,
        runner.plan.len(),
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
