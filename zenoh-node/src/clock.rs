//! Node time: seconds since the node started (wall clock), or the clock topic (`use_sim_time`).

use crate::cdr::{Clock, Message};
use crate::keys::{topic_key, topic_name, Flavour};
use crate::session::{declare_error, SessionError};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{mpsc, Arc, Mutex};
use std::time::Instant;

/// Where time comes from.
#[derive(Debug, Clone)]
pub enum NodeClock {
    Wall(Instant),
    /// The latest clock sample, s (`NaN` before the first).
    Sim(Arc<AtomicU64>),
}

impl NodeClock {
    pub fn now(&self) -> f64 {
        match self {
            NodeClock::Wall(start) => start.elapsed().as_secs_f64(),
            NodeClock::Sim(bits) => f64::from_bits(bits.load(Ordering::Acquire)),
        }
    }
}

/// A clock sample and when it arrived.
#[derive(Debug, Clone, Copy)]
pub struct ClockSample {
    pub t: f64,
    pub arrived: Instant,
}

/// The clock topic: the time, and each new sample for the loop.
pub struct SimClock {
    pub clock: NodeClock,
    pub samples: mpsc::Receiver<ClockSample>,
    _subscriber: zenoh::pubsub::Subscriber<()>,
}

impl SimClock {
    pub async fn subscribe(
        session: &zenoh::Session,
        flavour: Flavour,
        topic: &str,
    ) -> Result<Self, SessionError> {
        let key = topic_key::<Clock>(flavour, &topic_name("", topic));
        let bits = Arc::new(AtomicU64::new(f64::NAN.to_bits()));
        let (tx, samples) = mpsc::channel();
        let tx = Mutex::new(tx);
        let shared = bits.clone();
        let subscriber = session
            .declare_subscriber(&key)
            .callback(move |sample| {
                if let Ok(c) = Clock::from_cdr(&sample.payload().to_bytes()) {
                    let t = c.clock.seconds();
                    shared.store(t.to_bits(), Ordering::Release);
                    let arrived = Instant::now();
                    let _ = crate::node::lock(&tx).send(ClockSample { t, arrived });
                }
            })
            .await
            .map_err(|e| declare_error(&key, e))?;
        Ok(Self {
            clock: NodeClock::Sim(bits),
            samples,
            _subscriber: subscriber,
        })
    }
}
