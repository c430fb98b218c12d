//! The problem data of one tick: [`QpData`] (the controller's input, dense and fixed-size) written
//! into the dense P, q, A, b of a QP, always the same entries, so that the sparsity pattern
//! taken from them at construction holds for every later tick.

use clarabel::algebra::CscMatrix;
use nalgebra::{SMatrix, SVector};

use super::layout::{Layout, NX};
use crate::controller::polygon::MAX_EDGES;
use crate::controller::settings::{FrictionModel, Settings};
use crate::N_LEGS;

/// The per-tick data of both QPs of a contact set, in scaled units.
#[derive(Debug, Clone)]
pub struct QpData {
    /// Hessian of the normalised cost (Clarabel's P = this, cost 1/2 z^T P z + q^T z).
    pub hessian: SMatrix<f64, NX, NX>,
    /// Linear term q of the normalised cost.
    pub gradient: SVector<f64, NX>,
    /// COP row coefficients: row k, stance foot i (in leg order), normalised.
    pub cop: SMatrix<f64, MAX_EDGES, N_LEGS>,
    /// tau_j / tau_max,j = (tau_a z + tau_b)_j.
    pub tau_a: SMatrix<f64, NX, NX>,
    /// The constant part of tau_j / tau_max,j; see `tau_a`.
    pub tau_b: SVector<f64, NX>,
    /// f_min / f_ref.
    pub fz_min: f64,
    /// Factor on each stance foot's friction bound (stance order; 1: the settings' bound), the
    /// slip reaction's (`controller::slip`).
    pub friction_scale: [f64; N_LEGS],
}

impl Default for QpData {
    fn default() -> Self {
        QpData {
            hessian: SMatrix::identity(),
            gradient: SVector::zeros(),
            cop: SMatrix::from_element(-1.0),
            tau_a: SMatrix::from_element(1.0),
            tau_b: SVector::zeros(),
            fz_min: 0.0,
            friction_scale: [1.0; N_LEGS],
        }
    }
}

/// A dense column-major buffer that records which entries were written (the pattern).
#[derive(Debug, Clone)]
pub(super) struct Dense {
    pub(super) m: usize,
    pub(super) val: Vec<f64>,
    touched: Vec<bool>,
}

impl Dense {
    fn new(m: usize, n: usize) -> Self {
        Dense {
            m,
            val: vec![0.0; m * n],
            touched: vec![false; m * n],
        }
    }

    #[inline]
    fn set(&mut self, r: usize, c: usize, v: f64) {
        let k = r + self.m * c;
        self.val[k] = v;
        self.touched[k] = true;
    }

    /// The CSC pattern of the touched entries (upper triangle only if `upper`), with the
    /// dense index of every nonzero.
    pub(super) fn csc(&self, n: usize, upper: bool) -> (CscMatrix<f64>, Vec<usize>) {
        let mut colptr = Vec::with_capacity(n + 1);
        let mut rowval = Vec::new();
        let mut nzval = Vec::new();
        let mut index = Vec::new();
        colptr.push(0);
        for c in 0..n {
            for r in 0..self.m {
                let k = r + self.m * c;
                if self.touched[k] && (!upper || r <= c) {
                    rowval.push(r);
                    nzval.push(self.val[k]);
                    index.push(k);
                }
            }
            colptr.push(rowval.len());
        }
        (CscMatrix::new(self.m, n, colptr, rowval, nzval), index)
    }
}

/// The dense data of one QP and what `fill` needs besides the tick's data.
#[derive(Debug, Clone)]
pub(super) struct Buffers {
    layout: Layout,
    /// mu_A of the pyramid, or mu of the cone.
    pub(super) mu: f64,
    /// Linear slack weights: normal force, COP, torque, friction.
    weights: [f64; 4],
    pub(super) a: Dense,
    pub(super) p: Dense,
    pub(super) q: Vec<f64>,
    pub(super) b: Vec<f64>,
}

impl Buffers {
    /// Zeroed buffers for `layout`, with the friction bound and slack weights of `settings`.
    pub(super) fn new(layout: Layout, settings: &Settings) -> Self {
        let mu = settings.friction_bound();
        let w = &settings.slack_weights;
        Buffers {
            layout,
            mu,
            weights: [w.normal_force, w.cop, w.torque, w.friction],
            a: Dense::new(layout.m, layout.n),
            p: Dense::new(layout.n, layout.n),
            q: vec![0.0; layout.n],
            b: vec![0.0; layout.m],
        }
    }

    /// Writes the dense P, q, A, b of `data`. Writes the same entries whatever the data, so the
    /// pattern never changes.
    pub(super) fn fill(&mut self, d: &QpData) {
        let l = self.layout;
        let sl = l.slacks;
        let (a, b, p, q) = (&mut self.a, &mut self.b, &mut self.p, &mut self.q);
        let mu = self.mu;
        for (j, qj) in q.iter_mut().enumerate().take(NX) {
            for i in 0..=j {
                p.set(i, j, d.hessian[(i, j)]);
            }
            *qj = d.gradient[j];
        }
        let slack_weights = [sl.normal_force, sl.cop, sl.torque, sl.friction];
        for (col, w) in slack_weights.iter().zip(self.weights) {
            if let Some(c) = *col {
                p.set(c, c, 1.0);
                q[c] = w;
            }
        }
        for i in 0..l.n_fz {
            let r = l.row_fz + i;
            a.set(r, l.force_col(i, 2), -1.0);
            if let Some(c) = sl.normal_force {
                a.set(r, c, -1.0);
            }
            b[r] = -d.fz_min;
        }
        for k in 0..l.n_cop {
            let r = l.row_cop + k;
            for i in 0..l.p {
                a.set(r, l.force_col(i, 2), d.cop[(k, i)]);
            }
            if let Some(c) = sl.cop {
                a.set(r, c, -1.0);
            }
            b[r] = 0.0;
        }
        if l.n_tau > 0 {
            for j in 0..NX {
                for (sign, r) in [(1.0, l.row_tau + 2 * j), (-1.0, l.row_tau + 2 * j + 1)] {
                    for c in 0..NX {
                        a.set(r, c, sign * d.tau_a[(j, c)]);
                    }
                    if let Some(c) = sl.torque {
                        a.set(r, c, -1.0);
                    }
                    b[r] = 1.0 - sign * d.tau_b[j];
                }
            }
        }
        match l.friction {
            FrictionModel::Pyramid => {
                for i in 0..l.p {
                    for (t, comp) in [(0usize, 0usize), (1, 1)] {
                        for (u, sign) in [(0usize, 1.0), (1, -1.0)] {
                            let r = l.row_tan + 4 * i + 2 * t + u;
                            a.set(r, l.force_col(i, comp), sign);
                            a.set(r, l.force_col(i, 2), -mu * d.friction_scale[i]);
                            if let Some(c) = sl.friction {
                                a.set(r, c, -1.0);
                            }
                            b[r] = 0.0;
                        }
                    }
                }
            }
            FrictionModel::Cone => {
                for i in 0..l.p {
                    let r = l.row_soc + 3 * i;
                    a.set(r, l.force_col(i, 2), -mu * d.friction_scale[i]);
                    if let Some(c) = sl.friction {
                        a.set(r, c, -1.0);
                    }
                    b[r] = 0.0;
                    a.set(r + 1, l.force_col(i, 0), -1.0);
                    b[r + 1] = 0.0;
                    a.set(r + 2, l.force_col(i, 1), -1.0);
                    b[r + 2] = 0.0;
                }
            }
        }
        let mut r = l.row_slack;
        for c in sl.iter() {
            a.set(r, c, -1.0);
            b[r] = 0.0;
            r += 1;
        }
        if let Some(c) = sl.normal_force {
            a.set(r, c, 1.0);
            b[r] = d.fz_min;
        }
    }
}
