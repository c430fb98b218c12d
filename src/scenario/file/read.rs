//! Reading a scenario file: the raw TOML tables and the validator that turns them into a
//! [`Scenario`], naming the field of every error.

use std::path::Path;

use nalgebra::{Vector2, Vector3};
use serde::Deserialize;

use crate::bounds;
use crate::controller::SettingsOverlay;
use crate::scenario::perturbation::{RawPerturbation, RawSensors};
use crate::{Leg, Model};

use super::checks::*;
use super::error::ScenarioError;
use super::scenario::Scenario;
use super::spec::*;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawScenario {
    name: Option<String>,
    description: Option<String>,
    robot: Option<String>,
    duration: f64,
    control_rate: f64,
    controller: ControllerKind,
    plant: PlantKind,
    physics: Option<RawPhysics>,
    push: Option<RawPush>,
    gait: RawGait,
    recovery: Option<RawRecovery>,
    controller_settings: Option<toml::Table>,
    ground: Option<GroundOverrides>,
    perturbation: Option<RawPerturbation>,
    sensors: Option<RawSensors>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawPhysics {
    rigid_substep: Option<f64>,
    compliant_substep: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawPush {
    force: Option<[f64; 3]>,
    force_per_weight: Option<[f64; 3]>,
    point: Option<[f64; 3]>,
    start: f64,
    duration: f64,
}

#[derive(Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub(super) enum RawGait {
    Stand {},
    Crawl(RawCrawl),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawCrawl {
    sequence: Vec<String>,
    start: f64,
    shift_duration: f64,
    swing_duration: f64,
    step: [f64; 2],
    step_height: f64,
    body_margin: f64,
    touchdown_offset: Option<f64>,
    final_shift_duration: Option<f64>,
    reference_height: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawRecovery {
    window: Option<f64>,
    position_tolerance: Option<f64>,
    angle_tolerance: Option<f64>,
    max_slip: Option<f64>,
}

pub(super) fn parse(text: &str, path: &Path) -> Result<Scenario, ScenarioError> {
    let raw: RawScenario =
        crate::model::toml_file::deserialize(text).map_err(|e| ScenarioError::Syntax {
            path: path.to_owned(),
            field: e.field,
            message: e.message,
        })?;
    Validator { path }.scenario(raw)
}

pub(super) struct Validator<'a> {
    path: &'a Path,
}

impl Validator<'_> {
    fn fail(&self, field: impl Into<String>, message: impl Into<String>) -> ScenarioError {
        ScenarioError::Invalid {
            path: self.path.to_owned(),
            field: field.into(),
            message: message.into(),
        }
    }

    fn finite(&self, field: &str, values: &[f64]) -> Result<(), ScenarioError> {
        crate::model::toml_file::finite(values).map_err(|m| self.fail(field, m))
    }

    fn positive(&self, field: &str, x: f64) -> Result<f64, ScenarioError> {
        crate::model::toml_file::positive(x).map_err(|m| self.fail(field, m))
    }

    fn nonnegative(&self, field: &str, x: f64) -> Result<f64, ScenarioError> {
        self.finite(field, &[x])?;
        if x >= 0.0 {
            Ok(x)
        } else {
            Err(self.fail(field, format!("must not be negative, got {x}")))
        }
    }

    fn scenario(&self, raw: RawScenario) -> Result<Scenario, ScenarioError> {
        let name = match raw.name {
            Some(n) if n.trim().is_empty() => return Err(self.fail("name", "must not be empty")),
            Some(n) => n,
            None => self
                .path
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "scenario".to_owned()),
        };
        let duration = self.positive("duration", raw.duration)?;
        let control_rate = self.positive("control_rate", raw.control_rate)?;
        if !(bounds::MIN_CONTROL_RATE..=bounds::MAX_CONTROL_RATE).contains(&control_rate) {
            return Err(self.fail(
                "control_rate",
                format!(
                    "{control_rate} Hz is outside [{}, {}] Hz",
                    bounds::MIN_CONTROL_RATE,
                    bounds::MAX_CONTROL_RATE
                ),
            ));
        }
        let period = 1.0 / control_rate;
        if duration < period {
            return Err(self.fail(
                "duration",
                format!("{duration} s is shorter than one control period ({period} s)"),
            ));
        }
        check_ticks(duration, control_rate).map_err(|m| self.fail("duration", m))?;
        let mut physics = Physics::default();
        if let Some(p) = raw.physics {
            for (field, value, slot) in [
                (
                    "physics.rigid_substep",
                    p.rigid_substep,
                    &mut physics.rigid_substep,
                ),
                (
                    "physics.compliant_substep",
                    p.compliant_substep,
                    &mut physics.compliant_substep,
                ),
            ] {
                if let Some(h) = value {
                    check_substep(h, period).map_err(|m| self.fail(field, m))?;
                    *slot = h;
                }
            }
        }
        let robot = raw
            .robot
            .unwrap_or_else(|| crate::builtin::DEFAULT_ROBOT.to_owned());
        let model =
            crate::builtin::robot_model(&robot).map_err(|e| self.fail("robot", e.to_string()))?;
        let push = raw
            .push
            .map(|p| self.push(p, duration, &model))
            .transpose()?;
        let gait = self.gait(raw.gait, duration)?;
        let recovery = self.recovery(raw.recovery)?;
        let controller_settings =
            SettingsOverlay::from_table(&raw.controller_settings.unwrap_or_default())
                .map_err(|e| self.fail(format!("controller_settings.{}", e.field), e.message))?;
        check_settings(&controller_settings, &model).map_err(|(field, m)| self.fail(field, m))?;
        let ground = raw.ground.unwrap_or_default();
        let (k_lo, k_hi) = bounds::GROUND_STIFFNESS;
        for (field, value, lo, hi) in [
            (
                "ground.normal_stiffness",
                ground.normal_stiffness,
                k_lo,
                k_hi,
            ),
            (
                "ground.tangential_stiffness",
                ground.tangential_stiffness,
                k_lo,
                k_hi,
            ),
            (
                "ground.friction_coefficient",
                ground.friction_coefficient,
                0.0,
                bounds::MAX_FRICTION_COEFFICIENT,
            ),
        ] {
            if let Some(x) = value {
                self.positive(field, x)?;
                self.within(field, x, lo, hi)?;
            }
        }
        for (field, value) in [
            ("ground.normal_damping", ground.normal_damping),
            ("ground.tangential_damping", ground.tangential_damping),
        ] {
            if let Some(x) = value {
                self.nonnegative(field, x)?;
                self.within(field, x, 0.0, bounds::MAX_GROUND_DAMPING)?;
            }
        }
        let perturbation = crate::scenario::perturbation::perturbation(
            raw.perturbation.unwrap_or_default(),
            &model,
        )
        .map_err(|(field, m)| self.fail(field, m))?;
        let sensors =
            crate::scenario::perturbation::sensors(raw.sensors.unwrap_or_default(), period)
                .map_err(|(field, m)| self.fail(field, m))?;
        Ok(Scenario {
            name,
            description: raw.description.unwrap_or_default(),
            source: self.path.to_owned(),
            robot,
            duration,
            control_rate,
            controller: raw.controller,
            plant: raw.plant,
            physics,
            push,
            gait,
            recovery,
            controller_settings,
            ground,
            perturbation,
            sensors,
        })
    }

    /// `x` within [lo, hi] (`lo` itself allowed; a zero `lo` is checked by the caller).
    fn within(&self, field: &str, x: f64, lo: f64, hi: f64) -> Result<(), ScenarioError> {
        if x < lo || x > hi {
            return Err(self.fail(field, format!("{x} is outside the bounds [{lo}, {hi}]")));
        }
        Ok(())
    }

    fn push(&self, p: RawPush, duration: f64, model: &Model) -> Result<PushSpec, ScenarioError> {
        let (field, force) = match (p.force, p.force_per_weight) {
            (Some(f), None) => ("push.force", PushForce::Newtons(Vector3::from(f))),
            (None, Some(f)) => ("push.force_per_weight", PushForce::PerWeight(Vector3::from(f))),
            (Some(_), Some(_)) => {
                return Err(self.fail(
                    "push.force_per_weight",
                    "give either `force` (N) or `force_per_weight`, not both",
                ))
            }
            (None, None) => {
                return Err(self.fail(
                    "push.force",
                    "missing (give `force` in N or `force_per_weight`, a fraction of the robot's weight)",
                ))
            }
        };
        let raw_force = match force {
            PushForce::Newtons(f) | PushForce::PerWeight(f) => f,
        };
        self.finite(field, raw_force.as_slice())?;
        check_push_force(&force, model).map_err(|m| self.fail(field, m))?;
        let point = p.point.unwrap_or([0.0; 3]);
        self.finite("push.point", &point)?;
        check_push_point(&Vector3::from(point), model).map_err(|m| self.fail("push.point", m))?;
        let start = self.nonnegative("push.start", p.start)?;
        let length = self.nonnegative("push.duration", p.duration)?;
        if start >= duration {
            return Err(self.fail(
                "push.start",
                format!("the push starts at {start} s, not within the simulated {duration} s"),
            ));
        }
        if start + length > duration * (1.0 + 1e-12) {
            return Err(self.fail(
                "push.duration",
                format!(
                    "the push ends at {} s, after the simulated {duration} s",
                    start + length
                ),
            ));
        }
        Ok(PushSpec {
            force,
            point: Vector3::from(point),
            start,
            duration: length,
        })
    }

    fn gait(&self, g: RawGait, duration: f64) -> Result<GaitSpec, ScenarioError> {
        let c = match g {
            RawGait::Stand {} => return Ok(GaitSpec::Stand),
            RawGait::Crawl(c) => c,
        };
        if c.sequence.is_empty() {
            return Err(self.fail("gait.sequence", "must name at least one leg"));
        }
        let mut sequence = Vec::with_capacity(c.sequence.len());
        for (i, name) in c.sequence.iter().enumerate() {
            let leg: Leg = name.parse().map_err(|e: crate::UnknownLeg| {
                self.fail(format!("gait.sequence[{i}]"), e.to_string())
            })?;
            sequence.push(leg);
        }
        self.finite("gait.step", &c.step)?;
        let spec = CrawlSpec {
            sequence,
            start: self.nonnegative("gait.start", c.start)?,
            shift_duration: self.phase("gait.shift_duration", c.shift_duration)?,
            swing_duration: self.phase("gait.swing_duration", c.swing_duration)?,
            step: Vector2::from(c.step),
            step_height: self.nonnegative("gait.step_height", c.step_height)?,
            body_margin: self.nonnegative("gait.body_margin", c.body_margin)?,
            touchdown_offset: {
                let x = c.touchdown_offset.unwrap_or(0.0);
                self.finite("gait.touchdown_offset", &[x])?;
                if x > 0.0 {
                    return Err(self.fail(
                        "gait.touchdown_offset",
                        format!("must not be positive (a target above the ground), got {x}"),
                    ));
                }
                x
            },
            final_shift_duration: self.nonnegative(
                "gait.final_shift_duration",
                c.final_shift_duration.unwrap_or(c.shift_duration),
            )?,
            reference_height: c
                .reference_height
                .map(|h| {
                    let h = self.positive("gait.reference_height", h)?;
                    self.within(
                        "gait.reference_height",
                        h,
                        0.0,
                        crate::model::bounds::MAX_LENGTH,
                    )?;
                    Ok(h)
                })
                .transpose()?,
        };
        if spec.step.norm() > 0.3 {
            return Err(self.fail(
                "gait.step",
                format!(
                    "a step of {:.3} m is beyond the legs' reach",
                    spec.step.norm()
                ),
            ));
        }
        if spec.step_height > 0.2 {
            return Err(self.fail(
                "gait.step_height",
                format!("{} m is beyond the legs' reach", spec.step_height),
            ));
        }
        if spec.end() > duration * (1.0 + 1e-12) {
            return Err(self.fail(
                "gait",
                format!(
                    "the crawl ends at {} s, after the simulated {duration} s",
                    spec.end()
                ),
            ));
        }
        Ok(GaitSpec::Crawl(spec))
    }

    fn phase(&self, field: &str, x: f64) -> Result<f64, ScenarioError> {
        self.positive(field, x)?;
        if x < bounds::MIN_PHASE_DURATION {
            return Err(self.fail(
                field,
                format!(
                    "{x} s is shorter than the shortest phase, {} s",
                    bounds::MIN_PHASE_DURATION
                ),
            ));
        }
        Ok(x)
    }

    fn recovery(&self, r: Option<RawRecovery>) -> Result<RecoveryCriteria, ScenarioError> {
        let mut out = RecoveryCriteria::default();
        let Some(r) = r else {
            return Ok(out);
        };
        if let Some(x) = r.window {
            out.window = self.positive("recovery.window", x)?;
        }
        if let Some(x) = r.position_tolerance {
            out.position_tolerance = self.positive("recovery.position_tolerance", x)?;
        }
        if let Some(x) = r.angle_tolerance {
            out.angle_tolerance = self.positive("recovery.angle_tolerance", x)?;
        }
        if let Some(x) = r.max_slip {
            out.max_slip = self.nonnegative("recovery.max_slip", x)?;
        }
        Ok(out)
    }
}

impl Scenario {
    /// Reads and validates a scenario file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, ScenarioError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Io {
            path: path.to_owned(),
            source,
        })?;
        Self::from_toml_str(&text, path)
    }

    /// Parses and validates scenario text; `path` names it in errors (and its stem is the
    /// default name).
    pub fn from_toml_str(text: &str, path: impl AsRef<Path>) -> Result<Self, ScenarioError> {
        parse(text, path.as_ref())
    }

    /// Resolves `name_or_path`: an existing file (or anything with a path separator or a
    /// `.toml` extension) is read as is; a bare name is `scenarios/<name>.toml` in the working
    /// directory if that exists, else the shipped scenario of that name.
    pub fn resolve(name_or_path: &str) -> Result<Self, ScenarioError> {
        let as_path = Path::new(name_or_path);
        let looks_like_path = name_or_path.contains(std::path::MAIN_SEPARATOR)
            || name_or_path.contains('/')
            || as_path.extension().is_some_and(|e| e == "toml");
        if looks_like_path || as_path.is_file() {
            return Self::from_file(as_path);
        }
        let local = Path::new("scenarios").join(format!("{name_or_path}.toml"));
        if local.is_file() {
            return Self::from_file(&local);
        }
        match BUILTIN.iter().find(|(n, _)| *n == name_or_path) {
            Some((n, text)) => Self::from_toml_str(text, format!("<builtin>/{n}.toml")),
            None => Err(ScenarioError::UnknownName {
                name: name_or_path.to_owned(),
                known: BUILTIN
                    .iter()
                    .map(|(n, _)| *n)
                    .collect::<Vec<_>>()
                    .join(", "),
            }),
        }
    }
}

/// The shipped scenarios, compiled in (the files in `scenarios/`).
pub const BUILTIN: [(&str, &str); 3] = [
    (
        "standing-push",
        include_str!("../../../scenarios/standing-push.toml"),
    ),
    (
        "oblique-push",
        include_str!("../../../scenarios/oblique-push.toml"),
    ),
    (
        "walking-push",
        include_str!("../../../scenarios/walking-push.toml"),
    ),
];
