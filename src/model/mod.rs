//! The robot model: an immutable description of the quadruped, read from the same TOML file the
//! code generator derives the symbolic dynamics from (`models/*.toml`).
//!
//! The topology is fixed (a floating body and four 3-joint legs in the order of
//! [`Leg`](crate::Leg) and [`Joint`](crate::Joint)); everything else (offsets, axes, masses,
//! inertias, limits) comes from the file.

mod file;

use nalgebra::{Matrix3, Vector3};
use std::path::{Path, PathBuf};

pub use file::ModelError;

use crate::{Joint, Leg, JOINTS_PER_LEG, N_LEGS};

/// Mass properties of one rigid body, in its own frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Inertial {
    /// Mass (kg). May be zero for a massless link, whose inertia is then zero too.
    pub mass: f64,
    /// Centre of mass in the link frame (m).
    pub com: Vector3<f64>,
    /// Rotational inertia about the centre of mass, in the link frame (kg m^2).
    pub inertia: Matrix3<f64>,
}

/// The main body (the floating base).
#[derive(Debug, Clone, PartialEq)]
pub struct BodyModel {
    pub inertial: Inertial,
    /// Length, width, height of the body box (m); used for plots.
    pub size: Vector3<f64>,
}

/// One leg: three revolute joints (HAA, HFE, KFE) and a point foot.
#[derive(Debug, Clone, PartialEq)]
pub struct LegModel {
    /// Origin of each joint frame in its parent frame (HAA: in the body frame).
    pub origins: [Vector3<f64>; JOINTS_PER_LEG],
    /// Unit rotation axis of each joint, in its own frame.
    pub axes: [Vector3<f64>; JOINTS_PER_LEG],
    /// Foot point in the KFE (shank) frame.
    pub foot: Vector3<f64>,
    /// Links moved by HAA, HFE, KFE (hip, thigh, shank).
    pub links: [Inertial; JOINTS_PER_LEG],
    /// Joint position limits (lower, upper) in rad.
    pub position_limits: [[f64; 2]; JOINTS_PER_LEG],
    /// Symmetric joint torque limits (N m).
    pub torque_limits: [f64; JOINTS_PER_LEG],
}

/// The nominal standing pose the model file asks for.
#[derive(Debug, Clone, PartialEq)]
pub struct Nominal {
    /// Height of the body centre above the ground (m), body level, feet below the hips.
    pub base_height: f64,
    /// Sign of the knee angle (KFE) in the nominal stance, +1 or -1, the same for all legs.
    pub kfe_sign: f64,
}

/// Where a model came from: its path and the SHA-256 of the file's bytes, which the generated
/// code records so that a model and the code derived from it cannot be mixed up silently.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ModelSource {
    pub path: PathBuf,
    pub sha256: String,
}

/// An immutable quadruped model.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    pub name: String,
    /// Gravitational acceleration (m/s^2), acting along -z of the world.
    pub gravity: f64,
    /// Coulomb friction coefficient between feet and ground.
    pub friction_coefficient: f64,
    pub body: BodyModel,
    /// Legs in the order of [`Leg`].
    pub legs: [LegModel; N_LEGS],
    pub nominal: Nominal,
    pub source: ModelSource,
}

impl Model {
    /// Reads and validates a model file. Every error names the file and the offending field.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, ModelError> {
        file::load(path.as_ref())
    }

    /// Parses and validates model text; `path` is only used in error messages and as the source.
    pub fn from_toml_str(text: &str, path: impl AsRef<Path>) -> Result<Self, ModelError> {
        file::parse(text, path.as_ref())
    }

    /// The model of one leg.
    pub fn leg(&self, leg: Leg) -> &LegModel {
        &self.legs[leg.index()]
    }

    /// Total mass of the robot (kg).
    pub fn total_mass(&self) -> f64 {
        self.body.inertial.mass
            + self
                .legs
                .iter()
                .flat_map(|l| l.links.iter())
                .map(|l| l.mass)
                .sum::<f64>()
    }

    /// Position limits of one joint.
    pub fn position_limits(&self, leg: Leg, joint: Joint) -> [f64; 2] {
        self.leg(leg).position_limits[joint.index()]
    }
}
