//! The primary QP of the linear friction model (the pyramid) on quadbal-qp, the dense
//! Goldfarb-Idnani dual active-set solver: exact to rounding, a few microseconds, no allocation.
//!
//! The rows are those of [`Layout`] in the same order, with two differences that the dual
//! method makes cheaper: a joint's two torque rows are one two-sided row
//! (`-1 <= tau_j / tau_max,j <= 1`, 12 rows instead of 24: at most one side can be active, and
//! the solver checks one row), and the minimum normal force is a lower bound (`F_z >= f_min`)
//! rather than a negated upper one. With four feet, torque limits and a minimum normal force
//! that is 4 + 4 + 12 + 16 = 36 rows ([`MAX_EXACT_ROWS`]).
//!
//! One solver serves every contact set (it holds only workspace); each contact set keeps the
//! active set of its last certified solve, the warm start of its next tick. A solve counts as
//! the QP's optimum only if its KKT residual ([`quadbal_qp::Qp::kkt_residual`], in the scaled
//! units where the data are O(1)) is within the controller's tolerance; the caller decides what
//! to do otherwise (Clarabel, or the relaxed QP for an infeasible one).

use quadbal_qp::{ActiveSet, KktResidual, Qp, Settings as QpSettings, Solver, Status};

use super::assembly::QpData;
use super::layout::{Layout, MAX_ROWS, NX};
use crate::controller::error::ControlError;
use crate::controller::polygon::MAX_EDGES;
use crate::controller::settings::{FrictionModel, Settings};
use crate::{ContactSet, N_LEGS};

/// Most rows of the two-sided form: F_z rows, COP rows, one row per joint, pyramid rows.
pub const MAX_EXACT_ROWS: usize = N_LEGS + MAX_EDGES + NX + 4 * N_LEGS;

/// Contact sets, indexed by [`ContactSet::bits`].
const SETS: usize = 1 << N_LEGS;

/// The QP type of the active-set solver.
pub type ExactProblem = Qp<NX, MAX_EXACT_ROWS>;

/// How one active-set solve ended, as the controller reads it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ExactOutcome {
    /// Solved and certified: the KKT residual is within the tolerance.
    Optimal,
    /// The solver proved the QP primal infeasible.
    Infeasible,
    /// The solver stopped without a certified optimum: its status, and the KKT residual of
    /// what it returned (NaN when it returned nothing).
    Failed(Status, f64),
}

/// Where the rows of the two-sided form are, for one contact set.
#[derive(Debug, Clone, Copy)]
struct Rows {
    fz: usize,
    cop: usize,
    tau: usize,
    n_tau: usize,
    tan: usize,
    m: usize,
}

impl Rows {
    fn of(l: &Layout) -> Self {
        let fz = 0;
        let cop = fz + l.n_fz;
        let tau = cop + l.n_cop;
        let n_tau = l.n_tau / 2;
        let tan = tau + n_tau;
        Rows {
            fz,
            cop,
            tau,
            n_tau,
            tan,
            m: tan + 4 * l.p,
        }
    }
}

/// The active-set solver of the primary QPs, its data and each contact set's last active set.
#[derive(Debug, Clone)]
pub struct ExactQp {
    qp: ExactProblem,
    solver: Solver<NX, MAX_EXACT_ROWS>,
    /// The last certified active set of each contact set, `None` until there is one (or after
    /// a solve that did not certify).
    last: [Option<ActiveSet<NX>>; SETS],
    /// mu_A of the pyramid.
    mu: f64,
    /// The KKT residual a solve must reach to count as the optimum.
    tol_kkt: f64,
    kkt: KktResidual,
    /// The contact set whose data `qp` holds.
    contacts: Option<ContactSet>,
}

impl ExactQp {
    /// The solver for `settings` (pyramid friction; the caller does not use it for the cone).
    pub fn new(settings: &Settings) -> Result<Self, ControlError> {
        let s = &settings.solver;
        let qp_settings = QpSettings {
            max_iter: s.active_set_max_iter,
            ..QpSettings::default()
        };
        let invalid = |_| ControlError::InvalidSettings {
            field: "solver.active_set_max_iter".into(),
            reason: "must be >= 1".into(),
        };
        Ok(ExactQp {
            qp: Qp::new(NX, 0).map_err(invalid)?,
            solver: Solver::new(qp_settings).map_err(invalid)?,
            last: [None; SETS],
            mu: settings.friction_bound(),
            tol_kkt: s.polish_tol,
            kkt: KktResidual::default(),
            contacts: None,
        })
    }

    /// Writes `data` as the two-sided QP of `layout` (a pyramid layout of a stance set).
    pub fn fill(&mut self, layout: &Layout, data: &QpData) {
        debug_assert_eq!(layout.friction, FrictionModel::Pyramid);
        let rows = Rows::of(layout);
        let qp = &mut self.qp;
        // Within capacity by construction (MAX_EXACT_ROWS counts every row group at its most).
        let _ = qp.set_dimensions(NX, rows.m);
        qp.h = data.hessian;
        qp.g = data.gradient;
        qp.a.fill(0.0);
        for i in 0..layout.n_fz {
            let r = rows.fz + i;
            qp.a[(r, layout.force_col(i, 2))] = 1.0;
            qp.l[r] = data.fz_min;
            qp.u[r] = f64::INFINITY;
        }
        for k in 0..layout.n_cop {
            let r = rows.cop + k;
            for i in 0..layout.p {
                qp.a[(r, layout.force_col(i, 2))] = data.cop[(k, i)];
            }
            qp.l[r] = f64::NEG_INFINITY;
            qp.u[r] = 0.0;
        }
        for j in 0..rows.n_tau {
            let r = rows.tau + j;
            for c in 0..NX {
                qp.a[(r, c)] = data.tau_a[(j, c)];
            }
            qp.l[r] = -1.0 - data.tau_b[j];
            qp.u[r] = 1.0 - data.tau_b[j];
        }
        for i in 0..layout.p {
            let bound = self.mu * data.friction_scale[i];
            for (t, comp) in [0usize, 1].into_iter().enumerate() {
                for (u, sign) in [1.0, -1.0].into_iter().enumerate() {
                    let r = rows.tan + 4 * i + 2 * t + u;
                    qp.a[(r, layout.force_col(i, comp))] = sign;
                    qp.a[(r, layout.force_col(i, 2))] = -bound;
                    qp.l[r] = f64::NEG_INFINITY;
                    qp.u[r] = 0.0;
                }
            }
        }
        self.contacts = Some(layout.contacts);
    }

    /// Solves the QP last filled: from the contact set's last certified active set if `warm`
    /// and there is one, else cold (from the unconstrained minimiser). Certifies the result by
    /// its KKT residual and keeps its active set for the next tick only then.
    pub fn solve(&mut self, warm: bool) -> ExactOutcome {
        let Some(contacts) = self.contacts else {
            return ExactOutcome::Failed(Status::Unsolved, f64::NAN);
        };
        let idx = contacts.bits() as usize;
        let sol = match (warm, &self.last[idx]) {
            (true, Some(set)) => self.solver.solve_warm(&self.qp, set),
            _ => self.solver.solve(&self.qp),
        };
        self.last[idx] = None;
        self.kkt = match sol.status {
            Status::Solved | Status::MaxIterations | Status::Infeasible => {
                self.qp.kkt_residual(&sol.x, &sol.y)
            }
            _ => KktResidual {
                stationarity: f64::NAN,
                primal: f64::NAN,
                dual: f64::NAN,
                complementarity: f64::NAN,
            },
        };
        match sol.status {
            Status::Solved if self.kkt.within(self.tol_kkt) => {
                self.last[idx] = Some(sol.active);
                ExactOutcome::Optimal
            }
            Status::Infeasible => ExactOutcome::Infeasible,
            status => ExactOutcome::Failed(status, self.kkt.max()),
        }
    }

    /// The solution of the last solve (scaled units; meaningful after [`ExactOutcome::Optimal`]).
    pub fn x(&self) -> &nalgebra::SVector<f64, NX> {
        &self.solver.solution().x
    }

    /// The iterations of the last solve (rows added plus rows dropped).
    pub fn iterations(&self) -> u32 {
        self.solver.solution().iterations
    }

    /// Whether the last solve started from a previous active set.
    pub fn warm_started(&self) -> bool {
        self.solver.solution().warm_start == quadbal_qp::WarmStart::Used
    }

    /// The KKT residual of the last solve's result.
    pub fn kkt(&self) -> KktResidual {
        self.kkt
    }

    /// The QP last filled, in the solver's form (for tests, benchmarks and diagnostics).
    pub fn problem(&self) -> &ExactProblem {
        &self.qp
    }

    /// The contact set whose QP [`ExactQp::problem`] holds.
    pub fn contacts(&self) -> Option<ContactSet> {
        self.contacts
    }

    /// The last solve's multipliers in the row order of Clarabel's form ([`Layout`]: minimum
    /// normal force as `-F_z <= -f_min`, each joint's two torque rows), so that a dense copy of
    /// that form carries them; `out` has [`MAX_ROWS`] entries, the first `layout.m` written.
    pub fn multipliers_in_layout(&self, layout: &Layout, out: &mut [f64; MAX_ROWS]) {
        let rows = Rows::of(layout);
        let y = &self.solver.solution().y;
        out.fill(0.0);
        for i in 0..layout.n_fz {
            out[layout.row_fz + i] = -y[rows.fz + i];
        }
        for k in 0..layout.n_cop {
            out[layout.row_cop + k] = y[rows.cop + k];
        }
        for j in 0..rows.n_tau {
            let yj = y[rows.tau + j];
            out[layout.row_tau + 2 * j] = yj.max(0.0);
            out[layout.row_tau + 2 * j + 1] = (-yj).max(0.0);
        }
        for k in 0..4 * layout.p {
            out[layout.row_tan + k] = y[rows.tan + k];
        }
    }
}
