//! Why a control tick produced no torques.

use crate::Leg;

/// A control tick that produced no command. A tick that succeeds with reduced quality (a relaxed
/// or inexact QP) is not an error: see [`TickStatus`](crate::controller::TickStatus).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ControlError {
    /// An element of q or v is NaN or infinite.
    #[error("non-finite state: {which}[{index}] = {value}")]
    NonFiniteState {
        /// `q` or `v` of the [`State`](crate::controller::State).
        which: &'static str,
        /// The first offending coordinate (0-based, docs/method.md section 2 order).
        index: usize,
        /// Its value: NaN or an infinity.
        value: f64,
    },
    /// An element of the reference is NaN or infinite.
    #[error("non-finite reference: {which}[{index}] = {value}")]
    NonFiniteReference {
        /// The [`Reference`](crate::controller::Reference) field: `q`, `v`, `feedforward`, or
        /// `swing_feet.position`, `.velocity`, `.acceleration` of a swing-foot target.
        which: &'static str,
        /// The first offending entry (0-based: a coordinate, or x, y, z of a target).
        index: usize,
        /// Its value: NaN or an infinity.
        value: f64,
    },
    /// A stance leg's Jacobian J_L is singular or nearly so (e.g. a straight knee).
    #[error("stance leg {leg} is singular: det J_L = {det:e} ({ratio:e} of its nominal value)")]
    SingularLeg {
        /// The first stance leg below the threshold.
        leg: Leg,
        /// Its det J_L at the measured state (m^3).
        det: f64,
        /// |det J_L| over its nominal-stance value (NaN if undefined), below
        /// [`Settings::singular_leg_ratio`](crate::controller::Settings::singular_leg_ratio).
        ratio: f64,
    },
    /// The 6x6 floating-base block M_1 chi of the dynamics rows could not be inverted.
    #[error("the floating-base block of M_1 chi is singular (reciprocal condition {rcond:e})")]
    SingularBaseInertia {
        /// min / max of |U_ii| in its LU factors, an estimate of the reciprocal condition
        /// number; refused at or below 1e-12, or NaN.
        rcond: f64,
    },
    /// A settings field is invalid.
    #[error("invalid settings: field `{field}` {reason}")]
    InvalidSettings {
        /// Path of the [`Settings`](crate::controller::Settings) field, with the index of an
        /// array element: `kp_body[2]`, `integral.gain[4]`, `solver.tol_gap`.
        field: String,
        /// The bound it breaks, e.g. `must be finite and > 0 (is -1)`.
        reason: String,
    },
    /// A leg is singular in the model's nominal stance, so it cannot be the reference of the
    /// singular-leg test.
    #[error("leg {leg} is singular in the nominal stance (det J_L = {det:e})")]
    SingularNominalStance {
        /// The singular leg.
        leg: Leg,
        /// Its Jacobian determinant in the nominal stance.
        det: f64,
    },
    /// Building a Clarabel solver failed (at construction only).
    #[error("building the QP solver for stance {contacts}: {message}")]
    SolverSetup {
        /// The contact set whose solver (primary or relaxed) failed.
        contacts: crate::ContactSet,
        /// Clarabel's error.
        message: String,
    },
    /// The tick's QP gave no finite forces and torques, its relaxed fallback included.
    #[error("the QP failed: {0}")]
    QpFailed(QpFailure),
    /// The dynamics produced a non-finite term (a bug in a `Dynamics` implementation, or a
    /// state far outside the model's range).
    #[error("non-finite dynamics term: {0}")]
    NonFiniteDynamics(
        /// The term: `M`, `h`, `foot positions`, `foot Jacobians`, `chi`, `chidot v`,
        /// `Jdot v`, or `torques` (pseudo-inverse controller, singular-leg hold).
        &'static str,
    ),
}

/// What made a tick's QP fail ([`ControlError::QpFailed`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum QpFailure {
    /// The relaxed QP, the last resort of an infeasible tick, gave no finite forces.
    #[error("its relaxed fallback gave no finite forces (Clarabel status {clarabel})")]
    Relaxed {
        /// Clarabel's status of the relaxed solve (`NumericalError`, `MaxIterations`, ...).
        clarabel: &'static str,
    },
    /// With no foot on the ground the cost's Hessian was not positive definite, so the
    /// unconstrained minimiser does not exist.
    #[error("flight Hessian not positive definite")]
    FlightHessian,
    /// The QP's forces gave non-finite torques or accelerations.
    #[error("non-finite torques")]
    NonFiniteTorques,
}
