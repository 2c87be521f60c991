//! Where a command's scenario comes from: a preset, a scenario file over it, then `--set`s.

use anyhow::{Context, Result};
use esc_core::{preset, Scenario};
use std::path::PathBuf;

pub const DEFAULT_PRESET: &str = "table1";

#[derive(clap::Args, Clone)]
pub struct ScenarioSource {
    /// Preset to start from; `esc presets` lists them [default: table1]
    #[arg(long, value_name = "NAME")]
    pub preset: Option<String>,

    /// Scenario file (TOML); its keys override the preset's. `esc scenario NAME` prints one
    #[arg(long, value_name = "FILE.toml")]
    pub scenario: Option<PathBuf>,

    /// Set one key after the preset and the file, e.g. `--set law.epsilon=0.002`; repeatable,
    /// applied in order
    #[arg(long = "set", value_name = "SECTION.KEY=VALUE")]
    pub set: Vec<String>,
}

impl ScenarioSource {
    /// The scenario and its name: the preset's, else the scenario file's stem.
    pub fn resolve(&self) -> Result<(String, Scenario)> {
        let mut scenario = preset(self.preset.as_deref().unwrap_or(DEFAULT_PRESET))?;
        if let Some(path) = &self.scenario {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("reading scenario file {}", path.display()))?;
            scenario = Scenario::from_toml_over(&scenario, &text)
                .with_context(|| format!("in scenario file {}", path.display()))?;
        }
        if !self.set.is_empty() {
            scenario = scenario.with_assignments(&self.set).context("in --set")?;
        }
        let name = match (&self.preset, &self.scenario) {
            (Some(name), _) => name.clone(),
            (None, Some(path)) => path
                .file_stem()
                .map_or_else(|| "scenario".to_string(), |s| s.to_string_lossy().into_owned()),
            (None, None) => DEFAULT_PRESET.to_string(),
        };
        Ok((name, scenario))
    }
}
