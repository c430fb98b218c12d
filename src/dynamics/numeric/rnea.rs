//! The recursive Newton-Euler algorithm (Featherstone 2008, table 5.1): inverse dynamics
//! tau = M(q) a + h(q, v) of the tree, with gravity as a fictitious upward base acceleration.

use nalgebra::Vector3;

use super::spatial::{Force, Motion};
use super::tree::{Tree, N_BODIES};
use crate::dynamics::VectorQ;

/// The generalised forces that produce acceleration `a` at state (`q`, `v`), gravity `gravity`
/// (m/s^2) acting along -z of the world.
pub fn rnea(tree: &Tree, q: &VectorQ, v: &VectorQ, a: &VectorQ, gravity: f64) -> VectorQ {
    let x = tree.parent_transforms(q);
    let base_acceleration = Motion::new(Vector3::zeros(), Vector3::new(0.0, 0.0, gravity));
    let mut vel = [Motion::zero(); N_BODIES];
    let mut acc = [Motion::zero(); N_BODIES];
    let mut f = [Force::zero(); N_BODIES];

    for i in 0..N_BODIES {
        let s = tree.joint[i].motion_subspace();
        let vj = s * v[i];
        let (vp, ap) = match tree.parent[i] {
            Some(p) => (vel[p], acc[p]),
            None => (Motion::zero(), base_acceleration),
        };
        vel[i] = x[i].apply_motion(&vp) + vj;
        acc[i] = x[i].apply_motion(&ap) + s * a[i] + vel[i].cross_motion(&vj);
        let inertia = &tree.inertia[i];
        f[i] = inertia * &acc[i] + vel[i].cross_force(&(inertia * &vel[i]));
    }

    let mut tau = VectorQ::zeros();
    for i in (0..N_BODIES).rev() {
        tau[i] = tree.joint[i].motion_subspace().dot(&f[i]);
        if let Some(p) = tree.parent[i] {
            let fp = x[i].transpose_apply_force(&f[i]);
            f[p] += fp;
        }
    }
    tau
}
