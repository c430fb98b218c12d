//! The scenario file: its TOML format, a strict parser and the validation of every value.
//!
//! ```toml
//! name = "standing-push"              # optional, default: the file's stem
//! description = "..."                 # optional
//! duration = 3.0                      # simulated time (s)
//! control_rate = 1000.0               # controller ticks per second (Hz)
//! controller = "qp"                   # qp | pseudo-inverse
//! plant = "rigid"                     # rigid | compliant
//!
//! [physics]                           # optional
//! rigid_substep = 0.001               # integration step of the rigid plant (s)
//! compliant_substep = 0.0005          # integration step of the compliant plant (s)
//!
//! [push]                              # optional: no push without it
//! force = [200.0, 0.0, 0.0]           # N, world frame
//! point = [0.0, 0.0, 0.0]             # application point in the body frame (m)
//! start = 0.5                         # s
//! duration = 0.1                      # s
//!
//! [gait]
//! kind = "stand"                      # stand | crawl (see `GaitSpec`)
//! ```
//!
//! Optional tables `[recovery]` (the criteria of `recovered`), `[controller_settings]` (gains,
//! margins, the friction coefficient the controller assumes) and `[ground]` (the compliant
//! ground) override the documented defaults; `[perturbation]` and `[sensors]` make the plant
//! differ from the controller's model and the measurements from the plant's state
//! ([`perturbation`](super::perturbation)). Unknown keys, values of the wrong type, and values
//! out of range are errors naming the field; the physical bounds of every value (the longest
//! run, the shortest substep, the largest push, ...) are the constants of [`crate::bounds`].

use std::path::{Path, PathBuf};

use nalgebra::{Vector2, Vector3};
use serde::Deserialize;

use super::perturbation::{Perturbation, RawPerturbation, RawSensors, Sensors};
use crate::bounds;
use crate::controller::{ControlError, Settings, SettingsOverlay};
use crate::sim::{GroundParams, Push, COMPLIANT_SUBSTEP, RIGID_SUBSTEP};
use crate::{Leg, Model};

/// Why a scenario could not be read.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("{path}: cannot read scenario file: {source}")]
    Io {
        /// The path as given.
        path: PathBuf,
        /// The operating system's reason.
        #[source]
        source: std::io::Error,
    },
    /// A name that is neither a file nor a shipped scenario (see [`Scenario::resolve`]).
    #[error("no scenario `{name}`: not a file, not scenarios/{name}.toml, and not one of the shipped scenarios ({known})")]
    UnknownName {
        /// The name as given.
        name: String,
        /// The names of the shipped scenarios ([`BUILTIN`]), comma-separated.
        known: String,
    },
    /// Not TOML, a missing or unknown key, or a value of the wrong type.
    #[error("{path}: {}", crate::model::toml_file::with_field(.field, .message))]
    Syntax {
        /// The file, or `<builtin>/NAME.toml` for a shipped scenario.
        path: PathBuf,
        /// Dotted path of the field, e.g. `push.force`; empty when the error concerns the whole
        /// file (text that is not TOML, say).
        field: String,
        /// The parser's reason, with the line number when it gives one.
        message: String,
    },
    /// Well-formed TOML whose values do not make a scenario.
    #[error("{path}: {}", crate::model::toml_file::with_field(.field, .message))]
    Invalid {
        /// The file, or `<builtin>/NAME.toml` for a shipped scenario.
        path: PathBuf,
        /// Dotted path of the field, e.g. `gait.sequence[2]` or `controller_settings.kp_body`.
        field: String,
        /// Why: usually the bound broken and the value given.
        message: String,
    },
}

impl ScenarioError {
    /// The dotted path of the offending field (empty when there is none).
    pub fn field(&self) -> &str {
        match self {
            ScenarioError::Io { .. } | ScenarioError::UnknownName { .. } => "",
            ScenarioError::Syntax { field, .. } | ScenarioError::Invalid { field, .. } => field,
        }
    }
}

/// Which balance controller runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ControllerKind {
    /// The QP controller of docs/method.md section 4.
    Qp,
    /// The paper's pseudo-inverse baseline, eq. (20-21).
    PseudoInverse,
}

impl ControllerKind {
    /// The name used in scenario files, on the command line and in the outputs: `qp` or
    /// `pseudo-inverse` (the inverse of its [`FromStr`](std::str::FromStr)).
    pub fn name(self) -> &'static str {
        match self {
            ControllerKind::Qp => "qp",
            ControllerKind::PseudoInverse => "pseudo-inverse",
        }
    }
}

impl std::str::FromStr for ControllerKind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "qp" => Ok(ControllerKind::Qp),
            "pseudo-inverse" => Ok(ControllerKind::PseudoInverse),
            _ => Err(format!(
                "unknown controller `{s}` (expected qp or pseudo-inverse)"
            )),
        }
    }
}

/// Which plant is simulated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum PlantKind {
    /// Stance feet pinned (the paper's).
    Rigid,
    /// Full dynamics on a compliant ground where feet slip and lift off.
    Compliant,
}

impl PlantKind {
    /// The name used in scenario files, on the command line and in the outputs: `rigid` or
    /// `compliant` (the inverse of its [`FromStr`](std::str::FromStr)).
    pub fn name(self) -> &'static str {
        match self {
            PlantKind::Rigid => "rigid",
            PlantKind::Compliant => "compliant",
        }
    }
}

impl std::str::FromStr for PlantKind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "rigid" => Ok(PlantKind::Rigid),
            "compliant" => Ok(PlantKind::Compliant),
            _ => Err(format!("unknown plant `{s}` (expected rigid or compliant)")),
        }
    }
}

/// The integration steps of the plants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Physics {
    /// Substep of the rigid plant (s). Default 1 ms, one per control tick.
    pub rigid_substep: f64,
    /// Substep of the compliant plant (s). Default 0.5 ms ([`COMPLIANT_SUBSTEP`]).
    pub compliant_substep: f64,
}

impl Default for Physics {
    fn default() -> Self {
        Physics {
            rigid_substep: RIGID_SUBSTEP,
            compliant_substep: COMPLIANT_SUBSTEP,
        }
    }
}

/// A crawl: the legs of `sequence` swing one after the other. Before each swing the body
/// moves (a quintic in time, at rest at both ends) to the point nearest to it that lies at least
/// `body_margin` inside the triangle of the three other feet; the foot then swings by `step`
/// along a quintic (zero velocity and acceleration at lift-off and touch-down) at most
/// `step_height` above the straight line between its lift-off and touch-down points. After the
/// last touch-down the body moves back over the centroid of the four feet.
#[derive(Debug, Clone, PartialEq)]
pub struct CrawlSpec {
    /// The swinging legs, in order.
    pub sequence: Vec<Leg>,
    /// When the first body shift begins (s).
    pub start: f64,
    /// Duration of each body shift (s).
    pub shift_duration: f64,
    /// Duration of each swing (s).
    pub swing_duration: f64,
    /// Horizontal displacement of each swinging foot (m, world x and y).
    pub step: Vector2<f64>,
    /// Apex height of the swing above the straight line (m).
    pub step_height: f64,
    /// Distance (m) of the body position inside the support triangle during a swing.
    pub body_margin: f64,
    /// Vertical offset of the touch-down target (m, negative: below the lift-off height).
    pub touchdown_offset: f64,
    /// Duration of the final shift back over the four feet (s); 0: no final shift.
    pub final_shift_duration: f64,
    /// The standing height (the model's `nominal.base_height`, m) the crawl is written for. On
    /// a robot standing h high it is scaled for equal Froude number ([`CrawlSpec::on`]): the
    /// lengths (`step`, `step_height`, `body_margin`, `touchdown_offset`) by s = h /
    /// `reference_height`, the times (`start` and the durations) by sqrt(s), so that the body
    /// and the feet move with the same accelerations in g, which the same friction coefficient
    /// then allows on every robot. `None`: metres and seconds on every robot.
    pub reference_height: Option<f64>,
}

impl CrawlSpec {
    /// The factors (lengths, times) by which this crawl is scaled on `model`: (s, sqrt(s)) with
    /// s = the robot's standing height over [`reference_height`](Self::reference_height), or
    /// (1, 1) without one.
    pub fn scales(&self, model: &Model) -> (f64, f64) {
        match self.reference_height {
            Some(reference) => {
                let s = model.nominal.base_height / reference;
                (s, s.sqrt())
            }
            None => (1.0, 1.0),
        }
    }

    /// This crawl on `model`, scaled by [`scales`](Self::scales).
    pub fn on(&self, model: &Model) -> CrawlSpec {
        let (length, time) = self.scales(model);
        CrawlSpec {
            start: self.start * time,
            shift_duration: self.shift_duration * time,
            swing_duration: self.swing_duration * time,
            final_shift_duration: self.final_shift_duration * time,
            step: self.step * length,
            step_height: self.step_height * length,
            body_margin: self.body_margin * length,
            touchdown_offset: self.touchdown_offset * length,
            ..self.clone()
        }
    }

    /// When the last phase (the final shift) ends.
    pub fn end(&self) -> f64 {
        self.start
            + self.sequence.len() as f64 * (self.shift_duration + self.swing_duration)
            + self.final_shift_duration
    }
}

/// The gait: what the feet and the body are asked to do.
#[derive(Debug, Clone, PartialEq)]
pub enum GaitSpec {
    /// All four feet down, the body held in its initial pose.
    Stand,
    /// A statically stable crawl.
    Crawl(CrawlSpec),
}

impl GaitSpec {
    /// The gait on `model` (a crawl scaled, see [`CrawlSpec::on`]).
    pub fn on(&self, model: &Model) -> GaitSpec {
        match self {
            GaitSpec::Stand => GaitSpec::Stand,
            GaitSpec::Crawl(c) => GaitSpec::Crawl(c.on(model)),
        }
    }

    /// The factor by which the gait's times are scaled on `model` (1 but for a crawl with a
    /// `reference_height`): a push's start is scaled by it too, so that it comes at the same
    /// moment of the crawl on every robot.
    pub fn time_scale(&self, model: &Model) -> f64 {
        match self {
            GaitSpec::Stand => 1.0,
            GaitSpec::Crawl(c) => c.scales(model).1,
        }
    }
}

/// What `recovered` means.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RecoveryCriteria {
    /// Time after the push ends within which the body must be back (s). Default 2.
    pub window: f64,
    /// Largest body position error once back (m). Default 5 mm.
    pub position_tolerance: f64,
    /// Largest body angle error once back (rad). Default 0.01.
    pub angle_tolerance: f64,
    /// Largest slip of a stance foot (m, compliant plant). Default 1 mm.
    pub max_slip: f64,
}

impl Default for RecoveryCriteria {
    fn default() -> Self {
        RecoveryCriteria {
            window: 2.0,
            position_tolerance: 0.005,
            angle_tolerance: 0.01,
            max_slip: 0.001,
        }
    }
}

/// Overrides of the compliant ground (the rest keep [`GroundParams::for_model`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GroundOverrides {
    /// [`GroundParams::normal_stiffness`] k_n (N/m, > 0).
    pub normal_stiffness: Option<f64>,
    /// [`GroundParams::normal_damping`] c_n (N s/m, >= 0).
    pub normal_damping: Option<f64>,
    /// [`GroundParams::tangential_stiffness`] k_t of the stiction spring (N/m, > 0).
    pub tangential_stiffness: Option<f64>,
    /// [`GroundParams::tangential_damping`] c_t (N s/m, >= 0).
    pub tangential_damping: Option<f64>,
    /// [`GroundParams::friction_coefficient`]: the ground's real Coulomb mu (> 0), the slip
    /// limit of the compliant plant; the controller's assumed mu is set separately
    /// (`friction_coefficient` of `[controller_settings]`).
    pub friction_coefficient: Option<f64>,
}

impl GroundOverrides {
    /// `base` with the overrides applied.
    pub fn apply(&self, mut base: GroundParams) -> GroundParams {
        macro_rules! set {
            ($($f:ident),*) => { $( if let Some(x) = self.$f { base.$f = x; } )* };
        }
        set!(
            normal_stiffness,
            normal_damping,
            tangential_stiffness,
            tangential_damping,
            friction_coefficient
        );
        base
    }
}

/// A validated scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// The file's `name`, or its stem when it has none; never empty. Names the run in
    /// `summary.json` and the terminal verdict.
    pub name: String,
    /// The file's free-text `description` (empty without one).
    pub description: String,
    /// Where it was read from (a path, or `<builtin>/NAME.toml`).
    pub source: PathBuf,
    /// The robot it runs on, by name (`robot`; default [`builtin::DEFAULT_ROBOT`], the
    /// paper's): one of [`builtin::robot_names`]. Change it with [`Scenario::with_robot`].
    ///
    /// [`builtin::DEFAULT_ROBOT`]: crate::builtin::DEFAULT_ROBOT
    /// [`builtin::robot_names`]: crate::builtin::robot_names
    pub robot: String,
    /// Simulated time (s), at least one control period.
    pub duration: f64,
    /// Controller rate (Hz).
    pub control_rate: f64,
    /// The balance controller that runs.
    pub controller: ControllerKind,
    /// The simulated plant.
    pub plant: PlantKind,
    /// Integration substeps of both plants; only the one of [`Scenario::plant`] is used (see
    /// [`Scenario::substep`]).
    pub physics: Physics,
    /// The push, if any; its window lies within the simulated time.
    pub push: Option<PushSpec>,
    /// What the feet and the body are asked to do; a crawl ends within the simulated time.
    pub gait: GaitSpec,
    /// The thresholds of `recovered` in `summary.json`.
    pub recovery: RecoveryCriteria,
    /// The `[controller_settings]` table, applied to [`Settings::for_model`] of the run's
    /// robot when the run starts (keys and types checked when the file is read, and the
    /// bounds on the file's robot; [`SettingsOverlay::set`] adds a key).
    pub controller_settings: SettingsOverlay,
    /// The `[ground]` table, applied to [`GroundParams::for_model`] when the run starts; used
    /// by the compliant plant only.
    pub ground: GroundOverrides,
    /// The `[perturbation]` table: how the plant differs from the controller's model
    /// (default: not at all).
    pub perturbation: Perturbation,
    /// The `[sensors]` table: the noise on what the controller measures, and the actuation
    /// delay (default: exact, immediate).
    pub sensors: Sensors,
}

/// The force of a push: in newtons, or as a fraction of the robot's weight m g (the paper's
/// 200 N on its 50 kg robot is 0.41 weights), so that one scenario means the same on every robot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PushForce {
    /// World-frame force (N).
    Newtons(Vector3<f64>),
    /// World-frame force per unit of the robot's weight (dimensionless).
    PerWeight(Vector3<f64>),
}

impl PushForce {
    /// The force in newtons on a robot of weight `weight` (N).
    pub fn newtons(&self, weight: f64) -> Vector3<f64> {
        match self {
            PushForce::Newtons(f) => *f,
            PushForce::PerWeight(f) => f * weight,
        }
    }
}

/// A scenario's push: its force, where it acts and when.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PushSpec {
    /// The force.
    pub force: PushForce,
    /// Application point (m), in the body frame, relative to the body's centre of mass
    /// (`body.com` of the model): the zero point pushes the body without a moment about it.
    pub point: Vector3<f64>,
    /// Start time (s).
    pub start: f64,
    /// Duration (s).
    pub duration: f64,
}

impl PushSpec {
    /// End time (s).
    pub fn end(&self) -> f64 {
        self.start + self.duration
    }

    /// The plant's push on `model`: the force in newtons, the point from the body frame's
    /// origin, the start scaled by `time_scale` (the gait's, [`GaitSpec::time_scale`]; the
    /// duration is not: the paper's push is 0.41 weights for 0.1 s on every robot).
    pub fn on(&self, model: &Model, time_scale: f64) -> Push {
        Push {
            force: self.force.newtons(model.total_mass() * model.gravity),
            point: model.body.inertial.com + self.point,
            start: self.start * time_scale,
            duration: self.duration,
        }
    }
}

impl Scenario {
    /// The control period (s).
    pub fn control_period(&self) -> f64 {
        1.0 / self.control_rate
    }

    /// Number of control ticks: the duration in whole control periods.
    pub fn ticks(&self) -> usize {
        (self.duration * self.control_rate - 1e-9).ceil().max(0.0) as usize
    }

    /// The plant's push on `model` ([`PushSpec::on`] with the gait's time scale), or no push.
    pub fn push_on(&self, model: &Model) -> Push {
        let time_scale = self.gait.time_scale(model);
        self.push.map_or(Push::NONE, |p| p.on(model, time_scale))
    }

    /// The substep of the plant of this scenario.
    pub fn substep(&self) -> f64 {
        match self.plant {
            PlantKind::Rigid => self.physics.rigid_substep,
            PlantKind::Compliant => self.physics.compliant_substep,
        }
    }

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

/// The number of control ticks of `duration` s at `control_rate` Hz, refused over
/// [`bounds::MAX_TICKS`] with the size the run would have.
pub fn check_ticks(duration: f64, control_rate: f64) -> Result<usize, String> {
    let ticks = (duration * control_rate - 1e-9).ceil().max(0.0);
    if ticks.is_finite() && ticks <= bounds::MAX_TICKS as f64 {
        return Ok(ticks as usize);
    }
    let (samples, csv) = run_size_gb(ticks);
    Err(format!(
        "{duration} s at {control_rate} Hz is {ticks:e} control ticks, more than the {} a run may \
         have (its samples, held in memory, would take {samples:.3e} GB and its CSV \
         {csv:.3e} GB)",
        bounds::MAX_TICKS
    ))
}

/// Checks a plant substep `h` (s) against the control period `period` (s): at least
/// [`bounds::MIN_SUBSTEP`], at most the period, and at most [`bounds::MAX_SUBSTEPS_PER_TICK`]
/// substeps per tick. The one rule for the scenario file, `quadbal simulate` and the sweep.
pub fn check_substep(h: f64, period: f64) -> Result<(), String> {
    crate::model::toml_file::positive(h)?;
    if h < bounds::MIN_SUBSTEP {
        return Err(format!(
            "{h} s is shorter than the shortest substep, {} s",
            bounds::MIN_SUBSTEP
        ));
    }
    if h > period * (1.0 + 1e-9) {
        return Err(format!(
            "{h} s is longer than the control period ({period} s)"
        ));
    }
    let per_tick = (period / h - 1e-9).ceil();
    if per_tick > bounds::MAX_SUBSTEPS_PER_TICK as f64 {
        return Err(format!(
            "{h} s makes {per_tick} substeps per control period ({period} s), more than {}",
            bounds::MAX_SUBSTEPS_PER_TICK
        ));
    }
    Ok(())
}

/// Checks a push force on `model` against [`bounds::MAX_PUSH_WEIGHTS`] of its weights.
pub fn check_push_force(force: &PushForce, model: &Model) -> Result<(), String> {
    let weight = model.total_mass() * model.gravity;
    let f = force.newtons(weight);
    crate::model::toml_file::finite(f.as_slice())?;
    let max = bounds::MAX_PUSH_WEIGHTS * weight;
    if f.norm() > max {
        return Err(format!(
            "|force| = {:e} N is more than {} weights of the robot {} ({max:.0} N)",
            f.norm(),
            bounds::MAX_PUSH_WEIGHTS,
            model.name
        ));
    }
    Ok(())
}

/// Checks a push point (m, body frame) against [`bounds::MAX_PUSH_POINT_DIAGONALS`] of the
/// body's diagonal.
pub fn check_push_point(point: &Vector3<f64>, model: &Model) -> Result<(), String> {
    crate::model::toml_file::finite(point.as_slice())?;
    let max = bounds::MAX_PUSH_POINT_DIAGONALS * model.body.size.norm();
    if point.norm() > max {
        return Err(format!(
            "|point| = {:e} m is farther from the body centre than {} body diagonals ({max:.3} m)",
            point.norm(),
            bounds::MAX_PUSH_POINT_DIAGONALS
        ));
    }
    Ok(())
}

impl Scenario {
    /// Re-checks what a caller may have changed after reading the file (the public fields):
    /// the tick count, both substeps against the control period, the push, the perturbation
    /// and the sensors. `quadbal sweep`
    /// checks its cases (and its `--substep`) with this, so one rule holds everywhere.
    pub fn check(&self) -> Result<(), ScenarioError> {
        let fail = |field: &str, message: String| ScenarioError::Invalid {
            path: self.source.clone(),
            field: field.to_owned(),
            message,
        };
        check_ticks(self.duration, self.control_rate).map_err(|m| fail("duration", m))?;
        let period = self.control_period();
        check_substep(self.physics.rigid_substep, period)
            .map_err(|m| fail("physics.rigid_substep", m))?;
        check_substep(self.physics.compliant_substep, period)
            .map_err(|m| fail("physics.compliant_substep", m))?;
        let model =
            crate::builtin::robot_model(&self.robot).map_err(|e| fail("robot", e.to_string()))?;
        if let Some(p) = &self.push {
            check_push_force(&p.force, &model).map_err(|m| fail("push.force", m))?;
            check_push_point(&p.point, &model).map_err(|m| fail("push.point", m))?;
        }
        self.perturbation
            .check(&model)
            .map_err(|(field, m)| fail(field, m))?;
        self.sensors
            .check(period)
            .map_err(|(field, m)| fail(field, m))?;
        check_settings(&self.controller_settings, &model).map_err(|(field, m)| fail(&field, m))?;
        Ok(())
    }

    /// This scenario on the robot `name` (checked: a robot of this build, and the push within
    /// its bounds on that robot).
    pub fn with_robot(mut self, name: &str) -> Result<Self, ScenarioError> {
        self.robot = name.to_owned();
        self.check()?;
        Ok(self)
    }
}

/// The shipped scenarios, compiled in (the files in `scenarios/`).
pub const BUILTIN: [(&str, &str); 3] = [
    (
        "standing-push",
        include_str!("../../scenarios/standing-push.toml"),
    ),
    (
        "oblique-push",
        include_str!("../../scenarios/oblique-push.toml"),
    ),
    (
        "walking-push",
        include_str!("../../scenarios/walking-push.toml"),
    ),
];

/// `overlay` on `model`'s defaults within [`Settings::validate`]'s bounds; the error names
/// the key (`controller_settings.kp_body`) and the element (`kp_body[2]`).
pub(crate) fn check_settings(
    overlay: &SettingsOverlay,
    model: &Model,
) -> Result<(), (String, String)> {
    match overlay.apply(&Settings::for_model(model)).validate() {
        Ok(()) => Ok(()),
        Err(ControlError::InvalidSettings { field, reason }) => Err((
            format!(
                "controller_settings.{}",
                field.split('[').next().unwrap_or(&field)
            ),
            format!("`{field}` {reason}"),
        )),
        Err(other) => Err(("controller_settings".into(), other.to_string())),
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScenario {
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
struct RawPhysics {
    rigid_substep: Option<f64>,
    compliant_substep: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPush {
    force: Option<[f64; 3]>,
    force_per_weight: Option<[f64; 3]>,
    point: Option<[f64; 3]>,
    start: f64,
    duration: f64,
}

#[derive(Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
enum RawGait {
    Stand {},
    Crawl(RawCrawl),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCrawl {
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
struct RawRecovery {
    window: Option<f64>,
    position_tolerance: Option<f64>,
    angle_tolerance: Option<f64>,
    max_slip: Option<f64>,
}

fn parse(text: &str, path: &Path) -> Result<Scenario, ScenarioError> {
    let raw: RawScenario =
        crate::model::toml_file::deserialize(text).map_err(|e| ScenarioError::Syntax {
            path: path.to_owned(),
            field: e.field,
            message: e.message,
        })?;
    Validator { path }.scenario(raw)
}

struct Validator<'a> {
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
        let perturbation =
            super::perturbation::perturbation(raw.perturbation.unwrap_or_default(), &model)
                .map_err(|(field, m)| self.fail(field, m))?;
        let sensors = super::perturbation::sensors(raw.sensors.unwrap_or_default(), period)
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

/// Samples' and CSV's sizes of `ticks` ticks, in GB, for messages.
fn run_size_gb(ticks: f64) -> (f64, f64) {
    let sample = std::mem::size_of::<crate::report::record::Sample>() as f64;
    (
        ticks * sample / 1e9,
        ticks * bounds::CSV_BYTES_PER_TICK as f64 / 1e9,
    )
}

#[cfg(test)]
mod run_size_tests {
    use super::*;

    #[test]
    fn sizes_of_the_longest_run_are_reasonable() {
        let (samples, csv) = run_size_gb(bounds::MAX_TICKS as f64);
        assert!(samples < 0.5 && csv < 0.5, "{samples} {csv}");
    }
}
