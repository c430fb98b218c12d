//! What a simulation records: one [`Sample`] per control tick, and the facts about the run
//! ([`RunInfo`]) that the time series, the summary and the plots need.

use nalgebra::{Vector2, Vector3};

use crate::controller::{QpStatus, SupportPolygon, Torques};
use crate::dynamics::{FootPositions, VectorQ};
use crate::{ContactSet, N_LEGS};

/// One control tick: the state at its start, the command computed from it, and what the plant
/// did over the tick. `f64::NAN` marks a value that does not exist at this tick (an
/// acceleration of a stance leg's joint, a swing target of a stance foot, an undefined COP).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time at the start of the tick (s).
    pub t: f64,
    /// Measured configuration and velocity.
    pub q: VectorQ,
    pub v: VectorQ,
    /// The desired configuration, velocity and feed-forward acceleration (body rows; the
    /// swing legs follow `swing_target`).
    pub q_des: VectorQ,
    pub v_des: VectorQ,
    /// The joint torques applied over the tick.
    pub tau: Torques,
    /// The gait's stance set (what the controller was told).
    pub contacts: ContactSet,
    /// The feet the plant had on the ground at the end of the tick.
    pub plant_contacts: ContactSet,
    /// Foot positions at the start of the tick (world).
    pub feet: FootPositions,
    /// The plant's contact forces over the tick (world, ground on robot; column per leg).
    pub force: FootPositions,
    /// The controller's contact forces (QP or pseudo-inverse).
    pub force_cmd: FootPositions,
    /// |F_t| / F_z of each foot's plant force (NaN for a swing foot).
    pub friction_ratio: [f64; N_LEGS],
    /// Horizontal slip of each foot from its touch-down point (compliant plant).
    pub slip: [f64; N_LEGS],
    /// The plant reported a (would-be) slip of this foot.
    pub slipping: [bool; N_LEGS],
    /// The plant reported a (would-be) lift-off of this foot.
    pub lift_off: [bool; N_LEGS],
    /// Centre of pressure of the plant's forces (world x, y).
    pub cop: Vector2<f64>,
    /// Centre of pressure of the controller's forces.
    pub cop_cmd: Vector2<f64>,
    /// Signed distance of `cop` inside the (unshrunk) support polygon of `contacts` (m).
    pub cop_margin: f64,
    /// The support polygon of `contacts` at the controller's foot positions, shrunk by the
    /// controller's margin.
    pub support: SupportPolygon,
    /// Desired (PD law) and admissible (QP) accelerations, in the full 18-coordinate layout:
    /// the body rows, and the joint rows of the swing legs; NaN on the stance legs' joints.
    pub qdd_des: VectorQ,
    pub qdd_adm: VectorQ,
    /// The swing foot's target position (NaN for a stance foot).
    pub swing_target: [Vector3<f64>; N_LEGS],
    /// Desired and admissible foot accelerations of the swing feet (NaN for a stance foot).
    pub tip_acc_des: [Vector3<f64>; N_LEGS],
    pub tip_acc_adm: [Vector3<f64>; N_LEGS],
    /// How the controller's tick went.
    pub status: QpStatus,
    pub iterations: u32,
    /// QP solve time (us; the whole tick for the pseudo-inverse controller).
    pub solve_us: f64,
    /// Wall time of the controller's tick (us).
    pub tick_us: f64,
}

/// The facts of a run the outputs need besides the samples.
#[derive(Debug, Clone, PartialEq)]
pub struct RunInfo {
    pub scenario: String,
    pub description: String,
    pub plant: &'static str,
    pub controller: &'static str,
    /// Simulated duration (s) and control period (s).
    pub duration: f64,
    pub control_period: f64,
    /// The plant's integration step (s).
    pub substep: f64,
    /// Friction coefficient of the feet (the slip limit).
    pub mu: f64,
    /// The inscribed pyramid's mu / sqrt(2) when the controller uses it, else mu.
    pub mu_controller: f64,
    /// The push window (start, end), if there is a push, and its force.
    pub push: Option<(f64, f64)>,
    pub push_force: Vector3<f64>,
    /// The recovery criteria.
    pub window: f64,
    pub position_tolerance: f64,
    pub angle_tolerance: f64,
    pub max_slip: f64,
    /// Whether any leg swings (walking plots).
    pub walking: bool,
    /// Wall time of the simulation loop (s).
    pub wall_time: f64,
    /// Why the run stopped early, if it did.
    pub failure: Option<String>,
}
