//! Reading configuration files (TOML): scenarios and training scenes, with errors that
//! name the file and the key.

use std::path::Path;

use serde::de::DeserializeOwned;

use crate::error::SimError;
use crate::world::ScenarioSpec;

/// The scenario `aeolus run` uses when given no file: two motorboats crossing under
/// autopilot on a TMA sea (`assets/scenarios/default.toml`, embedded in the binary).
pub const DEFAULT_SCENARIO: &str = include_str!("../../../assets/scenarios/default.toml");

/// Parses scenario TOML; `origin` names the file in errors.
pub fn parse_scenario(text: &str, origin: &str) -> Result<ScenarioSpec, SimError> {
    parse_toml(text, origin)
}

/// Reads and parses a scenario file.
pub fn load_scenario(path: &Path) -> Result<ScenarioSpec, SimError> {
    load_toml(path)
}

/// The scenario of the file `path` and the folder its relative paths start from, or with
/// no file the embedded default ([`DEFAULT_SCENARIO`]) and the working directory.
pub fn scenario_or_default(
    path: Option<&Path>,
) -> Result<(ScenarioSpec, std::path::PathBuf), SimError> {
    Ok(match path {
        Some(path) => (
            load_scenario(path)?,
            path.parent().unwrap_or(Path::new(".")).to_path_buf(),
        ),
        None => (
            parse_scenario(DEFAULT_SCENARIO, "default scenario")?,
            std::path::PathBuf::from("."),
        ),
    })
}

/// Parses TOML of any configuration type (unknown keys are errors where the type says
/// so); `origin` names the file in errors.
pub fn parse_toml<T: DeserializeOwned>(text: &str, origin: &str) -> Result<T, SimError> {
    toml::from_str(text).map_err(|source| SimError::Parse {
        origin: origin.to_owned(),
        source: Box::new(source),
    })
}

/// The largest configuration file read, bytes (the biggest shipped suite is 40 kB).
pub const MAX_CONFIG_BYTES: u64 = 16 << 20;

/// Reads and parses a TOML configuration file (a scenario, a training scene), refusing one
/// longer than [`MAX_CONFIG_BYTES`] or not UTF-8.
pub fn load_toml<T: DeserializeOwned>(path: &Path) -> Result<T, SimError> {
    parse_toml(&read_config(path)?, &path.display().to_string())
}

/// The text of a configuration file, refusing one longer than [`MAX_CONFIG_BYTES`] or
/// not UTF-8 (for a reader that parses it more than one way).
pub fn read_config(path: &Path) -> Result<String, SimError> {
    let read = |source| SimError::Read {
        path: path.to_path_buf(),
        source,
    };
    let bytes = aeolus_hull::load::read_limited(path, MAX_CONFIG_BYTES).map_err(read)?;
    let text = String::from_utf8(bytes).map_err(|e| {
        read(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!(
                "not a text file: byte {} is not UTF-8",
                e.utf8_error().valid_up_to()
            ),
        ))
    })?;
    Ok(text)
}
