//! A model's identity: the GUID (FMI 2.0) and instantiation token (FMI 3.0) hashed from its
//! description, so that the model table never depends on the description writer.

use crate::model::ModelInfo;

impl ModelInfo {
    /// Stable across builds and compilers: a hash of the model's modelDescription.xml without
    /// its GUID (every variable, type, unit, start, description and the default experiment, in
    /// the standard's own serialisation), so any change of the interface changes it.
    pub fn guid(&self) -> String {
        identity(&super::render(self, ""))
    }

    /// The FMI 3.0 instantiation token: as [`ModelInfo::guid`], of the FMI 3.0 description.
    pub fn instantiation_token(&self) -> String {
        identity(&super::render3(self, ""))
    }
}

/// A GUID-shaped hash of `text`.
fn identity(text: &str) -> String {
    let a = fnv1a(0xcbf2_9ce4_8422_2325, text.as_bytes());
    let b = fnv1a(0x6c62_272e_07bb_0142, text.as_bytes());
    format!(
        "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
        a >> 32,
        (a >> 16) & 0xffff,
        a & 0xffff,
        b >> 48,
        b & 0xffff_ffff_ffff
    )
}

fn fnv1a(seed: u64, bytes: &[u8]) -> u64 {
    bytes
        .iter()
        .fold(seed, |h, b| (h ^ u64::from(*b)).wrapping_mul(0x0100_0000_01b3))
}
