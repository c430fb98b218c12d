//! The validated scenario: what a run is made of, and the checks a changed one is re-run through.

use std::path::PathBuf;

use crate::controller::SettingsOverlay;
use crate::scenario::perturbation::{Perturbation, Sensors};
use crate::sim::Push;
use crate::Model;

use super::checks::*;
use super::error::ScenarioError;
use super::spec::*;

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
    /// The `[controller_settings]` table, applied to [`Settings::for_model`](crate::controller::Settings::for_model) of the run's
    /// robot when the run starts (keys and types checked when the file is read, and the
    /// bounds on the file's robot; [`SettingsOverlay::set`] adds a key).
    pub controller_settings: SettingsOverlay,
    /// The `[ground]` table, applied to
    /// [`GroundParams::for_model`](crate::sim::GroundParams::for_model) when the run starts; used
    /// by the compliant plant only.
    pub ground: GroundOverrides,
    /// The `[perturbation]` table: how the plant differs from the controller's model
    /// (default: not at all).
    pub perturbation: Perturbation,
    /// The `[sensors]` table: the noise on what the controller measures, and the actuation
    /// delay (default: exact, immediate).
    pub sensors: Sensors,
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
