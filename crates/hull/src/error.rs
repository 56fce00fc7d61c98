//! Errors of the hull crate.

/// What can go wrong with a hull mesh, a vessel file or a command.
#[derive(Debug, thiserror::Error)]
pub enum HullError {
    /// A file could not be read or parsed.
    #[error("cannot load `{path}`: {reason}")]
    Load {
        /// The file.
        path: String,
        /// Why.
        reason: String,
    },
    /// The mesh is not a closed, consistently wound, outward-facing, finite triangle mesh.
    #[error("invalid hull mesh{}: {reason}", source_name(.name))]
    InvalidMesh {
        /// The mesh's file or name, if known.
        name: Option<String>,
        /// What is wrong, with the offending index.
        reason: String,
    },
    /// A parameter is out of range.
    #[error("invalid parameter `{field}` = {value}: allowed {allowed}")]
    InvalidParameter {
        /// The field's name (key path in a file).
        field: String,
        /// The value, formatted.
        value: String,
        /// The allowed range.
        allowed: String,
    },
    /// A solver found no answer (for example no floating equilibrium: the hull sinks).
    #[error("{0}")]
    NoSolution(String),
}

fn source_name(name: &Option<String>) -> String {
    name.as_ref().map(|n| format!(" `{n}`")).unwrap_or_default()
}

impl HullError {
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
