//! quadbal: whole-body balance control of a quadruped by optimal regulation of contact forces
//! and body accelerations (Moosavian & Khorram 2015), on generated rigid-body dynamics.

pub mod builtin;
pub mod controller;
pub mod dynamics;
pub mod generated_dynamics;
pub mod linalg;
pub mod numeric;
pub mod report;
pub mod scenario;
pub mod sim;
pub mod sweep;

pub use dynamics::Dynamics;
pub use generated_dynamics::{GeneratedDynamics, ModelMismatch};
pub use model::{Model, ModelError};
pub use numeric::NumericDynamics;
pub use quadbal_generated::{
    ContactSet, Joint, Leg, UnknownLeg, JOINTS_PER_LEG, NQ, NV, N_BASE, N_LEGS,
};
pub use quadbal_model as model;
