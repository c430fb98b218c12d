//! The QP of one contact set on the dense active-set solver (the pyramid) and on Clarabel (the
//! cone, the relaxed QP, the fallback), Clarabel's with its fixed sparsity pattern, built once
//! and then only updated (docs/method.md section 4; the paper's eq. 36-37, after the analytic elimination of the dynamics rows).
//!
//! [`QpController`](crate::controller::QpController) eliminates the dynamics rows and writes
//! each tick's data into a [`QpData`]: dense, fixed-size, in scaled units. This module turns it
//! into the QP of the contact set, primary or relaxed (with slacks), and solves it:
//!
//! - `formulation.rs`: the tick's data, step by step: the dynamics rows eliminated, the cost,
//!   the COP, friction and torque rows.
//! - `layout.rs`: the [`Layout`], which variables and rows the QP has and in which order (its
//!   doc has the table of rows), and the scaling of the variables: accelerations in g, forces
//!   in the nominal foot load, so that the data are O(1), the units the solver's and the
//!   polish's tolerances are set in.
//! - `assembly.rs`: writes a [`QpData`] into the dense P, q, A, b of the QP. It writes the same
//!   entries whatever the values, because Clarabel's in-place updates need the sparsity pattern
//!   it was built with: a coefficient that happens to be zero stays a stored nonzero.
//! - `clarabel.rs`: the [`QpInstance`], one Clarabel solver built on that pattern at
//!   construction; each tick copies the dense values into its nonzeros, updates it in place and
//!   runs it. Construction is the only allocation: `step` must not allocate. Also Clarabel's
//!   settings and what its statuses mean to the controller.
//! - `active_set.rs`: the exact solve of the equality-constrained QP on a set of active rows,
//!   accepted only if the KKT conditions hold. After Clarabel it polishes the interior-point
//!   solution (which stops at a tolerance) to the exact one; before it, started from the last
//!   tick's active set, it replaces Clarabel whenever that set, or one a few corrections away,
//!   passes the check.
//! - `exact.rs`: [`ExactQp`], the primary QP of the pyramid in the two-sided form of
//!   quadbal-qp's dense dual active-set solver (Goldfarb-Idnani), which solves it exactly in
//!   microseconds, cold or from the last tick's active set, certified by its KKT residual;
//!   Clarabel is then only its fallback, and stays the solver of the cone and of the relaxed QP.
//! - `dense.rs`: [`DenseProblem`], a dense copy of the last problem and its solution, for tests
//!   and diagnostics.

mod active_set;
mod assembly;
mod clarabel;
mod dense;
mod exact;
pub(in crate::controller) mod formulation;
mod layout;

pub use assembly::QpData;
pub use clarabel::{clarabel_settings, status_name, QpInstance};
pub(in crate::controller) use clarabel::{qp_status, usable};
pub use dense::DenseProblem;
pub use exact::{ExactOutcome, ExactProblem, ExactQp, MAX_EXACT_ROWS};
pub(in crate::controller) use layout::Scaling;
pub use layout::{Layout, MAX_ROWS, NX, TORQUE_ROWS};
