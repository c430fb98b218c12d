//! The simulated robot: two plants behind one interface ([`Plant`]).
//!
//! - [`RigidPlant`], the paper's: stance feet pinned, the reduced dynamics (18) integrated in
//!   the independent coordinates, the contact forces reconstructed so that a would-be slip or
//!   lift-off is reported.
//! - [`CompliantPlant`]: the full 18-DoF dynamics on a compliant [ground] where feet
//!   really slide and lift off.
//!
//! Both are generic over the [`Dynamics`](crate::Dynamics) they integrate, step without
//! allocating, and are deterministic (the same inputs give bit-identical states).

pub mod arrowhead;
pub mod compliant;
pub mod delay;
pub mod error;
pub mod ground;
pub mod noise;
pub mod plant;
pub mod push;
pub mod rigid;

pub use compliant::{CompliantPlant, COMPLIANT_SUBSTEP};
pub use delay::ActuationDelay;
pub use error::SimError;
pub use ground::{FootContact, GroundParams};
pub use noise::{NoiseLevels, NoiseRng, SensorNoise};
pub use plant::{
    force_roundoff, friction_ratio, without_roundoff, FootReport, JointTorques, Plant, StepReport,
    FORCE_ROUNDOFF_ULPS,
};
pub use push::Push;
pub use rigid::{RigidPlant, RIGID_SUBSTEP};
