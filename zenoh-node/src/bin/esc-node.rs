//! `esc-node`: the ESC source-seeking controller for ROS 2 robots over zenoh.
//!
//! `esc-node --config examples/zenoh/burger-ros2dds.toml`

use clap::Parser;
use esc_zenoh_node::config::{NodeConfig, TransportFlags};
use esc_zenoh_node::node::clock::NodeClock;
use esc_zenoh_node::node::{self, ClockDriven, RobotNode};
use esc_zenoh_node::process::{exit_code, stop_signal, Failure};
use esc_zenoh_node::record::Recorder;
use esc_zenoh_node::transport::session;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

#[derive(Parser, Debug)]
#[command(version, about = "ESC source seeking for ROS 2 robots over zenoh")]
struct Args {
    /// The node's configuration (TOML or json5); without it, one Burger over ros2dds with the
    /// bounded law of preset `burger-light-gaussian`.
    #[arg(short, long)]
    config: Option<PathBuf>,
    /// Follow the clock topic instead of the wall clock.
    #[arg(long)]
    use_sim_time: bool,
    /// The namespace of the (single) robot.
    #[arg(long)]
    namespace: Option<String>,
    /// Validate, print the keys and exit.
    #[arg(long)]
    check: bool,
    /// Record every robot's pose and measurement samples, commands and telemetry to this MCAP
    /// file (Foxglove, rosbag2's MCAP storage).
    #[arg(long, value_name = "FILE.mcap")]
    record: Option<PathBuf>,
    #[command(flatten)]
    transport: TransportFlags,
}

fn load(args: &Args) -> Result<NodeConfig, Failure> {
    let mut c = match &args.config {
        Some(p) => NodeConfig::from_file(p).map_err(Failure::input)?,
        None => NodeConfig::default(),
    };
    args.transport.apply(&mut c.transport);
    c.transport.use_sim_time |= args.use_sim_time;
    if let Some(ns) = &args.namespace {
        match c.robots.as_mut_slice() {
            [one] => one.namespace = ns.clone(),
            _ => {
                return Err(Failure::input(
                    "`--namespace` needs exactly one robot in the configuration",
                ))
            }
        }
    }
    Ok(c)
}

/// Validates, then prints the keys (`--check`) or runs the robots until a stop signal.
async fn start(args: Args) -> Result<(), Failure> {
    let config = load(&args)?;
    let (flavour, robots) = config.validate().map_err(Failure::invalid_configuration)?;
    let zenoh_config = args
        .transport
        .zenoh_config(&config.transport)
        .map_err(Failure::input)?;
    if args.check {
        for r in &robots {
            println!("{}", esc_zenoh_node::node::describe_keys(flavour, r));
        }
        return Ok(());
    }
    let recorder = args
        .record
        .as_deref()
        .map(Recorder::create)
        .transpose()
        .map_err(Failure::input)?;
    serve(zenoh_config, flavour, &robots, &config, recorder.map(Arc::new))
        .await
        .map_err(Failure::run)
}

#[tokio::main]
async fn main() -> ExitCode {
    esc_zenoh_node::logging::init();
    exit_code(start(Args::parse()).await)
}

async fn serve(
    zenoh_config: zenoh::Config,
    flavour: esc_zenoh_node::transport::keys::Flavour,
    robots: &[esc_zenoh_node::config::ValidRobot],
    config: &NodeConfig,
    recorder: Option<Arc<Recorder>>,
) -> Result<(), String> {
    let Some(session) = open_retrying(zenoh_config).await else {
        tracing::info!("stopped before a session opened: nothing was commanded");
        return Ok(());
    };
    let transport = &config.transport;
    let clock = if transport.use_sim_time {
        NodeClock::sim()
    } else {
        NodeClock::Wall(std::time::Instant::now())
    };
    let mut nodes = Vec::new();
    for r in robots {
        nodes.push(
            RobotNode::declare(&session, flavour, r, clock.clone())
                .await
                .map_err(|e| e.to_string())?,
        );
    }
    if let Some(r) = &recorder {
        for node in &nodes {
            node.record(r).map_err(|e| e.to_string())?;
        }
    }
    tracing::info!("{} robot(s) running ({})", nodes.len(), session.zid());
    let shutdown = Arc::new(AtomicBool::new(false));
    let stop = shutdown.clone();
    let worker = if transport.use_sim_time {
        let (driven, subscriber) =
            ClockDriven::subscribe(&session, flavour, &transport.clock_topic, &clock, nodes)
                .await
                .map_err(|e| e.to_string())?;
        let stall = robots
            .iter()
            .map(|r| r.config.stale_timeout)
            .fold(f64::INFINITY, f64::min);
        std::thread::spawn(move || {
            let _ = driven.supervise(&clock, &stop, Duration::from_secs_f64(stall));
            drop(subscriber);
        })
    } else {
        let priority = transport.realtime_priority;
        std::thread::spawn(move || node::run(&nodes, &clock, &stop, priority))
    };
    stop_signal().await;
    shutdown.store(true, Ordering::Relaxed);
    tokio::task::spawn_blocking(move || worker.join())
        .await
        .map_err(|e| e.to_string())?
        .map_err(|_| "the control loop panicked".to_string())?;
    tracing::info!("stopped, zero velocity sent");
    if let Some(r) = &recorder {
        r.finish().map_err(|e| e.to_string())?;
    }
    session.close().await.map_err(|e| e.to_string())
}

/// The zenoh session, retried with back-off (1 s, doubling to 30 s) while it cannot open (a
/// router or bridge not reachable yet), each failure logged with the endpoints; `None` when a
/// signal arrives first.
async fn open_retrying(config: zenoh::Config) -> Option<zenoh::Session> {
    let endpoints = config
        .get_json("connect/endpoints")
        .unwrap_or_else(|_| "[]".into());
    let mut delay = std::time::Duration::from_secs(1);
    loop {
        match session::open(config.clone()).await {
            Ok(s) => return Some(s),
            Err(e) => tracing::warn!(
                "cannot open the zenoh session to {endpoints}: {e}; retrying in {} s",
                delay.as_secs()
            ),
        }
        tokio::select! {
            _ = tokio::time::sleep(delay) => {}
            _ = stop_signal() => return None,
        }
        delay = (delay * 2).min(std::time::Duration::from_secs(30));
    }
}
