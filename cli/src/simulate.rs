//! `esc simulate`: one scenario (or both laws of it) to a run directory.

use crate::mcap::McapRun;
use crate::output::{
    write_scenario, write_summary, RunSummary, TrajectoryCsv, SCENARIO_TOML, SUMMARY_JSON, TRAJECTORY_CSV,
    TRAJECTORY_SVG,
};
use crate::plot::{self, Figure, Trace};
use crate::progress::Bars;
use crate::source::ScenarioSource;
use anyhow::{anyhow, Context, Result};
use esc_core::law::Order;
use esc_core::scenario::ControlMode;
use esc_core::simulate::{output_times, DivergenceReason, SummaryBuilder, CONVERGENCE_TOLERANCE};
use esc_core::{Scenario, Simulation, Summary};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The SVG keeps at most about this many points per trace; the CSV keeps every row.
const PLOT_POINTS: usize = 4000;

/// Run a scenario and write its trajectory, summary and plot.
///
/// The scenario is the preset (table1 when neither --preset nor --scenario is given), then the
/// file's keys over it, then each --set in order. Writes, in DIR:
///   trajectory.csv  time,x,y,theta,J,J_measured,v,h,x_avg,y_avg (x_avg, y_avg: the position
///                   averaged over the last dither period), one row per sim.output_interval from t = 0
///   summary.json    preset, diverged, final_x, final_y (the robot), final_x_avg, final_y_avg,
///                   final_distance and time_to_0.01 (of the averaged position), their
///                   _instantaneous versions (of the robot), max_abs_v,
///                   steps, wall_seconds, and divergence, final_time, law_order, scenario, set;
///                   coming to rest (law.rest = "auto"): time_to_rest, rest_distance,
///                   rest_speed, path_at_rest, reacquire_time, rest_fraction, time_lost and
///                   source_estimate {x, y, radius} (docs/rest.md)
///   trajectory.svg  x(t), y(t) and the path y(x), as in the paper's Figure 3, and the
///                   orbit centre's distance to the target on a log scale
///   scenario.toml   the resolved scenario (`esc simulate --scenario DIR/scenario.toml` repeats the run)
/// A diverged run is a result: its files are written and the exit status is 0.
#[derive(clap::Args)]
#[command(verbatim_doc_comment)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub source: ScenarioSource,

    /// Output directory [default: runs/<preset name, or the scenario file's stem>]
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,

    /// Run the scenario with both laws, law.order = third and law.order = first. DIR/third/ and
    /// DIR/first/ each get the four files of a run; DIR/trajectory.csv and DIR/summary.json are
    /// those of the scenario's own law.order, and DIR/trajectory.svg overlays both laws
    #[arg(long)]
    pub compare: bool,

    /// Also write the run as ROS 2 topics in an MCAP file (Foxglove, rosbag2), on simulated
    /// time: /odom, /cmd_vel, /esc/j, /esc/j_measured at every row, /esc/path (the averaged
    /// path) at the end
    #[arg(long, value_name = "FILE.mcap", conflicts_with = "compare")]
    pub mcap: Option<PathBuf>,
}

/// What a run needs besides its scenario: where it came from, for the summary and the title.
struct Origin<'a> {
    name: String,
    file: Option<&'a Path>,
    set: &'a [String],
}

pub fn run(args: SimulateArgs) -> Result<()> {
    let (origin, scenario) = resolve(&args)?;
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| Path::new("runs").join(&origin.name));
    let bars = Bars::for_stdout();
    if args.compare {
        compare(&origin, &scenario, &dir, &bars)
    } else {
        create_dir(&dir)?;
        let outcome = simulate(&scenario, &dir, &bars, &origin.name, args.mcap.as_deref())?;
        write_run_files(&dir, &origin, &scenario, &outcome)?;
        let mut report = Report::default();
        report_run(&mut report, &origin.name, &scenario, &outcome);
        report.line(format_args!("  wrote {}: {}", dir.display(), file_list()));
        if let Some(mcap) = &args.mcap {
            report.line(format_args!("  wrote {}", mcap.display()));
        }
        report.print()
    }
}

fn resolve(args: &SimulateArgs) -> Result<(Origin<'_>, Scenario)> {
    let (name, scenario) = args.source.resolve()?;
    let origin = Origin {
        name,
        file: args.source.scenario.as_deref(),
        set: &args.source.set,
    };
    Ok((origin, scenario))
}

/// One law's run of `--compare`, in its own subdirectory.
struct LawRun {
    order: Order,
    scenario: Scenario,
    dir: PathBuf,
}

fn compare(origin: &Origin, scenario: &Scenario, dir: &Path, bars: &Bars) -> Result<()> {
    let runs = [Order::Third, Order::First].map(|order| {
        let mut law_scenario = scenario.clone();
        law_scenario.law.order = order;
        LawRun {
            order,
            scenario: law_scenario,
            dir: dir.join(order.name()),
        }
    });
    for run in &runs {
        create_dir(&run.dir)?;
    }
    let law_simulation = |run: &LawRun| {
        let label = format!("{} ({})", origin.name, run.order.name());
        simulate(&run.scenario, &run.dir, bars, &label, None)
    };
    let [third, first] = &runs;
    // The laws are independent: one on another thread halves the wall time.
    let (third_outcome, first_outcome) = std::thread::scope(|scope| {
        let third_thread = scope.spawn(|| law_simulation(third));
        let first_outcome = law_simulation(first);
        let third_outcome = third_thread
            .join()
            .map_err(|_| anyhow!("the third-order run stopped unexpectedly"))
            .and_then(|outcome| outcome);
        (third_outcome, first_outcome)
    });
    let outcomes = [third_outcome?, first_outcome?];

    for (run, outcome) in runs.iter().zip(&outcomes) {
        write_run_files(&run.dir, origin, &run.scenario, outcome)?;
        if run.order == scenario.law.order {
            for file in [TRAJECTORY_CSV, SUMMARY_JSON] {
                let (from, to) = (run.dir.join(file), dir.join(file));
                std::fs::copy(&from, &to)
                    .with_context(|| format!("copying {} to {}", from.display(), to.display()))?;
            }
        }
    }
    write_scenario(&dir.join(SCENARIO_TOML), scenario)?;
    let traces: Vec<Trace> = runs
        .iter()
        .zip(&outcomes)
        .map(|(run, outcome)| trace(run.order, outcome))
        .collect();
    let figure = Figure {
        title: format!(
            "{}: third-order (C3) and first-order (C1) laws, {}",
            origin.name,
            gains(scenario)
        ),
        start: (scenario.robot.x0, scenario.robot.y0),
        target: outcomes[0].target,
        traces: &traces,
    };
    plot::write_svg(&dir.join(TRAJECTORY_SVG), &figure)?;

    let mut report = Report::default();
    for (run, outcome) in runs.iter().zip(&outcomes) {
        report_run(&mut report, &origin.name, &run.scenario, outcome);
        report.line(format_args!("  wrote {}: {}", run.dir.display(), file_list()));
    }
    report.line(format_args!(
        "final distance: third order {} m, first order {} m",
        metres(outcomes[0].summary.final_distance),
        metres(outcomes[1].summary.final_distance)
    ));
    report.line(format_args!(
        "wrote {}: {TRAJECTORY_CSV} and {SUMMARY_JSON} of law.order = {}, {TRAJECTORY_SVG} of both, {SCENARIO_TOML}",
        dir.display(),
        scenario.law.order.name()
    ));
    report.print()
}

/// A finished run: the core's summary, the loop's wall time and the points to plot.
struct Outcome {
    summary: Summary,
    wall_seconds: f64,
    target: (f64, f64),
    plot_points: Vec<[f64; 4]>,
}

/// Runs `scenario` to `sim.t_end` (or divergence), writing `dir/trajectory.csv` as it goes.
fn simulate(
    scenario: &Scenario,
    dir: &Path,
    bars: &Bars,
    label: &str,
    mcap: Option<&Path>,
) -> Result<Outcome> {
    esc_core::simulate::preflight(scenario)?;
    let mut sim = Simulation::new(scenario)?;
    let mut csv = TrajectoryCsv::create(&dir.join(TRAJECTORY_CSV))?;
    let mut summary = SummaryBuilder::for_scenario(scenario);
    let times = output_times(scenario.sim.t_end, scenario.sim.output_interval);
    let rows = times.size_hint().0;
    let turn_rate = esc_core::tuning::executed_turn_rate(scenario);
    let mut recording = mcap
        .map(|path| McapRun::create(path, rows, turn_rate))
        .transpose()?;
    let mut progress = bars.row_progress(
        label,
        rows as u64,
        scenario.sim.output_interval,
        scenario.sim.t_end,
    );
    let stride = rows.div_ceil(PLOT_POINTS).max(1);
    let mut plot_points = Vec::with_capacity(rows / stride + 2);
    let mut last = None;
    let started = Instant::now();
    for (index, t) in times.enumerate() {
        sim.advance_to(t);
        let row = sim.sample();
        summary.add(&row);
        csv.write(&row)?;
        if let Some(r) = recording.as_mut() {
            r.write(&row);
        }
        let (xd, yd) = sim.target();
        let point = [row.time, row.x, row.y, (row.x_avg - xd).hypot(row.y_avg - yd)];
        if index % stride == 0 {
            plot_points.push(point);
        }
        last = Some((index, point));
        progress.rows_done(index as u64 + 1);
        if sim.divergence().is_some() {
            break;
        }
    }
    csv.finish()?;
    if let Some(r) = recording {
        r.finish()?;
    }
    let wall_seconds = started.elapsed().as_secs_f64();
    progress.finish();
    if let Some((_, point)) = last.filter(|(index, _)| index % stride != 0) {
        plot_points.push(point);
    }
    Ok(Outcome {
        summary: summary.finish(&sim),
        wall_seconds,
        target: sim.target(),
        plot_points,
    })
}

fn write_run_files(dir: &Path, origin: &Origin, scenario: &Scenario, outcome: &Outcome) -> Result<()> {
    let summary = RunSummary {
        preset: &origin.name,
        scenario: origin.file,
        set: origin.set,
        law_order: scenario.law.order,
        summary: &outcome.summary,
        wall_seconds: outcome.wall_seconds,
    };
    write_summary(&dir.join(SUMMARY_JSON), &summary)?;
    write_scenario(&dir.join(SCENARIO_TOML), scenario)?;
    let traces = [trace(scenario.law.order, outcome)];
    let figure = Figure {
        title: format!(
            "{}: {}, {}",
            origin.name,
            law_name(scenario.law.order),
            gains(scenario)
        ),
        start: (scenario.robot.x0, scenario.robot.y0),
        target: outcome.target,
        traces: &traces,
    };
    plot::write_svg(&dir.join(TRAJECTORY_SVG), &figure)
}

fn trace(order: Order, outcome: &Outcome) -> Trace {
    Trace {
        label: law_name(order).to_string(),
        color: match order {
            Order::Third => plot::THIRD_ORDER_COLOR,
            Order::First => plot::FIRST_ORDER_COLOR,
            Order::Bounded => plot::BOUNDED_COLOR,
        },
        points: outcome.plot_points.clone(),
    }
}

fn report_run(report: &mut Report, name: &str, scenario: &Scenario, outcome: &Outcome) {
    let s = &outcome.summary;
    let mode = match scenario.control.mode {
        ControlMode::Continuous => "continuous control".to_string(),
        ControlMode::Sampled => format!("sampled at {} Hz", scenario.control.rate_hz),
    };
    let (xd, yd) = outcome.target;
    report.line(format_args!(
        "{name}: {}, {mode}, t_end = {} s",
        law_name(scenario.law.order),
        scenario.sim.t_end
    ));
    match (&s.divergence, s.time_to_tolerance) {
        (Some(d), _) => {
            let reason = match d.reason {
                DivergenceReason::NonFinite => "the state stopped being finite".to_string(),
                DivergenceReason::TooFar => format!(
                    "driven more than {:.3} m from the target: sim.divergence_distance and \
                     sim.divergence_factor set this bound",
                    scenario.divergence_bound()
                ),
            };
            report.line(format_args!("  diverged at t = {} s ({reason})", d.time));
        }
        (None, Some(t)) => report.line(format_args!(
            "  converged: within {CONVERGENCE_TOLERANCE} m of the target ({xd}, {yd}) from t = {t} s"
        )),
        (None, None) => report.line(format_args!(
            "  not converged: not within {CONVERGENCE_TOLERANCE} m of the target ({xd}, {yd}) at t_end"
        )),
    }
    report.line(format_args!(
        "  final distance {} m at t = {} s; max |v| = {:.4} m/s",
        metres(s.final_distance),
        s.final_time,
        s.max_abs_v
    ));
    report.line(format_args!(
        "  {} steps in {:.3} s",
        s.steps, outcome.wall_seconds
    ));
}

/// The human summary, written to stdout at once: a closed pipe is then an error, not a panic.
#[derive(Default)]
struct Report(String);

impl Report {
    fn line(&mut self, line: std::fmt::Arguments) {
        self.0.push_str(&line.to_string());
        self.0.push('\n');
    }

    fn print(&self) -> Result<()> {
        let mut out = std::io::stdout().lock();
        out.write_all(self.0.as_bytes())?;
        out.flush()?;
        Ok(())
    }
}

fn create_dir(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating output directory {}", dir.display()))
}

fn file_list() -> String {
    [TRAJECTORY_CSV, SUMMARY_JSON, TRAJECTORY_SVG, SCENARIO_TOML].join(", ")
}

fn law_name(order: Order) -> &'static str {
    match order {
        Order::Third => "third-order law (C3)",
        Order::First => "first-order law (C1)",
        Order::Bounded => "bounded normalised law",
    }
}

fn gains(scenario: &Scenario) -> String {
    let l = &scenario.law;
    match l.order {
        Order::Bounded => format!(
            "A = {} m/s, κ = {:.4}, ε = {} s, Ω = {}",
            l.speed_amplitude,
            scenario.bounded_law().phase_gain,
            l.epsilon,
            l.omega
        ),
        _ => format!("a = {}, c = {}, ε = {} s", l.a, l.c, l.epsilon),
    }
}

/// A distance in metres: to the millimetre, or in scientific notation below a centimetre.
fn metres(d: f64) -> String {
    if d >= 0.01 {
        format!("{d:.3}")
    } else {
        format!("{d:.2e}")
    }
}
