//! The model file format (TOML, `format_version = 2`) and its validation.
//!
//! Parsing is strict: unknown keys are errors (a typo must not silently fall back to a default)
//! and every error carries the dotted path of the field, e.g. `legs.LF.thigh.mass`.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Deserializer};
use sha2::{Digest, Sha256};

use crate::bounds;
use crate::{
    BodyModel, ImportSource, Inertial, LegModel, Model, ModelSource, Nominal, NominalError,
};
use crate::{JOINTS_PER_LEG, LEG_NAMES};

/// The only file format this runtime reads. Format 1 had one knee sign (`nominal.kfe_sign`) for
/// a stance with the feet below the hips; format 2 gives each leg its standing angles
/// (`nominal_angles`), a foot radius and velocity limits, and may record its URDF (`[source]`).
pub const FORMAT_VERSION: u32 = 2;

/// Why a model file was rejected.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    /// The file could not be read.
    #[error("{path}: cannot read model file: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// Not TOML, a missing or unknown key, or a value of the wrong type. Shown as the path,
    /// the field and the message, or the path and the message for an error of the whole file
    /// (`models/x.toml: TOML syntax error at line 2, column 5: invalid key`).
    #[error("{path}: {}", crate::toml_file::with_field(.field, .message))]
    Syntax {
        /// The file.
        path: PathBuf,
        /// Dotted path of the field; empty for the whole file.
        field: String,
        /// Why, with the line where TOML gives one.
        message: String,
    },
    /// Well-formed TOML whose values are not a valid robot.
    #[error("{path}: {}", crate::toml_file::with_field(.field, .message))]
    Invalid {
        /// The file.
        path: PathBuf,
        /// Dotted path of the field.
        field: String,
        /// Why.
        message: String,
    },
}

impl ModelError {
    /// The dotted path of the offending field (empty for I/O errors).
    pub fn field(&self) -> &str {
        match self {
            ModelError::Io { .. } => "",
            ModelError::Syntax { field, .. } | ModelError::Invalid { field, .. } => field,
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawModel {
    format_version: u32,
    name: String,
    gravity: f64,
    source: Option<RawSource>,
    contact: RawContact,
    nominal: RawNominal,
    body: RawBody,
    // Kept as raw tables so that leg names are checked before their contents.
    legs: BTreeMap<String, toml::Value>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawContact {
    friction_coefficient: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSource {
    urdf: String,
    urdf_sha256: String,
    srdf: Option<String>,
    srdf_sha256: Option<String>,
    importer: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawNominal {
    base_height: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBody {
    mass: f64,
    #[serde(deserialize_with = "exact")]
    size: [f64; 3],
    #[serde(deserialize_with = "exact")]
    com: [f64; 3],
    #[serde(deserialize_with = "exact2")]
    inertia: [[f64; 3]; 3],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawInertial {
    mass: f64,
    #[serde(deserialize_with = "exact")]
    com: [f64; 3],
    #[serde(deserialize_with = "exact2")]
    inertia: [[f64; 3]; 3],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLeg {
    #[serde(deserialize_with = "exact2")]
    origins: [[f64; 3]; JOINTS_PER_LEG],
    #[serde(deserialize_with = "exact2")]
    axes: [[f64; 3]; JOINTS_PER_LEG],
    #[serde(deserialize_with = "exact")]
    foot: [f64; 3],
    foot_radius: f64,
    #[serde(deserialize_with = "exact2")]
    position_limits: [[f64; 2]; JOINTS_PER_LEG],
    #[serde(deserialize_with = "exact")]
    velocity_limits: [f64; JOINTS_PER_LEG],
    #[serde(deserialize_with = "exact")]
    torque_limits: [f64; JOINTS_PER_LEG],
    #[serde(deserialize_with = "exact")]
    nominal_angles: [f64; JOINTS_PER_LEG],
    hip: RawInertial,
    thigh: RawInertial,
    shank: RawInertial,
}

/// A fixed-length array that, unlike serde's own, rejects extra elements.
fn exact<'de, D: Deserializer<'de>, const N: usize>(d: D) -> Result<[f64; N], D::Error> {
    to_array(Vec::<f64>::deserialize(d)?)
}

/// A matrix of fixed size, given as rows, rejecting rows or elements too many.
fn exact2<'de, D: Deserializer<'de>, const R: usize, const C: usize>(
    d: D,
) -> Result<[[f64; C]; R], D::Error> {
    let rows = Vec::<Vec<f64>>::deserialize(d)?;
    to_array(
        rows.into_iter()
            .map(to_array)
            .collect::<Result<Vec<_>, _>>()?,
    )
}

fn to_array<T, E: serde::de::Error, const N: usize>(v: Vec<T>) -> Result<[T; N], E> {
    let len = v.len();
    v.try_into()
        .map_err(|_| E::invalid_length(len, &format!("an array of {N} elements").as_str()))
}

pub(super) fn load(path: &Path) -> Result<Model, ModelError> {
    let text = std::fs::read_to_string(path).map_err(|source| ModelError::Io {
        path: path.to_owned(),
        source,
    })?;
    parse(&text, path)
}

pub(super) fn parse(text: &str, path: &Path) -> Result<Model, ModelError> {
    let raw: RawModel = crate::toml_file::deserialize(text).map_err(|e| ModelError::Syntax {
        path: path.to_owned(),
        field: e.field,
        message: e.message,
    })?;
    let sha256 = format!("{:x}", Sha256::digest(text.as_bytes()));
    Validator { path }.model(raw, sha256)
}

struct Validator<'a> {
    path: &'a Path,
}

impl Validator<'_> {
    fn fail(&self, field: impl Into<String>, message: impl Into<String>) -> ModelError {
        ModelError::Invalid {
            path: self.path.to_owned(),
            field: field.into(),
            message: message.into(),
        }
    }

    fn finite(&self, field: &str, values: &[f64]) -> Result<(), ModelError> {
        crate::toml_file::finite(values).map_err(|m| self.fail(field, m))
    }

    fn positive(&self, field: &str, x: f64) -> Result<f64, ModelError> {
        crate::toml_file::positive(x).map_err(|m| self.fail(field, m))
    }

    fn vector(&self, field: &str, v: [f64; 3]) -> Result<Vector3<f64>, ModelError> {
        self.finite(field, &v)?;
        if let Some(x) = v.iter().find(|x| x.abs() > bounds::MAX_LENGTH) {
            return Err(self.fail(
                field,
                format!(
                    "{x} m is longer than the longest length, {} m",
                    bounds::MAX_LENGTH
                ),
            ));
        }
        Ok(Vector3::from(v))
    }

    /// A leg offset: a [`vector`](Self::vector) also within
    /// [`bounds::MAX_OFFSET_BODY_DIAGONALS`] body diagonals.
    fn offset(&self, field: &str, v: [f64; 3], diagonal: f64) -> Result<Vector3<f64>, ModelError> {
        let v = self.vector(field, v)?;
        let max = bounds::MAX_OFFSET_BODY_DIAGONALS * diagonal;
        if v.norm() > max {
            return Err(self.fail(
                field,
                format!(
                    "|{:?}| = {} m is more than {} body diagonals ({max} m)",
                    v.as_slice(),
                    v.norm(),
                    bounds::MAX_OFFSET_BODY_DIAGONALS
                ),
            ));
        }
        Ok(v)
    }

    fn at_most(&self, field: &str, x: f64, max: f64, unit: &str) -> Result<f64, ModelError> {
        if x > max {
            let u = if unit.is_empty() {
                String::new()
            } else {
                format!(" {unit}")
            };
            return Err(self.fail(field, format!("{x}{u} is more than {max}{u}")));
        }
        Ok(x)
    }

    fn inertia(
        &self,
        field: &str,
        rows: [[f64; 3]; 3],
        massless: bool,
    ) -> Result<Matrix3<f64>, ModelError> {
        self.finite(field, rows.as_flattened())?;
        let m = Matrix3::from_fn(|r, c| rows[r][c]);
        let scale = m.abs().max().max(f64::MIN_POSITIVE);
        if (m - m.transpose()).abs().max() > 1e-12 * scale {
            return Err(self.fail(field, "inertia matrix is not symmetric"));
        }
        if massless {
            if m.abs().max() != 0.0 {
                return Err(self.fail(field, "a massless link must have zero inertia"));
            }
            return Ok(m);
        }
        let max_eig = m.symmetric_eigenvalues().max();
        if max_eig > bounds::MAX_INERTIA {
            return Err(self.fail(
                field,
                format!(
                    "largest principal moment {max_eig:e} kg m^2 is more than {:e} kg m^2",
                    bounds::MAX_INERTIA
                ),
            ));
        }
        let min_eig = m.symmetric_eigenvalues().min();
        if min_eig <= 0.0 {
            return Err(self.fail(
                field,
                format!(
                    "inertia matrix is not positive definite (smallest eigenvalue {min_eig:e})"
                ),
            ));
        }
        // A physical inertia satisfies the triangle inequality on its principal moments.
        let e = m.symmetric_eigenvalues();
        let (a, b, c) = (e[0], e[1], e[2]);
        let tol = 1e-9 * (a + b + c);
        if a > b + c + tol || b > a + c + tol || c > a + b + tol {
            return Err(self.fail(
                field,
                "principal moments violate the triangle inequality (no rigid body has this inertia)",
            ));
        }
        Ok(m)
    }

    fn inertial(
        &self,
        field: &str,
        raw: RawInertial,
        diagonal: f64,
    ) -> Result<Inertial, ModelError> {
        let mass_field = format!("{field}.mass");
        self.finite(&mass_field, &[raw.mass])?;
        if raw.mass < 0.0 {
            return Err(self.fail(
                mass_field,
                format!("must not be negative, got {}", raw.mass),
            ));
        }
        self.at_most(&mass_field, raw.mass, bounds::MAX_MASS, "kg")?;
        Ok(Inertial {
            mass: raw.mass,
            com: self.offset(&format!("{field}.com"), raw.com, diagonal)?,
            inertia: self.inertia(&format!("{field}.inertia"), raw.inertia, raw.mass == 0.0)?,
        })
    }

    fn leg(&self, name: &str, raw: RawLeg, diagonal: f64) -> Result<LegModel, ModelError> {
        let f = |k: &str| format!("legs.{name}.{k}");
        let mut origins = [Vector3::zeros(); JOINTS_PER_LEG];
        let mut axes = [Vector3::zeros(); JOINTS_PER_LEG];
        for j in 0..JOINTS_PER_LEG {
            origins[j] = self.offset(&f("origins"), raw.origins[j], diagonal)?;
            let axis = self.vector(&f("axes"), raw.axes[j])?;
            if (axis.norm() - 1.0).abs() > 1e-9 {
                return Err(self.fail(
                    f("axes"),
                    format!(
                        "axis {j} must be a unit vector, its norm is {}",
                        axis.norm()
                    ),
                ));
            }
            axes[j] = axis;
        }
        for (j, [lo, hi]) in raw.position_limits.iter().enumerate() {
            self.finite(&f("position_limits"), &[*lo, *hi])?;
            if lo >= hi {
                return Err(self.fail(
                    f("position_limits"),
                    format!("joint {j}: lower limit {lo} is not below upper limit {hi}"),
                ));
            }
            if lo.abs().max(hi.abs()) > bounds::MAX_JOINT_ANGLE {
                return Err(self.fail(
                    f("position_limits"),
                    format!(
                        "joint {j}: limits [{lo}, {hi}] rad go beyond one turn (|limit| <= {} rad)",
                        bounds::MAX_JOINT_ANGLE
                    ),
                ));
            }
        }
        for v in raw.velocity_limits {
            self.positive(&f("velocity_limits"), v)?;
            self.at_most(
                &f("velocity_limits"),
                v,
                bounds::MAX_JOINT_VELOCITY,
                "rad/s",
            )?;
        }
        for t in raw.torque_limits {
            self.positive(&f("torque_limits"), t)?;
            self.at_most(&f("torque_limits"), t, bounds::MAX_TORQUE, "N m")?;
        }
        self.finite(&f("nominal_angles"), &raw.nominal_angles)?;
        for (j, (angle, [lo, hi])) in raw
            .nominal_angles
            .iter()
            .zip(raw.position_limits)
            .enumerate()
        {
            if !(lo..=hi).contains(angle) {
                return Err(self.fail(
                    f("nominal_angles"),
                    format!("joint {j}: {angle} rad is outside its position limits [{lo}, {hi}]"),
                ));
            }
        }
        let foot = self.offset(&f("foot"), raw.foot, diagonal)?;
        self.finite(&f("foot_radius"), &[raw.foot_radius])?;
        if raw.foot_radius < 0.0 {
            return Err(self.fail(
                f("foot_radius"),
                format!("must not be negative, got {}", raw.foot_radius),
            ));
        }
        self.at_most(
            &f("foot_radius"),
            raw.foot_radius,
            foot.norm(),
            "m (the distance from the knee to the foot centre)",
        )?;
        Ok(LegModel {
            origins,
            axes,
            foot,
            foot_radius: raw.foot_radius,
            links: [
                self.inertial(&f("hip"), raw.hip, diagonal)?,
                self.inertial(&f("thigh"), raw.thigh, diagonal)?,
                self.inertial(&f("shank"), raw.shank, diagonal)?,
            ],
            position_limits: raw.position_limits,
            velocity_limits: raw.velocity_limits,
            torque_limits: raw.torque_limits,
            nominal_angles: raw.nominal_angles,
        })
    }

    fn sha256(&self, field: &str, hex: String) -> Result<String, ModelError> {
        if hex.len() != 64
            || !hex
                .bytes()
                .all(|b| b.is_ascii_digit() || (b'a'..=b'f').contains(&b))
        {
            return Err(self.fail(field, "must be 64 lowercase hexadecimal digits (a SHA-256)"));
        }
        Ok(hex)
    }

    fn source(&self, raw: RawSource) -> Result<ImportSource, ModelError> {
        let srdf = match (raw.srdf, raw.srdf_sha256) {
            (Some(srdf), Some(hash)) => Some((srdf, self.sha256("source.srdf_sha256", hash)?)),
            (None, None) => None,
            (Some(_), None) => {
                return Err(self.fail("source.srdf_sha256", "missing (an srdf needs its hash)"))
            }
            (None, Some(_)) => {
                return Err(self.fail("source.srdf", "missing (a hash without its srdf)"))
            }
        };
        Ok(ImportSource {
            urdf: raw.urdf,
            urdf_sha256: self.sha256("source.urdf_sha256", raw.urdf_sha256)?,
            srdf,
            importer: raw.importer,
        })
    }

    fn model(&self, raw: RawModel, sha256: String) -> Result<Model, ModelError> {
        if raw.format_version != FORMAT_VERSION {
            return Err(self.fail(
                "format_version",
                format!(
                    "this runtime reads format {FORMAT_VERSION}, the file has {}",
                    raw.format_version
                ),
            ));
        }
        if raw.name.trim().is_empty() {
            return Err(self.fail("name", "must not be empty"));
        }
        // The name is the robot's module and feature in the generated crate, and its name on
        // the command line.
        let mut chars = raw.name.chars();
        let valid = chars.next().is_some_and(|c| c.is_ascii_lowercase())
            && chars.all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_');
        if !valid {
            return Err(self.fail(
                "name",
                format!(
                    "`{}` must be lowercase letters, digits and `_`, starting with a letter (it names the robot's generated module)",
                    raw.name
                ),
            ));
        }
        let gravity = self.positive("gravity", raw.gravity)?;
        self.at_most("gravity", gravity, bounds::MAX_GRAVITY, "m/s^2")?;
        let mu = self.positive(
            "contact.friction_coefficient",
            raw.contact.friction_coefficient,
        )?;
        self.at_most(
            "contact.friction_coefficient",
            mu,
            bounds::MAX_FRICTION_COEFFICIENT,
            "",
        )?;
        let base_height = self.positive("nominal.base_height", raw.nominal.base_height)?;
        self.at_most("nominal.base_height", base_height, bounds::MAX_LENGTH, "m")?;
        let imported_from = raw.source.map(|s| self.source(s)).transpose()?;
        let body_mass = self.positive("body.mass", raw.body.mass)?;
        let (m_lo, m_hi) = bounds::BODY_MASS;
        if !(m_lo..=m_hi).contains(&body_mass) {
            return Err(self.fail(
                "body.mass",
                format!("{body_mass} kg is outside [{m_lo}, {m_hi}] kg"),
            ));
        }
        for s in raw.body.size {
            self.positive("body.size", s)?;
            if !(bounds::MIN_BODY_SIZE..=bounds::MAX_LENGTH).contains(&s) {
                return Err(self.fail(
                    "body.size",
                    format!(
                        "{s} m is outside [{}, {}] m",
                        bounds::MIN_BODY_SIZE,
                        bounds::MAX_LENGTH
                    ),
                ));
            }
        }
        let diagonal = Vector3::from(raw.body.size).norm();
        let body = BodyModel {
            inertial: Inertial {
                mass: body_mass,
                com: self.offset("body.com", raw.body.com, diagonal)?,
                inertia: self.inertia("body.inertia", raw.body.inertia, false)?,
            },
            size: Vector3::from(raw.body.size),
        };

        let expected = LEG_NAMES;
        if let Some(unknown) = raw.legs.keys().find(|k| !expected.contains(&k.as_str())) {
            return Err(self.fail(
                format!("legs.{unknown}"),
                format!(
                    "unknown leg (a model has exactly the legs {})",
                    expected.join(", ")
                ),
            ));
        }
        let mut raw_legs = raw.legs;
        let mut legs = Vec::with_capacity(LEG_NAMES.len());
        for name in LEG_NAMES {
            let table = raw_legs.remove(name).ok_or_else(|| {
                self.fail(
                    format!("legs.{name}"),
                    format!(
                        "missing (a model has exactly the legs {})",
                        expected.join(", ")
                    ),
                )
            })?;
            let raw_leg: RawLeg = serde_path_to_error::deserialize(table).map_err(|e| {
                let inner = e.path().to_string();
                ModelError::Syntax {
                    path: self.path.to_owned(),
                    field: if inner == "." {
                        format!("legs.{name}")
                    } else {
                        format!("legs.{name}.{inner}")
                    },
                    message: e.into_inner().message().to_owned(),
                }
            })?;
            legs.push(self.leg(name, raw_leg, diagonal)?);
        }
        let legs: [LegModel; 4] = legs.try_into().unwrap_or_else(|_| unreachable!());
        let joint_angles = crate::nominal::solve(&legs, base_height).map_err(|e| {
            let field = match &e {
                NominalError::Unreachable { .. } => "nominal.base_height".to_owned(),
                NominalError::FarFromNominal { leg, .. } => format!("legs.{leg}.nominal_angles"),
                NominalError::OutOfLimits { leg, .. } => format!("legs.{leg}.position_limits"),
            };
            self.fail(field, format!("nominal stance: {e}"))
        })?;

        Ok(Model {
            name: raw.name,
            gravity,
            friction_coefficient: mu,
            body,
            legs,
            nominal: Nominal {
                base_height,
                joint_angles,
            },
            imported_from,
            source: ModelSource {
                path: self.path.to_owned(),
                sha256,
            },
        })
    }
}
