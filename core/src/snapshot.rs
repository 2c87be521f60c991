//! Byte strings of a run's state: `ESCS`, a version byte, an FNV-1a checksum of the payload,
//! then the payload (JSON, whose shortest round-trip numbers restore every f64 exactly).

const MAGIC: &[u8; 4] = b"ESCS";
const VERSION: u8 = 1;
const HEADER: usize = 4 + 1 + 8;

/// Why bytes cannot be restored as a run's state.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SnapshotError {
    /// The bytes are not a sealed state: bad header, checksum or payload.
    #[error("not a saved state: {0}")]
    Corrupt(&'static str),
    /// The state was saved in another format version.
    #[error("saved state of version {0}; this build reads version {VERSION}")]
    Version(u8),
    /// The state does not fit this simulation.
    #[error("saved state does not fit this simulation: {0}")]
    Mismatch(String),
}

fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(*b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// Seals a JSON value as a checked byte string.
pub fn seal(value: &serde_json::Value) -> Vec<u8> {
    let payload = serde_json::to_vec(value).expect("a JSON value always serialises");
    let mut out = Vec::with_capacity(HEADER + payload.len());
    out.extend_from_slice(MAGIC);
    out.push(VERSION);
    out.extend_from_slice(&fnv1a(&payload).to_le_bytes());
    out.extend_from_slice(&payload);
    out
}

/// The JSON value of a sealed byte string, once header, version and checksum check out.
pub fn open(bytes: &[u8]) -> Result<serde_json::Value, SnapshotError> {
    if bytes.len() < HEADER || &bytes[..4] != MAGIC {
        return Err(SnapshotError::Corrupt("missing the ESCS header"));
    }
    if bytes[4] != VERSION {
        return Err(SnapshotError::Version(bytes[4]));
    }
    let checksum = u64::from_le_bytes(bytes[5..HEADER].try_into().expect("8 bytes"));
    let payload = &bytes[HEADER..];
    if fnv1a(payload) != checksum {
        return Err(SnapshotError::Corrupt("checksum mismatch"));
    }
    serde_json::from_slice(payload).map_err(|_| SnapshotError::Corrupt("payload is not a state"))
}
