//! `esc scenario NAME`: a preset as an editable scenario file.

use anyhow::Result;
use esc_core::preset;
use esc_core::scenario::presets::PRESETS;
use esc_core::Scenario;
use std::io::Write;

/// Print a preset as a TOML scenario file, to edit and run with `esc simulate --scenario FILE`.
#[derive(clap::Args)]
pub struct ScenarioArgs {
    /// Preset name (`esc presets` lists them).
    pub name: String,
}

pub fn run(args: ScenarioArgs) -> Result<()> {
    let scenario = preset(&args.name)?;
    let mut out = std::io::stdout().lock();
    out.write_all(document(&args.name, &scenario).as_bytes())?;
    out.flush()?;
    Ok(())
}

/// The preset's TOML preceded by comment lines saying how to use it.
pub fn document(name: &str, scenario: &Scenario) -> String {
    let description = PRESETS.iter().find(|(n, _)| *n == name).map_or("", |(_, d)| d);
    let step_note = if scenario.sim.step.is_none() {
        "# `sim.step` is absent, so the integration step defaults to ε/100 (control.mode =\n\
         # \"continuous\") or a tenth of the control period (\"sampled\"); set it to override."
    } else {
        "# `sim.step` is set; remove it to default to ε/100 (control.mode = \"continuous\") or\n\
         # a tenth of the control period (\"sampled\")."
    };
    format!(
        "# esc preset `{name}`: {description}\n\
         # Save as FILE.toml, edit, and run with `esc simulate --scenario FILE.toml`\n\
         # (or change single keys: `esc simulate --preset {name} --set section.key=value`).\n\
         # Keys left out of a file keep the values of `--preset` (Table 1 without it).\n\
         {step_note}\n\n{}",
        scenario.to_toml()
    )
}
