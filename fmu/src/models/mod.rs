//! One adapter per FMU over the core: its variable table and its running model.

pub mod esc_controller;
pub mod esc_unicycle;
pub mod objective;
pub mod scenario_parameters;
pub mod unicycle;

use crate::model::ModelInfo;

/// Every FMU this library implements.
pub fn all() -> Vec<ModelInfo> {
    vec![
        esc_unicycle::info(),
        esc_controller::info(),
        unicycle::info(),
        objective::info(),
    ]
}
