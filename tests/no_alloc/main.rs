//! No allocation on the hot paths (a counting global allocator, one per test binary: this one),
//! for the dynamics, the controller's tick and the plants' steps.
//!
//! One test binary per area (each links the library and Clarabel once); one module per
//! behaviour.

#[path = "../controller/support.rs"]
mod controller_support;
#[path = "../support/counting_alloc.rs"]
mod counting_alloc;
#[path = "../sim/support.rs"]
mod sim_support;

mod controller;
mod dynamics;
mod sim;
