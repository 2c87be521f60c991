//! `esc`: run the paper's extremum-seeking scenarios and write their trajectories.

use clap::{Parser, Subcommand};
use std::io::{self, Write};
use std::process::ExitCode;

mod check;
mod fmu;
mod keys;
mod mcap;
mod output;
mod plot;
mod presets;
mod progress;
mod scenario;
mod simulate;
mod source;
mod sweep;
mod tune;

#[derive(Parser)]
#[command(
    name = "esc",
    version,
    about = "Model-free source seeking for a unicycle: simulate the ESC paper's scenarios",
    long_about = "Model-free source seeking for a unicycle robot by exponentially convergent \
                  extremum-seeking control.\n\nStart with `esc presets`, run one with \
                  `esc simulate --preset NAME`, and print one as an editable scenario file \
                  with `esc scenario NAME`. Before a robot runs a design, `esc check` it; `esc tune` proposes \
                  one for a robot and a loop delay; `esc sweep` runs many."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    Simulate(simulate::SimulateArgs),
    Presets(presets::PresetsArgs),
    Scenario(scenario::ScenarioArgs),
    Keys(keys::KeysArgs),
    Check(check::CheckArgs),
    Tune(tune::TuneArgs),
    #[command(args_conflicts_with_subcommands = true)]
    Sweep(sweep::SweepArgs),
    /// Build the FMI 2.0 and FMI 3.0 co-simulation FMUs
    Fmu(fmu::FmuArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Simulate(args) => simulate::run(args),
        Command::Presets(args) => presets::run(args),
        Command::Scenario(args) => scenario::run(args),
        Command::Keys(args) => keys::run(args),
        Command::Check(args) => check::run(args),
        Command::Tune(args) => tune::run(args),
        Command::Sweep(args) => sweep::run(args),
        Command::Fmu(args) => fmu::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        // `esc scenario table1 | head` is not a failure.
        Err(e) if is_broken_pipe(&e) => ExitCode::SUCCESS,
        Err(e) => {
            // Nothing is left to tell if stderr itself is closed.
            let _ = writeln!(io::stderr(), "esc: error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain()
        .filter_map(|cause| cause.downcast_ref::<io::Error>())
        .any(|io| io.kind() == io::ErrorKind::BrokenPipe)
}
