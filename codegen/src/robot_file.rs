//! One robot's model file as the emitter takes it: validated by the model crate, with its hash
//! and text, which `render` copies into the robot's crate and `index` checks the crate against.

use std::path::Path;

use quadbal_model::Model;

/// One robot: its model file, validated (what `render` copies into the robot's crate and
/// `index` checks the crate against).
#[derive(Debug, Clone, PartialEq)]
pub struct IndexedRobot {
    /// The model's name: the robot's crate (`quadbal-generated-<name>`), module and feature.
    pub name: String,
    /// The model file's path as given (recorded in the banner and in `Robot`'s docs).
    pub model_path: String,
    /// SHA-256 of the model file's bytes.
    pub sha256: String,
    /// The model file's text, copied into the robot's crate.
    pub text: String,
}

impl IndexedRobot {
    /// Reads `path` with the model validator.
    pub fn from_model_file(path: &Path) -> Result<Self, quadbal_model::ModelError> {
        let text =
            std::fs::read_to_string(path).map_err(|source| quadbal_model::ModelError::Io {
                path: path.to_owned(),
                source,
            })?;
        let model = Model::from_toml_str(&text, path)?;
        Ok(IndexedRobot {
            name: model.name,
            model_path: path.display().to_string(),
            sha256: model.source.sha256,
            text,
        })
    }
}
