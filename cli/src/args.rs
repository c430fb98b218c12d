//! Parsing of the command-line arguments: numbers, with errors that say which flag and item,
//! and the plant and controller names, whose possible values `--help` lists.

use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
use quadbal::dynamics::VectorQ;
use quadbal::scenario::{ControllerKind, PlantKind};
use quadbal::NQ;

/// The values of `--controller`, each with what it is.
const CONTROLLERS: [(&str, &str); 2] = [
    (
        "qp",
        "the QP controller (contact forces on Clarabel, eq. 37)",
    ),
    (
        "pseudo-inverse",
        "the paper's pseudo-inverse baseline (eq. 20-21)",
    ),
];

/// The values of `--plant`, each with what it is.
const PLANTS: [(&str, &str); 2] = [
    (
        "rigid",
        "stance feet pinned to the ground (the paper's plant)",
    ),
    (
        "compliant",
        "full dynamics on a compliant ground where feet slip and lift off",
    ),
];

fn possible_values(values: &[(&'static str, &'static str)]) -> PossibleValuesParser {
    PossibleValuesParser::new(
        values
            .iter()
            .map(|&(name, help)| PossibleValue::new(name).help(help)),
    )
}

/// `--model` or `--robot` (clap makes them exclusive): the file given, the robot of this build
/// named, or the paper's robot without either (so the command works outside the repository).
pub fn model(
    path: Option<&std::path::Path>,
    robot: Option<&str>,
) -> Result<quadbal::Model, quadbal::ModelError> {
    match (path, robot) {
        (Some(path), _) => quadbal::Model::from_file(path),
        (None, Some(name)) => Ok(quadbal::builtin::robot_model(name)
            .expect("clap admits only the names of builtin::robot_names")),
        (None, None) => Ok(quadbal::builtin::model()),
    }
}

/// `--robot`: one of the robots compiled into this build ([`quadbal::builtin::robot_names`]),
/// which `--help` and the error for any other name list; the error also says what to do when
/// the repository has the robot this build lacks (rebuild after `make codegen`).
pub fn robot_parser() -> RobotParser {
    RobotParser { all: false }
}

/// `--robot` of `sweep`: a robot of this build, or `all` for every one of them.
pub fn robot_or_all_parser() -> RobotParser {
    RobotParser { all: true }
}

/// The parser of `--robot` ([`robot_parser`], [`robot_or_all_parser`]): clap's check of the
/// possible values, with a tip from [`quadbal::builtin::UnknownRobot`]'s remedy.
#[derive(Debug, Clone, Copy)]
pub struct RobotParser {
    all: bool,
}

impl RobotParser {
    fn names(self) -> Vec<&'static str> {
        let mut names = quadbal::builtin::robot_names();
        if self.all {
            names.push("all");
        }
        names
    }
}

impl TypedValueParser for RobotParser {
    type Value = String;

    fn parse_ref(
        &self,
        cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &std::ffi::OsStr,
    ) -> Result<String, clap::Error> {
        let parsed = PossibleValuesParser::new(self.names()).parse_ref(cmd, arg, value);
        parsed.map_err(|mut e| {
            let remedy = value
                .to_str()
                .and_then(|name| quadbal::builtin::robot_model(name).err())
                .and_then(|unknown| unknown.remedy);
            if let Some(remedy) = remedy {
                use clap::error::{ContextKind, ContextValue};
                e.insert(
                    ContextKind::Suggested,
                    ContextValue::StyledStrs(vec![remedy.into()]),
                );
            }
            e
        })
    }

    fn possible_values(&self) -> Option<Box<dyn Iterator<Item = PossibleValue> + '_>> {
        Some(Box::new(self.names().into_iter().map(PossibleValue::new)))
    }
}

/// `--controller`: one of `CONTROLLERS` (listed by `--help`), as a [`ControllerKind`].
pub fn controller_parser() -> impl TypedValueParser<Value = ControllerKind> {
    possible_values(&CONTROLLERS).map(|name| {
        name.parse::<ControllerKind>()
            .expect("every listed controller parses (tested)")
    })
}

/// `--plant`: one of `PLANTS` (listed by `--help`), as a [`PlantKind`].
pub fn plant_parser() -> impl TypedValueParser<Value = PlantKind> {
    possible_values(&PLANTS).map(|name| {
        name.parse::<PlantKind>()
            .expect("every listed plant parses (tested)")
    })
}

/// A command-line value that could not be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("--{flag}: {message}")]
pub struct ArgError {
    pub flag: &'static str,
    pub message: String,
}

/// Parses exactly `n` comma-separated finite numbers.
pub fn numbers(flag: &'static str, text: &str, n: usize) -> Result<Vec<f64>, ArgError> {
    let err = |message: String| ArgError { flag, message };
    let items: Vec<&str> = text.split(',').map(str::trim).collect();
    if items.len() != n {
        return Err(err(format!(
            "expected {n} comma-separated numbers, got {}",
            items.len()
        )));
    }
    items
        .iter()
        .enumerate()
        .map(|(i, s)| match s.parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(x),
            Ok(_) => Err(err(format!("item {} (`{s}`) is not finite", i + 1))),
            Err(_) => Err(err(format!("item {} (`{s}`) is not a number", i + 1))),
        })
        .collect()
}

/// Parses a configuration (or a reference configuration) of `NQ` numbers, each within its
/// physical bound ([`quadbal::bounds::check_configuration`]).
pub fn configuration(flag: &'static str, text: &str) -> Result<VectorQ, ArgError> {
    let q = numbers(flag, text, NQ)?;
    quadbal::bounds::check_configuration(&q).map_err(|message| ArgError { flag, message })?;
    Ok(VectorQ::from_column_slice(&q))
}

/// Parses a velocity (or a reference velocity) of `NQ` numbers, each within its physical
/// bound ([`quadbal::bounds::check_velocity`]).
pub fn velocity(flag: &'static str, text: &str) -> Result<VectorQ, ArgError> {
    let v = numbers(flag, text, NQ)?;
    quadbal::bounds::check_velocity(&v).map_err(|message| ArgError { flag, message })?;
    Ok(VectorQ::from_column_slice(&v))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_listed_plants_and_controllers_are_the_kinds() {
        for (name, _) in CONTROLLERS {
            assert_eq!(name.parse::<ControllerKind>().unwrap().name(), name);
        }
        for (name, _) in PLANTS {
            assert_eq!(name.parse::<PlantKind>().unwrap().name(), name);
        }
        // Every kind is listed (a new variant must be added to the list).
        for c in [ControllerKind::Qp, ControllerKind::PseudoInverse] {
            match c {
                ControllerKind::Qp | ControllerKind::PseudoInverse => {
                    assert!(CONTROLLERS.iter().any(|(n, _)| *n == c.name()))
                }
            }
        }
        for p in [PlantKind::Rigid, PlantKind::Compliant] {
            match p {
                PlantKind::Rigid | PlantKind::Compliant => {
                    assert!(PLANTS.iter().any(|(n, _)| *n == p.name()))
                }
            }
        }
    }

    #[test]
    fn counts_and_items_are_checked() {
        assert!(numbers("q", "1,2,3", 3).is_ok());
        let e = numbers("q", "1,2", 3).unwrap_err();
        assert_eq!(
            e.to_string(),
            "--q: expected 3 comma-separated numbers, got 2"
        );
        let e = numbers("v", "1,x,3", 3).unwrap_err();
        assert_eq!(e.to_string(), "--v: item 2 (`x`) is not a number");
        let e = numbers("v", "1,inf,3", 3).unwrap_err();
        assert_eq!(e.to_string(), "--v: item 2 (`inf`) is not finite");
        let mut v = vec!["0"; NQ];
        v[2] = "1e155";
        let e = velocity("v", &v.join(",")).unwrap_err();
        assert!(e.to_string().starts_with("--v: item 3 (1e155)"), "{e}");
        assert!(e.to_string().contains("100 m/s"), "{e}");
        let mut q = vec!["0"; NQ];
        q[0] = "1e154";
        let e = configuration("q-ref", &q.join(",")).unwrap_err();
        assert!(e.to_string().starts_with("--q-ref: item 1"), "{e}");
    }
}
