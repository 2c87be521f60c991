//! The `esc-node` loops: every robot on the wall clock, or stepped by the clock topic.

use super::robot_node::RobotNode;
use crate::node::clock::{ClockSample, NodeClock, SimClock};
use crate::node::control::Input;
use crate::sync::lock;
use crate::transport::keys::Flavour;
use crate::transport::session::SessionError;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// What a loop measured: with the clock topic, the time from a clock sample's arrival to the
/// return of the cmd_vel put it triggered (the first `LATENCY_SAMPLES` steps).
#[derive(Debug, Clone, Default)]
pub struct LoopStats {
    /// Clock sample arrival to cmd_vel put, per step.
    pub latencies: Vec<Duration>,
}

const LATENCY_SAMPLES: usize = 1_000_000;

/// The last stretch before a deadline that the wall-clock loop spins instead of sleeping: a
/// sleeping thread (a halted vCPU on a VM) can wake a millisecond late. At most a tenth of
/// the shortest period, so that a fast SCHED_FIFO loop still leaves its core to others.
const SPIN: Duration = Duration::from_millis(1);

/// Runs every robot's loop on this thread on the wall clock until `shutdown`, then sends each
/// zero velocity. Each robot steps at its own rate, on deadlines (no drift; a late step is not
/// repeated). With `priority` > 0 the thread first asks for SCHED_FIFO at that priority.
pub fn run(nodes: &[RobotNode], clock: &NodeClock, shutdown: &AtomicBool, priority: u8) {
    if priority > 0 {
        if let Err(e) = crate::node::realtime::raise(priority) {
            tracing::warn!("control loop at normal priority ({e})");
        }
    }
    let poll = Duration::from_millis(50);
    let shortest = nodes.iter().map(|n| n.period).fold(f64::INFINITY, f64::min);
    let spin = SPIN.min(Duration::from_secs_f64((shortest / 10.0).min(1.0)));
    let start = Instant::now();
    let mut next: Vec<(u64, Instant)> = nodes.iter().map(|_| (0, start)).collect();
    while !shutdown.load(Ordering::Relaxed) {
        let due = next.iter().map(|n| n.1).min().unwrap_or(start + poll);
        let now = Instant::now();
        if due > now {
            // Sleep to just before the deadline, then spin: the sleep's overshoot (tens of
            // µs, more under load) stays out of the period.
            let left = due - now;
            if left > spin {
                std::thread::sleep((left - spin).min(poll));
            } else {
                std::hint::spin_loop();
            }
            continue;
        }
        let t = clock.now();
        for (node, (k, at)) in nodes.iter().zip(next.iter_mut()) {
            if *at <= now {
                let _ = node.tick(t);
                let period = Duration::from_secs_f64(node.period);
                // Skip the periods already missed rather than bunching steps.
                while *at <= Instant::now() {
                    *k += 1;
                    *at = start + period.mul_f64(*k as f64);
                }
            }
        }
    }
    stop_all(nodes, clock.now());
}

fn stop_all(nodes: &[RobotNode], t: f64) {
    for node in nodes {
        node.stop(t);
        tracing::info!("{}", node.pose_age_summary());
    }
}

/// `use_sim_time`: robots step in the clock subscriber's callback, each on the first sample
/// of each of its periods once its first input has arrived, so a step waits for no thread
/// hand-over.
pub struct ClockDriven {
    nodes: Vec<RobotNode>,
    steps: Mutex<ClockSteps>,
}

#[derive(Default)]
struct ClockSteps {
    last: Vec<Option<i64>>,
    stats: LoopStats,
    arrived: Option<Instant>,
    stalled: bool,
    /// Shut down: samples still in flight step nothing after the final zero.
    closed: bool,
}

impl ClockDriven {
    /// Subscribes the clock topic `topic` (setting `clock`, a [`NodeClock::sim`]) and steps
    /// `nodes` on its samples; the loop lives as long as the returned subscriber.
    pub async fn subscribe(
        session: &zenoh::Session,
        flavour: Flavour,
        topic: &str,
        clock: &NodeClock,
        nodes: Vec<RobotNode>,
    ) -> Result<(Arc<Self>, SimClock), SessionError> {
        let steps = ClockSteps {
            last: vec![None; nodes.len()],
            ..ClockSteps::default()
        };
        let driven = Arc::new(Self {
            nodes,
            steps: Mutex::new(steps),
        });
        let on_sample = driven.clone();
        let subscriber =
            SimClock::subscribe(session, flavour, topic, clock, move |s| on_sample.on_sample(s)).await?;
        Ok((driven, subscriber))
    }

    /// Every robot records the clock's publisher; a second one faults each (one log line).
    fn track_clock_source(&self, gid: [u8; 16]) {
        let lines: Vec<String> = self
            .nodes
            .iter()
            .filter_map(|node| lock(&node.control).source_seen(Input::Clock, gid))
            .collect();
        if let Some(line) = lines.first() {
            tracing::warn!("clock: {line}");
        }
    }

    /// Steps each robot on the first clock sample of each of its periods, once it has an input.
    pub fn on_sample(&self, sample: ClockSample) {
        if !sample.t.is_finite() {
            return;
        }
        let mut guard = lock(&self.steps);
        let steps = &mut *guard;
        if steps.closed {
            return;
        }
        if let Some(gid) = sample.source {
            self.track_clock_source(gid);
        }
        steps.arrived = Some(sample.arrived);
        steps.stalled = false;
        for (node, last) in self.nodes.iter().zip(steps.last.iter_mut()) {
            let index = (sample.t / node.period + 1e-6).floor() as i64;
            // A clock that went back (a restarted simulator) starts the count anew.
            if last.is_none_or(|l| index > l || index < l - 1) {
                {
                    let mut control = lock(&node.control);
                    // Before its first input a robot has had no command: it waits silently
                    // (a lockstep simulator republishes the step) rather than take a zero.
                    if !control.has_inputs() {
                        continue;
                    }
                    control.clock_started(sample.t);
                }
                *last = Some(index);
                let (_, commanded) = node.tick(sample.t);
                if steps.stats.latencies.len() < LATENCY_SAMPLES {
                    steps.stats.latencies.push(commanded - sample.arrived);
                }
            }
        }
    }

    /// Until `shutdown`: whenever the clock topic falls silent for `stall` of wall time (a
    /// simulator that died or froze), zero velocity once; at the end zero velocity.
    pub fn supervise(&self, clock: &NodeClock, shutdown: &AtomicBool, stall: Duration) -> LoopStats {
        while !shutdown.load(Ordering::Relaxed) {
            std::thread::sleep(Duration::from_millis(20).min(stall));
            let mut steps = lock(&self.steps);
            if !steps.stalled && steps.arrived.is_some_and(|at| at.elapsed() > stall) {
                steps.stalled = true;
                stop_all(&self.nodes, clock.now());
            }
        }
        let mut steps = lock(&self.steps);
        steps.closed = true;
        stop_all(&self.nodes, clock.now());
        steps.stats.clone()
    }
}
