//! Solving A x = b for the joint-space inertia of the quadruped plus foot terms J_j^T G J_j, by
//! block elimination of the legs.
//!
//! The robot is a tree: the body, then four 3-joint legs that are not each other's ancestors,
//! so the leg-leg blocks of M between different legs are zero ("arrowhead" pattern). A term
//! J_j^T G J_j of foot j only touches the body and leg j, so it keeps the pattern. Eliminating
//! each leg's 3x3 block (Cholesky) leaves a 6x6 Schur complement on the body: a few hundred
//! flops instead of the dense 18x18 factorization. The blocks are kept in plain arrays and the
//! factorizations written out, since this runs at every substep of the compliant plant.

// Index loops are the clearest way to write small dense factorizations.
#![allow(clippy::needless_range_loop)]

use crate::dynamics::linalg::Cholesky;
use crate::dynamics::{FootJacobians, MatrixV, VectorQ};
use crate::{Leg, JOINTS_PER_LEG, N_BASE, N_LEGS};

const B: usize = N_BASE;
const L: usize = JOINTS_PER_LEG;

/// The blocks of a symmetric matrix with the arrowhead pattern: the body block, each leg's
/// diagonal block and each leg's coupling to the body. Only the lower triangles of the
/// diagonal blocks are used (and updated by [`Arrowhead::add_foot_term`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Arrowhead {
    /// A[0..6, 0..6], `body[r][c]`.
    body: [[f64; B]; B],
    /// A[leg, leg] of each leg, `legs[j][r][c]`.
    legs: [[[f64; L]; L]; N_LEGS],
    /// A[leg, 0..6] of each leg (3 x 6), `coupling[j][r][c]`.
    coupling: [[[f64; B]; L]; N_LEGS],
}

impl Arrowhead {
    /// The blocks of `a`. Its leg-leg blocks between different legs are not read (they must
    /// be zero for [`Arrowhead::solve`] to solve `a`).
    pub fn from_dense(a: &MatrixV) -> Self {
        let mut out = Arrowhead {
            body: [[0.0; B]; B],
            legs: [[[0.0; L]; L]; N_LEGS],
            coupling: [[[0.0; B]; L]; N_LEGS],
        };
        for r in 0..B {
            for c in 0..B {
                out.body[r][c] = a[(r, c)];
            }
        }
        for leg in Leg::ALL {
            let (j, first) = (leg.index(), leg.first_coordinate());
            for r in 0..L {
                for c in 0..L {
                    out.legs[j][r][c] = a[(first + r, first + c)];
                }
                for c in 0..B {
                    out.coupling[j][r][c] = a[(first + r, c)];
                }
            }
        }
        out
    }

    /// Adds J_j^T diag(g) J_j, J_j the rows of foot `leg` in `jac` (non-zero on the body and
    /// on the leg's own joints only), to the lower triangles and the coupling.
    pub fn add_foot_term(&mut self, leg: Leg, jac: &FootJacobians, g: &[f64; 3]) {
        let (j, first) = (leg.index(), leg.first_coordinate());
        for (k, &gk) in g.iter().enumerate() {
            if gk == 0.0 {
                continue;
            }
            let row = 3 * j + k;
            let jb: [f64; B] = std::array::from_fn(|c| jac[(row, c)]);
            let jl: [f64; L] = std::array::from_fn(|c| jac[(row, first + c)]);
            for r in 0..B {
                let s = gk * jb[r];
                for c in 0..=r {
                    self.body[r][c] += s * jb[c];
                }
            }
            for r in 0..L {
                let s = gk * jl[r];
                for c in 0..=r {
                    self.legs[j][r][c] += s * jl[c];
                }
                for c in 0..B {
                    self.coupling[j][r][c] += s * jb[c];
                }
            }
        }
    }

    /// The block Cholesky factorization, or `None` if a pivot is not positive (A not
    /// positive definite) or not finite.
    pub fn factor(&self) -> Option<ArrowheadFactor> {
        let mut schur = self.body;
        let mut legs = [Cholesky::<L>::EMPTY; N_LEGS];
        let mut ws = [[[0.0; B]; L]; N_LEGS];
        for j in 0..N_LEGS {
            let f = Cholesky::<L>::new(&self.legs[j])?;
            let a_lb = &self.coupling[j];
            // W = L_l^-1 A_lb (3 x 6); S -= W^T W (lower triangle).
            let w = &mut ws[j];
            for col in 0..B {
                let sol = f.solve_lower(std::array::from_fn(|r| a_lb[r][col]));
                for r in 0..L {
                    w[r][col] = sol[r];
                }
            }
            for r in 0..B {
                for col in 0..=r {
                    schur[r][col] -=
                        w[0][r] * w[0][col] + w[1][r] * w[1][col] + w[2][r] * w[2][col];
                }
            }
            legs[j] = f;
        }
        Some(ArrowheadFactor {
            body: Cholesky::<B>::new(&schur)?,
            legs,
            ws,
        })
    }

    /// x with A x = b, or `None` if A is not positive definite (see [`Arrowhead::factor`]).
    pub fn solve(&self, b: &VectorQ) -> Option<VectorQ> {
        Some(self.factor()?.solve(b))
    }
}

/// The factorization of an [`Arrowhead`]: each leg block's Cholesky factor L_l,
/// W = L_l^-1 A_lb, and the Cholesky factor of the body's Schur complement A_bb - sum W^T W.
#[derive(Debug, Clone, Copy)]
pub struct ArrowheadFactor {
    body: Cholesky<B>,
    legs: [Cholesky<L>; N_LEGS],
    ws: [[[f64; B]; L]; N_LEGS],
}

impl ArrowheadFactor {
    /// x with A x = b: y_l = L_l^-1 b_l, x_b = S^-1 (b_b - sum W^T y_l), then
    /// x_l = L_l^-T (y_l - W x_b).
    pub fn solve(&self, b: &VectorQ) -> VectorQ {
        let mut c: [f64; B] = std::array::from_fn(|i| b[i]);
        let mut ys = [[0.0; L]; N_LEGS];
        for leg in Leg::ALL {
            let (j, first) = (leg.index(), leg.first_coordinate());
            let y = self.legs[j].solve_lower(std::array::from_fn(|r| b[first + r]));
            let w = &self.ws[j];
            for r in 0..B {
                c[r] -= w[0][r] * y[0] + w[1][r] * y[1] + w[2][r] * y[2];
            }
            ys[j] = y;
        }
        let xb = self.body.solve(c);
        let mut out = VectorQ::zeros();
        for (i, x) in xb.iter().enumerate() {
            out[i] = *x;
        }
        for leg in Leg::ALL {
            let (j, first) = (leg.index(), leg.first_coordinate());
            let w = &self.ws[j];
            let r: [f64; L] = std::array::from_fn(|r| {
                let mut s = ys[j][r];
                for col in 0..B {
                    s -= w[r][col] * xb[col];
                }
                s
            });
            let x = self.legs[j].solve_upper(r);
            for k in 0..L {
                out[first + k] = x[k];
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An SPD matrix with the arrowhead pattern: B B^T + 5 restricted to the pattern.
    fn arrowhead_spd() -> MatrixV {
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
        a
    }

    #[test]
    fn agrees_with_the_dense_cholesky() {
        let a = arrowhead_spd();
        let b = VectorQ::from_fn(|i, _| (i as f64 * 1.3).cos());
        let dense = a.cholesky().unwrap().solve(&b);
        let x = Arrowhead::from_dense(&a).solve(&b).unwrap();
        assert!(
            (x - dense).norm() < 1e-12 * dense.norm(),
            "{:e}",
            (x - dense).norm()
        );
        assert!((a * x - b).norm() < 1e-12);
    }

    #[test]
    fn foot_terms_equal_the_dense_product() {
        let a = arrowhead_spd();
        // A foot Jacobian with the pattern of the real one: body columns and the leg's own.
        let mut jac = FootJacobians::zeros();
        for leg in Leg::ALL {
            let j = leg.index();
            for r in 0..3 {
                for c in (0..N_BASE).chain(leg.first_coordinate()..leg.first_coordinate() + 3) {
                    jac[(3 * j + r, c)] = ((r * 5 + c * 11 + j) as f64).cos();
                }
            }
        }
        let gains = [
            [2.0, 3.0, 0.0],
            [0.0, 0.0, 0.0],
            [1.0, 1.0, 1.0],
            [0.0, 0.5, 4.0],
        ];
        let mut blocks = Arrowhead::from_dense(&a);
        let mut dense = a;
        for leg in Leg::ALL {
            let g = gains[leg.index()];
            blocks.add_foot_term(leg, &jac, &g);
            let rows = jac.fixed_rows::<3>(3 * leg.index());
            let d = nalgebra::Matrix3::from_diagonal(&nalgebra::Vector3::from(g));
            dense += rows.transpose() * d * rows;
        }
        let expected = Arrowhead::from_dense(&dense);
        for r in 0..B {
            for c in 0..=r {
                let (got, want) = (blocks.body[r][c], expected.body[r][c]);
                assert!(
                    (got - want).abs() < 1e-12,
                    "body ({r}, {c}): {got} vs {want}"
                );
            }
        }
        let b = VectorQ::from_fn(|i, _| (i as f64 * 0.7).sin());
        let x = blocks.solve(&b).unwrap();
        assert!(
            (dense * x - b).norm() < 1e-12,
            "{:e}",
            (dense * x - b).norm()
        );
    }

    #[test]
    fn refuses_a_matrix_that_is_not_positive_definite() {
        let mut a = arrowhead_spd();
        a[(7, 7)] = -1.0;
        assert!(Arrowhead::from_dense(&a).solve(&VectorQ::zeros()).is_none());
        let mut a = arrowhead_spd();
        a[(0, 0)] = f64::NAN;
        assert!(Arrowhead::from_dense(&a).solve(&VectorQ::zeros()).is_none());
    }
}
