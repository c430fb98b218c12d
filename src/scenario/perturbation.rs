//! A plant that differs from the controller's model, and sensors that are not exact: the
//! scenario file's `[perturbation]` and `[sensors]` tables.
//!
//! The controller always runs on the robot's nominal model (what a user knows of the robot);
//! the plant is built on [`Perturbation::apply`] of it, with the numeric dynamics
//! ([`NumericDynamics`](crate::NumericDynamics)), because the generated code is bound to the
//! unmodified model. Without a perturbation the plant is exactly the unperturbed one (the same
//! generated dynamics), so such a run is bit-identical to one without the tables.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::bounds;
use crate::sim::NoiseLevels;
use crate::Model;

/// How the plant differs from the controller's model. The default changes nothing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Perturbation {
    /// Factor on the body's mass and rotational inertia (1: the model's).
    pub body_mass_scale: f64,
    /// A point mass carried by the body (kg; 0: none).
    pub payload_mass: f64,
    /// Where the payload sits (m, body frame, from the body frame's origin).
    pub payload_position: [f64; 3],
    /// The body's centre of mass moved by this (m, body frame), its inertia about it kept: the
    /// model's COM is wrong by this much.
    pub com_offset: [f64; 3],
    /// Factor on every leg link's mass and rotational inertia (1: the model's).
    pub link_mass_scale: f64,
    /// Factor on the friction coefficient of the plant's ground (the compliant ground's, after
    /// `[ground]`; the rigid plant's slip limit, the model's mu): 0.9 is a ground 10 % more
    /// slippery than the controller assumes.
    pub ground_friction_scale: f64,
}

impl Default for Perturbation {
    fn default() -> Self {
        Perturbation {
            body_mass_scale: 1.0,
            payload_mass: 0.0,
            payload_position: [0.0; 3],
            com_offset: [0.0; 3],
            link_mass_scale: 1.0,
            ground_friction_scale: 1.0,
        }
    }
}

impl Perturbation {
    /// Whether the plant's model is the controller's (only the ground's friction may differ,
    /// which needs no other dynamics).
    pub fn changes_dynamics(&self) -> bool {
        let d = Perturbation::default();
        self.body_mass_scale != d.body_mass_scale
            || self.payload_mass != d.payload_mass
            || self.com_offset != d.com_offset
            || self.link_mass_scale != d.link_mass_scale
    }

    /// Whether anything differs from the model.
    pub fn is_none(&self) -> bool {
        *self == Perturbation::default()
    }

    /// The plant's model: `model` with the body's and links' masses scaled, the COM moved and
    /// the payload merged into the body (its mass, the combined COM, and the inertia about it
    /// by the parallel-axis theorem), the friction coefficient scaled.
    pub fn apply(&self, model: &Model) -> Model {
        let mut m = model.clone();
        let body = &mut m.body.inertial;
        body.mass *= self.body_mass_scale;
        body.inertia *= self.body_mass_scale;
        body.com += Vector3::from(self.com_offset);
        let payload = Vector3::from(self.payload_position);
        if self.payload_mass > 0.0 {
            let (m0, c0) = (body.mass, body.com);
            let mp = self.payload_mass;
            let total = m0 + mp;
            let c = (c0 * m0 + payload * mp) / total;
            body.inertia += parallel_axis(m0, &(c0 - c)) + parallel_axis(mp, &(payload - c));
            body.mass = total;
            body.com = c;
        }
        for leg in &mut m.legs {
            for link in &mut leg.links {
                link.mass *= self.link_mass_scale;
                link.inertia *= self.link_mass_scale;
            }
        }
        m.friction_coefficient *= self.ground_friction_scale;
        m
    }
}

/// The inertia of a point mass `mass` at `d` from a point, about that point: m (|d|^2 E - d d^T).
fn parallel_axis(mass: f64, d: &Vector3<f64>) -> Matrix3<f64> {
    (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * mass
}

/// What the controller measures and how late its torques act. The default is exact and
/// immediate.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Sensors {
    /// Seed of the noise generator ([`NoiseRng`](crate::sim::NoiseRng)): the same seed, the
    /// same noise.
    pub seed: u64,
    /// Standard deviations of the noise on each measured quantity.
    pub noise: NoiseLevels,
    /// Control ticks between a command and the torques reaching the joints.
    pub delay_ticks: usize,
}

impl Sensors {
    /// Whether the controller sees the plant's exact state and its torques act at once.
    pub fn is_exact(&self) -> bool {
        self.noise.is_zero() && self.delay_ticks == 0
    }
}

/// The `[perturbation]` table as written.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawPerturbation {
    body_mass_scale: Option<f64>,
    payload_mass: Option<f64>,
    payload_position: Option<[f64; 3]>,
    com_offset: Option<[f64; 3]>,
    link_mass_scale: Option<f64>,
    ground_friction_scale: Option<f64>,
}

/// The `[sensors]` table as written.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawSensors {
    seed: Option<u64>,
    base_position: Option<f64>,
    base_orientation: Option<f64>,
    base_linear_velocity: Option<f64>,
    base_angular_velocity: Option<f64>,
    joint_position: Option<f64>,
    joint_velocity: Option<f64>,
    actuation_delay: Option<f64>,
}

impl Perturbation {
    /// Checks the values against the bounds the scenario file has (for a perturbation set in
    /// code, as the robustness map does); errors are (field, message).
    pub fn check(&self, model: &Model) -> Result<(), (&'static str, String)> {
        let raw = RawPerturbation {
            body_mass_scale: Some(self.body_mass_scale),
            payload_mass: Some(self.payload_mass),
            payload_position: (self.payload_mass > 0.0).then_some(self.payload_position),
            com_offset: Some(self.com_offset),
            link_mass_scale: Some(self.link_mass_scale),
            ground_friction_scale: Some(self.ground_friction_scale),
        };
        perturbation(raw, model).map(|_| ())
    }
}

impl Sensors {
    /// Checks the values against the scenario file's bounds at the control period `period`
    /// (s); errors are (field, message).
    pub fn check(&self, period: f64) -> Result<(), (&'static str, String)> {
        let n = &self.noise;
        let raw = RawSensors {
            seed: Some(self.seed),
            base_position: Some(n.base_position),
            base_orientation: Some(n.base_orientation),
            base_linear_velocity: Some(n.base_linear_velocity),
            base_angular_velocity: Some(n.base_angular_velocity),
            joint_position: Some(n.joint_position),
            joint_velocity: Some(n.joint_velocity),
            actuation_delay: Some(self.delay_ticks as f64 * period),
        };
        sensors(raw, period).map(|_| ())
    }
}

/// `x` finite and within [lo, hi], or the message naming the bounds.
fn within(x: f64, lo: f64, hi: f64) -> Result<f64, String> {
    if x.is_finite() && (lo..=hi).contains(&x) {
        Ok(x)
    } else {
        Err(format!("{x} is outside the bounds [{lo}, {hi}]"))
    }
}

/// Validates `[perturbation]` for `model`; errors are (field, message).
pub(crate) fn perturbation(
    raw: RawPerturbation,
    model: &Model,
) -> Result<Perturbation, (&'static str, String)> {
    let (lo, hi) = bounds::MASS_SCALE;
    let diagonal = model.body.size.norm();
    let vector = |field: &'static str, v: Option<[f64; 3]>, max: f64| {
        let v = Vector3::from(v.unwrap_or([0.0; 3]));
        if v.iter().all(|x| x.is_finite()) && v.norm() <= max {
            Ok(v.into())
        } else {
            Err((
                field,
                format!("{v:?} is farther than {max:.3} m from the body frame's origin"),
            ))
        }
    };
    let scale = |field: &'static str, x: Option<f64>, lo: f64, hi: f64| {
        x.map_or(Ok(1.0), |x| within(x, lo, hi).map_err(|m| (field, m)))
    };
    let max_payload = bounds::MAX_PAYLOAD_MASSES * model.total_mass();
    let payload_mass = raw
        .payload_mass
        .map_or(Ok(0.0), |x| within(x, 0.0, max_payload))
        .map_err(|m| ("perturbation.payload_mass", m))?;
    let p = Perturbation {
        body_mass_scale: scale("perturbation.body_mass_scale", raw.body_mass_scale, lo, hi)?,
        payload_mass,
        payload_position: vector(
            "perturbation.payload_position",
            raw.payload_position,
            bounds::MAX_PAYLOAD_DIAGONALS * diagonal,
        )?,
        com_offset: vector(
            "perturbation.com_offset",
            raw.com_offset,
            bounds::MAX_COM_OFFSET_DIAGONALS * diagonal,
        )?,
        link_mass_scale: scale("perturbation.link_mass_scale", raw.link_mass_scale, lo, hi)?,
        ground_friction_scale: scale(
            "perturbation.ground_friction_scale",
            raw.ground_friction_scale,
            bounds::MIN_FRICTION_SCALE,
            bounds::MAX_FRICTION_COEFFICIENT / model.friction_coefficient,
        )?,
    };
    if raw.payload_position.is_some() && p.payload_mass == 0.0 {
        return Err((
            "perturbation.payload_position",
            "is given without a `payload_mass`".to_owned(),
        ));
    }
    Ok(p)
}

/// Validates `[sensors]` at the control period `period` (s); errors are (field, message).
pub(crate) fn sensors(raw: RawSensors, period: f64) -> Result<Sensors, (&'static str, String)> {
    let level = |field: &'static str, x: Option<f64>, max: f64| {
        x.map_or(Ok(0.0), |x| within(x, 0.0, max).map_err(|m| (field, m)))
    };
    let (p, v) = (bounds::MAX_POSITION_NOISE, bounds::MAX_VELOCITY_NOISE);
    let noise = NoiseLevels {
        base_position: level("sensors.base_position", raw.base_position, p)?,
        base_orientation: level("sensors.base_orientation", raw.base_orientation, p)?,
        base_linear_velocity: level("sensors.base_linear_velocity", raw.base_linear_velocity, v)?,
        base_angular_velocity: level(
            "sensors.base_angular_velocity",
            raw.base_angular_velocity,
            v,
        )?,
        joint_position: level("sensors.joint_position", raw.joint_position, p)?,
        joint_velocity: level("sensors.joint_velocity", raw.joint_velocity, v)?,
    };
    let delay = level(
        "sensors.actuation_delay",
        raw.actuation_delay,
        bounds::MAX_ACTUATION_DELAY,
    )?;
    let ticks = (delay / period).round();
    if (ticks * period - delay).abs() > 1e-9 * period.max(delay) {
        return Err((
            "sensors.actuation_delay",
            format!(
                "{delay} s is not a whole number of control periods ({period} s): the \
                 torques change once per tick"
            ),
        ));
    }
    Ok(Sensors {
        seed: raw.seed.unwrap_or(0),
        noise,
        delay_ticks: ticks as usize,
    })
}
