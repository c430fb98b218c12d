//! The plants: conservation laws, standing, contact, slip, determinism and convergence.
//!
//! One test binary per area (each links the library and Clarabel once); one module per
//! behaviour.

mod compliant_contact;
mod determinism;
mod faults;
mod free_fall;
mod push_slip;
mod rigid_feet_fixed;
mod sphere_feet;
mod standing;
mod substep_convergence;
mod support;
