//! A dense copy of a QP's last data and solution, for tests and diagnostics.

use super::clarabel::QpInstance;

/// A QP in dense form with its last solution; see [`QpInstance::dense_problem`].
#[derive(Debug, Clone)]
pub struct DenseProblem {
    /// P, n x n, both triangles.
    pub p: nalgebra::DMatrix<f64>,
    /// q, n.
    pub q: nalgebra::DVector<f64>,
    /// A, m x n, its rows in the order of [`Layout`](super::Layout).
    pub a: nalgebra::DMatrix<f64>,
    /// b, m.
    pub b: nalgebra::DVector<f64>,
    /// The rows of the nonnegative cone, first; the rest are 3-dim second-order cones.
    pub n_nonneg: usize,
    /// The primal solution of the last solve, n.
    pub x: nalgebra::DVector<f64>,
    /// The dual solution of the last solve (the rows' multipliers), m.
    pub z: nalgebra::DVector<f64>,
}

impl QpInstance {
    /// Dense copies of the last data, for tests and diagnostics (allocates): P (full,
    /// symmetric), q, A, b, and the number of nonnegative rows (the rest are 3-dim SOCs).
    pub fn dense_problem(&self) -> DenseProblem {
        let (n, m) = (self.layout.n, self.layout.m);
        let mut p = nalgebra::DMatrix::zeros(n, n);
        for j in 0..n {
            for i in 0..=j {
                p[(i, j)] = self.buf.p.val[i + n * j];
                p[(j, i)] = self.buf.p.val[i + n * j];
            }
        }
        let a = nalgebra::DMatrix::from_column_slice(m, n, &self.buf.a.val);
        DenseProblem {
            p,
            q: nalgebra::DVector::from_column_slice(&self.buf.q),
            a,
            b: nalgebra::DVector::from_column_slice(&self.buf.b),
            n_nonneg: self.layout.n_nonneg,
            x: nalgebra::DVector::from_column_slice(self.x()),
            z: nalgebra::DVector::from_column_slice(self.z()),
        }
    }
}
