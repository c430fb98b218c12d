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
    /// but always complete, so that the point returned is dual feasible. Default 200: a solve
    /// adds each row of its final active set (at most n) once, plus the rows it adds and drops
    /// again on the way; the controller's own QPs take at most 13 from cold, and of 100,000
    /// random QPs per size in the tests (natural ones with their unconstrained minimiser far
    /// out) none took more than 68 at n = 12, m = 48, nor more than 103 of 10,000 at the
    /// capacity n = 24, m = 64.
    pub max_iter: u32,
    /// Primal feasibility tolerance: row i counts as satisfied while it violates its bound by at
    /// most `tol_feas * max(|a_i|₂, |bound|, |a_i|₁ |x|∞)`, i.e. a relative distance of
    /// `tol_feas` from its half-space, or, for a large x, `tol_feas` relative to the scale at
    /// which a_i x is computed. The solve ends when every row is satisfied in this sense.
    /// Default 1e-10: well above the rounding of `a_i x` for data and solutions of order one
    /// (about 1e-15) and well below the 1e-9 at which a caller certifies the KKT conditions.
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
            max_iter: 200,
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
