//! The composite-rigid-body algorithm (Featherstone 2008, table 6.2): the joint-space inertia
//! matrix M(q) of the tree.

use super::spatial::SpatialInertia;
use super::tree::{Tree, N_BODIES};
use crate::dynamics::{MatrixV, VectorQ};

/// Writes M(q) into `m` (every element).
pub fn crba(tree: &Tree, q: &VectorQ, m: &mut MatrixV) {
    let x = tree.parent_transforms(q);
    let mut composite: [SpatialInertia; N_BODIES] = tree.inertia;
    for i in (0..N_BODIES).rev() {
        if let Some(p) = tree.parent[i] {
            let ic = x[i].transpose_apply_inertia(&composite[i]);
            composite[p] += ic;
        }
    }

    m.fill(0.0);
    for i in 0..N_BODIES {
        let si = tree.joint[i].motion_subspace();
        let mut f = &composite[i] * &si;
        m[(i, i)] = si.dot(&f);
        let mut j = i;
        while let Some(p) = tree.parent[j] {
            f = x[j].transpose_apply_force(&f);
            j = p;
            let mij = tree.joint[j].motion_subspace().dot(&f);
            m[(i, j)] = mij;
            m[(j, i)] = mij;
        }
    }
}
