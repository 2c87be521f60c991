//! `esc-robot-sim`: a virtual TurtleBot3 on the cmd_vel/odom topics, with a sensor and a clock.
//!
//! `esc-robot-sim --config examples/zenoh/sim-burger.toml --speedup 20`

use clap::Parser;
use esc_zenoh_node::cdr::Clock;
use esc_zenoh_node::keys::topic_name;
use esc_zenoh_node::publisher::{Delivery, RosPublisher};
use esc_zenoh_node::robot_sim::{self, SimConfig, SimRobot};
use esc_zenoh_node::session::{self, SessionFlags};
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
    /// A zenoh configuration file (json5), used untouched.
    #[arg(long)]
    zenoh_config: Option<PathBuf>,
    /// Simulated seconds per wall-clock second.
    #[arg(long)]
    speedup: Option<f64>,
    /// Stop after this much simulated time, s.
    #[arg(long)]
    t_end: Option<f64>,
    /// `ros2dds` or `rmw_zenoh`.
    #[arg(long)]
    flavour: Option<String>,
    #[command(flatten)]
    session: SessionFlags,
}

#[tokio::main]
async fn main() -> ExitCode {
    esc_zenoh_node::logging::init();
    let args = Args::parse();
    let mut config = match &args.config {
        Some(p) => match SimConfig::from_file(p) {
            Ok(c) => c,
            Err(e) => {
                tracing::error!("{e}");
                return ExitCode::from(2);
            }
        },
        None => SimConfig::default(),
    };
    if let Some(z) = &args.zenoh_config {
        config.transport.zenoh_config = Some(z.clone());
    }
    if let Some(f) = &args.flavour {
        config.transport.flavour = f.clone();
    }
    config.speedup = args.speedup.unwrap_or(config.speedup);
    config.t_end = args.t_end.or(config.t_end);
    let (flavour, scenarios) = match config.validate() {
        Ok(v) => v,
        Err(e) => {
            tracing::error!("invalid configuration: {e}");
            return ExitCode::from(2);
        }
    };
    let zenoh_config = match session::zenoh_config(config.transport.zenoh_config.as_deref(), &args.session) {
        Ok(z) => z,
        Err(e) => {
            tracing::error!("{e}");
            return ExitCode::from(2);
        }
    };
    let session = match session::open(zenoh_config).await {
        Ok(s) => s,
        Err(e) => {
            tracing::error!("{e}");
            return ExitCode::FAILURE;
        }
    };
    let sim_time = Arc::new(AtomicU64::new(0f64.to_bits()));
    let mut robots = Vec::new();
    // In lockstep every sample is on the step's critical path: none waits in a batch, and
    // none may be dropped (the clock, the inputs and the step's order are the loop).
    let delivery = if config.lockstep_hz.is_some() {
        Delivery::Lossless
    } else {
        Delivery::Batched
    };
    for (cfg, scenario) in config.robots.iter().zip(&scenarios) {
        match SimRobot::declare(&session, flavour, cfg, scenario, sim_time.clone(), delivery).await {
            Ok(r) => robots.push(r),
            Err(e) => {
                tracing::error!("{e}");
                return ExitCode::FAILURE;
            }
        }
    }
    let clock = if config.publish_clock {
        let name = topic_name("", &config.transport.clock_topic);
        match RosPublisher::declare::<Clock>(&session, flavour, &name, delivery).await {
            Ok(c) => Some(c),
            Err(e) => {
                tracing::error!("{e}");
                return ExitCode::FAILURE;
            }
        }
    } else {
        None
    };
    tracing::info!("{} robot(s) at {}x real time", robots.len(), config.speedup);
    let shutdown = Arc::new(AtomicBool::new(false));
    let stop = shutdown.clone();
    let worker = tokio::task::spawn_blocking(move || {
        let t = robot_sim::run(&mut robots, clock.as_ref(), &sim_time, &config, &stop);
        (t, robots)
    });
    let signal_stop = shutdown.clone();
    tokio::spawn(async move {
        use tokio::signal::unix::{signal, SignalKind};
        if let Ok(mut term) = signal(SignalKind::terminate()) {
            tokio::select! {
                _ = tokio::signal::ctrl_c() => {}
                _ = term.recv() => {}
            }
        } else {
            let _ = tokio::signal::ctrl_c().await;
        }
        signal_stop.store(true, Ordering::Relaxed);
    });
    let (t, robots) = match worker.await {
        Ok(v) => v,
        Err(e) => {
            tracing::error!("the simulation stopped: {e}");
            return ExitCode::FAILURE;
        }
    };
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
    ExitCode::SUCCESS
}
