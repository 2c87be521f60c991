//! A ROS 2 publisher over zenoh: CDR samples on a topic key, with rmw_zenoh's attachment
//! (sequence number, timestamp, GID) when that is the flavour.

use crate::cdr::Message;
use crate::keys::{publisher_gid, topic_key, AttachmentSequence, Flavour};
use crate::node::lock;
use crate::session::{declare_error, SessionError};
use std::sync::Mutex;
use zenoh::pubsub::Publisher;
use zenoh::qos::{CongestionControl, Priority};
use zenoh::Wait;

pub struct RosPublisher {
    pub key: String,
    publisher: Publisher<'static>,
    attachments: Option<Mutex<AttachmentSequence>>,
}

impl RosPublisher {
    /// A publisher of `M` on topic `name` (namespaced, no leading `/`). `realtime`: real-time
    /// priority and express (commands); otherwise data priority, batched (sensor streams).
    pub async fn declare<M: Message>(
        session: &zenoh::Session,
        flavour: Flavour,
        name: &str,
        realtime: bool,
    ) -> Result<Self, SessionError> {
        let key = topic_key::<M>(flavour, name);
        let mut builder = session
            .declare_publisher(key.clone())
            .congestion_control(CongestionControl::Drop);
        if realtime {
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
            eprintln!("{}: sample not sent: {e}", self.key);
        }
    }
}
