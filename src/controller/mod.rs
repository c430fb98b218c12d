//! The whole-body balance controller of docs/method.md section 4 and the paper's pseudo-inverse baseline.
//!
//! Both implement [`BalanceController`]: one `step` per control tick, from the measured
//! [`State`], a [`Reference`] and the [`ContactSet`] to a [`Command`] (torques, accelerations,
//! forces, COP, status). Construction allocates (one Clarabel solver per contact set, with its
//! sparsity pattern fixed); `step` does not.

pub mod baseline;
pub mod error;
mod forces;
pub mod hold;
pub mod integral;
mod overlay;
pub mod pd;
pub mod polygon;
pub mod qp;
pub mod qp_controller;
pub mod reference;
pub mod robust;
pub mod settings;
pub mod slip;
pub mod terms;
pub mod velocity_filter;

pub use baseline::PseudoInverseController;
pub use error::{ControlError, QpFailure};
pub use integral::BodyIntegral;
pub use overlay::{OverlayError, SettingsOverlay};
pub use polygon::{HalfPlane, SupportPolygon};
pub use qp::DenseProblem;
pub use qp_controller::QpController;
pub use reference::{
    Command, Fallback, FallbackReason, FootTarget, QpSolvers, Reference, Relaxation, SingularHold,
    State, TickStatus, Torques,
};
pub use robust::Robust;
pub use settings::{
    min_normal_force, stance_half_width, FrictionModel, IntegralSettings, Settings, SlackWeights,
    SlipSettings, SolverSettings, MIN_NORMAL_FORCE_SHARE, PAPER_STANCE_HALF_WIDTH,
};
pub use velocity_filter::VelocityFilter;

use crate::ContactSet;

/// A balance controller: one call per control tick.
pub trait BalanceController {
    /// Computes the joint torques for `state`, tracking `reference`, with the feet of
    /// `contacts` on the ground. An `Err` carries no torques; an `Ok` always has finite ones.
    fn step(
        &mut self,
        state: &State,
        reference: &Reference,
        contacts: ContactSet,
    ) -> Result<Command, ControlError>;
}
