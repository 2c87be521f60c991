//! `esc keys`: every scenario key with its type, unit, default, valid range and description.

use anyhow::{Context, Result};
use esc_core::scenario::keys::markdown_table;
use std::io::Write;
use std::path::PathBuf;

/// The markers between which `esc keys --readme` writes the table (docs/simulation.md has them).
pub const BEGIN: &str = "<!-- scenario-keys -->\n";
pub const END: &str = "<!-- /scenario-keys -->";

/// List every scenario key (a Markdown table; defaults are Table 1's)
#[derive(clap::Args)]
pub struct KeysArgs {
    /// Write the table into FILE between `<!-- scenario-keys -->` and `<!-- /scenario-keys -->`
    #[arg(long, value_name = "FILE")]
    readme: Option<PathBuf>,
}

pub fn run(args: KeysArgs) -> Result<()> {
    let table = markdown_table();
    let Some(path) = args.readme else {
        let mut out = std::io::stdout().lock();
        out.write_all(table.as_bytes())?;
        return Ok(out.flush()?);
    };
    let text = std::fs::read_to_string(&path).with_context(|| format!("reading {}", path.display()))?;
    let updated = replace_between(&text, &table)
        .with_context(|| format!("{} has no `{}` … `{END}` block", path.display(), BEGIN.trim_end()))?;
    std::fs::write(&path, updated).with_context(|| format!("writing {}", path.display()))
}

/// `text` with the block between the markers replaced by `table`.
pub fn replace_between(text: &str, table: &str) -> Option<String> {
    let start = text.find(BEGIN)? + BEGIN.len();
    let end = start + text[start..].find(END)?;
    Some(format!("{}{table}{}", &text[..start], &text[end..]))
}
