//! The balance controller: the QP's forces against its constraints and optimality conditions,
//! its failures, options and tuning, and the pseudo-inverse baseline.
//!
//! One test binary per area (each links the library and Clarabel once); one module per
//! behaviour.

mod active_set_vs_clarabel;
mod admissible;
mod baseline;
mod constraints;
mod contact_sets;
mod failures;
mod fresh_vs_updated;
mod kkt;
mod min_normal_force;
mod robots;
mod robust_terms;
mod settings_overlay;
mod support;
mod torque_limits;
