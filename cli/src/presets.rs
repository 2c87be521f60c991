//! `esc presets`: the paper's scenarios by name.

use anyhow::Result;
use esc_core::scenario::presets::PRESETS;
use std::io::Write;

/// List the preset scenarios, one per line: name, then what it reproduces.
#[derive(clap::Args)]
pub struct PresetsArgs {}

pub fn run(_args: PresetsArgs) -> Result<()> {
    let width = PRESETS.iter().map(|(name, _)| name.len()).max().unwrap_or(0);
    let mut out = std::io::stdout().lock();
    for (name, description) in PRESETS {
        writeln!(out, "{name:<width$}  {description}")?;
    }
    out.flush()?;
    Ok(())
}
