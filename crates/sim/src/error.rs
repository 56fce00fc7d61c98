//! The simulator's errors: one type, [`SimError`], whose variants say what kind of input
//! was wrong (a configuration value, an asset file, an action) and keep the lower crates'
//! errors as their `source`, so that a caller can both print a sentence naming the key and
//! what is allowed, and match on the cause.

use std::path::PathBuf;

use aeolus_hull::HullError;
use aeolus_ocean::OceanError;
use aeolus_sensors::SensorError;

use crate::policy::PolicyError;
use crate::recording::RecordingError;

/// What went wrong building or stepping a world, a training scene or a run.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// A configuration value is out of range or inconsistent with another.
    #[error("invalid `{key}`: {message}")]
    Invalid {
        /// Its key path in the configuration (`vessels[1].start`, `grid`).
        key: String,
        /// Its value and what is allowed.
        message: String,
    },
    /// The sea's parameters are invalid (or the GPU they ask for cannot be had).
    #[error("invalid `{key}`: {source}")]
    Sea {
        /// The key of the sea's table (`sea`).
        key: String,
        /// The ocean crate's error.
        #[source]
        source: OceanError,
    },
    /// A sensor's parameters are invalid.
    #[error("{source}")]
    Sensor {
        /// The sensor crate's error (it names the key).
        #[source]
        source: SensorError,
    },
    /// A task parameter (observation, rewards) is invalid.
    #[error("{source}")]
    Task {
        /// The task crate's error (it names the key).
        #[source]
        source: aeolus_task::ParamError,
    },
    /// A hull or force parameter is invalid.
    #[error("invalid `{key}`: {source}")]
    Hull {
        /// Its key path (`hull_forces`, `vessels[0].controller`).
        key: String,
        /// The hull crate's error.
        #[source]
        source: HullError,
    },
    /// A vessel file (or a built-in vessel) could not be loaded, or its hull is unusable.
    #[error("`{key}`: vessel `{vessel}`: {source}")]
    Vessel {
        /// Its key path (`vessels[2].vessel`).
        key: String,
        /// The vessel's name or file, as the configuration gives it.
        vessel: String,
        /// The hull crate's error.
        #[source]
        source: HullError,
    },
    /// A policy file could not be loaded or does not fit its vessel's sensors.
    #[error("`{key}`: {source}")]
    Policy {
        /// Its key path (`vessels[0].controller.path`).
        key: String,
        /// What is wrong with the policy.
        #[source]
        source: PolicyError,
    },
    /// A configuration file could not be read.
    #[error("cannot read `{}`: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// A configuration file is not valid TOML for its type (an unknown key, a wrong type).
    #[error("in `{origin}`: {source}")]
    Parse {
        /// The file, or what the text is.
        origin: String,
        /// The parser's error (it names the key and the line).
        #[source]
        source: Box<toml::de::Error>,
    },
    /// An action is NaN or outside [−1, 1].
    #[error("action of agent {agent}: {source}")]
    Action {
        /// The agent (vessel) whose action it is.
        agent: usize,
        /// The hull crate's error, naming `thrust` or `yaw`.
        #[source]
        source: HullError,
    },
    /// A batch of actions of the wrong length.
    #[error("{got} actions for {agents} agents: one [thrust, yaw] per agent")]
    ActionCount {
        /// Actions given.
        got: usize,
        /// Agents in the scene.
        agents: usize,
    },
    /// A recording could not be written.
    #[error(transparent)]
    Recording(#[from] RecordingError),
    /// A camera frame could not be rendered (no adapter, a failed device, a bad mesh).
    #[cfg(feature = "render")]
    #[error("rendering: {0}")]
    Render(#[from] aeolus_render::RenderError),
}

/// The broad kind of a [`SimError`], for callers that map errors onto their own (Python's
/// exceptions, exit codes).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ErrorKind {
    /// The configuration is wrong: a value, a key, a file's syntax.
    Config,
    /// An asset (vessel mesh, policy file) is missing or broken.
    Asset,
    /// An action is invalid.
    Action,
    /// Writing output (a recording, a rendered frame) failed.
    Output,
}

impl SimError {
    /// A configuration error at `key`.
    pub fn invalid(key: impl Into<String>, message: impl Into<String>) -> Self {
        Self::Invalid {
            key: key.into(),
            message: message.into(),
        }
    }

    /// What kind of input was wrong.
    pub fn kind(&self) -> ErrorKind {
        match self {
            Self::Invalid { .. }
            | Self::Sea { .. }
            | Self::Sensor { .. }
            | Self::Task { .. }
            | Self::Hull { .. }
            | Self::Read { .. }
            | Self::Parse { .. } => ErrorKind::Config,
            Self::Vessel { .. } | Self::Policy { .. } => ErrorKind::Asset,
            Self::Action { .. } | Self::ActionCount { .. } => ErrorKind::Action,
            Self::Recording(_) => ErrorKind::Output,
            #[cfg(feature = "render")]
            Self::Render(_) => ErrorKind::Output,
        }
    }
}

impl From<aeolus_task::ParamError> for SimError {
    fn from(source: aeolus_task::ParamError) -> Self {
        Self::Task { source }
    }
}

impl From<SensorError> for SimError {
    fn from(source: SensorError) -> Self {
        Self::Sensor { source }
    }
}
