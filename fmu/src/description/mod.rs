//! modelDescription.xml and documentation/index.html, generated from a model's variable table.

mod common;
mod fmi2;
mod fmi3;
mod identity;
mod tables;

pub use crate::cosimulation::LOG_CATEGORIES;
pub(crate) use common::{escape, number};
pub use fmi2::model_description;
pub(crate) use fmi2::render;
pub(crate) use fmi3::render3;
pub use fmi3::{model_description3, terminals_and_icons};
pub use tables::{documentation, markdown_table, readme_tables};
