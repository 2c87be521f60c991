//! A complete closed-loop experiment: the sections `[law] [filter] [objective] [measurement]
//! [robot] [control] [sim]`, shared by scenario files, presets and `--set section.key=value`.
//! Defaults are the paper's Table 1.

mod builders;
mod error;
pub mod keys;
mod parse;
pub mod presets;
mod sections;
mod validate;

pub use error::ScenarioError;
pub use parse::parse_value;
pub use sections::{
    ControlMode, ControlSection, FilterSection, LawSection, MeasurementSection, ObjectiveKind,
    ObjectiveSection, RobotSection, Scenario, SimSection,
};
