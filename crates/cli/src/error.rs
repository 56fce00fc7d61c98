//! The command line's error: the library's [`SimError`] (or a lower crate's error) kept as
//! it is, or a sentence about the command's own options.

use aeolus_sim::SimError;

/// What `aeolus` reports on stderr before exiting with status 2 (130 when interrupted).
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// The simulator refused the input or failed.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// The ocean's parameters are invalid (`aeolus ocean`).
    #[error(transparent)]
    Ocean(#[from] aeolus_ocean::OceanError),
    /// A hull could not be loaded or analysed (`aeolus hull`).
    #[error(transparent)]
    Hull(#[from] aeolus_hull::HullError),
    /// A picture could not be written.
    #[error(transparent)]
    Png(#[from] crate::png_file::PngError),
    /// JSON output could not be written.
    #[error("cannot write JSON: {0}")]
    Json(#[from] serde_json::Error),
    /// A progress bar's template is invalid (a bug).
    #[error("progress bar: {0}")]
    Progress(#[from] indicatif::style::TemplateError),
    /// An option of the command itself is invalid, or output failed; the sentence says
    /// which and what is allowed.
    #[error("{0}")]
    Usage(String),
    /// Ctrl-C or SIGTERM stopped the command after it wrote what it had done; exit
    /// status 130, as shells report an interrupted command.
    #[error("interrupted: {0}")]
    Interrupted(String),
}

impl CliError {
    /// The process's exit status for this error.
    pub fn exit_code(&self) -> u8 {
        match self {
            Self::Interrupted(_) => 130,
            _ => 2,
        }
    }
}

impl From<aeolus_sim::recording::RecordingError> for CliError {
    fn from(e: aeolus_sim::recording::RecordingError) -> Self {
        Self::Sim(SimError::Recording(e))
    }
}

impl From<String> for CliError {
    fn from(message: String) -> Self {
        Self::Usage(message)
    }
}

impl From<&str> for CliError {
    fn from(message: &str) -> Self {
        Self::Usage(message.to_owned())
    }
}

/// The result of a subcommand.
pub type CliResult<T = ()> = Result<T, CliError>;
