//! `esc fmu build`: the four FMI 2.0 and FMI 3.0 co-simulation FMUs, packaged around the fmu crate's
//! shared library, and the composed loop `EscLoop.ssp`; `esc fmu merge`: one multi-platform FMU
//! from the builds of several hosts.

use anyhow::{Context, Result};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct FmuArgs {
    #[command(subcommand)]
    command: FmuCommand,
}

#[derive(clap::Subcommand)]
enum FmuCommand {
    /// Package EscUnicycle, EscController, Unicycle and Objective as FMI 2.0 .fmu archives (and
    /// FMI 3.0 ones under fmi3/), and the loop EscController + Unicycle + Objective as
    /// EscLoop.ssp
    Build(BuildArgs),
    /// Join the binaries/ of the same FMU built on several hosts into one multi-platform FMU
    Merge(MergeArgs),
}

#[derive(clap::Args)]
struct MergeArgs {
    /// The .fmu files: the same FMU (identical modelDescription.xml) built on different hosts
    #[arg(value_name = "FMU", num_args = 2.., required = true)]
    inputs: Vec<PathBuf>,

    /// The merged .fmu to write
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
}

#[derive(clap::Args)]
struct BuildArgs {
    /// Directory for the .fmu files [default: target/fmu next to this build]
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,

    /// The built library (libesc_fmu.so, libesc_fmu.dylib, esc_fmu.dll) [default: the one this
    /// build of esc came with]
    #[arg(long, value_name = "PATH")]
    library: Option<PathBuf>,

    /// Also write each model's modelDescription.xml into this directory (FMI 3.0: into its
    /// fmi3/)
    #[arg(long, value_name = "DIR")]
    descriptions: Option<PathBuf>,
}

pub fn run(args: FmuArgs) -> Result<()> {
    match args.command {
        FmuCommand::Build(args) => build(args),
        FmuCommand::Merge(args) => merge(args),
    }
}

fn merge(args: MergeArgs) -> Result<()> {
    let folders = esc_fmu::merge::merge(&args.inputs, &args.out)
        .with_context(|| format!("cannot merge into {}", args.out.display()))?;
    println!(
        "wrote {} (binaries/ for {})",
        args.out.display(),
        folders.join(", ")
    );
    Ok(())
}

fn build(args: BuildArgs) -> Result<()> {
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
