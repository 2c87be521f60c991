//! Node time: seconds since the node started (wall clock), or the clock topic (`use_sim_time`).

use crate::cdr::{Clock, Message};
use crate::transport::keys::{topic_key, topic_name, Attachment, Flavour};
use crate::transport::session::{declare_error, SessionError};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::time::Instant;

/// Where time comes from.
#[derive(Debug, Clone)]
pub enum NodeClock {
    /// The wall clock, counted from the node's start.
    Wall(Instant),
    /// The latest clock sample, s (`NaN` before the first).
    Sim(Arc<AtomicU64>),
}

impl NodeClock {
    /// Node time, s: since the start on the wall clock, the latest clock sample on sim time.
    pub fn now(&self) -> f64 {
        match self {
            NodeClock::Wall(start) => start.elapsed().as_secs_f64(),
            NodeClock::Sim(bits) => f64::from_bits(bits.load(Ordering::Acquire)),
        }
    }
}

impl NodeClock {
    /// The time header stamps are compared with: the UNIX time for the wall clock (ROS stamps
    /// are), the clock topic's time with `use_sim_time`.
    pub fn stamp_now(&self) -> f64 {
        match self {
            NodeClock::Wall(_) => std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(f64::NAN, |d| d.as_secs_f64()),
            NodeClock::Sim(_) => self.now(),
        }
    }
}

/// A clock sample and when it arrived.
#[derive(Debug, Clone, Copy)]
pub struct ClockSample {
    /// The sample's time, s.
    pub t: f64,
    /// When it arrived, on the monotonic clock.
    pub arrived: Instant,
    /// Its publisher's GID, where the sample names one (rmw_zenoh's attachment).
    pub source: Option<[u8; 16]>,
}

impl NodeClock {
    /// A clock that follows the clock topic, NaN until [`SimClock::subscribe`] hears a sample.
    pub fn sim() -> Self {
        NodeClock::Sim(Arc::new(AtomicU64::new(f64::NAN.to_bits())))
    }
}

/// The clock topic's subscriber: it sets the [`NodeClock::Sim`] time, then hands each sample
/// to `on_sample` on zenoh's thread (so a step triggered by a sample waits for no other thread).
pub struct SimClock {
    _subscriber: zenoh::pubsub::Subscriber<()>,
}

impl SimClock {
    /// Subscribes to the clock topic `topic`; fails unless `clock` is a [`NodeClock::Sim`].
    pub async fn subscribe(
        session: &zenoh::Session,
        flavour: Flavour,
        topic: &str,
        clock: &NodeClock,
        on_sample: impl Fn(ClockSample) + Send + Sync + 'static,
    ) -> Result<Self, SessionError> {
        let key = topic_key::<Clock>(flavour, &topic_name("", topic));
        let NodeClock::Sim(bits) = clock.clone() else {
            return Err(declare_error(&key, "the node's clock is the wall clock"));
        };
        let subscriber = session
            .declare_subscriber(&key)
            .callback(move |sample| {
                if let Ok(c) = Clock::from_cdr(&sample.payload().to_bytes()) {
                    let t = c.clock.seconds();
                    bits.store(t.to_bits(), Ordering::Release);
                    let source = sample
                        .attachment()
                        .and_then(|a| Attachment::from_bytes(&a.to_bytes()).ok())
                        .map(|a| a.gid);
                    on_sample(ClockSample {
                        t,
                        arrived: Instant::now(),
                        source,
                    });
                }
            })
            .await
            .map_err(|e| declare_error(&key, e))?;
        Ok(Self {
            _subscriber: subscriber,
        })
    }
}
