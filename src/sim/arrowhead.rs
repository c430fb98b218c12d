//! Solving M x = b for the joint-space inertia of the quadruped (plus contact terms that keep its
//! pattern) by block elimination of the legs.
//!
//! The robot is a tree: the body, then four 3-joint legs that are not each other's ancestors,
//! so the leg-leg blocks of M between different legs are zero ("arrowhead" pattern). A term
//! J_j^T G J_j of foot j only touches the body and leg j, so it keeps the pattern. Eliminating
//! each leg's 3x3 block (Cholesky) leaves a 6x6 Schur complement on the body: a few hundred
//! flops instead of the dense 18x18 factorization.

use nalgebra::{Matrix3, SMatrix, Vector3, Vector6};

use crate::dynamics::{MatrixV, VectorQ};
use crate::{Leg, JOINTS_PER_LEG, N_BASE};

/// x with A x = b, reading only the body rows, the diagonal leg blocks and the body-leg blocks
/// of the symmetric positive definite `a` (its leg-leg blocks between different legs must be
/// zero). `None` if a block is not positive definite.
pub fn solve(a: &MatrixV, b: &VectorQ) -> Option<VectorQ> {
    let mut schur: SMatrix<f64, N_BASE, N_BASE> = a.fixed_view::<N_BASE, N_BASE>(0, 0).into_owned();
    let mut c: Vector6<f64> = b.fixed_rows::<N_BASE>(0).into_owned();
    let mut x_legs = [SMatrix::<f64, JOINTS_PER_LEG, N_BASE>::zeros(); 4];
    let mut y_legs = [Vector3::<f64>::zeros(); 4];
    for leg in Leg::ALL {
        let r = leg.first_coordinate();
        let all: Matrix3<f64> = a
            .fixed_view::<JOINTS_PER_LEG, JOINTS_PER_LEG>(r, r)
            .into_owned();
        let alb: SMatrix<f64, JOINTS_PER_LEG, N_BASE> =
            a.fixed_view::<JOINTS_PER_LEG, N_BASE>(r, 0).into_owned();
        let chol = all.cholesky()?;
        let x = chol.solve(&alb);
        let y = chol.solve(&b.fixed_rows::<JOINTS_PER_LEG>(r).into_owned());
        schur -= alb.transpose() * x;
        c -= alb.transpose() * y;
        x_legs[leg.index()] = x;
        y_legs[leg.index()] = y;
    }
    let xb = schur.cholesky()?.solve(&c);
    let mut out = VectorQ::zeros();
    out.fixed_rows_mut::<N_BASE>(0).copy_from(&xb);
    for leg in Leg::ALL {
        let j = leg.index();
        out.fixed_rows_mut::<JOINTS_PER_LEG>(leg.first_coordinate())
            .copy_from(&(y_legs[j] - x_legs[j] * xb));
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn agrees_with_the_dense_cholesky() {
        // An SPD matrix with the arrowhead pattern: B B^T + 1 restricted to the pattern.
        let mut a = MatrixV::from_fn(|i, j| ((i * 7 + j * 3) as f64).sin() * 0.3);
        a = a * a.transpose();
        for i in 0..18usize {
            for j in 0..18usize {
                let (li, lj) = (
                    i.checked_sub(6).map(|k| k / 3),
                    j.checked_sub(6).map(|k| k / 3),
                );
                if let (Some(li), Some(lj)) = (li, lj) {
                    if li != lj {
                        a[(i, j)] = 0.0;
                    }
                }
            }
            a[(i, i)] += 5.0;
        }
        let b = VectorQ::from_fn(|i, _| (i as f64 * 1.3).cos());
        let dense = a.cholesky().unwrap().solve(&b);
        let x = solve(&a, &b).unwrap();
        assert!(
            (x - dense).norm() < 1e-12 * dense.norm(),
            "{:e}",
            (x - dense).norm()
        );
        assert!((a * x - b).norm() < 1e-12);
    }
}
