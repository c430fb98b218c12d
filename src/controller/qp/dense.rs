//! A dense copy of a QP's last data and solution, for tests and diagnostics.

use super::assembly::QpData;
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
        self.dense_of(&self.buf, self.x(), self.z())
    }

    /// Dense copies of `data` written as this QP, with the solution `x` and multipliers `z`
    /// (in this QP's row order) given: the QP of a tick that Clarabel did not solve.
    pub fn dense_problem_with(&self, data: &QpData, x: &[f64], z: &[f64]) -> DenseProblem {
        let mut buf = self.buf.clone();
        buf.fill(data);
        self.dense_of(&buf, x, z)
    }

    fn dense_of(&self, buf: &super::assembly::Buffers, x: &[f64], z: &[f64]) -> DenseProblem {
        let (n, m) = (self.layout.n, self.layout.m);
        let mut p = nalgebra::DMatrix::zeros(n, n);
        for j in 0..n {
            for i in 0..=j {
                p[(i, j)] = buf.p.val[i + n * j];
                p[(j, i)] = buf.p.val[i + n * j];
            }
        }
        let a = nalgebra::DMatrix::from_column_slice(m, n, &buf.a.val);
        DenseProblem {
            p,
            q: nalgebra::DVector::from_column_slice(&buf.q),
            a,
            b: nalgebra::DVector::from_column_slice(&buf.b),
            n_nonneg: self.layout.n_nonneg,
            x: nalgebra::DVector::from_column_slice(&x[..n]),
            z: nalgebra::DVector::from_column_slice(&z[..m]),
        }
    }
}
