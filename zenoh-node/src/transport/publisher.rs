//! A ROS 2 publisher over zenoh: CDR samples on a topic key, with rmw_zenoh's attachment
//! (sequence number, timestamp, GID) when that is the flavour.

use crate::cdr::Message;
use crate::sync::lock;
use crate::transport::keys::{publisher_gid, topic_key, AttachmentSequence, Flavour};
use crate::transport::session::{declare_error, SessionError};
use std::sync::Mutex;
use zenoh::pubsub::Publisher;
use zenoh::qos::{CongestionControl, Priority};
use zenoh::Wait;

/// How a publisher's samples travel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Delivery {
    /// Data priority, batched, dropped under congestion (sensor streams on the wall clock).
    Batched,
    /// Real-time priority, express, dropped under congestion: on the wall clock a late
    /// command is worse than a lost one (commands).
    Express,
    /// Real-time priority, express, and the publisher waits under congestion: where simulated
    /// time waits for the sample (a lockstep simulator, a node on sim time), a dropped one is
    /// a lost step.
    Lossless,
}

/// A publisher of CDR samples on one ROS topic.
pub struct RosPublisher {
    /// The zenoh key expression it publishes on.
    pub key: String,
    publisher: Publisher<'static>,
    attachments: Option<Mutex<AttachmentSequence>>,
}

impl RosPublisher {
    /// A publisher of `M` on topic `name` (namespaced, no leading `/`).
    pub async fn declare<M: Message>(
        session: &zenoh::Session,
        flavour: Flavour,
        name: &str,
        delivery: Delivery,
    ) -> Result<Self, SessionError> {
        let key = topic_key::<M>(flavour, name);
        let congestion = match delivery {
            Delivery::Lossless => CongestionControl::Block,
            _ => CongestionControl::Drop,
        };
        let mut builder = session
            .declare_publisher(key.clone())
            .congestion_control(congestion);
        if delivery != Delivery::Batched {
            builder = builder.priority(Priority::RealTime).express(true);
        }
        let publisher = builder.await.map_err(|e| declare_error(&key, e))?;
        let attachments = matches!(flavour, Flavour::RmwZenoh { .. }).then(|| {
            Mutex::new(AttachmentSequence::new(publisher_gid(
                &session.zid().to_le_bytes(),
                &key,
            )))
        });
        Ok(Self {
            key,
            publisher,
            attachments,
        })
    }

    /// Sends one CDR sample (errors are reported, never raised: a lost sample is not a fault).
    pub fn put(&self, sample: Vec<u8>) {
        let mut put = self.publisher.put(sample);
        if let Some(seq) = &self.attachments {
            put = put.attachment(lock(seq).next_attachment().to_bytes().to_vec());
        }
        if let Err(e) = put.wait() {
            tracing::warn!("{}: sample not sent: {e}", self.key);
        }
    }
}
