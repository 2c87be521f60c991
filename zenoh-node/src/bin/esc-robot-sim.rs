//! `esc-robot-sim`: a virtual TurtleBot3 on the cmd_vel/odom topics, with a sensor and a clock.
//!
//! `esc-robot-sim --config examples/zenoh/sim-burger.toml --speedup 20`

use clap::Parser;
use esc_core::Scenario;
use esc_zenoh_node::cdr::Clock;
use esc_zenoh_node::config::TransportFlags;
use esc_zenoh_node::process::{exit_code, stop_signal, Failure};
use esc_zenoh_node::robot_sim::{self, SimConfig, SimRobot};
use esc_zenoh_node::transport::keys::{topic_name, Flavour};
use esc_zenoh_node::transport::publisher::{Delivery, RosPublisher};
use esc_zenoh_node::transport::session::{self, SessionError};
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Arc;

#[derive(Parser, Debug)]
#[command(version, about = "A virtual TurtleBot3 over zenoh for esc-node")]
struct Args {
    /// The simulator's configuration (TOML or json5); without it, one Burger on preset
    /// `burger-light-gaussian`.
    #[arg(short, long)]
    config: Option<PathBuf>,
    /// Simulated seconds per wall-clock second.
    #[arg(long)]
    speedup: Option<f64>,
    /// Stop after this much simulated time, s.
    #[arg(long)]
    t_end: Option<f64>,
    #[command(flatten)]
    transport: TransportFlags,
}

/// The configuration file (or the default robot) with the flags over it.
fn load(args: &Args) -> Result<SimConfig, Failure> {
    let mut config = match &args.config {
        Some(p) => SimConfig::from_file(p).map_err(Failure::input)?,
        None => SimConfig::default(),
    };
    args.transport.apply(&mut config.transport);
    config.speedup = args.speedup.unwrap_or(config.speedup);
    config.t_end = args.t_end.or(config.t_end);
    Ok(config)
}

/// Every configured robot, and the clock publisher if the simulator publishes it.
async fn declare(
    session: &zenoh::Session,
    config: &SimConfig,
    (flavour, scenarios): (Flavour, &[Scenario]),
    sim_time: &Arc<AtomicU64>,
) -> Result<(Vec<SimRobot>, Option<RosPublisher>), SessionError> {
    // In lockstep every sample is on the step's critical path: none waits in a batch, and
    // none may be dropped (the clock, the inputs and the step's order are the loop).
    let delivery = match config.lockstep_hz {
        Some(_) => Delivery::Lossless,
        None => Delivery::Batched,
    };
    let mut robots = Vec::new();
    for (cfg, scenario) in config.robots.iter().zip(scenarios) {
        robots.push(SimRobot::declare(session, flavour, cfg, scenario, sim_time.clone(), delivery).await?);
    }
    let clock = match config.publish_clock {
        true => {
            let name = topic_name("", &config.transport.clock_topic);
            Some(RosPublisher::declare::<Clock>(session, flavour, &name, delivery).await?)
        }
        false => None,
    };
    Ok((robots, clock))
}

/// Runs the robots on a blocking thread until `t_end` or a stop signal; the final time and
/// the robots.
async fn simulate(
    mut robots: Vec<SimRobot>,
    clock: Option<RosPublisher>,
    sim_time: Arc<AtomicU64>,
    config: SimConfig,
) -> Result<(f64, Vec<SimRobot>), Failure> {
    let shutdown = Arc::new(AtomicBool::new(false));
    let stop = shutdown.clone();
    let worker = tokio::task::spawn_blocking(move || {
        let t = robot_sim::run(&mut robots, clock.as_ref(), &sim_time, &config, &stop);
        (t, robots)
    });
    tokio::spawn(async move {
        stop_signal().await;
        shutdown.store(true, Ordering::Relaxed);
    });
    worker
        .await
        .map_err(|e| Failure::run(format!("the simulation stopped: {e}")))
}

async fn serve(args: Args) -> Result<(), Failure> {
    let config = load(&args)?;
    let (flavour, scenarios) = config.validate().map_err(Failure::invalid_configuration)?;
    let zenoh_config = args
        .transport
        .zenoh_config(&config.transport)
        .map_err(Failure::input)?;
    let session = session::open(zenoh_config).await.map_err(Failure::run)?;
    let sim_time = Arc::new(AtomicU64::new(0f64.to_bits()));
    let (robots, clock) = declare(&session, &config, (flavour, &scenarios), &sim_time)
        .await
        .map_err(Failure::run)?;
    tracing::info!("{} robot(s) at {}x real time", robots.len(), config.speedup);
    let (t, robots) = simulate(robots, clock, sim_time, config).await?;
    for r in &robots {
        let (received, rejected) = r.counters();
        tracing::info!(
            "t = {t:.2} s, pose ({:.4}, {:.4}), {received} commands, {rejected} rejected",
            r.pose.x,
            r.pose.y
        );
    }
    drop(robots);
    let _ = session.close().await;
    Ok(())
}

#[tokio::main]
async fn main() -> ExitCode {
    esc_zenoh_node::logging::init();
    exit_code(serve(Args::parse()).await)
}
