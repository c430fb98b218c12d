//! Why a plant step failed. A failed step leaves the plant's state as it was before the step.

use crate::Leg;

/// A simulation failure.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// An input (torque, push, step size) or the plant's own state is NaN or infinite.
    #[error("non-finite {what} at t = {time} s")]
    NonFinite {
        /// The quantity: `initial q`, `initial v`, `joint torque`, `push` or `state` (the
        /// plant's own state or contact forces after a substep).
        what: &'static str,
        /// The plant's time when it was detected (s): the start of the step or substep.
        time: f64,
    },
    /// The step size is not a positive finite number.
    #[error("invalid time step {dt} s (must be positive and finite)")]
    InvalidStep {
        /// The rejected step or substep length (s).
        dt: f64,
    },
    /// The (reduced) mass matrix is not positive definite: its Cholesky factorization failed.
    #[error("Cholesky factorization of the {which} mass matrix failed at t = {time} s")]
    Cholesky {
        /// `reduced`: chi^T M chi of the rigid plant (a substep or an impact at touch-down);
        /// `full`: the compliant plant's implicit-step matrix M + h J^T (C + h K) J.
        which: &'static str,
        /// The plant's time at the start of the failing substep (s).
        time: f64,
    },
    /// The coupling of the sliding feet's friction to their normal forces made the step's
    /// linear system singular (the Woodbury capacitance matrix could not be inverted).
    #[error("the friction of the sliding feet made the step singular at t = {time} s")]
    FrictionCoupling {
        /// The plant's time at the start of the failing substep (s).
        time: f64,
    },
    /// A stance leg's Jacobian J_L is singular (straight knee, foot on the HAA axis): its
    /// contact force and the constraint elimination are undefined.
    #[error("stance leg {leg} is singular at t = {time} s (|det J_L| = {det:e} m^3)")]
    SingularLeg {
        /// The first singular stance leg.
        leg: Leg,
        /// Its det J_L (m^3): below [`SINGULAR_DET`](crate::dynamics::SINGULAR_DET) in
        /// magnitude, or NaN.
        det: f64,
        /// The plant's time (s): at the start of the failing substep, or of the stance change.
        time: f64,
    },
    /// The Newton projection of a stance foot back onto its anchor did not converge.
    #[error(
        "stance foot {leg} could not be held at its anchor at t = {time} s (residual {residual:e} m)"
    )]
    Projection {
        /// The stance foot farthest from its anchor at the last check of the iteration.
        leg: Leg,
        /// That foot's distance from its anchor then (m; NaN if the iteration diverged).
        residual: f64,
        /// The plant's time at the start of the failing substep (s).
        time: f64,
    },
    /// A plant or ground parameter is out of range.
    #[error("invalid parameter `{name}` = {value}: {reason}")]
    InvalidParameter {
        /// The [`GroundParams`](crate::sim::GroundParams) field, e.g. `normal_stiffness`.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// The bound it breaks, e.g. `must be positive`.
        reason: &'static str,
    },
}
