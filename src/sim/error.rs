//! Why a plant step failed. A failed step leaves the plant's state as it was before the step.

use crate::Leg;

/// A simulation failure.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// An input (torque, push, step size) or the plant's own state is NaN or infinite.
    #[error("non-finite {what} at t = {time} s")]
    NonFinite { what: &'static str, time: f64 },
    /// The step size is not a positive finite number.
    #[error("invalid time step {dt} s (must be positive and finite)")]
    InvalidStep { dt: f64 },
    /// The (reduced) mass matrix is not positive definite: its Cholesky factorization failed.
    #[error("Cholesky factorization of the {which} mass matrix failed at t = {time} s")]
    Cholesky { which: &'static str, time: f64 },
    /// The coupling of the sliding feet's friction to their normal forces made the step's
    /// linear system singular (the Woodbury capacitance matrix could not be inverted).
    #[error("the friction of the sliding feet made the step singular at t = {time} s")]
    FrictionCoupling { time: f64 },
    /// A stance leg's Jacobian J_L is singular (straight knee, foot on the HAA axis): its
    /// contact force and the constraint elimination are undefined.
    #[error("stance leg {leg} is singular at t = {time} s (|det J_L| = {det:e} m^3)")]
    SingularLeg { leg: Leg, det: f64, time: f64 },
    /// The Newton projection of a stance foot back onto its anchor did not converge.
    #[error(
        "stance foot {leg} could not be held at its anchor at t = {time} s (residual {residual:e} m)"
    )]
    Projection { leg: Leg, residual: f64, time: f64 },
    /// A plant or ground parameter is out of range.
    #[error("invalid parameter `{name}` = {value}: {reason}")]
    InvalidParameter {
        name: &'static str,
        value: f64,
        reason: &'static str,
    },
}
