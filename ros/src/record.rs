//! An MCAP recorder with the `ros2` profile, which Foxglove and rosbag2's MCAP storage open:
//! `esc-node --record FILE.mcap` (every input the node took, as received, every command it sent
//! and its telemetry) and `esc simulate --mcap FILE.mcap`. ROS messages are CDR with their
//! `ros2msg` schemas ([`crate::msgdefs`]); telemetry is JSON with a JSON schema.

use crate::msgdefs::definition;
use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::Path;
use std::sync::Mutex;
use std::time::{SystemTime, UNIX_EPOCH};

/// Locks, recovering the data of a poisoned lock (a panic elsewhere must not stop recording).
fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|p| p.into_inner())
}

/// Why a recording could not be made.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// The file could not be created as an MCAP file.
    #[error("cannot record to {path}: {reason}")]
    Open {
        /// The file.
        path: String,
        /// The I/O or MCAP error.
        reason: String,
    },
    /// Writing failed, the recording is finished, or a ROS type has no message definition.
    #[error("recording: {0}")]
    Write(String),
}

/// A recorded topic.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Channel(u16);

struct Open {
    writer: mcap::Writer<BufWriter<File>>,
    sequence: u32,
}

/// An MCAP file being written, until [`Recorder::finish`].
pub struct Recorder {
    open: Mutex<Option<Open>>,
}

const TELEMETRY_SCHEMA: &str = r#"{"type":"object","properties":{"t":{"type":"number"},"x":{"type":"number"},"y":{"type":"number"},"J":{"type":"number"},"J_tilde":{"type":"number"},"h":{"type":"number"},"v":{"type":"number"},"omega":{"type":"number"},"state":{"type":"string"},"enabled":{"type":"boolean"}}}"#;

impl Recorder {
    /// Creates (or truncates) the uncompressed MCAP file `path`, with the `ros2` profile.
    pub fn create(path: &Path) -> Result<Recorder, RecordError> {
        let open = |reason: String| RecordError::Open {
            path: path.display().to_string(),
            reason,
        };
        let file = File::create(path).map_err(|e| open(e.to_string()))?;
        let options = mcap::WriteOptions::new().compression(None).profile("ros2");
        let writer = options
            .create(BufWriter::new(file))
            .map_err(|e| open(e.to_string()))?;
        Ok(Recorder {
            open: Mutex::new(Some(Open { writer, sequence: 0 })),
        })
    }

    fn add(
        &self,
        topic: &str,
        schema: (&str, &str, &str),
        message_encoding: &str,
    ) -> Result<Channel, RecordError> {
        let mut guard = lock(&self.open);
        let open = guard
            .as_mut()
            .ok_or_else(|| RecordError::Write("already finished".into()))?;
        let w = &mut open.writer;
        let failed = |e: mcap::McapError| RecordError::Write(e.to_string());
        let schema_id = w
            .add_schema(schema.0, schema.1, schema.2.as_bytes())
            .map_err(failed)?;
        let id = w
            .add_channel(schema_id, topic, message_encoding, &BTreeMap::new())
            .map_err(failed)?;
        Ok(Channel(id))
    }

    /// A channel for the ROS topic `topic` (a leading `/` is added) of `ros_type`.
    pub fn ros_channel(&self, topic: &str, ros_type: &str) -> Result<Channel, RecordError> {
        let text = definition(ros_type)
            .ok_or_else(|| RecordError::Write(format!("no message definition of {ros_type}")))?;
        self.add(
            &format!("/{}", topic.trim_start_matches('/')),
            (ros_type, "ros2msg", text),
            "cdr",
        )
    }

    /// The telemetry channel (JSON).
    pub fn telemetry_channel(&self, topic: &str) -> Result<Channel, RecordError> {
        let schema = ("esc/Telemetry", "jsonschema", TELEMETRY_SCHEMA);
        self.add(&format!("/{}", topic.trim_start_matches('/')), schema, "json")
    }

    /// One message on `channel`, stamped with the wall clock; a failure is logged once and
    /// recording stops (the robot's loop never waits on the file).
    pub fn write(&self, channel: Channel, data: &[u8]) {
        let now = SystemTime::now()
            .duration_since(UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos() as u64);
        self.write_at(channel, data, now);
    }

    /// One message on `channel`, logged and published at `time_ns` (ns; simulated time for
    /// `esc simulate --mcap`).
    pub fn write_at(&self, channel: Channel, data: &[u8], now: u64) {
        let mut guard = lock(&self.open);
        let Some(open) = guard.as_mut() else {
            return;
        };
        open.sequence = open.sequence.wrapping_add(1);
        let header = mcap::records::MessageHeader {
            channel_id: channel.0,
            sequence: open.sequence,
            log_time: now,
            publish_time: now,
        };
        if let Err(e) = open.writer.write_to_known_channel(&header, data) {
            tracing::error!("recording stopped: {e}");
            *guard = None;
        }
    }

    /// Writes the summary and closes the file.
    pub fn finish(&self) -> Result<(), RecordError> {
        match lock(&self.open).take() {
            Some(mut open) => open
                .writer
                .finish()
                .map(|_| ())
                .map_err(|e| RecordError::Write(e.to_string())),
            None => Ok(()),
        }
    }
}
