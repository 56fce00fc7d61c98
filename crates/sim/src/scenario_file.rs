//! Reading scenario files (TOML), with errors that name the file and the key.

use std::path::Path;

use crate::world::ScenarioSpec;

/// The scenario `aeolus run` uses when given no file: two motorboats crossing under
/// autopilot on a TMA sea (`assets/scenarios/default.toml`, embedded in the binary).
pub const DEFAULT_SCENARIO: &str = include_str!("../../../assets/scenarios/default.toml");

/// Parses scenario TOML; `origin` names the file in errors.
pub fn parse_scenario(text: &str, origin: &str) -> Result<ScenarioSpec, String> {
    toml::from_str(text).map_err(|e| format!("in `{origin}`: {e}"))
}

/// Reads and parses a scenario file.
pub fn load_scenario(path: &Path) -> Result<ScenarioSpec, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read `{}`: {e}", path.display()))?;
    parse_scenario(&text, &path.display().to_string())
}
