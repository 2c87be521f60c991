//! The zenoh session: the user's zenoh configuration file untouched (mode, endpoints, TLS,
//! user/password, access control), and flags for the common overrides.

use std::path::Path;

/// Why the zenoh session, or a publisher or subscriber on it, could not be set up.
#[derive(Debug, thiserror::Error)]
pub enum SessionError {
    /// The zenoh configuration file could not be read.
    #[error("zenoh configuration {path}: {reason}")]
    ConfigFile {
        /// The file.
        path: String,
        /// zenoh's error.
        reason: String,
    },
    /// A flag's value could not be set in the configuration.
    #[error("zenoh configuration `{key}` = {value}: {reason}")]
    ConfigKey {
        /// The configuration key, e.g. `listen/endpoints`.
        key: &'static str,
        /// The JSON5 value.
        value: String,
        /// zenoh's error.
        reason: String,
    },
    /// The session did not open.
    #[error("cannot open the zenoh session: {0}")]
    Open(String),
    /// A key expression could not be declared.
    #[error("cannot declare `{key}`: {reason}")]
    Declare {
        /// The key expression.
        key: String,
        /// Why not.
        reason: String,
    },
}

/// Flags over the configuration file.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct SessionFlags {
    /// zenoh mode: peer, client or router.
    #[arg(long)]
    pub mode: Option<String>,
    /// Endpoint to listen on (repeatable), e.g. tcp/127.0.0.1:7447.
    #[arg(long)]
    pub listen: Vec<String>,
    /// Endpoint to connect to (repeatable), e.g. tcp/127.0.0.1:7447.
    #[arg(long)]
    pub connect: Vec<String>,
    /// Turn multicast scouting off.
    #[arg(long)]
    pub no_multicast_scouting: bool,
}

fn set(config: &mut zenoh::Config, key: &'static str, value: String) -> Result<(), SessionError> {
    config
        .insert_json5(key, &value)
        .map_err(|e| SessionError::ConfigKey {
            key,
            value,
            reason: e.to_string(),
        })
}

fn endpoints(list: &[String]) -> String {
    let quoted: Vec<String> = list.iter().map(|e| format!("{e:?}")).collect();
    format!("[{}]", quoted.join(","))
}

/// The zenoh configuration: the file (or zenoh's defaults), then the flags.
pub fn zenoh_config(file: Option<&Path>, flags: &SessionFlags) -> Result<zenoh::Config, SessionError> {
    let mut config = match file {
        Some(path) => zenoh::Config::from_file(path).map_err(|e| SessionError::ConfigFile {
            path: path.display().to_string(),
            reason: e.to_string(),
        })?,
        None => zenoh::Config::default(),
    };
    if let Some(mode) = &flags.mode {
        set(&mut config, "mode", format!("{mode:?}"))?;
    }
    if !flags.listen.is_empty() {
        set(&mut config, "listen/endpoints", endpoints(&flags.listen))?;
    }
    if !flags.connect.is_empty() {
        set(&mut config, "connect/endpoints", endpoints(&flags.connect))?;
    }
    if flags.no_multicast_scouting {
        set(&mut config, "scouting/multicast/enabled", "false".into())?;
    }
    cap_message_size(&mut config)?;
    Ok(config)
}

/// The largest message zenoh reassembles for the node: 1 MiB, unless the configuration sets
/// its own. zenoh's default (1 GiB) lets one peer's samples on `odom` grow the node by gigabytes
/// before the node can refuse them.
pub const MAX_MESSAGE_SIZE: usize = 1 << 20;
const MAX_MESSAGE_SIZE_KEY: &str = "transport/link/rx/max_message_size";

fn cap_message_size(config: &mut zenoh::Config) -> Result<(), SessionError> {
    let default = zenoh::Config::default().get_json(MAX_MESSAGE_SIZE_KEY).ok();
    if config.get_json(MAX_MESSAGE_SIZE_KEY).ok() == default {
        set(config, MAX_MESSAGE_SIZE_KEY, MAX_MESSAGE_SIZE.to_string())?;
    }
    Ok(())
}

/// Opens the zenoh session of `config`.
pub async fn open(config: zenoh::Config) -> Result<zenoh::Session, SessionError> {
    zenoh::open(config)
        .await
        .map_err(|e| SessionError::Open(e.to_string()))
}

pub(crate) fn declare_error(key: &str, e: impl std::fmt::Display) -> SessionError {
    SessionError::Declare {
        key: key.to_string(),
        reason: e.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_message_size_is_capped_unless_the_file_sets_it() {
        let capped = zenoh_config(None, &SessionFlags::default()).unwrap();
        assert_eq!(
            capped.get_json(MAX_MESSAGE_SIZE_KEY).unwrap(),
            MAX_MESSAGE_SIZE.to_string()
        );
        let mut own = zenoh::Config::default();
        own.insert_json5(MAX_MESSAGE_SIZE_KEY, "65536").unwrap();
        cap_message_size(&mut own).unwrap();
        assert_eq!(own.get_json(MAX_MESSAGE_SIZE_KEY).unwrap(), "65536");
    }
}
