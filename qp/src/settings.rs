//! The solver's settings, with documented defaults and a `validate` (as Clarabel's
//! `DefaultSettings`).

use crate::Error;

/// Settings of a [`Solver`](crate::Solver). All tolerances are relative (dimensionless); they are
/// chosen for data of order one, such as the controller's QP in its scaled units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Most iterations of one solve: every constraint added (a full step) and every constraint
    /// dropped (a partial step) counts one. When it is reached the solve stops with
    /// [`Status::MaxIterations`](crate::Status) and the last (dual feasible, primal infeasible)
    /// iterate. A warm start's drops of rows with negative multipliers (at most n) count too,
    /// but always complete, so that the point returned is dual feasible. Default 100: a solve adds each row of
    /// its final active set (at most n) once, plus a few additions and drops when a row enters
    /// and leaves again; the controller-sized random tests (n = 12, m = 48) need at most a few
    /// tens.
    pub max_iter: u32,
    /// Primal feasibility tolerance: row i counts as satisfied while it violates its bound by at
    /// most `tol_feas * max(|a_i|, |bound|)` (|a_i| the row's Euclidean norm), i.e. a relative
    /// distance of `tol_feas` from its half-space. The solve ends when every row is satisfied in
    /// this sense. Default 1e-10: well above the rounding of `a_i x` for data and solutions of
    /// order one (about 1e-15) and well below the 1e-9 at which a caller certifies the KKT
    /// conditions.
    pub tol_feas: f64,
    /// Linear-dependence tolerance: a row whose normal, in the metric of H^-1, has a component
    /// orthogonal to the active rows' normals below `tol_dependent` of its length is treated as
    /// linearly dependent on them (Goldfarb-Idnani's z = 0: no primal step, a pure dual step).
    /// Default 1e-10: exactly dependent rows (duplicates, the four facets of a friction pyramid
    /// at its apex) come out at rounding level, about 1e-15 times the condition number of the
    /// factor; independent rows of well-scaled data are far above it.
    pub tol_dependent: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            max_iter: 100,
            tol_feas: 1e-10,
            tol_dependent: 1e-10,
        }
    }
}

impl Settings {
    /// Checks every field's range: `max_iter >= 1`; `tol_feas` and `tol_dependent` finite, in
    /// (0, 1e-3] (a looser tolerance would no longer solve the QP, only approximate it).
    pub fn validate(&self) -> Result<(), Error> {
        if self.max_iter == 0 {
            return Err(Error::InvalidSettings {
                field: "max_iter",
                reason: "must be >= 1",
            });
        }
        let in_range = |v: f64| v.is_finite() && v > 0.0 && v <= 1e-3;
        if !in_range(self.tol_feas) {
            return Err(Error::InvalidSettings {
                field: "tol_feas",
                reason: "must be finite, in (0, 1e-3]",
            });
        }
        if !in_range(self.tol_dependent) {
            return Err(Error::InvalidSettings {
                field: "tol_dependent",
                reason: "must be finite, in (0, 1e-3]",
            });
        }
        Ok(())
    }
}
