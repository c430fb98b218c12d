//! Inverse kinematics of the nominal standing pose (SPEC section 1): body at
//! (0, 0, base_height), level, each foot on the ground (z = 0) directly below its hip (the HAA
//! joint), every knee bent with the sign `model.nominal.kfe_sign`.

use nalgebra::{Matrix3, Vector3};

use super::kinematics::{foot_jacobians, foot_position, leg_jacobian, link_poses};
use super::tree::Tree;
use crate::dynamics::{FootJacobians, VectorQ};
use crate::{Joint, Leg, Model, JOINTS_PER_LEG};

/// Why the nominal configuration could not be found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IkError {
    #[error("leg {leg}: nominal-stance inverse kinematics did not converge (foot error {residual:e} m after {iterations} iterations)")]
    NoConvergence {
        leg: Leg,
        residual: f64,
        iterations: usize,
    },
    #[error(
        "leg {leg}: the nominal knee angle {kfe} rad does not have the model's sign {kfe_sign}"
    )]
    KneeSign { leg: Leg, kfe: f64, kfe_sign: f64 },
    #[error(
        "leg {leg}: the nominal {joint} angle {angle} rad is outside its limits [{lower}, {upper}]"
    )]
    OutOfLimits {
        leg: Leg,
        joint: Joint,
        angle: f64,
        lower: f64,
        upper: f64,
    },
}

/// Largest foot position error (m) accepted as converged.
pub const IK_TOLERANCE: f64 = 1e-13;
const MAX_ITERATIONS: usize = 100;
/// Levenberg-Marquardt damping (m^2): keeps steps bounded near a singular leg; negligible at a
/// regular solution (convergence stays practically quadratic).
const DAMPING: f64 = 1e-12;
/// The initial knee bend (rad), with the model's sign; the hip flexes by minus half of it so the
/// first guess has the foot roughly below the hip.
const INITIAL_KNEE: f64 = 1.0;

/// The nominal standing configuration q (18-vector): body at (0, 0, base_height), level, feet at
/// z = 0 directly below the hips, knees with the sign `model.nominal.kfe_sign`, found by damped
/// Newton iterations on each leg.
pub fn nominal_configuration(model: &Model) -> Result<VectorQ, IkError> {
    let tree = Tree::from_model(model);
    let mut q = VectorQ::zeros();
    q[2] = model.nominal.base_height;
    let sign = model.nominal.kfe_sign;
    for leg in Leg::ALL {
        let hip = Vector3::new(0.0, 0.0, model.nominal.base_height) + model.leg(leg).origins[0];
        let target = Vector3::new(hip.x, hip.y, 0.0);
        let first = leg.first_coordinate();
        q[first + Joint::KFE.index()] = sign * INITIAL_KNEE;
        q[first + Joint::HFE.index()] = -0.5 * sign * INITIAL_KNEE;
        solve_leg(&tree, leg, &target, &mut q)?;

        let kfe = q[first + Joint::KFE.index()];
        if kfe.is_nan() || kfe * sign <= 0.0 {
            return Err(IkError::KneeSign {
                leg,
                kfe,
                kfe_sign: sign,
            });
        }
        for joint in Joint::ALL {
            let angle = q[first + joint.index()];
            let [lower, upper] = model.position_limits(leg, joint);
            if !(lower..=upper).contains(&angle) {
                return Err(IkError::OutOfLimits {
                    leg,
                    joint,
                    angle,
                    lower,
                    upper,
                });
            }
        }
    }
    Ok(q)
}

fn foot_error(tree: &Tree, leg: Leg, target: &Vector3<f64>, q: &VectorQ) -> Vector3<f64> {
    target - foot_position(tree, &link_poses(tree, q), leg)
}

/// Moves `leg`'s joints in `q` until its foot is at `target` (world): damped Newton steps
/// (J^T J + lambda 1) dq = J^T e with step halving while the error grows.
fn solve_leg(tree: &Tree, leg: Leg, target: &Vector3<f64>, q: &mut VectorQ) -> Result<(), IkError> {
    let first = leg.first_coordinate();
    let mut jac = FootJacobians::zeros();
    let mut e = foot_error(tree, leg, target, q);
    for _ in 0..MAX_ITERATIONS {
        if e.norm() <= IK_TOLERANCE {
            return Ok(());
        }
        foot_jacobians(tree, q, &mut jac);
        let jl = leg_jacobian(&jac, leg);
        let normal = jl.transpose() * jl + Matrix3::identity() * DAMPING;
        let Some(step) = normal.cholesky().map(|c| c.solve(&(jl.transpose() * e))) else {
            break;
        };
        let mut scale = 1.0;
        loop {
            let mut trial = *q;
            for k in 0..JOINTS_PER_LEG {
                trial[first + k] += scale * step[k];
            }
            let e_trial = foot_error(tree, leg, target, &trial);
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
        Err(IkError::NoConvergence {
            leg,
            residual: e.norm(),
            iterations: MAX_ITERATIONS,
        })
    }
}
