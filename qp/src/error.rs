//! Errors of misuse: dimensions beyond the capacity, invalid settings. A QP that cannot be solved
//! is not an error but a [`Status`](crate::Status).

/// Misuse of the API, reported before any solve: nothing here depends on the problem's values.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum Error {
    /// A run-time dimension is zero where at least one is needed, or exceeds its compile-time
    /// capacity.
    #[error("{what} = {value} is outside 1..={capacity}")]
    Dimension {
        /// Which dimension: `"n"` (variables), `"m"` (rows; 0 is allowed) or `"active set"`.
        what: &'static str,
        /// The requested value.
        value: usize,
        /// The largest value allowed (the const-generic capacity).
        capacity: usize,
    },
    /// A [`Settings`](crate::Settings) field out of its range.
    #[error("invalid setting {field}: {reason}")]
    InvalidSettings {
        /// The field's name.
        field: &'static str,
        /// Its valid range.
        reason: &'static str,
    },
}
