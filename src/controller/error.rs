//! Why a control tick produced no torques.

use crate::Leg;

/// A control tick that produced no command. A tick that succeeds with reduced quality (a relaxed
/// or inexact QP) is not an error: see [`QpStatus`](crate::controller::QpStatus).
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
    /// Both the QP and its relaxed fallback failed to give finite forces.
    #[error("the QP and its relaxed fallback failed (Clarabel status {status})")]
    QpFailed {
        /// Clarabel's status of the last solve tried, or what else went wrong
        /// (`non-finite torques`, `flight Hessian not positive definite`).
        status: &'static str,
    },
    /// The dynamics produced a non-finite term (a bug in a `Dynamics` implementation, or a
    /// state far outside the model's range).
    #[error("non-finite dynamics term: {0}")]
    NonFiniteDynamics(
        /// The term: `M`, `h`, `foot positions`, `foot Jacobians`, `chi`, `chidot v`,
        /// `Jdot v`, or `torques` (pseudo-inverse controller, singular-leg hold).
        &'static str,
    ),
}
