//! bootstrap
#![forbid(unsafe_code)]
mod types;
pub use types::{ContactSet, Joint, Leg, UnknownLeg};
pub const NQ: usize = 18;
pub const NV: usize = 18;
pub const N_BASE: usize = 6;
pub const N_LEGS: usize = 4;
pub const JOINTS_PER_LEG: usize = 3;
