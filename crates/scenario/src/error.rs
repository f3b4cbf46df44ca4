//! What is wrong with a scenario file: which file, which field, what value.

use std::fmt;
use std::path::{Path, PathBuf};

/// A scenario file that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("{file}: cannot read: {reason}")]
    Io {
        /// The file.
        file: PathBuf,
        /// The OS error.
        reason: String,
    },
    /// Not valid TOML, or not the scenario schema (unknown or missing key,
    /// wrong type). toml's message names the line, the key and the value;
    /// `table` says which table it is about when toml's own position is lost
    /// (planner tables and variants are read from an already-parsed document).
    #[error("{file}: {}{message}", table.as_ref().map(|t| format!("{t}: ")).unwrap_or_default())]
    Parse {
        /// The file.
        file: PathBuf,
        /// The table the message is about, when toml's message cannot say.
        table: Option<String>,
        /// toml's message.
        message: String,
    },
    /// A field whose value is out of range or names something that does not exist.
    #[error("{file}: {field} = {value}: {reason}")]
    Field {
        /// The file.
        file: PathBuf,
        /// Dotted path of the field.
        field: String,
        /// Its value as written.
        value: String,
        /// What is wrong.
        reason: String,
    },
}

/// A field problem found while building one part of a scenario (a planner
/// from its table, a world from its spec), before the file is known.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FieldIssue {
    /// A value out of range: `field` is the full dotted path.
    #[error("{field} = {value}: {reason}")]
    Value {
        /// Dotted path of the field (`planners.rrt_apf.too_close`).
        field: String,
        /// Its value.
        value: String,
        /// What is wrong.
        reason: String,
    },
    /// A table that does not fit its schema (unknown key, wrong type).
    #[error("{table}: {message}")]
    Schema {
        /// Dotted path of the table.
        table: String,
        /// The deserializer's message.
        message: String,
    },
}

impl FieldIssue {
    /// A value problem at `field`.
    pub fn value(
        field: impl Into<String>,
        value: impl fmt::Display,
        reason: impl Into<String>,
    ) -> Self {
        Self::Value {
            field: field.into(),
            value: value.to_string(),
            reason: reason.into(),
        }
    }

    /// This issue as an error of `file`.
    pub fn in_file(self, file: &Path) -> ScenarioError {
        match self {
            Self::Value {
                field,
                value,
                reason,
            } => ScenarioError::Field {
                file: file.to_path_buf(),
                field,
                value,
                reason,
            },
            Self::Schema { table, message } => ScenarioError::Parse {
                file: file.to_path_buf(),
                table: Some(table),
                message,
            },
        }
    }
}

/// `v` if it is finite and above zero.
pub(crate) fn positive(field: &str, v: f64) -> Result<f64, FieldIssue> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(FieldIssue::value(
            field,
            fmt_f64(v),
            "must be a finite number above zero",
        ))
    }
}

/// `v` if it is finite and not negative.
pub(crate) fn non_negative(field: &str, v: f64) -> Result<f64, FieldIssue> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(FieldIssue::value(
            field,
            fmt_f64(v),
            "must be a finite number, zero or above",
        ))
    }
}

/// `v` if it is a probability.
pub(crate) fn probability(field: &str, v: f64) -> Result<f64, FieldIssue> {
    if (0.0..=1.0).contains(&v) {
        Ok(v)
    } else {
        Err(FieldIssue::value(
            field,
            fmt_f64(v),
            "must be a probability in [0, 1]",
        ))
    }
}

/// A number as a user would write it back (`NaN`, `inf`, `-0.5`).
/// Very large and very small magnitudes in exponent form, since `Display`
/// writes every digit of 1e308.
pub(crate) fn fmt_f64(v: f64) -> String {
    let a = v.abs();
    if a.is_finite() && (a >= 1e15 || (a != 0.0 && a < 1e-6)) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}
