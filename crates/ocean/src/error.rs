//! Errors of the ocean crate.

/// What can go wrong when building an ocean.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OceanError {
    /// A parameter is outside its allowed range (or NaN).
    #[error("invalid ocean parameter `{field}` = {value}: allowed {allowed}")]
    InvalidParameter {
        /// Name of the field, as spelled in the configuration (`cascade_sizes[1]`, ...).
        field: String,
        /// The offending value, formatted.
        value: String,
        /// What the field accepts.
        allowed: String,
    },
    /// The GPU backend was asked for and no suitable adapter exists.
    #[error("no GPU adapter for the ocean: {tried}")]
    NoAdapter {
        /// What was tried and found.
        tried: String,
    },
    /// The GPU failed during an update.
    #[error("GPU ocean: {0}")]
    Gpu(String),
}

impl OceanError {
    pub(crate) fn invalid(
        field: impl Into<String>,
        value: impl std::fmt::Display,
        allowed: impl Into<String>,
    ) -> Self {
        Self::InvalidParameter {
            field: field.into(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }
}
