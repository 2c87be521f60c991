//! The simulation loop: publishes, steps and keeps pace, in lockstep with the nodes if asked.

use super::config::SimConfig;
use super::sim_robot::SimRobot;
use crate::cdr::{Clock, Message, Time};
use crate::sync::lock;
use crate::transport::publisher::RosPublisher;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// How long a lockstep simulator waits for a command before it steps on without one.
const LOCKSTEP_WAIT: Duration = Duration::from_secs(1);
/// How often it republishes while it holds time at 0 for the first commands.
const LOCKSTEP_REPUBLISH: Duration = Duration::from_millis(50);
const LOCKSTEP_SPIN: Duration = Duration::from_micros(500);

/// Waits until every robot that has ever had a command has received one since `before` (or
/// `limit` passes): a robot no node drives does not hold the others.
fn await_commands(robots: &[SimRobot], before: &[u64], limit: Duration) {
    let driven: Vec<(&SimRobot, u64)> = robots
        .iter()
        .zip(before)
        .filter(|(r, _)| r.counters().0 > 0)
        .map(|(r, b)| (r, *b))
        .collect();
    let end = Instant::now() + limit;
    // Spin first: the answer usually comes within a few hundred µs, and a thread put to sleep
    // (a halted vCPU on a VM) takes tens of µs more to wake.
    let spin_end = Instant::now() + LOCKSTEP_SPIN;
    while Instant::now() < spin_end {
        if driven.iter().all(|(r, b)| r.counters().0 > *b) {
            return;
        }
        std::hint::spin_loop();
    }
    for (r, b) in driven {
        let mut inbox = lock(&r.inbox);
        while inbox.received <= b {
            let left = end.saturating_duration_since(Instant::now());
            if left.is_zero() {
                return;
            }
            inbox = r
                .arrival
                .wait_timeout(inbox, left)
                .unwrap_or_else(|p| p.into_inner())
                .0;
        }
    }
}

/// The simulation loop on this thread: publishes, steps, keeps pace with `speedup`, until
/// `t_end` or `shutdown`. Returns the final simulated time.
pub fn run(
    robots: &mut [SimRobot],
    clock: Option<&RosPublisher>,
    sim_time: &AtomicU64,
    config: &SimConfig,
    shutdown: &AtomicBool,
) -> f64 {
    let mut start = Instant::now();
    let mut k: u64 = 0;
    let mut last_lockstep = None;
    loop {
        let t = k as f64 * config.step;
        sim_time.store(t.to_bits(), Ordering::Release);
        if shutdown.load(Ordering::Relaxed) || config.t_end.is_some_and(|end| t > end + 1e-9) {
            return t;
        }
        let before: Vec<u64> = robots.iter().map(|r| r.counters().0).collect();
        publish_step(robots, clock, t);
        if let Some(hz) = config.lockstep_hz {
            if k == 0 {
                let limit = Duration::from_secs_f64(config.lockstep_start_timeout.min(1e6));
                hold_for_first_commands(robots, clock, shutdown, limit);
                start = Instant::now();
            }
            let index = (t * hz + 1e-6).floor() as i64;
            if last_lockstep != Some(index) {
                last_lockstep = Some(index);
                await_commands(robots, &before, LOCKSTEP_WAIT);
            }
        }
        k += 1;
        // The arc spans t(k+1) − t(k), as the core's sampled simulation steps its grid.
        let dt = k as f64 * config.step - t;
        for r in robots.iter_mut() {
            r.advance(t, dt);
        }
        let deadline = start + Duration::from_secs_f64(k as f64 * config.step / config.speedup);
        let now = Instant::now();
        if deadline > now {
            std::thread::sleep(deadline - now);
        }
    }
}

/// Odom, poses and readings due at `t`, then the clock, so that a node stepping on the clock
/// sees this step's inputs.
fn publish_step(robots: &mut [SimRobot], clock: Option<&RosPublisher>, t: f64) {
    for r in robots.iter_mut() {
        r.publish(t);
    }
    if let Some(c) = clock {
        c.put(
            Clock {
                clock: Time::from_seconds(t),
            }
            .to_cdr(),
        );
    }
}

/// Lockstep at t = 0: republishes until every robot has a command (a node that starts later
/// then sees the first step), or `limit` passes.
fn hold_for_first_commands(
    robots: &mut [SimRobot],
    clock: Option<&RosPublisher>,
    shutdown: &AtomicBool,
    limit: Duration,
) {
    let end = Instant::now() + limit;
    while Instant::now() < end && !shutdown.load(Ordering::Relaxed) {
        if robots.iter().all(|r| r.counters().0 > 0) {
            return;
        }
        std::thread::sleep(LOCKSTEP_REPUBLISH.min(end.saturating_duration_since(Instant::now())));
        if robots.iter().any(|r| r.counters().0 == 0) {
            publish_step(robots, clock, 0.0);
        }
    }
}
