//! Why a control tick produced no torques.

use crate::Leg;

/// A control tick that produced no command. A tick that succeeds with reduced quality (a relaxed
/// or inexact QP) is not an error: see [`QpStatus`](crate::controller::QpStatus).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ControlError {
    /// An element of q or v is NaN or infinite.
    #[error("non-finite state: {which}[{index}] = {value}")]
    NonFiniteState {
        which: &'static str,
        index: usize,
        value: f64,
    },
    /// An element of the reference is NaN or infinite.
    #[error("non-finite reference: {which}[{index}] = {value}")]
    NonFiniteReference {
        which: &'static str,
        index: usize,
        value: f64,
    },
    /// A stance leg's Jacobian J_L is singular or nearly so (e.g. a straight knee).
    #[error("stance leg {leg} is singular: det J_L = {det:e} ({ratio:e} of its nominal value)")]
    SingularLeg { leg: Leg, det: f64, ratio: f64 },
    /// The 6x6 floating-base block M_1 chi of the dynamics rows could not be inverted.
    #[error("the floating-base block of M_1 chi is singular (reciprocal condition {rcond:e})")]
    SingularBaseInertia { rcond: f64 },
    /// A settings field is invalid.
    #[error("invalid settings: field `{field}` {reason}")]
    InvalidSettings {
        field: &'static str,
        reason: &'static str,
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
        contacts: crate::ContactSet,
        message: String,
    },
    /// Both the QP and its relaxed fallback failed to give finite forces.
    #[error("the QP and its relaxed fallback failed (Clarabel status {status})")]
    QpFailed { status: &'static str },
    /// The dynamics produced a non-finite term (a bug in a `Dynamics` implementation, or a
    /// state far outside the model's range).
    #[error("non-finite dynamics term: {0}")]
    NonFiniteDynamics(&'static str),
}
