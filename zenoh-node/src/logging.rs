//! The binaries log through `tracing` to stderr, one line per event: `RUST_LOG` filters (as
//! zenoh's examples read it; default: `info` for the project, `warn` for zenoh itself).

use tracing_subscriber::EnvFilter;

/// What is logged without `RUST_LOG`.
pub const DEFAULT_FILTER: &str =
    "info,zenoh=warn,zenoh_transport=warn,zenoh_link_tcp=warn,zenoh_link_tls=warn";

/// Starts logging; a second call keeps the first logger.
pub fn init() {
    let filter = EnvFilter::try_from_default_env().unwrap_or_else(|_| EnvFilter::new(DEFAULT_FILTER));
    let _ = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .with_ansi(false)
        .with_target(false)
        .try_init();
}
