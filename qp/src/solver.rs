//! The Goldfarb-Idnani dual active-set method on a [`Qp`], cold or warm started.
//!
//! The iterate is always dual feasible: x minimises the objective subject to the active rows
//! held as equalities, with nonnegative multipliers of the active inequalities (an "S-pair").
//! Each major iteration picks the most violated row p (by distance to its half-space) and moves
//! along the primal direction z = J₂ J₂ᵀ n⁺ (which keeps the active rows' values) while the
//! multipliers change by -t R⁻¹ J₁ᵀ n⁺ and p's grows by t, until either p holds (a full step:
//! p joins the active set) or an active multiplier reaches zero first (a partial step: that
//! row leaves, and the same p is tried again). If n⁺ depends linearly on the active normals
//! (z = 0) only the dual step exists; if no multiplier limits it either, the QP is primally
//! infeasible. The objective strictly increases with every full step, so no active set repeats
//! and the method ends in finitely many steps (as Goldfarb and Idnani show; in floating point
//! `max_iter` bounds it regardless).

#![allow(clippy::needless_range_loop)] // Index loops over the run-time n, m and q.

use nalgebra::SVector;

use crate::active_set::{ActiveSet, Bound};
use crate::factor::{axpy, dot, Factor};
use crate::problem::Qp;
use crate::settings::Settings;
use crate::Error;

/// How a solve ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Status {
    /// No solve yet.
    Unsolved,
    /// The KKT conditions hold: every row within `tol_feas`, every multiplier of the right sign,
    /// stationarity and complementarity to rounding. x is the unique minimiser.
    Solved,
    /// Primal infeasible: the dual method found a violated row that no step can satisfy (its
    /// normal is a nonpositive combination of the active ones), or a row's bounds exclude every
    /// value (l > u, l = +inf, u = -inf, a zero row whose bounds exclude 0; then x, y are zero).
    /// Otherwise x and y are the last iterate, not a solution (see `MaxIterations`).
    Infeasible,
    /// `max_iter` iterations without reaching a solution. x and y are the last iterate: they
    /// satisfy stationarity and dual feasibility (y includes the multiplier of the row that was
    /// being added, which may be violated), not primal feasibility.
    MaxIterations,
    /// H is not (numerically) positive definite: a Cholesky pivot below 100 ε of H's largest
    /// diagonal entry, or none positive. x is zero.
    NotPositiveDefinite,
    /// A NaN or an infinity in H (upper triangle), g or A, or a NaN in l or u. x is zero.
    NonFiniteInput,
    /// The arithmetic broke down (a non-finite iterate, from data near the limits of f64). x is
    /// zero.
    NumericalError,
}

/// What became of a warm start.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum WarmStart {
    /// A cold solve.
    NotRequested,
    /// The solve started from the given set (after dropping the rows whose multipliers came out
    /// negative, each counted as an iteration).
    Used,
    /// The set was not consistent with the QP (a row out of range, repeated, free or zero; a
    /// bound that is infinite; an equality bound on an inequality row; rows linearly
    /// dependent; more rows than variables) and the solve started cold.
    Rejected,
}

/// The result of a solve.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution<const N: usize, const M: usize> {
    /// How the solve ended.
    pub status: Status,
    /// The primal solution (leading n entries; the rest zero).
    pub x: SVector<f64, N>,
    /// One multiplier per row (leading m entries; the rest zero), signed as Clarabel's and
    /// OSQP's: H x + g + Aᵀ y = 0, y_i >= 0 when row i is at its upper bound, y_i <= 0 at its
    /// lower bound, either sign for an equality, exactly 0 for a row not in the active set
    /// (on `Solved`; see [`Status::MaxIterations`] for the last iterate's).
    pub y: SVector<f64, M>,
    /// The active rows (at most n, linearly independent), in the solver's order.
    pub active: ActiveSet<N>,
    /// Iterations: rows added plus rows dropped.
    pub iterations: u32,
    /// 1/2 xᵀ H x + gᵀ x (NaN for `NotPositiveDefinite`, `NonFiniteInput`, `NumericalError`).
    pub objective: f64,
    /// What became of the warm start, if one was requested.
    pub warm_start: WarmStart,
}

impl<const N: usize, const M: usize> Solution<N, M> {
    const fn new() -> Self {
        Solution {
            status: Status::Unsolved,
            x: SVector::from_array_storage(nalgebra::ArrayStorage([[0.0; N]; 1])),
            y: SVector::from_array_storage(nalgebra::ArrayStorage([[0.0; M]; 1])),
            active: ActiveSet::new(),
            iterations: 0,
            objective: f64::NAN,
            warm_start: WarmStart::NotRequested,
        }
    }
}

/// A refinement step that moved x by at most this (relative to max(1, |x|∞)) reached rounding
/// level: no second step.
const REFINED: f64 = 1e-13;

/// Refinement is skipped when the iterations' path to x (|x0|∞ plus the sum of |t| |z|∞) is at
/// most this times max(1, |x|∞), and likewise for the multipliers: x then carries at most
/// about n ε PATH_RATIO of relative rounding error (3e-13 for n = 12), far below `tol_feas`.
/// Longer paths (a far unconstrained minimiser, from an ill-conditioned H or a large g) lose
/// the digits of their length and get them back by refinement.
const PATH_RATIO: f64 = 1e2;

/// Row states.
const INACTIVE: u8 = 0;
const ACTIVE: u8 = 1;
/// Free rows (no finite bound) and zero rows whose bounds admit 0: never violated.
const SKIP: u8 = 2;

/// The dual active-set solver for QPs with at most `N` variables and `M` rows. Holds all its
/// workspace inline: construction is the only place anything is set up, and no solve allocates.
#[derive(Debug, Clone)]
pub struct Solver<const N: usize, const M: usize> {
    settings: Settings,
    f: Factor<N>,
    /// J = U⁻¹ before any row is added, kept to undo a rejected warm start.
    j0: [[f64; N]; N],
    /// The active rows in R's column order, the sign s of their normal n = s a_i (+1: lower
    /// bound, -1: upper; +1 for equalities), whether they are equalities, their multipliers
    /// (>= 0 for inequalities: u_j of H x + g = sum_j u_j n_j).
    act_row: [usize; N],
    act_sign: [f64; N],
    act_eq: [bool; N],
    act_u: [f64; N],
    /// The active rows' oriented normals n_j = s_j a_j and bounds b_j (n_j·x >= b_j).
    act_n: [[f64; N]; N],
    act_b: [f64; N],
    state: [u8; M],
    inv_norm: [f64; M],
    /// Violation thresholds of each side: tol_feas max(|a_i|, |bound|), and |a_i|₁ for the
    /// part that grows with x (tol_feas |a_i|₁ |x|∞).
    thr_lo: [f64; M],
    thr_up: [f64; M],
    norm1: [f64; M],
    /// The bounds the violation check sees: a row's own while it is inactive, none (-inf,
    /// +inf) while it is active or skipped, so that the check is one branch-free loop over all
    /// rows.
    wl: [f64; M],
    wu: [f64; M],
    /// The violation scores of the last check.
    score: [f64; M],
    ax: [f64; M],
    x0: [f64; N],
    x: [f64; N],
    /// The row being added when the iterations stopped, its normal's sign and multiplier (0
    /// when none: the last major iteration completed).
    pending_row: usize,
    pending_sign: f64,
    pending_u: f64,
    /// The paths of x and u (see [`PATH_RATIO`]).
    path_x: f64,
    path_u: f64,
    np: [f64; N],
    /// The indices of np's nonzeros.
    np_nz: [usize; N],
    np_nnz: usize,
    d: [f64; N],
    z: [f64; N],
    rv: [f64; N],
    solution: Solution<N, M>,
}

impl<const N: usize, const M: usize> Solver<N, M> {
    /// A solver with `settings` (validated).
    pub fn new(settings: Settings) -> Result<Self, Error> {
        settings.validate()?;
        Ok(Solver {
            settings,
            f: Factor::new(),
            j0: [[0.0; N]; N],
            act_row: [0; N],
            act_sign: [1.0; N],
            act_eq: [false; N],
            act_u: [0.0; N],
            act_n: [[0.0; N]; N],
            act_b: [0.0; N],
            state: [SKIP; M],
            inv_norm: [0.0; M],
            thr_lo: [0.0; M],
            thr_up: [0.0; M],
            norm1: [0.0; M],
            wl: [f64::NEG_INFINITY; M],
            wu: [f64::INFINITY; M],
            score: [0.0; M],
            ax: [0.0; M],
            x0: [0.0; N],
            x: [0.0; N],
            pending_row: 0,
            pending_sign: 1.0,
            pending_u: 0.0,
            path_x: 0.0,
            path_u: 0.0,
            np: [0.0; N],
            np_nz: [0; N],
            np_nnz: 0,
            d: [0.0; N],
            z: [0.0; N],
            rv: [0.0; N],
            solution: Solution::new(),
        })
    }

    /// The settings.
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// The last solve's result.
    pub fn solution(&self) -> &Solution<N, M> {
        &self.solution
    }

    /// Solves `qp` from the unconstrained minimiser -H⁻¹ g (the cold start).
    pub fn solve(&mut self, qp: &Qp<N, M>) -> &Solution<N, M> {
        self.run(qp, None)
    }

    /// Solves `qp` starting from the active set `active` (typically the last tick's
    /// [`Solution::active`]): the minimiser with those rows held as equalities, after dropping
    /// rows with negative multipliers, is a dual feasible start from which the method proceeds
    /// as from the cold one. With the optimal set it ends after 0 iterations. A set that is
    /// not consistent with `qp` (see [`WarmStart::Rejected`]) falls back to the cold start.
    pub fn solve_warm(&mut self, qp: &Qp<N, M>, active: &ActiveSet<N>) -> &Solution<N, M> {
        self.run(qp, Some(active))
    }

    /// [`Solver::solve_warm`] from the active set of this solver's last solve (empty after an
    /// input error).
    pub fn solve_from_last(&mut self, qp: &Qp<N, M>) -> &Solution<N, M> {
        let last = self.solution.active;
        self.run(qp, Some(&last))
    }

    /// One solve, dispatched on the CPU: with AVX2 (most x86-64 CPUs since 2013) the same code
    /// compiled for it, whose vector loops do twice the work per instruction; otherwise the
    /// baseline (SSE2) build. Both perform the same IEEE operations in the same order (no FMA,
    /// no reassociation: the code fixes every summation order), so their results are
    /// identical bit for bit (checked by a unit test).
    fn run(&mut self, qp: &Qp<N, M>, warm: Option<&ActiveSet<N>>) -> &Solution<N, M> {
        #[cfg(all(target_arch = "x86_64", not(target_feature = "avx2")))]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2, checked just above.
            unsafe { self.run_avx2(qp, warm) };
            return &self.solution;
        }
        self.run_impl(qp, warm);
        &self.solution
    }

    #[cfg(all(target_arch = "x86_64", not(target_feature = "avx2")))]
    #[target_feature(enable = "avx2")]
    unsafe fn run_avx2(&mut self, qp: &Qp<N, M>, warm: Option<&ActiveSet<N>>) {
        self.run_impl(qp, warm);
    }

    #[inline(always)]
    fn run_impl(&mut self, qp: &Qp<N, M>, warm: Option<&ActiveSet<N>>) {
        let n = qp.n();
        let sol = &mut self.solution;
        sol.x = SVector::zeros();
        sol.y = SVector::zeros();
        sol.active.clear();
        sol.iterations = 0;
        sol.objective = f64::NAN;
        sol.warm_start = if warm.is_some() {
            WarmStart::Used
        } else {
            WarmStart::NotRequested
        };
        let feasible = match self.classify(qp) {
            Ok(feasible) => feasible,
            Err(s) => {
                self.solution.status = s;
                return;
            }
        };
        if !self.f.reset(qp.h.as_slice(), n) {
            // The factorisation fails on any non-finite entry of H's upper triangle (a pivot
            // that is not finite and positive); tell that apart from a finite H that is not
            // positive definite.
            let finite = (0..n).all(|c| (0..=c).all(|i| qp.h[(i, c)].is_finite()));
            self.solution.status = if finite {
                Status::NotPositiveDefinite
            } else {
                Status::NonFiniteInput
            };
            return;
        }
        if !feasible {
            self.solution.status = Status::Infeasible;
            return;
        }
        // The unconstrained minimiser x0 = -H⁻¹ g = -J Jᵀ g.
        let mut g = [0.0; N];
        g[..n].copy_from_slice(&qp.g.as_slice()[..n]);
        self.f.project(&g, n, &mut self.d);
        self.x0 = [0.0; N];
        for c in 0..n {
            axpy(-self.d[c], &self.f.j[c], &mut self.x0);
        }
        self.x = self.x0;
        self.path_x = self.x0.iter().fold(0.0f64, |s, v| s.max(v.abs()));
        self.path_u = 0.0;
        let mut iterations = 0;
        self.pending_u = 0.0;
        if let Some(set) = warm {
            if !self.warm_start(qp, set, &mut iterations) {
                self.solution.warm_start = WarmStart::Rejected;
            }
        }
        let mut status = self.iterate(qp, &mut iterations);
        // Refine the solution on its active set when the path to it was long against its size
        // (rounding then matters); if that moved x by more than a fraction of the feasibility
        // tolerance, a row the iterations saw as satisfied may no longer be: check again (and
        // continue the iterations if one is violated), twice at most.
        let mut rechecks = 0;
        while status == Status::Solved {
            let x_inf = self.x.iter().fold(0.0f64, |s, v| s.max(v.abs()));
            let u_inf = self.act_u[..self.f.q]
                .iter()
                .fold(0.0f64, |s, v| s.max(v.abs()));
            if self.path_x <= PATH_RATIO * x_inf.max(1.0)
                && self.path_u <= PATH_RATIO * u_inf.max(1.0)
            {
                break;
            }
            let mut moved = self.refine(qp);
            let scale = 1f64.max(self.x.iter().fold(0.0, |s, v| s.max(v.abs())));
            if moved > REFINED * scale {
                moved = self.refine(qp);
            }
            // The refined point is accurate: the paths start again from it.
            self.path_x = self.x.iter().fold(0.0f64, |s, v| s.max(v.abs()));
            self.path_u = self.act_u[..self.f.q]
                .iter()
                .fold(0.0f64, |s, v| s.max(v.abs()));
            if moved <= 0.1 * self.settings.tol_feas || rechecks == 2 {
                break;
            }
            rechecks += 1;
            status = self.iterate(qp, &mut iterations);
        }
        self.finish(qp, status, iterations);
    }

    /// Checks g, A, l, u and sets each row's state, norm and thresholds. Err: the input is not
    /// finite. Ok(false): a row's bounds exclude every value (the QP is infeasible whatever H
    /// is, reported after H's own checks).
    #[inline(always)]
    fn classify(&mut self, qp: &Qp<N, M>) -> Result<bool, Status> {
        let (n, m) = (qp.n(), qp.m());
        // x * 0 is 0 for a finite x and NaN otherwise; summed in independent lanes (no early
        // exit, no branch per entry) this checks a whole array at the cost of an axpy.
        let mut probe = [0.0; N];
        for (p, g) in probe.iter_mut().zip(&qp.g.as_slice()[..n]) {
            *p += g * 0.0;
        }
        if probe.iter().any(|p| *p != 0.0) {
            return Err(Status::NonFiniteInput);
        }
        // Row norms, by columns of A (contiguous, vectorised). A non-finite entry makes its
        // row's norm non-finite, which the row loop checks.
        let a = qp.a.as_slice();
        let mut norm2 = [0.0; M];
        self.norm1 = [0.0; M];
        for c in 0..n {
            let col = &a[M * c..M * c + m];
            for ((s2, s1), v) in norm2[..m].iter_mut().zip(&mut self.norm1[..m]).zip(col) {
                *s2 += v * v;
                *s1 += v.abs();
            }
        }
        let tol = self.settings.tol_feas;
        let mut feasible = true;
        for i in 0..m {
            let (l, u) = (qp.l[i], qp.u[i]);
            if l.is_nan() || u.is_nan() {
                return Err(Status::NonFiniteInput);
            }
            if !norm2[i].is_finite() {
                // A non-finite entry, or finite ones so large that their squares overflow.
                let finite = (0..n).all(|c| a[i + M * c].is_finite());
                return Err(if finite {
                    Status::NumericalError
                } else {
                    Status::NonFiniteInput
                });
            }
            self.state[i] = INACTIVE;
            if l > u || l == f64::INFINITY || u == f64::NEG_INFINITY {
                feasible = false;
            } else if l == f64::NEG_INFINITY && u == f64::INFINITY {
                self.state[i] = SKIP;
            } else if norm2[i] == 0.0 {
                // l <= 0 x <= u: a constant condition.
                if l > tol || u < -tol {
                    feasible = false;
                }
                self.state[i] = SKIP;
            }
            let norm = norm2[i].sqrt();
            self.inv_norm[i] = if norm > 0.0 { 1.0 / norm } else { 0.0 };
            self.thr_lo[i] = tol * norm.max(l.abs());
            self.thr_up[i] = tol * norm.max(u.abs());
            (self.wl[i], self.wu[i]) = if self.state[i] == INACTIVE {
                (l, u)
            } else {
                (f64::NEG_INFINITY, f64::INFINITY)
            };
        }
        Ok(feasible)
    }

    /// Loads row `row` with normal sign `sign` into `np` and returns its oriented bound b
    /// (the row holds when np·x >= b).
    #[inline(always)]
    fn load_row(&mut self, qp: &Qp<N, M>, row: usize, sign: f64) -> f64 {
        let n = qp.n();
        let a = qp.a.as_slice();
        self.np = [0.0; N];
        self.np_nnz = 0;
        for c in 0..n {
            let v = a[row + M * c];
            if v != 0.0 {
                self.np[c] = sign * v;
                self.np_nz[self.np_nnz] = c;
                self.np_nnz += 1;
            }
        }
        if sign > 0.0 {
            qp.l[row]
        } else {
            -qp.u[row]
        }
    }

    /// d = Jᵀ n⁺ for the row in `np`, sparse when it has few nonzeros.
    #[inline(always)]
    fn project_np(&mut self, n: usize) {
        if 2 * self.np_nnz <= n {
            let nz = &self.np_nz[..self.np_nnz];
            self.f.project_sparse(&self.np, nz, n, &mut self.d);
        } else {
            self.f.project(&self.np, n, &mut self.d);
        }
    }

    /// Whether the row in `d` = Jᵀ n⁺ depends linearly on the active rows: its component in
    /// the null-space part d[q..n] is below `tol_dependent` of its length. Returns that
    /// component's squared norm, and whether it is too small.
    #[inline(always)]
    fn null_component(&self, n: usize) -> (f64, bool) {
        let q = self.f.q;
        let d2: f64 = self.d[q..n].iter().map(|v| v * v).sum();
        let d1: f64 = self.d[..q].iter().map(|v| v * v).sum();
        let tol = self.settings.tol_dependent;
        (d2, d2 <= tol * tol * (d1 + d2))
    }

    /// Builds the factor of `set` and the S-pair it defines. Ok(false): the set is not
    /// consistent and the cold start is restored.
    #[inline(always)]
    fn warm_start(&mut self, qp: &Qp<N, M>, set: &ActiveSet<N>, iterations: &mut u32) -> bool {
        let (n, m) = (qp.n(), qp.m());
        if set.len() > n {
            return false;
        }
        self.j0 = self.f.j;
        for (row, bound) in set.iter() {
            if row >= m || self.state[row] != INACTIVE {
                self.undo_warm_start(qp);
                return false;
            }
            let eq = qp.l[row] == qp.u[row];
            let sign = match bound {
                _ if eq => 1.0,
                Bound::Lower if qp.l[row].is_finite() => 1.0,
                Bound::Upper if qp.u[row].is_finite() => -1.0,
                _ => {
                    self.undo_warm_start(qp);
                    return false;
                }
            };
            let b = self.load_row(qp, row, sign);
            self.project_np(n);
            if self.null_component(n).1 {
                self.undo_warm_start(qp);
                return false;
            }
            self.push_active(n, row, sign, eq, b, 0.0);
        }
        // The minimiser on the set; drop the most negative inequality multiplier until none is
        // negative, so that the start is dual feasible (each drop an iteration; at most n of
        // them, always completed, so that even a start that uses up `max_iter` returns a dual
        // feasible point).
        loop {
            self.solve_on_active_set();
            let mut worst = (0.0, usize::MAX);
            for k in 0..self.f.q {
                if !self.act_eq[k] && self.act_u[k] < worst.0 {
                    worst = (self.act_u[k], k);
                }
            }
            if worst.1 == usize::MAX {
                return true;
            }
            *iterations += 1;
            self.drop_active(qp, worst.1);
        }
    }

    #[inline(always)]
    fn undo_warm_start(&mut self, qp: &Qp<N, M>) {
        for k in 0..self.f.q {
            let row = self.act_row[k];
            self.state[row] = INACTIVE;
            (self.wl[row], self.wu[row]) = (qp.l[row], qp.u[row]);
        }
        self.f.j = self.j0;
        self.f.r = [[0.0; N]; N];
        self.f.q = 0;
        self.x = self.x0;
    }

    /// Appends an active row (its normal in `np`, its d = Jᵀ n⁺ in `d`) to the set and the
    /// factor.
    #[inline(always)]
    fn push_active(&mut self, n: usize, row: usize, sign: f64, eq: bool, b: f64, u: f64) {
        let q = self.f.q;
        self.act_row[q] = row;
        self.act_sign[q] = sign;
        self.act_eq[q] = eq;
        self.act_u[q] = u;
        self.act_n[q] = self.np;
        self.act_b[q] = b;
        self.state[row] = ACTIVE;
        (self.wl[row], self.wu[row]) = (f64::NEG_INFINITY, f64::INFINITY);
        self.f.add(&mut self.d, n);
    }

    /// The minimiser with the active rows as equalities, from the factor: with v = b - Nᵀ x0,
    /// w = R⁻ᵀ v, the multipliers are u = R⁻¹ w and x = x0 + J₁ w (H⁻¹ N u = J₁ R u). The
    /// start from a warm set.
    #[inline(always)]
    fn solve_on_active_set(&mut self) {
        let q = self.f.q;
        let mut v = [0.0; N];
        for k in 0..q {
            v[k] = self.act_b[k] - dot(&self.act_n[k], &self.x0);
        }
        let mut w = [0.0; N];
        self.f.solve_rt(&v, &mut w);
        self.f.range_space_step(&w, &mut self.z);
        for c in 0..N {
            self.x[c] = self.x0[c] + self.z[c];
        }
        self.f.solve_r(&w, &mut self.rv);
        self.act_u[..q].copy_from_slice(&self.rv[..q]);
        self.path_x += self.z.iter().fold(0.0f64, |s, v| s.max(v.abs()));
        self.path_u = self.rv[..q].iter().fold(0.0f64, |s, v| s.max(v.abs()));
    }

    /// One step of iterative refinement of (x, u) on the active set: with the residuals
    /// r = H x + g - N u and r_b = b - Nᵀ x at the current point, the correction is the
    /// equality-constrained minimiser of 1/2 dxᵀ H dx + rᵀ dx subject to Nᵀ dx = r_b, by the
    /// formula of [`Solver::solve_on_active_set`] with e0 = -H⁻¹ r in place of x0. Both the
    /// iterations and that formula build x as x0 plus steps; when x0 = -H⁻¹ g is large (an
    /// ill-conditioned H, a large g) and x small, that sum loses the digits of x0's magnitude,
    /// and the residuals at x, computed at x's magnitude, give them back. Returns |dx|₂.
    #[inline(always)]
    fn refine(&mut self, qp: &Qp<N, M>) -> f64 {
        let (n, q) = (qp.n(), self.f.q);
        let hs = qp.h.as_slice();
        // r = H x + g (H symmetric from its upper triangle, by columns) - sum_j u_j n_j.
        let mut r = [0.0; N];
        r[..n].copy_from_slice(&qp.g.as_slice()[..n]);
        for c in 0..n {
            let col = &hs[N * c..N * c + n];
            let xc = self.x[c];
            let mut s = 0.0;
            for i in 0..c {
                r[i] += col[i] * xc;
                s += col[i] * self.x[i];
            }
            r[c] += s + col[c] * xc;
        }
        for k in 0..q {
            axpy(-self.act_u[k], &self.act_n[k], &mut r);
        }
        // e0 = -H⁻¹ r = -J Jᵀ r.
        self.f.project(&r, n, &mut self.d);
        let mut e0 = [0.0; N];
        for c in 0..n {
            axpy(-self.d[c], &self.f.j[c], &mut e0);
        }
        let mut v = [0.0; N];
        for k in 0..q {
            v[k] = self.act_b[k] - dot(&self.act_n[k], &self.x) - dot(&self.act_n[k], &e0);
        }
        let mut w = [0.0; N];
        self.f.solve_rt(&v, &mut w);
        self.f.range_space_step(&w, &mut self.z);
        let mut moved = 0.0;
        for c in 0..N {
            let dx = e0[c] + self.z[c];
            self.x[c] += dx;
            moved += dx * dx;
        }
        self.f.solve_r(&w, &mut self.rv);
        for k in 0..q {
            let u = self.act_u[k] + self.rv[k];
            // A multiplier the iterations kept >= 0 comes out of the correction at most
            // rounding below 0 (a weakly active row).
            self.act_u[k] = if self.act_eq[k] { u } else { u.max(0.0) };
        }
        moved.sqrt()
    }

    /// Removes the active row at position k.
    #[inline(always)]
    fn drop_active(&mut self, qp: &Qp<N, M>, k: usize) {
        let q = self.f.q;
        let row = self.act_row[k];
        self.state[row] = INACTIVE;
        (self.wl[row], self.wu[row]) = (qp.l[row], qp.u[row]);
        self.act_row.copy_within(k + 1..q, k);
        self.act_sign.copy_within(k + 1..q, k);
        self.act_eq.copy_within(k + 1..q, k);
        self.act_u.copy_within(k + 1..q, k);
        self.act_n.copy_within(k + 1..q, k);
        self.act_b.copy_within(k + 1..q, k);
        self.f.remove(k);
    }

    /// The main loop, from the current S-pair, until no row is violated (`Solved`) or it
    /// stops otherwise.
    #[inline(always)]
    fn iterate(&mut self, qp: &Qp<N, M>, iterations: &mut u32) -> Status {
        match self.iterate_inner(qp, iterations) {
            Ok(()) => Status::Solved,
            Err(s) => s,
        }
    }

    #[inline(always)]
    fn iterate_inner(&mut self, qp: &Qp<N, M>, iterations: &mut u32) -> Result<(), Status> {
        let (n, m) = (qp.n(), qp.m());
        let a = qp.a.as_slice();
        let (l, u) = (qp.l.as_slice(), qp.u.as_slice());
        let tol_dep2 = self.settings.tol_dependent * self.settings.tol_dependent;
        loop {
            // Row values, by columns of A (contiguous, vectorised).
            self.ax[..m].fill(0.0);
            for c in 0..n {
                let xc = self.x[c];
                for (v, aic) in self.ax[..m].iter_mut().zip(&a[M * c..M * c + m]) {
                    *v += xc * aic;
                }
            }
            // The most violated row by distance to its half-space. A violation counts beyond
            // tol_feas max(|a_i|, |bound|, |a_i|₁ |x|∞): the last term is the scale at which
            // a_i x is computed, whose rounding is no violation.
            // Scores first, in one branch-free (vectorised) loop over the working bounds, then
            // the largest.
            let x_inf = self.x.iter().fold(0.0f64, |s, v| s.max(v.abs()));
            let tol_x = self.settings.tol_feas * x_inf;
            for i in 0..m {
                let grows = tol_x * self.norm1[i];
                let below = self.wl[i] - self.ax[i];
                let above = self.ax[i] - self.wu[i];
                let lo = if below > self.thr_lo[i].max(grows) {
                    below
                } else {
                    0.0
                };
                let up = if above > self.thr_up[i].max(grows) {
                    above
                } else {
                    0.0
                };
                self.score[i] = lo.max(up) * self.inv_norm[i];
            }
            let (mut p, mut best) = (usize::MAX, 0.0);
            for (i, &sc) in self.score[..m].iter().enumerate() {
                if sc > best {
                    (p, best) = (i, sc);
                }
            }
            if p == usize::MAX {
                return Ok(());
            }
            let sign = if l[p] - self.ax[p] > self.ax[p] - u[p] {
                1.0
            } else {
                -1.0
            };
            let eq = l[p] == u[p];
            let b = self.load_row(qp, p, sign);
            // s = n⁺·x - b < 0: p's (oriented) slack; u_p its multiplier.
            let mut s = sign * self.ax[p] - b;
            let mut u_p = 0.0;
            // If the solve stops before p joins (the limit, or infeasibility), p's multiplier
            // belongs to the returned point: H x + g = N u + u_p n⁺ holds only with it.
            self.pending_row = p;
            self.pending_sign = sign;
            self.pending_u = 0.0;
            loop {
                if *iterations >= self.settings.max_iter {
                    self.pending_u = u_p;
                    return Err(Status::MaxIterations);
                }
                *iterations += 1;
                let q = self.f.q;
                self.project_np(n);
                self.f.null_space_step(&self.d, n, &mut self.z);
                self.f.solve_r(&self.d, &mut self.rv);
                let d2: f64 = self.d[q..n].iter().map(|v| v * v).sum();
                let d1: f64 = self.d[..q].iter().map(|v| v * v).sum();
                let dependent = d2 <= tol_dep2 * (d1 + d2);
                // The dual step length t1: the first active inequality multiplier to reach 0.
                let (mut t1, mut k) = (f64::INFINITY, usize::MAX);
                for j in 0..q {
                    if !self.act_eq[j] && self.rv[j] > 0.0 {
                        let t = self.act_u[j] / self.rv[j];
                        if t < t1 {
                            (t1, k) = (t, j);
                        }
                    }
                }
                // The primal step length t2: p's slack to zero along z (n⁺·z = |d₂|²).
                let t2 = if dependent { f64::INFINITY } else { -s / d2 };
                if k == usize::MAX && dependent {
                    self.pending_u = u_p;
                    return Err(Status::Infeasible);
                }
                let t = t1.min(t2);
                if !dependent {
                    let mut z_inf = 0.0f64;
                    for c in 0..N {
                        self.x[c] += t * self.z[c];
                        z_inf = z_inf.max(self.z[c].abs());
                    }
                    self.path_x += t * z_inf;
                }
                let rv_inf = self.rv[..q].iter().fold(0.0f64, |s, v| s.max(v.abs()));
                self.path_u += t * rv_inf + t;
                for j in 0..q {
                    let v = self.act_u[j] - t * self.rv[j];
                    // Rounding must not make a multiplier that t1 keeps >= 0 negative.
                    self.act_u[j] = if self.act_eq[j] { v } else { v.max(0.0) };
                }
                u_p += t;
                if t2 <= t1 {
                    // Full step: p holds and joins the active set.
                    self.push_active(n, p, sign, eq, b, u_p);
                    break;
                }
                // Partial step: row k leaves; p is still violated, by less.
                s += t * d2;
                self.act_u[k] = 0.0;
                self.drop_active(qp, k);
            }
        }
    }

    /// Writes the solution: y from the multipliers, the active set, the objective.
    #[inline(always)]
    fn finish(&mut self, qp: &Qp<N, M>, mut status: Status, iterations: u32) {
        let (n, q) = (qp.n(), self.f.q);
        let sol = &mut self.solution;
        sol.iterations = iterations;
        for c in 0..n {
            sol.x[c] = self.x[c];
        }
        if status != Status::Solved && self.pending_u != 0.0 {
            sol.y[self.pending_row] = -self.pending_sign * self.pending_u;
        }
        for k in 0..q {
            let row = self.act_row[k];
            // H x + g = sum u_j n_j with n_j = s_j a_j, so y_row = -s_j u_j.
            sol.y[row] = -self.act_sign[k] * self.act_u[k];
            let bound = if self.act_eq[k] {
                Bound::Equality
            } else if self.act_sign[k] > 0.0 {
                Bound::Lower
            } else {
                Bound::Upper
            };
            // Cannot fail: q <= n <= N.
            let _ = sol.active.push(row, bound);
        }
        sol.objective = qp.objective_inline(&sol.x);
        let finite = sol.objective.is_finite()
            && sol.x.iter().all(|v| v.is_finite())
            && sol.y.iter().all(|v| v.is_finite());
        if !finite {
            status = Status::NumericalError;
            sol.x = SVector::zeros();
            sol.y = SVector::zeros();
            sol.active.clear();
            sol.objective = f64::NAN;
        }
        sol.status = status;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// A random QP: H = BᵀB + I/10, rows around a feasible point, some two-sided, some
    /// equalities, g pushing the unconstrained minimiser away.
    fn random_qp(rng: &mut rand_chacha::ChaCha8Rng, n: usize, m: usize) -> Qp<12, 48> {
        let mut qp = Qp::<12, 48>::new(n, m).unwrap();
        let b: Vec<f64> = (0..n * n).map(|_| rng.gen_range(-1.0..1.0)).collect();
        for i in 0..n {
            for j in 0..n {
                let bb: f64 = (0..n).map(|k| b[k * n + i] * b[k * n + j]).sum();
                qp.h[(i, j)] = bb + if i == j { 0.1 } else { 0.0 };
            }
            qp.g[i] = rng.gen_range(-10.0..10.0);
        }
        let xf: Vec<f64> = (0..n).map(|_| rng.gen_range(-1.0..1.0)).collect();
        for i in 0..m {
            let mut ax = 0.0;
            for c in 0..n {
                qp.a[(i, c)] = rng.gen_range(-1.0..1.0);
                ax += qp.a[(i, c)] * xf[c];
            }
            match rng.gen_range(0..10) {
                0 => (qp.l[i], qp.u[i]) = (ax, ax),
                1..=4 => qp.u[i] = ax + rng.gen_range(0.0..1.0),
                5..=8 => qp.l[i] = ax - rng.gen_range(0.0..1.0),
                _ => (qp.l[i], qp.u[i]) = (ax - 0.5, ax + 0.5),
            }
        }
        qp
    }

    /// The AVX2 build of the solve and the baseline one give the same bits: the dispatch in
    /// `Solver::run` changes the speed, never the result.
    #[test]
    #[cfg(all(target_arch = "x86_64", not(target_feature = "avx2")))]
    fn avx2_and_baseline_agree_bit_for_bit() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            eprintln!("no AVX2 on this CPU: nothing to compare");
            return;
        }
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let settings = Settings::default();
        let (mut base, mut wide) = (
            Solver::<12, 48>::new(settings).unwrap(),
            Solver::<12, 48>::new(settings).unwrap(),
        );
        let mut iterations = 0;
        for case in 0..2000 {
            let n = 1 + case % 12;
            let m = rng.gen_range(0..=48);
            let qp = random_qp(&mut rng, n, m);
            let warm = base.solution().active;
            for start in [None, Some(&warm)] {
                base.run_impl(&qp, start);
                // SAFETY: AVX2 is available (checked above).
                unsafe { wide.run_avx2(&qp, start) };
                let (a, b) = (base.solution(), wide.solution());
                assert_eq!(a.status, b.status, "case {case}");
                assert_eq!(a.iterations, b.iterations, "case {case}");
                assert_eq!(a.active, b.active, "case {case}");
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(a.x.as_slice()), bits(b.x.as_slice()), "case {case}");
                assert_eq!(bits(a.y.as_slice()), bits(b.y.as_slice()), "case {case}");
                assert_eq!(a.objective.to_bits(), b.objective.to_bits(), "case {case}");
                iterations += a.iterations;
            }
        }
        assert!(
            iterations > 10_000,
            "the problems should exercise the iterations"
        );
    }
}
