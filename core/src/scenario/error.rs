//! The scenario error type.

/// A scenario key with a value it cannot take, or a document that is not a scenario.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScenarioError {
    /// A key's value has the wrong type or is out of range.
    #[error("`{key}` = {value}: {reason}")]
    Invalid {
        /// The key, `section.key`.
        key: String,
        /// The value given.
        value: String,
        /// Why the value is rejected.
        reason: String,
    },
    /// A key no scenario has.
    #[error(
        "`{key}` is not a scenario key ({value}); the sections and keys are listed by `esc scenario table1`"
    )]
    UnknownKey {
        /// The unknown key.
        key: String,
        /// The value it was given.
        value: String,
    },
    /// The document is not valid TOML, or not a scenario.
    #[error("not a scenario document: {0}")]
    Syntax(String),
    /// No preset has this name.
    #[error("unknown preset `{0}`; `esc presets` lists them")]
    UnknownPreset(String),
    /// The run's numbers overflow from its start, and this key's value is why.
    #[error(
        "`{key}` = {value:e}: the run's numbers overflow (its first steps are not finite); the \
         largest {key} that keeps them finite here is {largest:.3e}"
    )]
    Overflow {
        /// The key to blame (its default value keeps the numbers finite).
        key: String,
        /// The value given.
        value: f64,
        /// The value between the default and the one given, farthest from the default, that
        /// keeps the numbers finite.
        largest: f64,
    },
    /// The run's numbers overflow from its start, and no one key's default value avoids it.
    #[error(
        "the run's numbers overflow (its first steps are not finite), and no one key set back to \
         its default avoids it: lower the gains, amplitudes and field coefficients"
    )]
    OverflowUnattributed,
}

pub(super) fn invalid(key: &str, value: impl std::fmt::Display, reason: &str) -> ScenarioError {
    ScenarioError::Invalid {
        key: key.to_string(),
        value: value.to_string(),
        reason: reason.to_string(),
    }
}
