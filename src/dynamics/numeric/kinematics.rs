//! Forward kinematics: world poses of the links, foot positions, the world-frame foot-tip
//! velocity Jacobians and the foot-tip bias acceleration Jdot v.

use nalgebra::{Matrix3, SMatrix, Vector3};

use super::spatial::Motion;
use super::tree::{JointKind, Tree, N_BODIES};
use crate::dynamics::{FootJacobians, FootPositions, FootVector, VectorQ};
use crate::{Leg, N_BASE, N_LEGS};

/// The world pose of every link frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkPoses {
    /// Orientation: link coordinates to world coordinates.
    pub rotation: [Matrix3<f64>; N_BODIES],
    /// Origin in the world.
    pub position: [Vector3<f64>; N_BODIES],
}

/// World poses of all links at `q`.
pub fn link_poses(tree: &Tree, q: &VectorQ) -> LinkPoses {
    let mut rotation = [Matrix3::identity(); N_BODIES];
    let mut position = [Vector3::zeros(); N_BODIES];
    for i in 0..N_BODIES {
        let x = tree.parent_transform(i, q[i]);
        let (rp, pp) = match tree.parent[i] {
            Some(p) => (rotation[p], position[p]),
            None => (Matrix3::identity(), Vector3::zeros()),
        };
        rotation[i] = rp * x.rotation.transpose();
        position[i] = pp + rp * x.translation;
    }
    LinkPoses { rotation, position }
}

/// World position of `leg`'s foot, given the link poses.
pub fn foot_position(tree: &Tree, poses: &LinkPoses, leg: Leg) -> Vector3<f64> {
    let b = Tree::foot_body(leg);
    poses.position[b] + poses.rotation[b] * tree.foot[leg.index()]
}

/// World positions of the four feet (column j = `Leg::ALL[j]`).
pub fn foot_positions(tree: &Tree, q: &VectorQ, p: &mut FootPositions) {
    let poses = link_poses(tree, q);
    for leg in Leg::ALL {
        p.set_column(leg.index(), &foot_position(tree, &poses, leg));
    }
}

/// The world-frame foot-tip velocity Jacobians, rows 3j..3j+3 = `Leg::ALL[j]`: column i is the
/// foot velocity due to a unit rate of joint i (axis for a prismatic joint, axis × lever arm for a
/// revolute one, both in the world).
pub fn foot_jacobians(tree: &Tree, q: &VectorQ, jac: &mut FootJacobians) {
    let poses = link_poses(tree, q);
    jac.fill(0.0);
    for leg in Leg::ALL {
        let tip = foot_position(tree, &poses, leg);
        for i in 0..N_BODIES {
            if !Tree::supports_foot(i, leg) {
                continue;
            }
            let axis = poses.rotation[i] * tree.joint[i].axis();
            let column = match tree.joint[i] {
                JointKind::Prismatic(_) => axis,
                JointKind::Revolute(_) => axis.cross(&(tip - poses.position[i])),
            };
            jac.fixed_view_mut::<3, 1>(3 * leg.index(), i)
                .copy_from(&column);
        }
    }
}

/// Jdot(q, v) v: the classical (world-frame) acceleration of each foot tip at zero qdd, without
/// gravity, from the spatial velocity and bias-acceleration recursion.
pub fn foot_jdot_v(tree: &Tree, q: &VectorQ, v: &VectorQ, out: &mut FootVector) {
    let x = tree.parent_transforms(q);
    let poses = link_poses(tree, q);
    let mut vel = [Motion::zero(); N_BODIES];
    let mut acc = [Motion::zero(); N_BODIES];
    for i in 0..N_BODIES {
        let vj = tree.joint[i].motion_subspace() * v[i];
        let (vp, ap) = match tree.parent[i] {
            Some(p) => (vel[p], acc[p]),
            None => (Motion::zero(), Motion::zero()),
        };
        vel[i] = x[i].apply_motion(&vp) + vj;
        acc[i] = x[i].apply_motion(&ap) + vel[i].cross_motion(&vj);
    }
    for leg in Leg::ALL {
        let b = Tree::foot_body(leg);
        let r = tree.foot[leg.index()];
        let velocity = vel[b].linear_at(&r);
        let classical = acc[b].linear_at(&r) + vel[b].angular.cross(&velocity);
        out.fixed_rows_mut::<3>(3 * leg.index())
            .copy_from(&(poses.rotation[b] * classical));
    }
}

/// J_L,j = dP_tip,j / dq_L,j: the 3x3 block of `leg`'s own joints.
pub fn leg_jacobian(jac: &FootJacobians, leg: Leg) -> Matrix3<f64> {
    jac.fixed_view::<3, 3>(3 * leg.index(), leg.first_coordinate())
        .into_owned()
}

/// J_b,j = dP_tip,j / dx_b: the 3x6 block of the body coordinates.
pub fn body_jacobian(jac: &FootJacobians, leg: Leg) -> SMatrix<f64, 3, N_BASE> {
    jac.fixed_view::<3, N_BASE>(3 * leg.index(), 0).into_owned()
}

/// det J_L,j of every leg.
pub fn leg_jacobian_determinants(jac: &FootJacobians) -> [f64; N_LEGS] {
    let mut d = [0.0; N_LEGS];
    for leg in Leg::ALL {
        d[leg.index()] = leg_jacobian(jac, leg).determinant();
    }
    d
}
