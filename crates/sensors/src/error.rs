//! Errors of the sensor parameters.

/// A sensor parameter out of range.
#[derive(Debug, thiserror::Error, PartialEq)]
#[error("invalid `{field}` = {value}: allowed {allowed}")]
pub struct SensorError {
    /// The parameter, as its key path (`sonar.rays`).
    pub field: String,
    /// Its value, printed.
    pub value: String,
    /// What is allowed.
    pub allowed: String,
}

impl SensorError {
    pub(crate) fn invalid(
        field: impl Into<String>,
        value: impl std::fmt::Display,
        allowed: impl Into<String>,
    ) -> Self {
        Self {
            field: field.into(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }
}

/// `value` must be finite and inside [lo, hi].
pub(crate) fn check(
    field: &str,
    value: f64,
    lo: f64,
    hi: f64,
    unit: &str,
) -> Result<(), SensorError> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(())
    } else {
        // Debug prints 1e300 as `1e300`, not as 301 digits.
        Err(SensorError::invalid(
            field,
            format!("{value:?}"),
            format!("a finite value in [{lo}, {hi}] {unit}"),
        ))
    }
}
