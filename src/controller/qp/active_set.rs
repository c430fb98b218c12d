//! The exact solve of the QP on a set of active rows (a Schur-complement range-space solve of
//! the equality-constrained QP), accepted only if the KKT conditions hold: after Clarabel as
//! the polish of its interior-point solution, and before it as the warm start from the last
//! tick's active set.

use nalgebra::{SMatrix, SVector};

use super::assembly::QpData;
use super::clarabel::QpInstance;
use super::layout::{MAX_ROWS, NX};
use crate::controller::settings::FrictionModel;
use crate::dynamics::linalg::Cholesky;
use crate::N_LEGS;

/// Regularisation of the polish's KKT matrix (scaled units, data O(1)).
const POLISH_DELTA: f64 = 1e-9;
/// Iterative-refinement steps of the polish against the unregularised KKT matrix.
const POLISH_REFINEMENTS: usize = 3;

impl QpInstance {
    /// Active-set polish of the last primary solve (after OSQP's "solution polishing"): takes
    /// the rows the interior-point solution marks active (dual z_i > slack s_i), solves the
    /// equality-constrained QP min 1/2 z^T P z + q^T z s.t. A_act z = b_act exactly (LU of its
    /// KKT matrix), and accepts the result only if it satisfies every row to `tol` (scaled
    /// units, where the data are O(1)) with nonnegative multipliers: it is then the QP's exact
    /// solution (to rounding), whatever tolerance the interior-point method stopped at. A foot
    /// with three or more of its four pyramid rows active is at the apex (F = 0): its rows are
    /// replaced by F = 0 and its multiplier y checked against the pyramid's dual cone,
    /// |y_x| + |y_y| <= -y_z / mu_A. A row violated by the polished point is added to the
    /// active set and the polish repeated, twice at most. Not attempted for the relaxed QP or
    /// when a friction cone is active (its row is not linear). Returns whether `out` was
    /// written.
    pub fn polish(&mut self, data: &QpData, tol: f64, out: &mut SVector<f64, NX>) -> bool {
        let l = self.layout;
        self.last_active_valid = false;
        if l.relaxed || l.n != NX || l.m > MAX_ROWS {
            return false;
        }
        let (s, z) = (&self.solver.solution.s, &self.solver.solution.z);
        if s.len() != l.m || z.len() != l.m {
            return false;
        }
        // An active cone: the slack at the cone's boundary relative to its multiplier.
        for i in 0..(l.m - l.n_nonneg) / 3 {
            let r = l.n_nonneg + 3 * i;
            let margin = s[r] - (s[r + 1] * s[r + 1] + s[r + 2] * s[r + 2]).sqrt();
            if z[r] > margin {
                return false;
            }
        }
        let mut active = [false; MAX_ROWS];
        for (r, act) in active.iter_mut().enumerate().take(l.n_nonneg) {
            *act = z[r] > s[r];
        }
        let ok = self.solve_active_set(data, tol, &mut active, out);
        self.last_active = active;
        self.last_active_valid = ok;
        ok
    }

    /// The warm start: the active-set solve of [`QpInstance::polish`] from the active set of
    /// the last successful polish or warm start (the empty set the first time: the
    /// unconstrained minimiser), on `data` (written into the buffers here). If it verifies
    /// (every row satisfied to `tol`, multipliers nonnegative: the KKT conditions, sufficient
    /// for this convex QP) it is the QP's exact solution and Clarabel need not run. Returns
    /// whether `out` was written.
    pub fn warm_start(&mut self, data: &QpData, tol: f64, out: &mut SVector<f64, NX>) -> bool {
        let l = self.layout;
        if l.relaxed || l.n != NX || l.m > MAX_ROWS {
            return false;
        }
        self.buf.fill(data);
        let mut active = if self.last_active_valid {
            self.last_active
        } else {
            [false; MAX_ROWS]
        };
        let ok = self.solve_active_set(data, tol, &mut active, out);
        if ok {
            self.last_active = active;
            self.last_active_valid = true;
        }
        ok
    }

    /// Solves the equality-constrained QP on `active` (grown by violated rows, shrunk by rows
    /// with negative multipliers, four tries in all) and verifies the KKT conditions; see
    /// [`QpInstance::polish`]. The buffers must hold the current data.
    fn solve_active_set(
        &self,
        data: &QpData,
        tol: f64,
        active: &mut [bool; MAX_ROWS],
        out: &mut SVector<f64, NX>,
    ) -> bool {
        let l = &self.layout;
        let pyramid = l.friction == FrictionModel::Pyramid;
        let Some(chol) = Cholesky::from_matrix(&data.hessian) else {
            return false;
        };
        let z_u = -chol.solve_vector(&SVector::<f64, NX>::from_column_slice(&self.buf.q[..NX]));
        let a = &self.buf.a;
        let row_dot = |r: usize, x: &SVector<f64, NX>| -> f64 {
            (0..NX).map(|c| a.val[r + a.m * c] * x[c]).sum()
        };
        for _attempt in 0..4 {
            // Feet at the apex of their pyramid.
            let mut apex = [false; N_LEGS];
            if pyramid {
                for (i, flag) in apex.iter_mut().enumerate().take(l.p) {
                    let r0 = l.row_tan + 4 * i;
                    let on = |k: usize| active[r0 + k];
                    let count = (0..4).filter(|&k| on(k)).count();
                    *flag = count >= 3 || (on(0) && on(1)) || (on(2) && on(3));
                }
            }
            // The equality rows A_k z = b_k: active rows of A, and unit rows on the force
            // components of apex feet (b = 0). Unused rows stay zero.
            let mut ak = SMatrix::<f64, NX, NX>::zeros();
            let mut bk = SVector::<f64, NX>::zeros();
            let mut k = 0;
            let mut rows = [usize::MAX; NX];
            for r in 0..l.n_nonneg {
                let in_apex_foot = pyramid
                    && r >= l.row_tan
                    && r < l.row_tan + 4 * l.p
                    && apex[(r - l.row_tan) / 4];
                if !active[r] || in_apex_foot {
                    continue;
                }
                if k == NX {
                    return false;
                }
                for c in 0..NX {
                    ak[(k, c)] = a.val[r + a.m * c];
                }
                bk[k] = self.buf.b[r];
                rows[k] = r;
                k += 1;
            }
            let first_apex = k;
            for (i, _) in apex.iter().enumerate().take(l.p).filter(|(_, &f)| f) {
                for comp in 0..3 {
                    if k == NX {
                        return false;
                    }
                    ak[(k, l.force_col(i, comp))] = 1.0;
                    k += 1;
                }
            }
            // Range-space solve of [P A_k^T; A_k 0] [z; y] = [-q; b_k] (P is positive definite):
            // S y = A_k z_u - b_k with S = A_k P^-1 A_k^T and z_u = -P^-1 q, then
            // z = z_u - P^-1 A_k^T y. Dependent rows (an apex foot's, or COP rows meeting
            // force rows) make S singular: it is factorised as S + d I and y refined against S.
            // With P = L L^T: V = L^-1 A_k^T, S = V^T V, P^-1 A_k^T y = L^-T (V y).
            // Column i of V is L^-1 (row i of A_k); rows past k are zero, and so are their
            // columns of V.
            let mut v = [[0.0; NX]; NX];
            for i in 0..k {
                v[i] = chol.solve_lower(std::array::from_fn(|c| ak[(i, c)]));
            }
            let mut schur = SMatrix::<f64, NX, NX>::identity();
            for i in 0..k {
                for j in 0..=i {
                    let s: f64 = (0..NX).map(|r| v[i][r] * v[j][r]).sum();
                    schur[(i, j)] = s;
                    schur[(j, i)] = s;
                }
            }
            let mut reg = schur;
            for i in 0..k {
                reg[(i, i)] += POLISH_DELTA;
            }
            let Some(reg_chol) = Cholesky::from_matrix(&reg) else {
                return false;
            };
            let rhs = ak * z_u - bk;
            let mut y = reg_chol.solve_vector(&rhs);
            for _ in 0..POLISH_REFINEMENTS {
                let r = rhs - schur * y;
                y += reg_chol.solve_vector(&r);
            }
            let vy: [f64; NX] = std::array::from_fn(|r| (0..k).map(|i| v[i][r] * y[i]).sum());
            let zp: SVector<f64, NX> = z_u - SVector::from(chol.solve_upper(vy));
            if !(zp.iter().all(|v| v.is_finite()) && y.iter().all(|v| v.is_finite())) {
                return false;
            }
            let sol = y;
            // In [P A^T; A 0] [z; y] = [-q; b], y are the multipliers of Clarabel's convention
            // (P z + q + A^T y = 0): an inequality's must be >= 0, an apex foot's must be a
            // nonnegative combination of its four pyramid rows.
            // A row with a negative multiplier leaves the active set (the most negative first).
            let mut worst = (0.0, usize::MAX);
            for i in 0..first_apex {
                if sol[i] < -tol && sol[i] < worst.0 {
                    worst = (sol[i], rows[i]);
                }
            }
            if worst.1 != usize::MAX {
                active[worst.1] = false;
                continue;
            }
            for f in 0..(k - first_apex) / 3 {
                let y = first_apex + 3 * f;
                if sol[y].abs() + sol[y + 1].abs() > -sol[y + 2] / self.buf.mu + tol {
                    return false;
                }
            }
            let mut violated = false;
            for (r, act) in active.iter_mut().enumerate().take(l.n_nonneg) {
                if row_dot(r, &zp) > self.buf.b[r] + tol {
                    violated = true;
                    *act = true;
                }
            }
            if violated {
                continue;
            }
            for i in 0..(l.m - l.n_nonneg) / 3 {
                let r = l.n_nonneg + 3 * i;
                let sv: [f64; 3] = std::array::from_fn(|t| self.buf.b[r + t] - row_dot(r + t, &zp));
                if sv[0] + tol < (sv[1] * sv[1] + sv[2] * sv[2]).sqrt() {
                    return false;
                }
            }
            out.copy_from(&zp);
            return true;
        }
        false
    }
}
