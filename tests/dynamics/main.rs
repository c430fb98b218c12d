//! Dynamics: the generated code against the numeric RNEA/CRBA reference, their properties, and the
//! reference against identities and finite differences.
//!
//! One test binary per area (each links the library and Clarabel once); one module per
//! behaviour.

mod generated_fused_vs_separate;
mod generated_properties;
mod generated_vs_numeric;
mod numeric_dynamics;
mod sin_cos;
mod support;
