//! FMI 3.0 FMU states: get, set, free, serialize and deserialize, the wrappers FMI 2.0 shares.

use super::types::{Fmi3FmuState, Fmi3Instance, ANY_STATE};

crate::cosimulation::fmu_state_functions! {
    version: "FMI 3.0",
    handle: Fmi3Instance,
    state: Fmi3FmuState,
    byte: u8,
    mask: ANY_STATE,
    get: fmi3GetFMUState,
    set: fmi3SetFMUState,
    free: fmi3FreeFMUState,
    size: fmi3SerializedFMUStateSize,
    serialize: fmi3SerializeFMUState,
    deserialize: fmi3DeserializeFMUState,
}
