//! Errors from building a world.

/// A world spec field that cannot be built, with its value and the reason.
///
/// `field` is a path inside the spec (`obstacles[3].vertices`); a caller that
/// embeds the spec in a larger file prefixes it with [`WorldError::within`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field} = {value}: {reason}")]
pub struct WorldError {
    /// Path of the offending field.
    pub field: String,
    /// The offending value, as written.
    pub value: String,
    /// What is wrong with it.
    pub reason: String,
}

impl WorldError {
    pub(crate) fn new(
        field: impl Into<String>,
        value: impl Into<String>,
        reason: impl Into<String>,
    ) -> Self {
        Self {
            field: field.into(),
            value: value.into(),
            reason: reason.into(),
        }
    }

    /// The same error with `prefix.` put before its field path.
    pub fn within(mut self, prefix: &str) -> Self {
        self.field = format!("{prefix}.{}", self.field);
        self
    }
}
