//! The quadbal robot model: an immutable description of the quadruped, read from the TOML file
//! (`models/*.toml`) that both the code generator and the runtime use.
//!
//! This crate is the one place where a model file is read and validated. The runtime
//! (`quadbal`) re-exports it; the code generator gets the validated model from it as JSON
//! ([`json`]), so every rule and every error message exists once.
//!
//! The topology is fixed (a floating body and four 3-joint legs in the order [`LEG_NAMES`],
//! joints [`JOINT_NAMES`]); everything else (offsets, axes, masses, inertias, limits) comes from
//! the file.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod bounds;
mod file;
pub mod json;
mod nominal;
pub mod toml_file;
mod topology;

use nalgebra::{Matrix3, Vector3};
use std::path::{Path, PathBuf};

pub use file::{ModelError, FORMAT_VERSION};
pub use nominal::{NominalError, IK_TOLERANCE, MAX_NOMINAL_CORRECTION};
pub use topology::{ContactSet, Joint, Leg, UnknownLeg};

/// Number of legs.
pub const N_LEGS: usize = 4;
/// Joints per leg (HAA, HFE, KFE).
pub const JOINTS_PER_LEG: usize = 3;
/// Leg names in coordinate order: left front, right front, left hind, right hind.
pub const LEG_NAMES: [&str; N_LEGS] = ["LF", "RF", "LH", "RH"];
/// Joint names of a leg, from the body outwards.
pub const JOINT_NAMES: [&str; JOINTS_PER_LEG] = ["HAA", "HFE", "KFE"];
/// Names of the links the joints HAA, HFE, KFE move, as in the model file.
pub const LINK_NAMES: [&str; JOINTS_PER_LEG] = ["hip", "thigh", "shank"];
/// Coordinates of the floating body: x, y, z, yaw, pitch, roll.
pub const N_BASE: usize = 6;
/// Configuration size: the body's 6 coordinates and the 12 joint angles.
pub const NQ: usize = N_BASE + N_LEGS * JOINTS_PER_LEG;
/// Velocity size: v = dq/dt has one entry per coordinate.
pub const NV: usize = NQ;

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
    /// Mass properties, in the body frame.
    pub inertial: Inertial,
    /// Length, width, height of the body box (m); used for plots.
    pub size: Vector3<f64>,
}

/// One leg: three revolute joints (HAA, HFE, KFE) and a foot, a sphere fixed on the shank.
#[derive(Debug, Clone, PartialEq)]
pub struct LegModel {
    /// Origin of each joint frame in its parent frame (HAA: in the body frame).
    pub origins: [Vector3<f64>; JOINTS_PER_LEG],
    /// Unit rotation axis of each joint, in its own frame.
    pub axes: [Vector3<f64>; JOINTS_PER_LEG],
    /// Centre of the foot's contact sphere in the KFE (shank) frame: the point whose position
    /// and Jacobian the dynamics give.
    pub foot: Vector3<f64>,
    /// Radius of the foot's contact sphere (m), 0 for a point foot: the ground contact is this
    /// far below [`foot`](Self::foot) along the world's z.
    pub foot_radius: f64,
    /// Links moved by HAA, HFE, KFE (hip, thigh, shank).
    pub links: [Inertial; JOINTS_PER_LEG],
    /// Joint position limits (lower, upper) in rad.
    pub position_limits: [[f64; 2]; JOINTS_PER_LEG],
    /// Symmetric joint velocity limits (rad/s).
    pub velocity_limits: [f64; JOINTS_PER_LEG],
    /// Symmetric joint torque limits (N m).
    pub torque_limits: [f64; JOINTS_PER_LEG],
    /// The standing pose's joint angles as the file gives them (rad); the stance actually used,
    /// [`Nominal::joint_angles`], is these moved (by at most [`MAX_NOMINAL_CORRECTION`]) to put
    /// the foot on the ground.
    pub nominal_angles: [f64; JOINTS_PER_LEG],
}

/// The nominal standing pose the model file asks for, and its solution.
#[derive(Debug, Clone, PartialEq)]
pub struct Nominal {
    /// Height of the body frame's origin above the ground (m), body level.
    pub base_height: f64,
    /// The joint angles (rad) that put each foot's contact point on the ground where the leg's
    /// [`LegModel::nominal_angles`] put it horizontally; legs in the order of [`LEG_NAMES`],
    /// joints HAA, HFE, KFE. Solved when the file was validated, foot error at most
    /// [`IK_TOLERANCE`].
    pub joint_angles: [[f64; JOINTS_PER_LEG]; N_LEGS],
}

/// Where an imported model came from (the file's optional `[source]` table, written by the
/// URDF importer): descriptions of the files and the SHA-256 of their bytes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ImportSource {
    /// The URDF the model was imported from, as the importer recorded it.
    pub urdf: String,
    /// SHA-256 of the URDF's bytes (lowercase hex).
    pub urdf_sha256: String,
    /// The SRDF the standing pose came from, and the SHA-256 of its bytes, if any.
    pub srdf: Option<(String, String)>,
    /// The importer and the options it ran with.
    pub importer: String,
}

/// Where a model came from: its path and the SHA-256 of the file's bytes, which the generated
/// code records so that a model and the code derived from it cannot be mixed up silently.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ModelSource {
    /// The path the model was read from (or named after, for text).
    pub path: PathBuf,
    /// SHA-256 of the file's bytes, lowercase hex.
    pub sha256: String,
}

/// An immutable quadruped model.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    /// The robot's name.
    pub name: String,
    /// Gravitational acceleration (m/s^2), acting along -z of the world.
    pub gravity: f64,
    /// Coulomb friction coefficient between feet and ground.
    pub friction_coefficient: f64,
    /// The floating base.
    pub body: BodyModel,
    /// Legs in the order of [`LEG_NAMES`].
    pub legs: [LegModel; N_LEGS],
    /// The nominal standing pose.
    pub nominal: Nominal,
    /// The URDF the model was imported from, if it was.
    pub imported_from: Option<ImportSource>,
    /// The file the model came from.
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

    /// The nominal standing configuration q: body at (0, 0, base_height), level, the legs at
    /// [`Nominal::joint_angles`].
    pub fn nominal_configuration(&self) -> nalgebra::SVector<f64, NQ> {
        let mut q = nalgebra::SVector::<f64, NQ>::zeros();
        q[2] = self.nominal.base_height;
        for (i, angles) in self.nominal.joint_angles.iter().enumerate() {
            for (j, a) in angles.iter().enumerate() {
                q[N_BASE + JOINTS_PER_LEG * i + j] = *a;
            }
        }
        q
    }

    /// Each foot point (the centre of its sphere) in the body frame in the nominal stance (m),
    /// legs in the order of [`LEG_NAMES`]; the contact points are a radius lower.
    pub fn nominal_foot_positions(&self) -> [Vector3<f64>; N_LEGS] {
        std::array::from_fn(|i| nominal::leg_chain(&self.legs[i], &self.nominal.joint_angles[i]).0)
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
}
