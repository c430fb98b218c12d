//! A partial [`Settings`]: the keys a scenario file's `[controller_settings]` table, the Python
//! `Settings` object or a program gives, each replacing one value of base settings (usually
//! [`Settings::for_model`]). The one definition of the settings is the struct; this works from
//! its serde form, so a field added there is at once a key here, in Python and in the docs'
//! check ([`Settings::field_paths`]).
//!
//! Keys and types are checked when a key is set (an unknown key, a string for a number, five
//! numbers for six), naming the dotted path; the bounds are [`Settings::validate`]'s, checked
//! when a controller is built from the result.

use crate::controller::settings::Settings;

/// An overlay key that is not a field of [`Settings`], or a value of the wrong type.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field}: {message}")]
pub struct OverlayError {
    /// Dotted path of the key, e.g. `integral.gain` (the first bad one).
    pub field: String,
    /// What is wrong, in serde's words for an unknown key or variant (`unknown field `ki`,
    /// expected one of ...`).
    pub message: String,
}

/// A set of [`Settings`] keys with their values, applied over base settings by
/// [`apply`](Self::apply). Empty by default (the base unchanged).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SettingsOverlay {
    table: toml::Table,
}

impl SettingsOverlay {
    /// No key: [`apply`](Self::apply) returns the base.
    pub fn new() -> Self {
        SettingsOverlay::default()
    }

    /// The keys of `table` (nested tables for the groups, `integral = { gain = [...] }` or
    /// dotted keys in TOML), checked against the fields of [`Settings`].
    pub fn from_table(table: &toml::Table) -> Result<Self, OverlayError> {
        let mut overlay = SettingsOverlay::new();
        overlay.merge(table, "")?;
        Ok(overlay)
    }

    /// Sets one key by its dotted path (`"friction_margin"`, `"integral.gain"`): the value
    /// replaces the base's when applied. Integers are taken for numbers.
    pub fn set(
        &mut self,
        path: &str,
        value: impl Into<toml::Value>,
    ) -> Result<&mut Self, OverlayError> {
        let mut leaf = toml::Table::new();
        let mut parts = path.rsplit('.');
        let last = parts.next().unwrap_or(path);
        leaf.insert(last.to_owned(), value.into());
        for part in parts {
            let mut outer = toml::Table::new();
            outer.insert(part.to_owned(), toml::Value::Table(leaf));
            leaf = outer;
        }
        self.merge(&leaf, "")?;
        Ok(self)
    }

    /// The overlay with one more key, for keys a program writes (for input, use
    /// [`set`](Self::set)): `SettingsOverlay::new().with("slip.speed", 0.0)`.
    ///
    /// # Panics
    ///
    /// When `path` is not a field of [`Settings`] or `value` is not of its type: a mistake in
    /// the program, not in its input.
    pub fn with(mut self, path: &str, value: impl Into<toml::Value>) -> Self {
        if let Err(e) = self.set(path, value) {
            panic!("SettingsOverlay::with: {e}");
        }
        self
    }

    /// Whether no key is set.
    pub fn is_empty(&self) -> bool {
        self.table.is_empty()
    }

    /// The keys set, as a TOML table (the groups as nested tables).
    pub fn table(&self) -> &toml::Table {
        &self.table
    }

    /// `base` with every key of the overlay replaced. Not validated: the bounds are checked by
    /// [`Settings::validate`] (every controller's constructor calls it).
    pub fn apply(&self, base: &Settings) -> Settings {
        let mut merged = to_table(base);
        overlay_into(&mut merged, &self.table);
        // Every key was checked against the settings' form when it was set, and every
        // `Settings` has that form.
        deserialize(merged).unwrap_or_else(|e| unreachable!("a checked overlay: {e}"))
    }

    /// Merges `table` (at `prefix`) into the overlay, leaf by leaf, each checked against the
    /// default settings' form: the key exists, the type matches (numbers as floats), and the
    /// settings with it deserialize, so that an error names the very key.
    fn merge(&mut self, table: &toml::Table, prefix: &str) -> Result<(), OverlayError> {
        let shape = to_table(&Settings::default());
        for (key, value) in table {
            let path = join(prefix, key);
            let base = lookup(&shape, &path).ok_or_else(|| unknown(&shape, &path))?;
            match (base, value) {
                (toml::Value::Table(_), toml::Value::Table(inner)) => self.merge(inner, &path)?,
                (toml::Value::Table(_), _) => {
                    return Err(OverlayError {
                        field: path,
                        message: "expected a table (a group of settings)".into(),
                    })
                }
                (base, value) => {
                    let value = coerce(base, value).map_err(|message| OverlayError {
                        field: path.clone(),
                        message,
                    })?;
                    let mut candidate = self.table.clone();
                    insert(&mut candidate, &path, value);
                    let mut merged = shape.clone();
                    overlay_into(&mut merged, &candidate);
                    deserialize(merged).map_err(|message| OverlayError {
                        field: path.clone(),
                        message,
                    })?;
                    self.table = candidate;
                }
            }
        }
        Ok(())
    }
}

impl Settings {
    /// The dotted path of every leaf field (`kp_body`, `integral.gain`, `solver.max_iter`): what a `[controller_settings]` table, the Python `Settings` and the
    /// docs' table take; sorted by path.
    pub fn field_paths() -> Vec<String> {
        fn walk(table: &toml::Table, prefix: &str, out: &mut Vec<String>) {
            for (key, value) in table {
                let path = join(prefix, key);
                match value {
                    toml::Value::Table(inner) => walk(inner, &path, out),
                    _ => out.push(path),
                }
            }
        }
        let mut out = Vec::new();
        walk(&to_table(&Settings::default()), "", &mut out);
        out
    }

    /// The value of the field at a dotted path (see [`field_paths`](Self::field_paths)), as a
    /// TOML value (a group as a table); `None` for a path that is no field.
    pub fn field(&self, path: &str) -> Option<toml::Value> {
        lookup(&to_table(self), path).cloned()
    }
}

/// `settings` in serde form. Settings are plain numbers, booleans, strings, arrays and
/// groups, which TOML holds exactly (an f64 is kept as the f64, not as text).
fn to_table(settings: &Settings) -> toml::Table {
    match toml::Value::try_from(settings) {
        Ok(toml::Value::Table(t)) => t,
        other => unreachable!("Settings serialize as a table, not {other:?}"),
    }
}

fn deserialize(table: toml::Table) -> Result<Settings, String> {
    toml::Value::Table(table)
        .try_into::<Settings>()
        .map_err(|e| e.message().trim().to_owned())
}

fn join(prefix: &str, key: &str) -> String {
    if prefix.is_empty() {
        key.to_owned()
    } else {
        format!("{prefix}.{key}")
    }
}

fn lookup<'a>(table: &'a toml::Table, path: &str) -> Option<&'a toml::Value> {
    let mut parts = path.split('.');
    let mut value = table.get(parts.next()?)?;
    for part in parts {
        value = value.as_table()?.get(part)?;
    }
    Some(value)
}

/// serde's message for an unknown field, with the fields of the group that was looked in.
fn unknown(shape: &toml::Table, path: &str) -> OverlayError {
    let (group, key) = path.rsplit_once('.').unwrap_or(("", path));
    let fields = if group.is_empty() {
        Some(shape)
    } else {
        lookup(shape, group).and_then(toml::Value::as_table)
    };
    let message = match fields {
        Some(t) => {
            let names: Vec<String> = t.keys().map(|k| format!("`{k}`")).collect();
            format!(
                "unknown field `{key}`, expected one of {}",
                names.join(", ")
            )
        }
        None => format!("unknown field `{key}`"),
    };
    OverlayError {
        field: path.to_owned(),
        message,
    }
}

/// `value` in the type of `base`: an integer for a float, arrays element by element, of the
/// base's length.
fn coerce(base: &toml::Value, value: &toml::Value) -> Result<toml::Value, String> {
    use toml::Value as V;
    match (base, value) {
        (V::Float(_), V::Float(_)) => Ok(value.clone()),
        (V::Float(_), V::Integer(i)) => Ok(V::Float(*i as f64)),
        (V::Float(_), _) => Err(format!("expected a number, found {}", value.type_str())),
        (V::Integer(_), V::Integer(_)) => Ok(value.clone()),
        (V::Integer(_), _) => Err(format!("expected an integer, found {}", value.type_str())),
        (V::Boolean(_), V::Boolean(_)) | (V::String(_), V::String(_)) => Ok(value.clone()),
        (V::Array(b), V::Array(v)) => {
            if b.len() != v.len() {
                return Err(format!("expected {} values, found {}", b.len(), v.len()));
            }
            b.iter()
                .zip(v)
                .map(|(b, v)| coerce(b, v))
                .collect::<Result<Vec<_>, _>>()
                .map(V::Array)
        }
        _ => Err(format!(
            "expected {}, found {}",
            base.type_str(),
            value.type_str()
        )),
    }
}

fn insert(table: &mut toml::Table, path: &str, value: toml::Value) {
    match path.split_once('.') {
        None => {
            table.insert(path.to_owned(), value);
        }
        Some((head, rest)) => {
            let inner = table
                .entry(head.to_owned())
                .or_insert_with(|| toml::Value::Table(toml::Table::new()));
            if let toml::Value::Table(t) = inner {
                insert(t, rest, value);
            }
        }
    }
}

/// Every leaf of `overlay` replaces the one of `base` (groups merged key by key).
fn overlay_into(base: &mut toml::Table, overlay: &toml::Table) {
    for (key, value) in overlay {
        match (base.get_mut(key), value) {
            (Some(toml::Value::Table(b)), toml::Value::Table(o)) => overlay_into(b, o),
            _ => {
                base.insert(key.clone(), value.clone());
            }
        }
    }
}
