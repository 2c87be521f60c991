//! What the binaries share around their work: how they end when something fails, and the
//! signals that stop them.

use std::process::ExitCode;

/// Why a binary stops before its work is done.
#[derive(Debug)]
pub enum Failure {
    /// Its input is wrong (a flag, the configuration file): exit status 2.
    Input(String),
    /// The run failed (the session, a declaration, the loop): exit status 1.
    Run(String),
}

impl Failure {
    /// A wrong input, with its reason.
    pub fn input(reason: impl std::fmt::Display) -> Self {
        Failure::Input(reason.to_string())
    }

    /// A configuration that did not validate.
    pub fn invalid_configuration(reason: impl std::fmt::Display) -> Self {
        Failure::Input(format!("invalid configuration: {reason}"))
    }

    /// A failed run, with its reason.
    pub fn run(reason: impl std::fmt::Display) -> Self {
        Failure::Run(reason.to_string())
    }

    /// Logs the reason and gives the exit status.
    pub fn exit(self) -> ExitCode {
        let (reason, code) = match self {
            Failure::Input(reason) => (reason, ExitCode::from(2)),
            Failure::Run(reason) => (reason, ExitCode::FAILURE),
        };
        tracing::error!("{reason}");
        code
    }
}

/// The exit status of a run: success, or the failure's.
pub fn exit_code(result: Result<(), Failure>) -> ExitCode {
    result.map_or_else(Failure::exit, |()| ExitCode::SUCCESS)
}

/// Returns when SIGINT (Ctrl-C) or SIGTERM arrives.
pub async fn stop_signal() {
    use tokio::signal::unix::{signal, SignalKind};
    match signal(SignalKind::terminate()) {
        Ok(mut term) => {
            tokio::select! {
                _ = tokio::signal::ctrl_c() => {}
                _ = term.recv() => {}
            }
        }
        Err(_) => {
            let _ = tokio::signal::ctrl_c().await;
        }
    }
}
