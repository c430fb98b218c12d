//! Why a scenario could not be read: the error, naming the file and the field.

use std::path::PathBuf;

/// Why a scenario could not be read.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("{path}: cannot read scenario file: {source}")]
    Io {
        /// The path as given.
        path: PathBuf,
        /// The operating system's reason.
        #[source]
        source: std::io::Error,
    },
    /// A name that is neither a file nor a shipped scenario (see [`Scenario::resolve`](super::Scenario::resolve)).
    #[error("no scenario `{name}`: not a file, not scenarios/{name}.toml, and not one of the shipped scenarios ({known})")]
    UnknownName {
        /// The name as given.
        name: String,
        /// The names of the shipped scenarios ([`BUILTIN`](super::BUILTIN)), comma-separated.
        known: String,
    },
    /// Not TOML, a missing or unknown key, or a value of the wrong type.
    #[error("{path}: {}", crate::model::toml_file::with_field(.field, .message))]
    Syntax {
        /// The file, or `<builtin>/NAME.toml` for a shipped scenario.
        path: PathBuf,
        /// Dotted path of the field, e.g. `push.force`; empty when the error concerns the whole
        /// file (text that is not TOML, say).
        field: String,
        /// The parser's reason, with the line number when it gives one.
        message: String,
    },
    /// Well-formed TOML whose values do not make a scenario.
    #[error("{path}: {}", crate::model::toml_file::with_field(.field, .message))]
    Invalid {
        /// The file, or `<builtin>/NAME.toml` for a shipped scenario.
        path: PathBuf,
        /// Dotted path of the field, e.g. `gait.sequence[2]` or `controller_settings.kp_body`.
        field: String,
        /// Why: usually the bound broken and the value given.
        message: String,
    },
}

impl ScenarioError {
    /// The dotted path of the offending field (empty when there is none).
    pub fn field(&self) -> &str {
        match self {
            ScenarioError::Io { .. } | ScenarioError::UnknownName { .. } => "",
            ScenarioError::Syntax { field, .. } | ScenarioError::Invalid { field, .. } => field,
        }
    }
}
