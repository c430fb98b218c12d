//! Strict TOML reading shared by the model and scenario files: every syntax or type error
//! comes back as the dotted path of the field and a one-line reason with its line number, and
//! the value checks both validators apply are written once.

use serde::de::DeserializeOwned;

/// A field that could not be read: its dotted path (empty for the whole file) and why.
pub struct FieldError {
    /// Dotted path of the field, e.g. `legs.LF.thigh.mass`; empty for the whole file.
    pub field: String,
    /// One line: the reason, with the line number where TOML gives one.
    pub message: String,
}

/// Deserializes `text`, rejecting what `T` rejects (unknown keys with `deny_unknown_fields`).
pub fn deserialize<T: DeserializeOwned>(text: &str) -> Result<T, FieldError> {
    serde_path_to_error::deserialize(toml::Deserializer::new(text)).map_err(|e| {
        let field = e.path().to_string();
        // toml's message starts with a location banner; keep its last line, the reason.
        let inner = e.into_inner();
        let reason = inner.message().lines().last().unwrap_or("invalid TOML");
        let at = inner
            .span()
            .map(|s| {
                let line = text[..s.start.min(text.len())].matches('\n').count() + 1;
                format!(" (line {line})")
            })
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
