//! ROS 2 parameters of `/<ns>/esc_node` in the rmw_zenoh flavour, so that `ros2 param
//! list/get/set/describe` work: the `rcl_interfaces` services as rmw_zenoh serves them (a
//! queryable on `<domain>/<ns>/esc_node/<service>/<dds type>/<hash>`, the request's attachment
//! answered with its sequence number and client GID) and `/parameter_events` on each change.
//!
//! All six of rclcpp's services are served (list, get, get types, describe, set and set
//! atomically): rclpy's parameter client, that of `ros2 param`, waits for every one of them.
//! The parameters are those of `<ns>/esc/params`; the tunable ones can be set, within the same
//! safe range ([`Tuning::apply`]), the others are read-only and a set is refused with the
//! reason in the response; an atomic set changes all of its parameters or, refusing one,
//! none.

mod messages;
mod requests;
mod service;

pub use messages::{Parameter, ParameterEvent, ParameterValue};
pub use requests::answer;
pub use service::Service;

use crate::cdr::{Message, Time};
use crate::ros_graph::params::Tuning;
use crate::ros_graph::tokens::NODE_NAME;
use crate::transport::keys::{topic_key, unix_ns, Attachment, AttachmentSequence, Distro, Flavour};
use crate::transport::session::{declare_error, SessionError};
use std::sync::{Arc, Mutex};
use zenoh::query::{Query, Queryable};
use zenoh::Wait;

/// The services' queryables and the `/parameter_events` publisher of one robot's node.
pub struct RosParameters {
    _queryables: Vec<Queryable<()>>,
}

struct Events {
    publisher: zenoh::pubsub::Publisher<'static>,
    sequence: Mutex<AttachmentSequence>,
    node: String,
}

impl Events {
    fn publish(&self, changed: Vec<Parameter>) {
        if changed.is_empty() {
            return;
        }
        let event = ParameterEvent {
            stamp: Time::from_seconds(unix_ns() as f64 * 1e-9),
            node: self.node.clone(),
            new_parameters: Vec::new(),
            changed_parameters: changed,
            deleted_parameters: Vec::new(),
        };
        let attachment = crate::sync::lock(&self.sequence).next_attachment();
        if let Err(e) = self
            .publisher
            .put(event.to_cdr())
            .attachment(attachment.to_bytes().to_vec())
            .wait()
        {
            tracing::warn!("/parameter_events: {e}");
        }
    }
}

impl RosParameters {
    /// Declares the parameter services and the `/parameter_events` publisher of the node in
    /// namespace `ns`, answering from `tuning`.
    pub async fn declare(
        session: &zenoh::Session,
        domain_id: u32,
        distro: Distro,
        ns: &str,
        tuning: Arc<Tuning>,
    ) -> Result<Self, SessionError> {
        let flavour = Flavour::RmwZenoh { domain_id, distro };
        let events_key = topic_key::<ParameterEvent>(flavour, "parameter_events");
        let publisher = session
            .declare_publisher(events_key.clone())
            .await
            .map_err(|e| declare_error(&events_key, e))?;
        let gid = crate::transport::keys::publisher_gid(&session.zid().to_le_bytes(), &events_key);
        let events = Arc::new(Events {
            publisher,
            sequence: Mutex::new(AttachmentSequence::new(gid)),
            node: format!("/{}", crate::transport::keys::topic_name(ns, NODE_NAME)),
        });
        let mut queryables = Vec::new();
        for service in Service::ALL {
            let key = service.key(domain_id, distro, ns);
            let (tuning, events) = (tuning.clone(), events.clone());
            let queryable = session
                .declare_queryable(key.clone())
                .callback(move |query| serve(service, &tuning, &events, &query))
                .await
                .map_err(|e| declare_error(&key, e))?;
            queryables.push(queryable);
        }
        Ok(Self {
            _queryables: queryables,
        })
    }
}

/// Answers one request; the reply carries the request's sequence number and client GID.
fn serve(service: Service, tuning: &Tuning, events: &Events, query: &Query) {
    let attachment = query.attachment().map(|a| a.to_bytes());
    let Some(request) = attachment.as_deref().and_then(|a| Attachment::from_bytes(a).ok()) else {
        let _ = query
            .reply_err("an rmw_zenoh request carries a 33-byte attachment; this one has none")
            .wait();
        return;
    };
    let payload = query.payload().map(|p| p.to_bytes().to_vec()).unwrap_or_default();
    match answer(service, tuning, &payload) {
        Ok((response, changed)) => {
            let reply = Attachment {
                sequence_number: request.sequence_number,
                source_timestamp_ns: unix_ns(),
                gid: request.gid,
            };
            let sent = query
                .reply(query.key_expr().clone(), response)
                .attachment(reply.to_bytes().to_vec())
                .wait();
            if let Err(e) = sent {
                tracing::warn!("{}: reply failed: {e}", service.leaf());
            }
            events.publish(changed);
        }
        Err(e) => {
            let _ = query.reply_err(format!("{}: {e}", service.leaf())).wait();
        }
    }
}
