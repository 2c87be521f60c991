//! `esc fmu build`: the four FMI 2.0 co-simulation FMUs, packaged around the fmu crate's
//! shared library.

use anyhow::{Context, Result};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct FmuArgs {
    #[command(subcommand)]
    command: FmuCommand,
}

#[derive(clap::Subcommand)]
enum FmuCommand {
    /// Package EscUnicycle, EscController, Unicycle and Objective as .fmu archives
    Build(BuildArgs),
}

#[derive(clap::Args)]
struct BuildArgs {
    /// Directory for the .fmu files [default: target/fmu next to this build]
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,

    /// The built libesc_fmu.so [default: the one this build of esc came with]
    #[arg(long, value_name = "PATH")]
    library: Option<PathBuf>,

    /// Also write each model's modelDescription.xml into this directory
    #[arg(long, value_name = "DIR")]
    descriptions: Option<PathBuf>,
}

pub fn run(args: FmuArgs) -> Result<()> {
    let FmuCommand::Build(args) = args.command;
    let program = std::env::current_exe().context("cannot locate the esc executable")?;
    let (default_library, default_out) = esc_fmu::package::default_paths(&program);
    let library = args.library.unwrap_or(default_library);
    let out = args.out.unwrap_or(default_out);
    if let Some(dir) = &args.descriptions {
        for path in esc_fmu::package::write_descriptions(dir)
            .with_context(|| format!("cannot write the model descriptions into {}", dir.display()))?
        {
            println!("wrote {}", path.display());
        }
    }
    let written = esc_fmu::package::package_all(&library, &out).with_context(|| {
        format!(
            "cannot package the FMUs from {} into {} (build the library with `cargo build --release -p esc-fmu`, or pass --library)",
            library.display(),
            out.display()
        )
    })?;
    for path in written {
        println!("wrote {}", path.display());
    }
    Ok(())
}
