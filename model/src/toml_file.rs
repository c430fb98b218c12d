//! Strict TOML reading shared by the model and scenario files: every syntax or type error
//! comes back as the dotted path of the field and a one-line reason with its line number, and
//! the value checks both validators apply are written once.

use serde::de::DeserializeOwned;

/// A field that could not be read: its dotted path (empty for the whole file) and why.
pub struct FieldError {
    /// Dotted path of the field, e.g. `legs.LF.thigh.mass`; empty for the whole file (a TOML
    /// syntax error, or a missing top-level key).
    pub field: String,
    /// One line: the reason, with the line number where TOML gives one. A syntax error reads
    /// `TOML syntax error at line 2, column 5: invalid key`.
    pub message: String,
}

impl std::fmt::Display for FieldError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&with_field(&self.field, &self.message))
    }
}

/// `field `legs.LF.hip.mass`: message`, or the message alone when the error is about the
/// whole file (no field): what the model and scenario errors show after the file's path.
pub fn with_field(field: &str, message: &str) -> String {
    if field.is_empty() {
        message.to_owned()
    } else {
        format!("field `{field}`: {message}")
    }
}

/// The 1-based line and column (in characters) of byte `index` of `text`, as TOML counts them:
/// an index at the end of the text is just past the last character of its last line.
fn line_column(text: &str, index: usize) -> (usize, usize) {
    let mut at = index.min(text.len().saturating_sub(1));
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    let past = index.saturating_sub(at);
    let line_start = text[..at].rfind('\n').map_or(0, |n| n + 1);
    let line = text[..line_start].matches('\n').count() + 1;
    (line, text[line_start..at].chars().count() + 1 + past)
}

/// Deserializes `text`, rejecting what `T` rejects (unknown keys with `deny_unknown_fields`).
///
/// Text that is not TOML at all is a syntax error of the whole file (an empty `field`); text
/// that is TOML but not a `T` names the field.
pub fn deserialize<T: DeserializeOwned>(text: &str) -> Result<T, FieldError> {
    if let Err(e) = text.parse::<toml::Table>() {
        // toml's reason may take several lines, e.g. `invalid array` then `expected `]``.
        let reason: Vec<&str> = e.message().lines().filter(|l| !l.is_empty()).collect();
        let reason = if reason.is_empty() {
            "invalid TOML".to_owned()
        } else {
            reason.join(": ")
        };
        let at = e
            .span()
            .map(|s| {
                let (line, column) = line_column(text, s.start);
                format!(" at line {line}, column {column}")
            })
            .unwrap_or_default();
        return Err(FieldError {
            field: String::new(),
            message: format!("TOML syntax error{at}: {reason}"),
        });
    }
    serde_path_to_error::deserialize(toml::Deserializer::new(text)).map_err(|e| {
        let field = e.path().to_string();
        // toml's message starts with a location banner; keep its last line, the reason.
        let inner = e.into_inner();
        let reason = inner.message().lines().last().unwrap_or("invalid TOML");
        let at = inner
            .span()
            .map(|s| format!(" (line {})", line_column(text, s.start).0))
            .unwrap_or_default();
        FieldError {
            field: if field == "." { String::new() } else { field },
            message: format!("{reason}{at}"),
        }
    })
}

/// Every value finite.
pub fn finite(values: &[f64]) -> Result<(), String> {
    match values.iter().find(|x| !x.is_finite()) {
        Some(x) => Err(format!("{x} is not a finite number")),
        None => Ok(()),
    }
}

/// A finite, strictly positive value.
pub fn positive(x: f64) -> Result<f64, String> {
    finite(&[x])?;
    if x > 0.0 {
        Ok(x)
    } else {
        Err(format!("must be positive, got {x}"))
    }
}
