//! quadbal: whole-body balance control of a quadruped by optimal regulation of contact forces
//! and body accelerations (Moosavian & Khorram 2015), on generated rigid-body dynamics.
//!
//! At every control tick one small QP (Clarabel) chooses the body accelerations and the stance
//! feet's contact forces together, keeping the forces inside the friction pyramid and the centre
//! of pressure inside the support polygon; inverse dynamics turns them into joint torques.
//!
//! # One control tick
//!
//! The README's example (`tests/docs/readme.rs` keeps the two the same):
//!
//! ```
//! use quadbal::controller::{BalanceController, QpController, Reference, Settings, State};
//! use quadbal::{ContactSet, Dynamics, VectorQ};
//!
//! let dynamics = quadbal::builtin::dynamics();            // the paper's robot, generated dynamics
//! let model = dynamics.model().clone();
//! let q0 = model.nominal_configuration();                  // solved when the model was validated
//! let mut controller = QpController::new(dynamics, Settings::for_model(&model))?; // allocates once
//! let state = State { q: q0, v: VectorQ::zeros() };
//! let command = controller.step(&state, &Reference::at_rest(q0), ContactSet::ALL)?; // no allocation
//! println!("tau = {:.2?}, status {:?}", command.tau.as_slice(), command.status);
//! # Ok::<(), quadbal::controller::ControlError>(())
//! ```
//!
//! It prints the twelve joint torques (N m; LF, RF, LH, RH, each HAA, HFE, KFE) as one row:
//! `tau = [0.00, 0.59, 13.73, -0.00, 0.59, 13.73, 0.00, 0.59, 14.28, 0.00, 0.59, 14.28], status
//! Solved`. What a tick returns, on a body moving sideways:
//!
//! ```
//! use quadbal::controller::{BalanceController, QpController, Reference, Settings, State};
//! use quadbal::{ContactSet, Dynamics, VectorQ};
//!
//! // The built-in robot (the paper's) and its generated dynamics.
//! let dynamics = quadbal::builtin::dynamics();
//! let model = dynamics.model().clone();
//! let q0 = model.nominal_configuration();
//!
//! // Built once (all allocation happens here); `step` does not allocate.
//! let mut controller = QpController::new(dynamics, Settings::for_model(&model))?;
//!
//! // The robot stands at its nominal pose, its body moving sideways at 0.1 m/s.
//! let mut v = VectorQ::zeros();
//! v[1] = 0.1;
//! let state = State { q: q0, v };
//! let command = controller.step(&state, &Reference::at_rest(q0), ContactSet::ALL)?;
//!
//! assert!(command.tau.iter().all(|t| t.is_finite()));
//! for (leg, force) in command.stance_forces() {
//!     assert!(force.z > 0.0, "{leg} pushes on the ground");
//! }
//! # Ok::<(), quadbal::controller::ControlError>(())
//! ```
//!
//! # Where things are
//!
//! - [`model`]: the robot description ([`Model`]), read and validated from a model file; the
//!   nominal stance. [`builtin`] has the robot compiled into the library.
//! - [`dynamics`]: the [`Dynamics`] trait (M, h, foot positions and world-frame Jacobians, chi),
//!   its generated implementation [`GeneratedDynamics`] and the numeric RNEA/CRBA reference
//!   [`NumericDynamics`].
//! - [`controller`]: the balance QP ([`controller::QpController`]) and the paper's
//!   pseudo-inverse baseline, behind [`controller::BalanceController`].
//! - [`sim`]: the rigid and compliant plants ([`sim::Plant`]).
//! - [`scenario`]: scenario files, the crawl reference, the simulation loop; [`report`]: the
//!   per-tick record, `timeseries.csv`, `summary.json`; [`sweep`]: the capability map.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod bounds;
pub mod builtin;
pub mod controller;
pub mod dynamics;
mod finite;
pub mod rebuild;
pub mod report;
pub mod robustness;
pub mod scenario;
pub mod sim;
pub mod sweep;

pub use dynamics::generated::{GeneratedDynamics, ModelMismatch};
pub use dynamics::numeric::NumericDynamics;
pub use dynamics::{Dynamics, MatrixV, VectorQ};
pub use model::{
    ContactSet, Joint, Leg, Model, ModelError, UnknownLeg, JOINTS_PER_LEG, NQ, NV, N_BASE, N_LEGS,
};
pub use quadbal_model as model;
