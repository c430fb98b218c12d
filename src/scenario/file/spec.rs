//! What a validated scenario is made of: the controller and plant kinds, the physics, the gait,
//! the recovery criteria, the ground overrides and the push.

use nalgebra::{Vector2, Vector3};
use serde::Deserialize;

use crate::sim::{GroundParams, Push, COMPLIANT_SUBSTEP, RIGID_SUBSTEP};
use crate::{Leg, Model};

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
