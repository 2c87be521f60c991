//! FMI 2.0 FMU states: get, set, free, serialize and deserialize, the wrappers FMI 3.0 shares.

use super::types::{Fmi2Byte, Fmi2Component, Fmi2FmuState, ANY_STATE};

crate::cosimulation::fmu_state_functions! {
    version: "FMI 2.0",
    handle: Fmi2Component,
    state: Fmi2FmuState,
    byte: Fmi2Byte,
    mask: ANY_STATE,
    get: fmi2GetFMUstate,
    set: fmi2SetFMUstate,
    free: fmi2FreeFMUstate,
    size: fmi2SerializedFMUstateSize,
    serialize: fmi2SerializeFMUstate,
    deserialize: fmi2DeSerializeFMUstate,
}
