//! An exact dense dual active-set solver for small strictly convex QPs:
//!
//! ```text
//! minimise  1/2 xᵀ H x + gᵀ x   subject to   l <= A x <= u,   H symmetric positive definite,
//! ```
//!
//! written for quadbal's per-tick contact-force QP (12 variables, up to about 48 rows) but
//! general: any n <= `N`, m <= `M` fixed at compile time as capacities of a
//! [`Qp<N, M>`](Qp) and a [`Solver<N, M>`](Solver), so that after construction nothing
//! allocates.
//!
//! # Method
//!
//! The dual method of D. Goldfarb and A. Idnani, "A numerically stable dual method for solving
//! strictly convex quadratic programs", *Mathematical Programming* 27, 1-33 (1983), the method
//! of quadprog and eiquadprog. It starts from the unconstrained minimiser -H⁻¹ g (or from a
//! given active set's minimiser: the warm start) and adds violated rows one at a time, dropping
//! rows whose multipliers would turn negative, so that every iterate is dual feasible and the
//! first primal feasible one is the solution. H is factorised once per solve (Cholesky); the
//! factor of the active rows, J = L⁻ᵀ Q and R with L⁻¹ N = Q R, is updated by Givens rotations
//! when a row is added or dropped (O(n²) each), never refactorised. Two-sided rows are handled
//! directly: at most one side of a row is active, equalities are added when violated and never
//! dropped. Linearly dependent rows (duplicates, redundant rows) need no special case: the
//! method takes a pure dual step for them, and detects primal infeasibility when that step is
//! unbounded.
//!
//! The result is exact to rounding: on [`Status::Solved`] every row holds to
//! [`Settings::tol_feas`] (relative, 1e-10 by default), the multipliers have the right signs
//! exactly, and when the path of the iterations was long against the solution's size (a far
//! unconstrained minimiser, whose digits the sum of steps loses) x and the multipliers get one
//! or two steps of iterative refinement on the final active set. [`Qp::kkt_residual`] measures
//! the KKT conditions of any candidate, so a caller can certify a solution ("KKT to 1e-9").
//! Failures are statuses, never panics, and no status returns a NaN.
//!
//! Tolerances: [`Settings::tol_feas`] for primal feasibility, [`Settings::tol_dependent`] for
//! treating a row as linearly dependent on the active ones; a Cholesky pivot below 100 ε of
//! H's largest diagonal entry means H is not positive definite.
//!
//! On x86-64 the solve is compiled twice, for the baseline and for AVX2, and picks the second
//! at run time where the CPU has it; both give the same bits (no FMA, fixed summation orders).
//!
//! # Example
//!
//! ```
//! use quadbal_qp::{Bound, Qp, Settings, Solver, Status, WarmStart};
//!
//! // minimise 1/2 |x|^2 - x_0 - x_1  subject to  x_0 + x_1 <= 1,  0 <= x_1 <= 0.25.
//! let mut qp = Qp::<2, 2>::new(2, 2)?;
//! qp.g[0] = -1.0;
//! qp.g[1] = -1.0;
//! qp.a[(0, 0)] = 1.0;
//! qp.a[(0, 1)] = 1.0;
//! qp.u[0] = 1.0;
//! qp.a[(1, 1)] = 1.0;
//! qp.l[1] = 0.0;
//! qp.u[1] = 0.25;
//!
//! let mut solver = Solver::<2, 2>::new(Settings::default())?;
//! let sol = solver.solve(&qp);
//! assert_eq!(sol.status, Status::Solved);
//! assert!((sol.x[0] - 0.75).abs() < 1e-12 && (sol.x[1] - 0.25).abs() < 1e-12);
//! assert_eq!(sol.active.bound_of(0), Some(Bound::Upper));
//! assert_eq!(sol.active.bound_of(1), Some(Bound::Upper));
//! assert!(sol.y[0] > 0.0 && sol.y[1] > 0.0); // both at their upper bounds
//! assert!(qp.kkt_residual(&sol.x, &sol.y).within(1e-9));
//!
//! // The next tick: a slightly different QP, started from this tick's active set.
//! let last = sol.active;
//! qp.g[0] = -1.1;
//! let sol = solver.solve_warm(&qp, &last);
//! assert_eq!(sol.status, Status::Solved);
//! assert_eq!(sol.warm_start, WarmStart::Used);
//! assert_eq!(sol.iterations, 0); // the same rows are active: no iteration needed
//! # Ok::<(), quadbal_qp::Error>(())
//! ```

mod active_set;
mod error;
mod factor;
mod problem;
mod settings;
mod solver;

pub use active_set::{ActiveSet, Bound};
pub use error::Error;
pub use problem::{KktResidual, Qp};
pub use settings::Settings;
pub use solver::{Solution, Solver, Status, WarmStart};
