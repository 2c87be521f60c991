//! `esc sweep`: many runs of a scenario over grids, ranges, random draws, seeds and rings of
//! starting points, in parallel.

use crate::progress::Bars;
use crate::source::ScenarioSource;
use crate::sweep_plot;
use crate::sweep_shard::{self, parse_shard, Manifest, MergeArgs, Part, Shard};
use anyhow::{anyhow, bail, Context, Result};
use esc_core::law::Order;
use esc_core::lbs::{floquet_rate, quartic_gains};
use esc_core::measurement::NoiseSource;
use esc_core::objective::EvenPower;
use esc_core::scenario::ObjectiveKind;
use esc_core::simulate::DivergenceReason;
use esc_core::tuning::{delay_design, effective_delay, executed_turn_rate, fitted_rate, theorem1_rate};
use esc_core::{Scenario, Summary};
use rayon::prelude::*;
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

#[derive(clap::Subcommand)]
pub enum SweepCommand {
    /// Join the parts of a sharded sweep into exactly the sweep.csv and plots the unsharded
    /// sweep writes
    Merge(MergeArgs),
}

/// One value of a dimension: what the CSV shows and what it sets.
#[derive(Clone)]
struct Point {
    labels: Vec<String>,
    assignments: Vec<(String, toml::Value)>,
}

struct Dimension {
    columns: Vec<String>,
    points: Vec<Point>,
}

/// A run to do: its index and the assignments of each dimension's point.
struct Plan {
    columns: Vec<String>,
    runs: Vec<Point>,
}

/// One finished run.
#[derive(Clone, PartialEq)]
pub struct Record {
    pub labels: Vec<String>,
    pub x0: f64,
    pub y0: f64,
    pub summary: Summary,
    pub measured_rate: Option<f64>,
    pub averaged_rate: Option<f64>,
    pub theorem1_rate: Option<f64>,
}

pub const SWEEP_CSV: &str = "sweep.csv";

pub fn run(args: SweepArgs) -> Result<()> {
    if let Some(SweepCommand::Merge(merge)) = args.command {
        return sweep_shard::merge(merge);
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
    write_csv(&dir.join(SWEEP_CSV), &plan.columns, &records)?;
    let plots = sweep_plot::write_all(
        &dir,
        &name,
        &plan.columns,
        &records,
        !args.ic_ring.is_empty(),
        &base,
    )?;
    writeln!(
        text,
        "  wrote {}: {SWEEP_CSV}, {}",
        dir.display(),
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

fn plan(args: &SweepArgs, base: &Scenario) -> Result<Plan> {
    let known = Scenario::known_keys();
    let key_of = |option: &str, text: &str| -> Result<(String, String)> {
        let (key, rest) = text
            .split_once('=')
            .ok_or_else(|| anyhow!("{option} {text}: expected KEY=..., e.g. {}", example(option)))?;
        let key = key.trim().to_string();
        if !known.contains(&key) {
            bail!(
                "{option} {text}: `{key}` is not a scenario key; the sections and keys are listed by \
                 `esc scenario table1`"
            );
        }
        Ok((key, rest.trim().to_string()))
    };
    let mut dimensions = Vec::new();
    for text in &args.grid {
        let (key, values) = key_of("--grid", text)?;
        let points = values
            .split(',')
            .map(str::trim)
            .filter(|v| !v.is_empty())
            .map(|v| Point {
                labels: vec![v.to_string()],
                assignments: vec![(key.clone(), esc_core::scenario::parse_value(v))],
            })
            .collect::<Vec<_>>();
        if points.is_empty() {
            bail!("--grid {text}: no values; list them as {key}=V1,V2,...");
        }
        dimensions.push(Dimension {
            columns: vec![key],
            points,
        });
    }
    for text in &args.range {
        let (key, spec) = key_of("--range", text)?;
        let parts: Vec<&str> = spec.split(':').collect();
        let bad = || {
            anyhow!(
                "--range {text}: expected {key}=START:STOP:N with finite START, STOP and an integer N ≥ 1"
            )
        };
        let [start, stop, n] = parts[..] else {
            return Err(bad());
        };
        let (start, stop) = (number(start).ok_or_else(bad)?, number(stop).ok_or_else(bad)?);
        let n: usize = n.trim().parse().ok().filter(|n| *n >= 1).ok_or_else(bad)?;
        let points = (0..n)
            .map(|i| {
                let v = if n == 1 {
                    start
                } else {
                    start + (stop - start) * i as f64 / (n - 1) as f64
                };
                Point {
                    labels: vec![format!("{v}")],
                    assignments: vec![(key.clone(), value_for(base, &key, v))],
                }
            })
            .collect();
        dimensions.push(Dimension {
            columns: vec![key],
            points,
        });
    }
    if !args.uniform.is_empty() {
        let mut bounds = Vec::new();
        for text in &args.uniform {
            let (key, spec) = key_of("--uniform", text)?;
            let bad = || anyhow!("--uniform {text}: expected {key}=LOW:HIGH with finite LOW ≤ HIGH");
            let (low, high) = spec.split_once(':').ok_or_else(bad)?;
            let (low, high) = (number(low).ok_or_else(bad)?, number(high).ok_or_else(bad)?);
            if low > high {
                return Err(bad());
            }
            bounds.push((key, low, high));
        }
        if args.draws == 0 {
            bail!("--draws 0: must be at least 1");
        }
        let mut rng = NoiseSource::new(args.draw_seed);
        let points = (0..args.draws)
            .map(|_| {
                let values: Vec<(String, f64)> = bounds
                    .iter()
                    .map(|(key, low, high)| (key.clone(), low + (high - low) * rng.uniform()))
                    .collect();
                Point {
                    labels: values.iter().map(|(_, v)| format!("{v}")).collect(),
                    assignments: values
                        .iter()
                        .map(|(k, v)| (k.clone(), value_for(base, k, *v)))
                        .collect(),
                }
            })
            .collect();
        dimensions.push(Dimension {
            columns: bounds.into_iter().map(|b| b.0).collect(),
            points,
        });
    }
    if let Some(n) = args.seeds {
        if n == 0 {
            bail!("--seeds 0: must be at least 1");
        }
        dimensions.push(Dimension {
            columns: vec!["measurement.seed".to_string()],
            points: (1..=n)
                .map(|seed| Point {
                    labels: vec![seed.to_string()],
                    assignments: vec![("measurement.seed".to_string(), toml::Value::Integer(seed as i64))],
                })
                .collect(),
        });
    }
    if !args.ic_ring.is_empty() {
        let mut points = Vec::new();
        for text in &args.ic_ring {
            let (radius, n) = ring(text)?;
            for k in 0..n {
                let angle = 360.0 * k as f64 / n as f64;
                let (sin, cos) = angle.to_radians().sin_cos();
                let (x0, y0) = (base.objective.xd + radius * cos, base.objective.yd + radius * sin);
                points.push(Point {
                    labels: vec![format!("{radius}"), format!("{angle}")],
                    assignments: vec![
                        ("robot.x0".to_string(), toml::Value::Float(x0)),
                        ("robot.y0".to_string(), toml::Value::Float(y0)),
                    ],
                });
            }
        }
        dimensions.push(Dimension {
            columns: vec!["ring_radius".to_string(), "ring_angle_deg".to_string()],
            points,
        });
    }
    if dimensions.is_empty() {
        bail!("nothing to sweep: give --grid, --range, --uniform, --seeds or --ic-ring");
    }
    let mut runs = vec![Point {
        labels: Vec::new(),
        assignments: Vec::new(),
    }];
    for d in &dimensions {
        runs = runs
            .iter()
            .flat_map(|run| {
                d.points.iter().map(move |p| Point {
                    labels: run.labels.iter().chain(&p.labels).cloned().collect(),
                    assignments: run.assignments.iter().chain(&p.assignments).cloned().collect(),
                })
            })
            .collect();
    }
    // Every run's values are checked before any runs, so a bad value is reported at once.
    for run in &runs {
        base.with_overrides(run.assignments.clone())
            .with_context(|| format!("in the sweep's values ({})", run.labels.join(", ")))?;
    }
    Ok(Plan {
        columns: dimensions.into_iter().flat_map(|d| d.columns).collect(),
        runs,
    })
}

fn example(option: &str) -> &'static str {
    match option {
        "--grid" => "--grid law.epsilon=0.001,0.002",
        "--range" => "--range measurement.delay=0:0.25:51",
        _ => "--uniform measurement.delay=0:0.25",
    }
}

fn number(text: &str) -> Option<f64> {
    text.trim().parse::<f64>().ok().filter(|v| v.is_finite())
}

/// An integer key (measurement.seed, law.kappa, objective.power) takes a rounded value.
fn value_for(base: &Scenario, key: &str, v: f64) -> toml::Value {
    let doc = toml::Table::try_from(base).expect("a scenario always serialises");
    let is_integer = key
        .split_once('.')
        .and_then(|(s, k)| doc.get(s)?.get(k).map(|x| x.is_integer()))
        .unwrap_or(false);
    if is_integer {
        toml::Value::Integer(v.round() as i64)
    } else {
        toml::Value::Float(v)
    }
}

fn ring(text: &str) -> Result<(f64, usize)> {
    let bad = |why: &str| anyhow!("--ic-ring {text}: {why}; expected radius=R,n=N, e.g. radius=0.85,n=16");
    let (mut radius, mut n) = (None, None);
    for part in text.split(',') {
        let (k, v) = part
            .split_once('=')
            .ok_or_else(|| bad("each part is name=value"))?;
        match k.trim() {
            "radius" => {
                radius = Some(
                    number(v)
                        .filter(|r| *r > 0.0)
                        .ok_or_else(|| bad("radius must be > 0"))?,
                )
            }
            "n" => {
                n = Some(
                    v.trim()
                        .parse::<usize>()
                        .ok()
                        .filter(|n| *n >= 1)
                        .ok_or_else(|| bad("n must be an integer ≥ 1"))?,
                )
            }
            other => return Err(bad(&format!("unknown part `{other}`"))),
        }
    }
    Ok((
        radius.ok_or_else(|| bad("radius is missing"))?,
        n.ok_or_else(|| bad("n is missing"))?,
    ))
}

/// The first line of `sweep.csv`.
pub fn csv_header(columns: &[String]) -> String {
    let mut text = String::from("run,");
    for c in columns {
        text.push_str(c);
        text.push(',');
    }
    text.push_str(
        "robot.x0,robot.y0,diverged,divergence_reason,divergence_time,final_time,final_x,final_y,final_distance,\
         time_to_0.01,max_abs_v,steps,measured_rate,averaged_rate,theorem1_rate,final_distance_instantaneous,\
         time_to_0.01_instantaneous\n",
    );
    text
}

/// Run `i`'s line of `sweep.csv`, newline included.
pub fn csv_row(i: usize, r: &Record) -> String {
    let opt = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v}"));
    let s = &r.summary;
    let reason = s.divergence.map_or("", |d| match d.reason {
        DivergenceReason::NonFinite => "non_finite",
        DivergenceReason::TooFar => "too_far",
    });
    format!(
        "{i},{}{},{},{},{reason},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
        r.labels.iter().map(|l| format!("{l},")).collect::<String>(),
        r.x0,
        r.y0,
        s.diverged,
        opt(s.divergence.map(|d| d.time)),
        s.final_time,
        s.final_x,
        s.final_y,
        s.final_distance,
        opt(s.time_to_tolerance),
        s.max_abs_v,
        s.steps,
        opt(r.measured_rate),
        opt(r.averaged_rate),
        opt(r.theorem1_rate),
        s.final_distance_instantaneous,
        opt(s.time_to_tolerance_instantaneous)
    )
}

fn write_csv(path: &Path, columns: &[String], records: &[Record]) -> Result<()> {
    let mut text = csv_header(columns);
    for (i, r) in records.iter().enumerate() {
        text.push_str(&csv_row(i, r));
    }
    std::fs::write(path, text).with_context(|| format!("writing {}", path.display()))
}
