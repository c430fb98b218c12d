//! One Clarabel solver per contact set and variant (primary or relaxed), built once on the
//! pattern of the assembled data, then per tick updated in place and run; Clarabel's settings,
//! and its statuses as the controller reads them.

use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus};

use super::assembly::{Buffers, QpData};
use super::layout::{Layout, MAX_ROWS, NX};
use crate::controller::error::ControlError;
use crate::controller::reference::TickStatus;
use crate::controller::settings::Settings;
use crate::ContactSet;

/// One Clarabel solver for one contact set (primary or relaxed), its pattern and buffers.
pub struct QpInstance {
    /// Where the variables and rows of this QP are.
    pub layout: Layout,
    /// The active set of the last successful polish or warm start.
    pub(super) last_active: [bool; MAX_ROWS],
    pub(super) last_active_valid: bool,
    pub(super) buf: Buffers,
    a_index: Vec<usize>,
    p_index: Vec<usize>,
    a_nz: Vec<f64>,
    p_nz: Vec<f64>,
    pub(super) solver: DefaultSolver<f64>,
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

impl QpInstance {
    /// Builds the solver of `contacts` (p >= 1) with the pattern of `data`.
    pub fn new(
        contacts: ContactSet,
        settings: &Settings,
        relaxed: bool,
        data: &QpData,
    ) -> Result<Self, ControlError> {
        let layout = Layout::new(contacts, settings, relaxed);
        let mut buf = Buffers::new(layout, settings);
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

    /// The primal solution of the last solve (length `layout.n`).
    pub fn x(&self) -> &[f64] {
        &self.solver.solution.x
    }

    /// The dual solution (multipliers of the rows) of the last solve.
    pub fn z(&self) -> &[f64] {
        &self.solver.solution.z
    }
}

/// The controller's status of a primary QP from Clarabel's, when its solution could not be
/// polished to the exact one (a polished solve is [`TickStatus::Solved`]): Clarabel's `Solved` is
/// then its interior point, at its tolerances.
pub(in crate::controller) fn qp_status(status: SolverStatus) -> TickStatus {
    match status {
        SolverStatus::Solved => TickStatus::InteriorPoint,
        SolverStatus::AlmostSolved => TickStatus::AlmostSolved,
        SolverStatus::MaxIterations | SolverStatus::MaxTime => TickStatus::MaxIterations,
        _ => TickStatus::Inaccurate,
    }
}

/// Whether the solution `x` of a solve that ended with `status` can be used: finite, and not
/// from a solve that found the QP infeasible or never started.
pub(in crate::controller) fn usable(status: SolverStatus, x: &[f64]) -> bool {
    let finite = x.iter().take(NX).all(|v| v.is_finite());
    finite
        && !matches!(
            status,
            SolverStatus::PrimalInfeasible
                | SolverStatus::AlmostPrimalInfeasible
                | SolverStatus::DualInfeasible
                | SolverStatus::AlmostDualInfeasible
                | SolverStatus::Unsolved
        )
}

/// Clarabel's status as a static name.
pub fn status_name(status: SolverStatus) -> &'static str {
    match status {
        SolverStatus::Unsolved => "Unsolved",
        SolverStatus::Solved => "Solved",
        SolverStatus::PrimalInfeasible => "PrimalInfeasible",
        SolverStatus::DualInfeasible => "DualInfeasible",
        SolverStatus::AlmostSolved => "AlmostSolved",
        SolverStatus::AlmostPrimalInfeasible => "AlmostPrimalInfeasible",
        SolverStatus::AlmostDualInfeasible => "AlmostDualInfeasible",
        SolverStatus::MaxIterations => "MaxIterations",
        SolverStatus::MaxTime => "MaxTime",
        SolverStatus::NumericalError => "NumericalError",
        SolverStatus::InsufficientProgress => "InsufficientProgress",
        SolverStatus::CallbackTerminated => "CallbackTerminated",
    }
}
