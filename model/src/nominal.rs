//! The nominal standing pose (docs/method.md section 1, and docs/robots.md for imported robots): body frame at (0, 0, base_height), level,
//! each leg at the joint angles that put its foot's contact point (the bottom of the foot
//! sphere) on the ground (z = 0) where the file's `nominal_angles` put it horizontally.
//!
//! The file's angles come from a robot's standing pose (an SRDF, or the paper's stance), so they
//! put the four feet on the ground only to the precision they were written with; the solve moves
//! each leg by the little that makes its foot touch exactly, and refuses a correction larger
//! than [`MAX_NOMINAL_CORRECTION`], which means the height and the angles disagree.
//!
//! It is solved once, when a model file is validated, so that a model whose stance cannot be
//! reached is rejected with the field to change, and every user of a [`Model`](crate::Model)
//! gets the stance without a fallible call. With the body level, a leg's kinematics are those of
//! its own 3-joint chain hung from the body frame, so the solve needs no tree: it is a damped
//! Newton iteration per leg on the chain below.

use nalgebra::{Matrix3, Rotation3, Unit, Vector3};

use crate::{LegModel, JOINTS_PER_LEG, JOINT_NAMES, LEG_NAMES};

/// Why the nominal stance of a model could not be found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NominalError {
    /// The foot cannot be brought to the ground at the nominal height.
    #[error("leg {leg}: the foot cannot reach the ground at this height (inverse kinematics left a foot error of {residual:e} m after {iterations} iterations)")]
    Unreachable {
        /// Leg name (`LF`, ...).
        leg: &'static str,
        /// Foot position error left (m).
        residual: f64,
        /// Newton iterations done.
        iterations: usize,
    },
    /// Reaching the ground needs joint angles far from the file's nominal angles.
    #[error(
        "leg {leg}: putting the foot on the ground at the nominal height moves the {joint} angle by {correction} rad from nominal_angles (at most {max} rad): the base height and the nominal angles disagree"
    )]
    FarFromNominal {
        /// Leg name.
        leg: &'static str,
        /// Joint name (`HAA`, `HFE`, `KFE`) moved the most.
        joint: &'static str,
        /// How far it moved (rad).
        correction: f64,
        /// [`MAX_NOMINAL_CORRECTION`].
        max: f64,
    },
    /// A joint angle of the solution is outside the joint's limits.
    #[error(
        "leg {leg}: the nominal {joint} angle {angle} rad is outside its limits [{lower}, {upper}]"
    )]
    OutOfLimits {
        /// Leg name.
        leg: &'static str,
        /// Joint name (`HAA`, `HFE`, `KFE`).
        joint: &'static str,
        /// The angle found (rad).
        angle: f64,
        /// Lower position limit (rad).
        lower: f64,
        /// Upper position limit (rad).
        upper: f64,
    },
}

impl NominalError {
    /// Index of the leg in [`LEG_NAMES`].
    pub fn leg_index(&self) -> usize {
        let leg = match self {
            NominalError::Unreachable { leg, .. }
            | NominalError::FarFromNominal { leg, .. }
            | NominalError::OutOfLimits { leg, .. } => *leg,
        };
        LEG_NAMES.iter().position(|l| *l == leg).unwrap_or(0)
    }
}

/// Largest change of a joint angle (rad) from the file's `nominal_angles` that the stance solve
/// accepts: enough for angles written to a few digits, far less than a different posture.
pub const MAX_NOMINAL_CORRECTION: f64 = 0.1;
/// Largest foot position error (m) accepted as converged.
pub const IK_TOLERANCE: f64 = 1e-13;
const MAX_ITERATIONS: usize = 100;
/// Levenberg-Marquardt damping (m^2): keeps steps bounded near a singular leg; negligible at a
/// regular solution (convergence stays practically quadratic).
const DAMPING: f64 = 1e-12;

/// Foot position in the body frame and the 3x3 leg Jacobian (body frame) at joint angles `q`.
pub(crate) fn leg_chain(leg: &LegModel, q: &[f64; JOINTS_PER_LEG]) -> (Vector3<f64>, Matrix3<f64>) {
    let mut rotation = Matrix3::identity();
    let mut position = Vector3::zeros();
    let mut joints = [(Vector3::zeros(), Vector3::zeros()); JOINTS_PER_LEG];
    for j in 0..JOINTS_PER_LEG {
        position += rotation * leg.origins[j];
        let axis = rotation * leg.axes[j];
        joints[j] = (position, axis);
        rotation *= Rotation3::from_axis_angle(&Unit::new_unchecked(leg.axes[j]), q[j]).matrix();
    }
    let foot = position + rotation * leg.foot;
    let jacobian = Matrix3::from_columns(&joints.map(|(p, a)| a.cross(&(foot - p))));
    (foot, jacobian)
}

/// The nominal joint angles of every leg (rows in leg order, HAA, HFE, KFE).
pub(crate) fn solve(
    legs: &[LegModel; crate::N_LEGS],
    base_height: f64,
) -> Result<[[f64; JOINTS_PER_LEG]; crate::N_LEGS], NominalError> {
    let mut angles = [[0.0; JOINTS_PER_LEG]; crate::N_LEGS];
    for (i, leg) in legs.iter().enumerate() {
        let name = LEG_NAMES[i];
        let start = leg.nominal_angles;
        // The ground, z = 0 in the world, is z = -base_height in the (level) body frame; the
        // sphere's centre is its radius above the ground.
        let (foot, _) = leg_chain(leg, &start);
        let target = Vector3::new(foot.x, foot.y, -base_height + leg.foot_radius);
        let mut q = start;
        solve_leg(leg, name, &target, &mut q)?;
        let (joint, correction) = (0..JOINTS_PER_LEG)
            .map(|j| (j, (q[j] - start[j]).abs()))
            .fold((0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
        if correction > MAX_NOMINAL_CORRECTION {
            return Err(NominalError::FarFromNominal {
                leg: name,
                joint: JOINT_NAMES[joint],
                correction,
                max: MAX_NOMINAL_CORRECTION,
            });
        }
        for (j, &angle) in q.iter().enumerate() {
            let [lower, upper] = leg.position_limits[j];
            if !(lower..=upper).contains(&angle) {
                return Err(NominalError::OutOfLimits {
                    leg: name,
                    joint: JOINT_NAMES[j],
                    angle,
                    lower,
                    upper,
                });
            }
        }
        angles[i] = q;
    }
    Ok(angles)
}

/// Moves the leg's joints until its foot is at `target` (body frame): damped Newton steps
/// (J^T J + lambda 1) dq = J^T e with step halving while the error grows.
fn solve_leg(
    leg: &LegModel,
    name: &'static str,
    target: &Vector3<f64>,
    q: &mut [f64; JOINTS_PER_LEG],
) -> Result<(), NominalError> {
    let error = |q: &[f64; JOINTS_PER_LEG]| target - leg_chain(leg, q).0;
    let mut e = error(q);
    for _ in 0..MAX_ITERATIONS {
        if e.norm() <= IK_TOLERANCE {
            return Ok(());
        }
        let (_, jl) = leg_chain(leg, q);
        let normal = jl.transpose() * jl + Matrix3::identity() * DAMPING;
        let Some(step) = normal.cholesky().map(|c| c.solve(&(jl.transpose() * e))) else {
            break;
        };
        let mut scale = 1.0;
        loop {
            let trial: [f64; JOINTS_PER_LEG] = std::array::from_fn(|k| q[k] + scale * step[k]);
            let e_trial = error(&trial);
            if e_trial.norm() < e.norm() || scale < 1e-6 {
                *q = trial;
                e = e_trial;
                break;
            }
            scale *= 0.5;
        }
    }
    if e.norm() <= IK_TOLERANCE {
        Ok(())
    } else {
        Err(NominalError::Unreachable {
            leg: name,
            residual: e.norm(),
            iterations: MAX_ITERATIONS,
        })
    }
}
