//! The kinematic tree of the robot, built from a [`Model`].
//!
//! Body (and joint) `i` is coordinate `i` of q: six root joints PX, PY, PZ (prismatic along the
//! world axes), RZ, RY, RX (revolute) with massless links between them, the main body on RX
//! (index 5), then per leg, in [`Leg`] order, HAA, HFE, KFE. The frame of joint `i` is its
//! parent's frame translated by `origin[i]` (parent coordinates), then rotated (revolute) or
//! shifted (prismatic) along the unit `axis[i]` by `q[i]`. Composed, the root chain gives the
//! body position (x, y, z) and orientation Rz(yaw) Ry(pitch) Rx(roll).

use nalgebra::Vector3;

use super::spatial::{axis_angle, Motion, SpatialInertia, Transform};
use crate::dynamics::VectorQ;
use crate::{Leg, Model, JOINTS_PER_LEG, NV, N_BASE, N_LEGS};

/// Number of bodies (= joints = coordinates) of the tree.
pub const N_BODIES: usize = NV;
/// Index of the main body (on the RX root joint).
pub const BODY: usize = N_BASE - 1;

/// A one-degree-of-freedom joint with a fixed unit axis in its own frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JointKind {
    /// Translation along the unit axis by q (m).
    Prismatic(Vector3<f64>),
    /// Right-handed rotation about the unit axis by q (rad).
    Revolute(Vector3<f64>),
}

impl JointKind {
    /// The unit axis, in the joint's frame (equal in the parent's frame after `origin`).
    pub fn axis(&self) -> Vector3<f64> {
        match *self {
            JointKind::Prismatic(a) | JointKind::Revolute(a) => a,
        }
    }

    /// The motion subspace S (a single column).
    pub fn motion_subspace(&self) -> Motion {
        match *self {
            JointKind::Prismatic(a) => Motion::new(Vector3::zeros(), a),
            JointKind::Revolute(a) => Motion::new(a, Vector3::zeros()),
        }
    }

    /// The joint transform X_J(q) from the (translated) parent frame to the joint frame.
    pub fn transform(&self, q: f64) -> Transform {
        match *self {
            JointKind::Prismatic(a) => Transform::translation(a * q),
            JointKind::Revolute(a) => Transform::rotation(axis_angle(&a, q)),
        }
    }
}

/// The robot as a kinematic tree with a spatial inertia per body.
#[derive(Debug, Clone, PartialEq)]
pub struct Tree {
    /// Parent body of each body; `None` for the world (only body 0).
    pub parent: [Option<usize>; N_BODIES],
    /// The joint of each body, between it and its parent.
    pub joint: [JointKind; N_BODIES],
    /// Origin of each joint frame in its parent's frame at zero joint angle.
    pub origin: [Vector3<f64>; N_BODIES],
    /// Spatial inertia of each body in its own frame.
    pub inertia: [SpatialInertia; N_BODIES],
    /// The foot point of each leg, in that leg's KFE frame.
    pub foot: [Vector3<f64>; N_LEGS],
}

impl Tree {
    /// The tree of `model`: the root chain, the body's inertia on the RX joint, and each leg's
    /// joints, links and foot point as the model file gives them (axes normalized).
    pub fn from_model(model: &Model) -> Self {
        let mut parent = [None; N_BODIES];
        let mut joint = [JointKind::Revolute(Vector3::x()); N_BODIES];
        let mut origin = [Vector3::zeros(); N_BODIES];
        let mut inertia = [SpatialInertia::zero(); N_BODIES];
        let mut foot = [Vector3::zeros(); N_LEGS];

        let e = [Vector3::x(), Vector3::y(), Vector3::z()];
        for i in 0..3 {
            joint[i] = JointKind::Prismatic(e[i]);
            joint[5 - i] = JointKind::Revolute(e[i]);
        }
        for (i, p) in parent.iter_mut().enumerate().take(N_BASE).skip(1) {
            *p = Some(i - 1);
        }
        let b = &model.body.inertial;
        inertia[BODY] = SpatialInertia::from_com(b.mass, &b.com, &b.inertia);

        for leg in Leg::ALL {
            let lm = &model.legs[leg.index()];
            let first = leg.first_coordinate();
            for k in 0..JOINTS_PER_LEG {
                let i = first + k;
                parent[i] = Some(if k == 0 { BODY } else { i - 1 });
                joint[i] = JointKind::Revolute(lm.axes[k].normalize());
                origin[i] = lm.origins[k];
                let l = &lm.links[k];
                inertia[i] = SpatialInertia::from_com(l.mass, &l.com, &l.inertia);
            }
            foot[leg.index()] = lm.foot;
        }
        Tree {
            parent,
            joint,
            origin,
            inertia,
            foot,
        }
    }

    /// The body carrying `leg`'s foot (its KFE link).
    pub fn foot_body(leg: Leg) -> usize {
        leg.first_coordinate() + JOINTS_PER_LEG - 1
    }

    /// Whether body `i` lies on the path from the root to the foot of `leg` (inclusive).
    pub fn supports_foot(i: usize, leg: Leg) -> bool {
        i < N_BASE || (leg.first_coordinate()..=Self::foot_body(leg)).contains(&i)
    }

    /// `i X λ(i)`: the transform from the parent of body `i` to body `i` at joint angle `q`
    /// (the translation by `origin[i]`, then the joint transform).
    pub fn parent_transform(&self, i: usize, q: f64) -> Transform {
        match self.joint[i] {
            JointKind::Prismatic(a) => Transform::translation(self.origin[i] + a * q),
            JointKind::Revolute(a) => Transform {
                rotation: axis_angle(&a, q).transpose(),
                translation: self.origin[i],
            },
        }
    }

    /// [`Self::parent_transform`] of every body.
    pub fn parent_transforms(&self, q: &VectorQ) -> [Transform; N_BODIES] {
        let mut x = [Transform::identity(); N_BODIES];
        for (i, xi) in x.iter_mut().enumerate() {
            *xi = self.parent_transform(i, q[i]);
        }
        x
    }

    /// Total mass of the tree.
    pub fn total_mass(&self) -> f64 {
        self.inertia.iter().map(|i| i.mass).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parent_transform_is_the_translation_then_the_joint_transform() {
        let model =
            Model::from_file(concat!(env!("CARGO_MANIFEST_DIR"), "/models/starleth.toml")).unwrap();
        let tree = Tree::from_model(&model);
        for i in 0..N_BODIES {
            let q = 0.3 + 0.1 * i as f64;
            let expected = tree.joint[i]
                .transform(q)
                .compose(&Transform::translation(tree.origin[i]));
            let x = tree.parent_transform(i, q);
            assert!(
                (x.motion_matrix() - expected.motion_matrix()).norm() < 1e-15,
                "{i}"
            );
        }
        assert_eq!(tree.parent[0], None);
        assert!((1..N_BODIES).all(|i| tree.parent[i].unwrap() < i));
        assert!((tree.total_mass() - model.total_mass()).abs() < 1e-12);
    }
}
