//! `esc-node-bench`: latency from a measurement's arrival to the cmd_vel publish, loop period
//! jitter at 50 Hz, and the CPU time of 100 robots in one process, all on loopback.
//!
//! `cargo run --release -p esc-zenoh-node --bin esc-node-bench`

use esc_zenoh_node::cdr::{Clock, Float64, Message, Time};
use esc_zenoh_node::config::{MeasurementSource, NodeConfig, RobotConfig};
use esc_zenoh_node::node::clock::NodeClock;
use esc_zenoh_node::node::{self, ClockDriven, RobotNode};
use esc_zenoh_node::transport::keys::Flavour;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{mpsc, Arc};
use std::time::{Duration, Instant};
use zenoh::Wait;

/// The wall-clock loop's SCHED_FIFO priority, as `esc-node`'s default `realtime_priority`.
const PRIORITY: u8 = 10;

fn peer(listen: Option<&str>, connect: Option<&str>) -> zenoh::Config {
    let mut c = zenoh::Config::default();
    c.insert_json5("mode", "\"peer\"").unwrap();
    c.insert_json5("scouting/multicast/enabled", "false").unwrap();
    if let Some(l) = listen {
        c.insert_json5("listen/endpoints", &format!("[\"{l}\"]")).unwrap();
    }
    if let Some(e) = connect {
        c.insert_json5("connect/endpoints", &format!("[\"{e}\"]"))
            .unwrap();
    }
    c
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    sorted[((sorted.len() - 1) as f64 * p).round() as usize]
}

fn robots(n: usize, measurement: MeasurementSource) -> Vec<esc_zenoh_node::config::ValidRobot> {
    let config = NodeConfig {
        robots: (0..n)
            .map(|i| RobotConfig {
                namespace: format!("r{i}"),
                measurement,
                // The figures in docs/node.md were measured on Table 2's design.
                preset: "table2".into(),
                ..RobotConfig::default()
            })
            .collect(),
        ..NodeConfig::default()
    };
    config.validate().expect("a valid configuration").1
}

fn cpu_seconds() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let fields: Vec<&str> = stat.rsplit(')').next().unwrap_or("").split_whitespace().collect();
    let ticks = |i: usize| fields.get(i).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
    (ticks(11) + ticks(12)) / 100.0
}

/// `p50 … us, p99 … us` of sorted microseconds.
fn p50_p99(sorted: &[f64]) -> String {
    format!(
        "p50 {:.1} us, p99 {:.1} us",
        percentile(sorted, 0.5),
        percentile(sorted, 0.99)
    )
}

/// Microseconds, sorted.
fn sorted_us(durations: impl Iterator<Item = Duration>) -> Vec<f64> {
    let mut us: Vec<f64> = durations.map(|d| d.as_secs_f64() * 1e6).collect();
    us.sort_by(f64::total_cmp);
    us
}

/// 1. Latency: a reading and a clock sample arrive; the node steps and publishes.
async fn latency(node_session: &zenoh::Session, bench: &zenoh::Session) {
    let sim_clock = NodeClock::sim();
    let one = robots(1, MeasurementSource::Float64);
    let nodes = vec![
        RobotNode::declare(node_session, Flavour::Ros2dds, &one[0], sim_clock.clone())
            .await
            .unwrap(),
    ];
    let (driven, sim) = ClockDriven::subscribe(node_session, Flavour::Ros2dds, "/clock", &sim_clock, nodes)
        .await
        .unwrap();
    let (tx, rx) = mpsc::channel::<Instant>();
    let _cmd = bench
        .declare_subscriber("r0/cmd_vel")
        .callback(move |_| {
            let _ = tx.send(Instant::now());
        })
        .await
        .unwrap();
    let reading = bench.declare_publisher("r0/light").await.unwrap();
    let clock = bench.declare_publisher("clock").express(true).await.unwrap();
    let stop = Arc::new(AtomicBool::new(false));
    let stop_view = stop.clone();
    let looper = std::thread::spawn(move || {
        let stats = driven.supervise(&sim_clock, &stop_view, Duration::from_secs(5));
        drop(sim);
        stats
    });
    tokio::time::sleep(Duration::from_millis(300)).await;
    let mut round_trips = Vec::new();
    for k in 0..3000u32 {
        reading.put(Float64 { data: 0.3 }.to_cdr()).wait().unwrap();
        let sent = Instant::now();
        let sample = Clock {
            clock: Time::from_seconds(f64::from(k) * 0.02),
        };
        clock.put(sample.to_cdr()).wait().unwrap();
        if let Ok(at) = rx.recv_timeout(Duration::from_secs(1)) {
            if k >= 100 {
                round_trips.push(at - sent);
            }
        }
        while rx.try_recv().is_ok() {}
    }
    stop.store(true, Ordering::Relaxed);
    let stats = looper.join().unwrap();
    let inside = sorted_us(stats.latencies.into_iter().skip(100));
    println!(
        "latency arrival of the clock sample (with the reading before it) -> cmd_vel put returned, {} steps: {}",
        inside.len(),
        p50_p99(&inside)
    );
    let round_trips = sorted_us(round_trips.into_iter());
    println!(
        "round trip bench put -> esc-node -> cmd_vel back at the bench (two zenoh hops), {} samples: {}",
        round_trips.len(),
        p50_p99(&round_trips)
    );
}

/// Runs `nodes` on the wall-clock loop on their own thread while `meanwhile` runs here.
async fn run_wall_clock(
    nodes: Vec<RobotNode>,
    wall: NodeClock,
    meanwhile: impl std::future::Future<Output = ()>,
) {
    let stop = Arc::new(AtomicBool::new(false));
    let stop_view = stop.clone();
    let looper = std::thread::spawn(move || node::run(&nodes, &wall, &stop_view, PRIORITY));
    meanwhile.await;
    stop.store(true, Ordering::Relaxed);
    looper.join().unwrap();
}

/// 2. Jitter of the 50 Hz wall-clock loop, from the telemetry's node times.
async fn jitter(node_session: &zenoh::Session, bench: &zenoh::Session) {
    let (ttx, trx) = mpsc::channel::<f64>();
    let _tele = bench
        .declare_subscriber("j0/esc/telemetry")
        .callback(move |s| {
            if let Ok(t) = esc_zenoh_node::node::telemetry::Telemetry::from_cbor(&s.payload().to_bytes()) {
                let _ = ttx.send(t.step.t);
            }
        })
        .await
        .unwrap();
    let mut cfg = robots(1, MeasurementSource::Known);
    cfg[0].config.namespace = "j0".into();
    let wall = NodeClock::Wall(Instant::now());
    let nodes = vec![
        RobotNode::declare(node_session, Flavour::Ros2dds, &cfg[0], wall.clone())
            .await
            .unwrap(),
    ];
    run_wall_clock(nodes, wall, tokio::time::sleep(Duration::from_secs(10))).await;
    let times: Vec<f64> = trx.try_iter().collect();
    let jitter = sorted_us(
        times
            .windows(2)
            .map(|w| Duration::from_secs_f64(((w[1] - w[0]) - 0.02).abs())),
    );
    println!(
        "50 Hz loop period jitter |dt - 20 ms| over {} periods: {}, max {:.1} us",
        jitter.len(),
        p50_p99(&jitter),
        jitter.last().copied().unwrap_or(0.0)
    );
}

/// 3. CPU time of 100 robots at 50 Hz (readings at 50 Hz each), 10 s.
async fn cpu(node_session: &zenoh::Session, bench: &zenoh::Session) {
    let many = robots(100, MeasurementSource::Float64);
    let wall = NodeClock::Wall(Instant::now());
    let mut nodes = Vec::new();
    for r in &many {
        nodes.push(
            RobotNode::declare(node_session, Flavour::Ros2dds, r, wall.clone())
                .await
                .unwrap(),
        );
    }
    let pubs: Vec<_> = (0..100)
        .map(|i| bench.declare_publisher(format!("r{i}/light")).wait().unwrap())
        .collect();
    let cpu0 = cpu_seconds();
    let readings = async {
        let start = Instant::now();
        let mut k = 0u32;
        while start.elapsed() < Duration::from_secs(10) {
            for p in &pubs {
                p.put(Float64 { data: 0.3 }.to_cdr()).wait().unwrap();
            }
            k += 1;
            let next = start + Duration::from_millis(20 * u64::from(k));
            tokio::time::sleep_until(next.into()).await;
        }
    };
    run_wall_clock(nodes, wall, readings).await;
    let cpu = cpu_seconds() - cpu0;
    println!(
        "100 robots at 50 Hz for 10 s: {cpu:.2} s CPU ({:.1}% of one core; includes the bench's own publisher session)",
        cpu / 10.0 * 100.0
    );
}

#[tokio::main]
async fn main() {
    let endpoint = "tcp/127.0.0.1:17471";
    let node_session = zenoh::open(peer(Some(endpoint), None)).await.unwrap();
    let bench = zenoh::open(peer(None, Some(endpoint))).await.unwrap();
    tokio::time::sleep(Duration::from_millis(500)).await;
    latency(&node_session, &bench).await;
    jitter(&node_session, &bench).await;
    cpu(&node_session, &bench).await;
    let _ = bench.close().await;
    let _ = node_session.close().await;
}
