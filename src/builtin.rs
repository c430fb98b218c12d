//! The robot compiled into the library: the model file the generated dynamics were derived
//! from (the paper's StarlETH-like quadruped, `models/starleth.toml`), so that a user gets a
//! working controller without a file on disk.

use crate::{GeneratedDynamics, Model};

/// The text of the built-in model file.
pub const MODEL_TEXT: &str = include_str!("../models/starleth.toml");
/// The path the generated code records for it (used in messages).
pub const MODEL_PATH: &str = quadbal_generated::starleth::MODEL_PATH;

/// The built-in model, validated (its nominal stance solved).
pub fn model() -> Model {
    // The text is compiled in and its validation is tested (below): failing here is
    // a build of this crate that should never have passed its tests.
    Model::from_toml_str(MODEL_TEXT, MODEL_PATH).expect("the built-in model file is valid")
}

/// The generated dynamics of the built-in model.
pub fn dynamics() -> GeneratedDynamics {
    GeneratedDynamics::new(model())
        .expect("the built-in model is the one the code was generated from")
}

#[cfg(test)]
mod tests {
    use crate::Dynamics;

    #[test]
    fn the_builtin_model_is_valid_and_is_the_generated_code_s() {
        let model = super::model();
        assert_eq!(model.name, "starleth");
        assert_eq!(
            model.source.sha256,
            quadbal_generated::starleth::MODEL_SHA256
        );
        assert_eq!(super::dynamics().model(), &model);
    }
}
