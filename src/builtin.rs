//! The robots compiled into the library: each robot of the generated crate carries the model file
//! its code was derived from, so a user gets a working controller for any of them by name, without
//! a file on disk. [`model`] and [`dynamics`] are the paper's StarlETH-like quadruped
//! (`models/starleth.toml`), the default everywhere.

use crate::{GeneratedDynamics, Model};

/// The text of the paper robot's model file.
pub const MODEL_TEXT: &str = include_str!("../models/starleth.toml");
/// The path the generated code records for it (used in messages).
pub const MODEL_PATH: &str = quadbal_generated::starleth::MODEL_PATH;
/// The name of the default robot, the paper's.
pub const DEFAULT_ROBOT: &str = "starleth";

/// A robot name that this build has no code for.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "unknown robot `{name}` (this build has: {}){}",
    .available.join(", "),
    .remedy.as_deref().map(|r| format!("; {r}")).unwrap_or_default()
)]
pub struct UnknownRobot {
    /// The name asked for.
    pub name: String,
    /// The robots of this build, by name.
    pub available: Vec<&'static str>,
    /// What to do, when the repository has the robot this build lacks (its crate in
    /// `generated/robots/`: rebuild; its model file in `models/`: `make codegen`, then
    /// rebuild), or its feature is off (`crate::rebuild`).
    pub remedy: Option<String>,
}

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

/// The names of the robots compiled into this build (the generated crate's features), sorted.
pub fn robot_names() -> Vec<&'static str> {
    // Through the tables of `ROBOTS` rather than the `Robot` enum, as everywhere in the library:
    // their type does not change when a robot is added, so neither does the library's code.
    quadbal_generated::ROBOTS.iter().map(|r| r.name).collect()
}

/// The model of the robot `name`, from the copy of its file the generated code carries.
pub fn robot_model(name: &str) -> Result<Model, UnknownRobot> {
    let robot = quadbal_generated::ROBOTS
        .iter()
        .find(|r| r.name == name)
        .ok_or_else(|| UnknownRobot {
            name: name.to_owned(),
            available: robot_names(),
            remedy: crate::rebuild::for_robot_name(name),
        })?;
    // Validated when it was generated, and in this crate's tests for every robot.
    Ok(Model::from_toml_str(robot.model_text, robot.model_path)
        .expect("a generated robot's model file is valid"))
}

/// The generated dynamics of the robot `name`.
pub fn robot(name: &str) -> Result<GeneratedDynamics, UnknownRobot> {
    let model = robot_model(name)?;
    Ok(GeneratedDynamics::new(model)
        .expect("a robot's model text is the file its code was generated from"))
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

    #[test]
    fn every_robot_of_the_build_loads_by_name_and_an_unknown_one_lists_them() {
        let names = super::robot_names();
        assert!(names.contains(&"starleth"), "{names:?}");
        for name in &names {
            let dynamics = super::robot(name).unwrap();
            assert_eq!(dynamics.model().name, *name);
            assert_eq!(dynamics.robot().name(), *name);
        }
        let e = super::robot("spot").unwrap_err();
        assert_eq!(e.available, names);
        assert!(e
            .to_string()
            .starts_with("unknown robot `spot` (this build has: "));
    }

    #[test]
    fn the_paper_robot_by_name_is_the_builtin_model() {
        assert_eq!(super::robot_model("starleth").unwrap(), super::model());
    }
}
