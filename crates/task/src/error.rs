//! Errors of the task's parameters.

/// A task parameter out of range: its key, its value and what is allowed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid `{key}` = {value}: allowed {allowed}")]
pub struct ParamError {
    /// The parameter as its key path (`rewards.reward_scale`).
    pub key: String,
    /// Its value, printed.
    pub value: String,
    /// What is allowed.
    pub allowed: String,
}

/// `value` must be finite and within [lo, hi] (`unit` printed after the range).
pub(crate) fn check(
    key: String,
    value: f64,
    lo: f64,
    hi: f64,
    unit: &str,
) -> Result<(), ParamError> {
    if value.is_finite() && (lo..=hi).contains(&value) {
        Ok(())
    } else {
        Err(ParamError {
            key,
            // Debug prints 1e300 as `1e300`, not as 301 digits.
            value: format!("{value:?}"),
            allowed: format!("a finite value in [{lo}, {hi}]{unit}"),
        })
    }
}
