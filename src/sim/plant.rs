//! The interface shared by the two plants: the state, one step under given joint torques and
//! push, and what the ground did during the step.

use nalgebra::{SVector, Vector3};

use super::{Push, SimError};
use crate::dynamics::VectorQ;
use crate::finite::first_non_finite;
use crate::{ContactSet, Joint, Leg, JOINTS_PER_LEG, N_LEGS};

/// Joint torques, in the order of q_L (LF, RF, LH, RH; HAA, HFE, KFE), N m.
pub type JointTorques = SVector<f64, 12>;

/// What one foot's contact did during a step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FootReport {
    /// Whether the foot is on the ground at the end of the step (rigid plant: in the stance
    /// set).
    pub contact: bool,
    /// Contact force, world frame, ground on robot (N). Rigid plant: the force the pinned foot
    /// needs, reconstructed from the equations of motion. Compliant plant: the mean force over
    /// the step (its impulse divided by the step).
    pub force: Vector3<f64>,
    /// |F_t| / F_z of `force` (0 with no force, infinite with a tangential force and F_z <= 0).
    pub friction_ratio: f64,
    /// Rigid plant: the foot would slip (|F_t| > mu F_z). Compliant plant: the foot slid (its
    /// friction force was on the cone) during at least one substep.
    pub slipping: bool,
    /// Rigid plant: the foot would lift off (F_z < 0). Compliant plant: the foot was on the
    /// ground at the start of the step and lost contact during it.
    pub lift_off: bool,
    /// Horizontal distance (m) of the foot from the point where it touched down (or where it
    /// stood at the start), at the end of the step; 0 off the ground and on the rigid plant.
    pub slip: f64,
}

impl FootReport {
    /// The report of a foot with force `force`; the flags and the slip are left false / zero.
    pub fn with_force(contact: bool, force: Vector3<f64>) -> Self {
        FootReport {
            contact,
            force,
            friction_ratio: friction_ratio(&force),
            ..FootReport::default()
        }
    }
}

/// |F_t| / F_z, 0 for a zero force, infinite when F_z <= 0 with a tangential force.
pub fn friction_ratio(f: &Vector3<f64>) -> f64 {
    let ft = f.x.hypot(f.y);
    if ft == 0.0 && f.z >= 0.0 {
        0.0
    } else if f.z > 0.0 {
        ft / f.z
    } else {
        f64::INFINITY
    }
}

/// How many units in the last place of the robot's weight m g a reconstructed contact force
/// may be off by rounding alone: [`force_roundoff`] is this many ulps of m g.
///
/// The rigid plant reconstructs a stance foot's force from the equations of motion,
/// J_L^T F = (M qdd + h - [0; tau])_L: a difference of terms of the order of the weight (the
/// gravity load each leg carries), each rounded, then a 3 x 3 solve. When the controller has
/// unloaded the foot (F = 0 exactly in the QP), what comes back is that rounding, observed at
/// 1e-15 to 2e-14 N, i.e. up to about 100 ulps of m g for the 250 N robot. 256 ulps (5.7e-14 m g,
/// 1.4e-11 N) is above that with margin and still eleven orders of magnitude below any force
/// that matters (a real pull of 1 N, the controller's minimum normal force).
pub const FORCE_ROUNDOFF_ULPS: f64 = 256.0;

/// The magnitude below which a reconstructed contact force is rounding, not force (N):
/// [`FORCE_ROUNDOFF_ULPS`] ulps of `weight` (m g, N).
pub fn force_roundoff(weight: f64) -> f64 {
    FORCE_ROUNDOFF_ULPS * f64::EPSILON * weight.abs()
}

/// `f`, or zero if its magnitude is at most `roundoff` (see [`force_roundoff`]): a foot the
/// controller unloaded carries no force, and has neither a friction ratio nor a pull.
pub fn without_roundoff(f: Vector3<f64>, roundoff: f64) -> Vector3<f64> {
    if f.norm() <= roundoff {
        Vector3::zeros()
    } else {
        f
    }
}

/// What a step did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepReport {
    /// Time at the end of the step (s).
    pub time: f64,
    /// One report per foot, in the order of [`Leg::ALL`].
    pub feet: [FootReport; N_LEGS],
    /// Number of integration substeps taken.
    pub substeps: u32,
}

impl StepReport {
    /// The report of one foot.
    pub fn foot(&self, leg: Leg) -> &FootReport {
        &self.feet[leg.index()]
    }

    /// Whether any foot slipped (or would have).
    pub fn any_slip(&self) -> bool {
        self.feet.iter().any(|f| f.slipping)
    }

    /// Whether any foot lifted off (or would have).
    pub fn any_lift_off(&self) -> bool {
        self.feet.iter().any(|f| f.lift_off)
    }

    /// The feet on the ground at the end of the step.
    pub fn contacts(&self) -> ContactSet {
        let legs = Leg::ALL.map(|l| (l, self.feet[l.index()].contact));
        legs.iter()
            .filter(|(_, c)| *c)
            .fold(ContactSet::NONE, |s, (l, _)| s.with(*l))
    }
}

/// A simulated robot: the state q = [x, y, z, yaw, pitch, roll, q_L], v = dq/dt (docs/method.md
/// section 2), the time, and one step of the dynamics under joint torques and a push.
///
/// Steps never allocate. A failed step leaves the state as it was.
pub trait Plant {
    /// A short name (`rigid`, `compliant`, `mujoco`): the run's `plant` in its records.
    fn name(&self) -> &'static str;
    /// The ground's friction coefficient, when the plant has one of its own (the run's
    /// records then give it as the plant's mu); `None` keeps the scenario's.
    fn friction_coefficient(&self) -> Option<f64> {
        None
    }
    /// The configuration q.
    fn q(&self) -> &VectorQ;
    /// The generalized velocity v = dq/dt.
    fn v(&self) -> &VectorQ;
    /// Simulated time (s).
    fn time(&self) -> f64;
    /// The feet currently on the ground.
    fn contacts(&self) -> ContactSet;
    /// World positions of the feet's contact anchors: where each foot on the ground is held
    /// (rigid) or touched down (compliant); `None` for a foot off the ground.
    fn anchors(&self) -> [Option<Vector3<f64>>; N_LEGS];
    /// Requests the feet of `set` on the ground (a gait schedule). The rigid plant pins newly
    /// added feet where they are (a plastic impact: the momentum-consistent projection of v)
    /// and releases removed ones; the compliant plant ignores it, its ground decides.
    fn set_stance(&mut self, set: ContactSet) -> Result<(), SimError>;
    /// Advances by `dt` seconds with the joint torques `tau` held constant and `push` acting
    /// where its window overlaps the step.
    fn step(&mut self, tau: &JointTorques, push: &Push, dt: f64) -> Result<StepReport, SimError>;
}

/// A boxed plant is a plant (the simulation's built-in one is a `Box<dyn Plant>`).
impl<P: Plant + ?Sized> Plant for Box<P> {
    fn name(&self) -> &'static str {
        (**self).name()
    }
    fn q(&self) -> &VectorQ {
        (**self).q()
    }
    fn v(&self) -> &VectorQ {
        (**self).v()
    }
    fn time(&self) -> f64 {
        (**self).time()
    }
    fn contacts(&self) -> ContactSet {
        (**self).contacts()
    }
    fn anchors(&self) -> [Option<Vector3<f64>>; N_LEGS] {
        (**self).anchors()
    }
    fn set_stance(&mut self, set: ContactSet) -> Result<(), SimError> {
        (**self).set_stance(set)
    }
    fn step(&mut self, tau: &JointTorques, push: &Push, dt: f64) -> Result<StepReport, SimError> {
        (**self).step(tau, push, dt)
    }
}

/// Checks the inputs of a plant step (a positive finite `dt`, finite torques, a valid push) and
/// returns the number of equal substeps of at most `max_substep` (to a relative 1e-9) that make
/// up `dt`. `time` is the plant's time, for the error.
pub(crate) fn checked_substeps(
    tau: &JointTorques,
    push: &Push,
    dt: f64,
    max_substep: f64,
    time: f64,
) -> Result<u32, SimError> {
    if !(dt.is_finite() && dt > 0.0) {
        return Err(SimError::InvalidStep { dt });
    }
    if let Some((i, value)) = first_non_finite(tau.iter()) {
        return Err(SimError::NonFiniteTorque {
            leg: Leg::ALL[i / JOINTS_PER_LEG],
            joint: Joint::ALL[i % JOINTS_PER_LEG],
            value,
            time,
        });
    }
    if let Some(what) = push.invalid_field() {
        return Err(SimError::NonFinitePush { what, time });
    }
    Ok(((dt / max_substep) * (1.0 - 1e-9)).ceil().max(1.0) as u32)
}

/// The largest magnitude of a state element (q or v) a plant accepts at the end of a substep:
/// sqrt(f64::MAX), about 1.3e154. The dynamics terms are quadratic in v (Coriolis and
/// centrifugal terms v_i v_j), so beyond this they overflow at the next evaluation: such a
/// state is as good as infinite, and is reported at the substep that made it rather than as a
/// later, unrelated failure (a singular leg, a non-finite dynamics term in the controller).
pub const STATE_LIMIT: f64 = 1.340_780_792_994_259_7e154;

/// Checks the end of a substep: the new `q`, `v` must be finite and within [`STATE_LIMIT`],
/// the contact `forces` (columns per leg) finite. `time` is the substep's start, for the
/// error.
pub(crate) fn check_state(
    q: &VectorQ,
    v: &VectorQ,
    forces: Option<&crate::dynamics::FootPositions>,
    time: f64,
) -> Result<(), SimError> {
    let bad = |which, (coordinate, value)| SimError::NonFiniteState {
        which,
        coordinate,
        value,
        time,
    };
    let out_of_range = |x: &VectorQ| {
        x.iter()
            .enumerate()
            .find(|(_, x)| x.is_nan() || x.abs() > STATE_LIMIT)
            .map(|(i, x)| (i, *x))
    };
    if let Some(e) = out_of_range(q) {
        return Err(bad("q", e));
    }
    if let Some(e) = out_of_range(v) {
        return Err(bad("v", e));
    }
    if let Some(e) = forces.and_then(|f| first_non_finite(f.iter())) {
        return Err(bad("contact force", e));
    }
    Ok(())
}

/// The generalized applied force of a substep, [0; tau] + J_push^T F with F the push's mean
/// force over `[ta, tb]`; an error if it overflowed (a finite but huge push).
pub(crate) fn applied_force(
    q: &VectorQ,
    tau: &JointTorques,
    push: &Push,
    ta: f64,
    tb: f64,
) -> Result<VectorQ, SimError> {
    let mut applied = push.generalized_force(q, &push.mean_force(ta, tb));
    if first_non_finite(applied.iter()).is_some() {
        return Err(SimError::NonFinitePush {
            what: "generalized force",
            time: ta,
        });
    }
    for i in 0..12 {
        applied[crate::N_BASE + i] += tau[i];
    }
    Ok(applied)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The robot's weight is about 250 N; the threshold is of the order of 1e-11 N.
    const WEIGHT: f64 = 250.0;

    #[test]
    fn round_off_is_no_force_but_a_real_pull_is() {
        let tol = force_roundoff(WEIGHT);
        assert!(tol > 1e-12 && tol < 1e-10, "{tol}");
        // What the rigid plant reconstructs on an unloaded foot.
        for f in [
            Vector3::new(0.0, 0.0, 1e-15),
            Vector3::new(0.0, 0.0, -1e-15),
            Vector3::new(3e-15, -2e-15, -1.5e-14),
        ] {
            let f = without_roundoff(f, tol);
            assert_eq!(f, Vector3::zeros());
            assert_eq!(friction_ratio(&f), 0.0);
            assert!(f.z >= 0.0);
        }
        // A real pull of 1 N, with or without a tangential force, stays.
        let pull = without_roundoff(Vector3::new(0.0, 0.0, -1.0), tol);
        assert_eq!(pull.z, -1.0);
        let pull = without_roundoff(Vector3::new(0.5, 0.0, -1.0), tol);
        assert_eq!(friction_ratio(&pull), f64::INFINITY);
        // A small but real force keeps its ratio.
        let f = without_roundoff(Vector3::new(1e-3, 0.0, 4e-3), tol);
        assert_eq!(friction_ratio(&f), 0.25);
    }
}
