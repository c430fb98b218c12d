//! The QP of one contact set on Clarabel, with its fixed sparsity pattern, built once and then
//! only updated (SPEC section 4, eq. 36-37, after the analytic elimination of the dynamics rows).
//!
//! Variables (scaled): z = [qdd_swing / g (3s); F / f_ref (3p)], 12 for every contact set of
//! this robot (3 per leg, either its swing accelerations or its foot force), f_ref = m g / p
//! the nominal load per foot; the relaxed variant appends one slack per relaxable row group.
//! Rows, in Clarabel's form A z + s = b, s in K, in this order:
//!
//! | rows | cone | meaning |
//! |---|---|---|
//! | p if f_min > 0 | nonneg | F_z,i >= f_min (`-F_z,i <= -f_min`); F_z >= 0 is implied by the friction rows |
//! | n_cop | nonneg | COP rows: sum_i c_ki F_z,i <= 0, each divided by max_i abs(c_ki) |
//! | 24 (optional) | nonneg | +-tau_j(z) <= tau_max,j, each divided by tau_max,j |
//! | 4p (pyramid) | nonneg | +-F_x - mu_A F_z <= 0, +-F_y - mu_A F_z <= 0 |
//! | slacks (relaxed) | nonneg | s_k >= 0, and s_fz <= f_min |
//! | 3p (cone) | SOC(3) each | (mu F_z, F_x, F_y) in the Lorentz cone |
//!
//! The relaxed variant subtracts its group's slack from every row of the group.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use nalgebra::{SMatrix, SVector};

use crate::controller::error::ControlError;
use crate::controller::polygon::{cop_rows, MAX_EDGES};
use crate::controller::settings::{FrictionModel, Settings};
use crate::linalg::Cholesky;
use crate::{ContactSet, N_LEGS};

/// QP variables besides the slacks: 3 per leg.
pub const NX: usize = 3 * N_LEGS;
/// Number of joint-torque rows when torque limits are on (both signs of 12 joints).
pub const TORQUE_ROWS: usize = 2 * NX;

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
    pub tau_b: SVector<f64, NX>,
    /// f_min / f_ref.
    pub fz_min: f64,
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
        }
    }
}

/// Columns of the slack variables of the relaxed QP.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
struct Slacks {
    normal_force: Option<usize>,
    cop: Option<usize>,
    torque: Option<usize>,
    friction: Option<usize>,
}

impl Slacks {
    fn iter(&self) -> impl Iterator<Item = usize> {
        [self.normal_force, self.cop, self.torque, self.friction]
            .into_iter()
            .flatten()
    }
}

/// Where everything is in the QP of one contact set.
#[derive(Debug, Clone, Copy)]
pub struct Layout {
    pub contacts: ContactSet,
    /// Stance feet p and swing legs s.
    pub p: usize,
    pub s: usize,
    /// Rows F_z,i >= f_min: p if f_min > 0, else none.
    pub n_fz: usize,
    pub n_cop: usize,
    pub n_tau: usize,
    pub friction: FrictionModel,
    pub relaxed: bool,
    /// Variables and rows.
    pub n: usize,
    pub m: usize,
    slacks: Slacks,
    row_fz: usize,
    row_cop: usize,
    row_tau: usize,
    row_tan: usize,
    row_slack: usize,
    n_nonneg: usize,
    row_soc: usize,
}

impl Layout {
    pub fn new(contacts: ContactSet, settings: &Settings, relaxed: bool) -> Self {
        let p = contacts.n_stance();
        let s = contacts.n_swing();
        let n_cop = cop_rows(contacts);
        let n_tau = if settings.torque_limits {
            TORQUE_ROWS
        } else {
            0
        };
        let pyramid = settings.friction_model == FrictionModel::Pyramid;
        let mut slacks = Slacks::default();
        let mut n = NX;
        if relaxed {
            let mut next = || {
                n += 1;
                Some(n - 1)
            };
            if settings.min_normal_force > 0.0 {
                slacks.normal_force = next();
            }
            if n_cop > 0 {
                slacks.cop = next();
            }
            if n_tau > 0 {
                slacks.torque = next();
            }
            slacks.friction = next();
        }
        // F_z >= 0 is implied by the pyramid rows (|F_x| <= mu_A F_z) and by the cone: the
        // F_z rows are only there for a positive minimum normal force.
        let n_fz = if settings.min_normal_force > 0.0 {
            p
        } else {
            0
        };
        let row_fz = 0;
        let row_cop = row_fz + n_fz;
        let row_tau = row_cop + n_cop;
        let row_tan = row_tau + n_tau;
        let row_slack = row_tan + if pyramid { 4 * p } else { 0 };
        let n_slack_rows = slacks.iter().count() + usize::from(slacks.normal_force.is_some());
        let n_nonneg = row_slack + n_slack_rows;
        let row_soc = n_nonneg;
        let m = row_soc + if pyramid { 0 } else { 3 * p };
        Layout {
            contacts,
            p,
            s,
            n_fz,
            n_cop,
            n_tau,
            friction: settings.friction_model,
            relaxed,
            n,
            m,
            slacks,
            row_fz,
            row_cop,
            row_tau,
            row_tan,
            row_slack,
            n_nonneg,
            row_soc,
        }
    }

    /// Column of the swing acceleration `k` (0..3s).
    pub fn swing_col(&self, k: usize) -> usize {
        k
    }

    /// Column of component `c` (x, y, z) of stance foot `i` (0..p, leg order).
    pub fn force_col(&self, i: usize, c: usize) -> usize {
        3 * self.s + 3 * i + c
    }

    fn cones(&self) -> Vec<SupportedConeT<f64>> {
        let mut cones = vec![SupportedConeT::NonnegativeConeT(self.n_nonneg)];
        if self.friction == FrictionModel::Cone {
            cones.extend((0..self.p).map(|_| SupportedConeT::SecondOrderConeT(3)));
        }
        cones
    }
}

/// Regularisation of the polish's KKT matrix (scaled units, data O(1)).
const POLISH_DELTA: f64 = 1e-9;
/// Iterative-refinement steps of the polish against the unregularised KKT matrix.
const POLISH_REFINEMENTS: usize = 3;
/// Most rows of a primary QP: F_z rows, COP rows, torque rows, pyramid rows.
const MAX_ROWS: usize = N_LEGS + N_LEGS + TORQUE_ROWS + 4 * N_LEGS;

/// A dense column-major buffer that records which entries were written (the pattern).
#[derive(Debug, Clone)]
struct Dense {
    m: usize,
    val: Vec<f64>,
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
    fn csc(&self, n: usize, upper: bool) -> (CscMatrix<f64>, Vec<usize>) {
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
struct Buffers {
    layout: Layout,
    /// mu_A of the pyramid, or mu of the cone.
    mu: f64,
    /// Linear slack weights: normal force, COP, torque, friction.
    weights: [f64; 4],
    a: Dense,
    p: Dense,
    q: Vec<f64>,
    b: Vec<f64>,
}

/// One Clarabel solver for one contact set (primary or relaxed), its pattern and buffers.
pub struct QpInstance {
    pub layout: Layout,
    /// The active set of the last successful polish or warm start.
    last_active: [bool; MAX_ROWS],
    last_active_valid: bool,
    buf: Buffers,
    a_index: Vec<usize>,
    p_index: Vec<usize>,
    a_nz: Vec<f64>,
    p_nz: Vec<f64>,
    solver: DefaultSolver<f64>,
}

/// Clarabel's settings from the controller's.
pub fn clarabel_settings(settings: &Settings) -> DefaultSettings<f64> {
    let s = &settings.solver;
    DefaultSettings {
        verbose: false,
        presolve_enable: false,
        input_sparse_dropzeros: false,
        max_iter: s.max_iter,
        tol_gap_abs: s.tol_gap,
        tol_gap_rel: s.tol_gap,
        tol_feas: s.tol_feas,
        iterative_refinement_enable: s.iterative_refinement,
        equilibrate_enable: s.equilibrate,
        max_step_fraction: s.max_step_fraction,
        ..DefaultSettings::default()
    }
}

impl Buffers {
    /// Writes the dense P, q, A, b of `data`. Writes the same entries whatever the data, so the
    /// pattern never changes.
    fn fill(&mut self, d: &QpData) {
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
                            a.set(r, l.force_col(i, 2), -mu);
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
                    a.set(r, l.force_col(i, 2), -mu);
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

impl QpInstance {
    /// Builds the solver of `contacts` (p >= 1) with the pattern of `data`.
    pub fn new(
        contacts: ContactSet,
        settings: &Settings,
        relaxed: bool,
        data: &QpData,
    ) -> Result<Self, ControlError> {
        let layout = Layout::new(contacts, settings, relaxed);
        let mu = match settings.friction_model {
            FrictionModel::Pyramid => settings.friction_coefficient / std::f64::consts::SQRT_2,
            FrictionModel::Cone => settings.friction_coefficient,
        };
        let w = &settings.slack_weights;
        let mut buf = Buffers {
            layout,
            mu,
            weights: [w.normal_force, w.cop, w.torque, w.friction],
            a: Dense::new(layout.m, layout.n),
            p: Dense::new(layout.n, layout.n),
            q: vec![0.0; layout.n],
            b: vec![0.0; layout.m],
        };
        buf.fill(data);
        let (pm, p_index) = buf.p.csc(layout.n, true);
        let (am, a_index) = buf.a.csc(layout.n, false);
        let mut solver = DefaultSolver::new(
            &pm,
            &buf.q,
            &am,
            &buf.b,
            &layout.cones(),
            clarabel_settings(settings),
        )
        .map_err(|e| ControlError::SolverSetup {
            contacts,
            message: e.to_string(),
        })?;
        // One solve at construction: Clarabel creates its per-phase timers on first use, so
        // without it the first tick that reaches a phase would allocate. Clarabel always starts
        // from its default point, so this solve does not influence any later one.
        solver.solve();
        Ok(QpInstance {
            layout,
            last_active: [false; MAX_ROWS],
            last_active_valid: false,
            a_nz: am.nzval.clone(),
            p_nz: pm.nzval.clone(),
            buf,
            a_index,
            p_index,
            solver,
        })
    }

    /// Updates the solver's data from `data` (in place, no allocation) and solves. Returns
    /// Clarabel's status and iterations.
    pub fn solve(&mut self, data: &QpData) -> (SolverStatus, u32) {
        self.buf.fill(data);
        for (nz, &k) in self.p_nz.iter_mut().zip(&self.p_index) {
            *nz = self.buf.p.val[k];
        }
        for (nz, &k) in self.a_nz.iter_mut().zip(&self.a_index) {
            *nz = self.buf.a.val[k];
        }
        let updated = self
            .solver
            .update_P(&self.p_nz)
            .and_then(|()| self.solver.update_q(&self.buf.q))
            .and_then(|()| self.solver.update_A(&self.a_nz))
            .and_then(|()| self.solver.update_b(&self.buf.b));
        if updated.is_err() {
            return (SolverStatus::NumericalError, 0);
        }
        self.solver.solve();
        (self.solver.solution.status, self.solver.solution.iterations)
    }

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

    /// The primal solution of the last solve (length `layout.n`).
    pub fn x(&self) -> &[f64] {
        &self.solver.solution.x
    }

    /// The dual solution (multipliers of the rows) of the last solve.
    pub fn z(&self) -> &[f64] {
        &self.solver.solution.z
    }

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

/// A QP in dense form with its last solution; see [`QpInstance::dense_problem`].
#[derive(Debug, Clone)]
pub struct DenseProblem {
    pub p: nalgebra::DMatrix<f64>,
    pub q: nalgebra::DVector<f64>,
    pub a: nalgebra::DMatrix<f64>,
    pub b: nalgebra::DVector<f64>,
    pub n_nonneg: usize,
    pub x: nalgebra::DVector<f64>,
    pub z: nalgebra::DVector<f64>,
}
