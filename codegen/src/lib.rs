//! quadbal-codegen: renders the IR of the symbolic derivation (CasADi instruction streams, see
//! `codegen/IR.md`) into the flat, allocation-free Rust of the generated crates: one per robot
//! (`quadbal-generated-<robot>`), the shared `quadbal-generated-types`, and the index
//! `quadbal-generated`.
//!
//! The pipeline is `Ir::parse` (check everything) -> `lower` (SSA statements per function) ->
//! `render` (view-models into askama templates, which hold no logic) -> `write_atomically`.
//!
//! The binary also runs the step before the derivation: `quadbal-codegen model-json` validates
//! the model file with `quadbal-model` (the one validator) and writes it as the JSON the
//! derivation reads (`quadbal_model::json`).

mod error;
mod functions;
pub mod index;
pub mod ir;
pub mod lower;
pub mod render;
mod robot_file;

pub use error::EmitError;
pub use index::{render_index, robot_crate_dir, stale_robot_crates};
pub use ir::Ir;
pub use render::{
    render, write_atomically, write_file_atomically, write_file_if_changed, RenderedFile,
};
pub use robot_file::IndexedRobot;
