//! Reading a configuration document, and the errors every configuration check reports.

use esc_core::ScenarioError;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// Why a configuration file was rejected.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    /// The file could not be read.
    #[error("cannot read {path}: {reason}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        reason: String,
    },
    /// The file is not valid TOML or json5.
    #[error("{path}: {reason}")]
    Syntax {
        /// The file.
        path: PathBuf,
        /// The parser's message.
        reason: String,
    },
    /// A field's value is out of range or malformed.
    #[error("`{field}` = {value}: {reason}")]
    Invalid {
        /// The field (`robots[0].rate_hz`).
        field: String,
        /// The rejected value.
        value: String,
        /// What the value must be.
        reason: String,
    },
    /// The core rejected a robot's scenario (its preset or an override).
    #[error("`{field}`: {source}")]
    Scenario {
        /// The robot's scenario field (`robots[0].scenario`).
        field: String,
        /// The core's error.
        #[source]
        source: ScenarioError,
    },
}

pub(crate) fn invalid(field: impl Into<String>, value: impl std::fmt::Display, reason: &str) -> ConfigError {
    ConfigError::Invalid {
        field: field.into(),
        value: value.to_string(),
        reason: reason.to_string(),
    }
}

/// Reads a TOML (`.toml`) or json5 (anything else) document into `T`.
pub fn read_document<T: for<'de> Deserialize<'de>>(path: &Path) -> Result<T, ConfigError> {
    let text = std::fs::read_to_string(path).map_err(|e| ConfigError::Read {
        path: path.to_path_buf(),
        reason: e.to_string(),
    })?;
    let syntax = |reason: String| ConfigError::Syntax {
        path: path.to_path_buf(),
        reason,
    };
    if path.extension().is_some_and(|e| e == "toml") {
        toml::from_str(&text).map_err(|e| syntax(e.message().to_string()))
    } else {
        json5::from_str(&text).map_err(|e| syntax(e.to_string()))
    }
}

/// A ROS name: letters, digits, `_` and `/` separators.
pub fn check_name(field: &str, name: &str, may_be_empty: bool) -> Result<(), ConfigError> {
    let ok_chars = name
        .chars()
        .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '/');
    let segments_ok = name.trim_matches('/').split('/').all(|s| !s.is_empty());
    if (name.is_empty() && may_be_empty) || (ok_chars && segments_ok) {
        Ok(())
    } else {
        Err(invalid(
            field,
            format!("{name:?}"),
            "must be a ROS name: letters, digits, `_`, segments separated by `/`",
        ))
    }
}

/// A path in a config file is relative to that file.
pub fn resolve(file: &Path, p: Option<PathBuf>) -> Option<PathBuf> {
    p.map(|p| match file.parent() {
        Some(dir) if p.is_relative() => dir.join(p),
        _ => p,
    })
}
