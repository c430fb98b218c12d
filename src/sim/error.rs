//! Why a plant step failed. A failed step leaves the plant's state as it was before the step.

use crate::dynamics::VectorQ;
use crate::finite::first_non_finite;
use crate::{Joint, Leg};

/// A simulation failure.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// A plant outside this crate (one given to
    /// [`Simulation::with_plant`](crate::scenario::Simulation::with_plant), e.g. MuJoCo through
    /// Python) failed; its own message.
    #[error("{plant} plant at t = {time} s: {message}")]
    External {
        /// The plant's [`name`](crate::sim::Plant::name).
        plant: &'static str,
        /// Simulated time at the start of the failed step (s).
        time: f64,
        /// What went wrong, in the plant's words.
        message: String,
    },
    /// The initial q or v given to a plant's constructor has a NaN or infinite element.
    #[error("non-finite initial {which}[{coordinate}] = {value}")]
    NonFiniteInitial {
        /// `q` or `v`.
        which: &'static str,
        /// The first offending coordinate (0-based, docs/method.md section 2 order).
        coordinate: usize,
        /// Its value: NaN or an infinity.
        value: f64,
    },
    /// A joint torque given to a step is NaN or infinite.
    #[error("non-finite torque {value} on joint {leg} {} at t = {time} s", joint.name())]
    NonFiniteTorque {
        /// The leg of the first offending joint.
        leg: Leg,
        /// The joint within the leg.
        joint: Joint,
        /// The torque: NaN or an infinity.
        value: f64,
        /// The plant's time at the start of the step (s).
        time: f64,
    },
    /// The push given to a step is invalid: a NaN or infinite field, a negative duration, or
    /// a force so large that its generalized force J_push^T F overflows.
    #[error("non-finite push ({what}) at t = {time} s")]
    NonFinitePush {
        /// What is wrong: `force`, `point`, `window` (start or duration not finite, or a
        /// negative duration) or `generalized force` (J_push^T F is not finite).
        what: &'static str,
        /// The plant's time (s): the start of the step, or of the substep whose generalized
        /// force overflowed.
        time: f64,
    },
    /// A substep made the plant's state NaN, infinite or larger than
    /// [`STATE_LIMIT`](crate::sim::plant::STATE_LIMIT) (where the dynamics overflow), or its
    /// contact forces NaN or infinite: e.g. a finite but huge push or velocity whose effect
    /// overflowed. The state is left as it was before the step.
    #[error("the state became non-finite at t = {time} s: {which}[{coordinate}] = {value:e}")]
    NonFiniteState {
        /// `q`, `v` or `contact force` (then `coordinate` is 3 leg + axis, legs in the order
        /// of [`Leg::ALL`]).
        which: &'static str,
        /// The first offending coordinate (0-based).
        coordinate: usize,
        /// Its value: NaN, an infinity, or beyond the limit.
        value: f64,
        /// The plant's time at the start of the substep that made it (s).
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

/// A plant's initial state: every element of q and v finite, or the first one that is not.
pub(crate) fn check_initial(q: &VectorQ, v: &VectorQ) -> Result<(), SimError> {
    for (which, x) in [("q", q), ("v", v)] {
        if let Some((coordinate, value)) = first_non_finite(x.iter()) {
            return Err(SimError::NonFiniteInitial {
                which,
                coordinate,
                value,
            });
        }
    }
    Ok(())
}
