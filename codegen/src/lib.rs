//! quadbal-codegen: renders the IR of the symbolic derivation (CasADi instruction streams, see
//! `codegen/IR.md`) into the flat, allocation-free Rust of the `quadbal-generated` crate.
//!
//! The pipeline is `Ir::parse` (check everything) -> `lower` (SSA statements per function) ->
//! `render` (view-models into askama templates, which hold no logic) -> `write_atomically`.

mod error;
pub mod ir;
pub mod lower;
pub mod render;

pub use error::EmitError;
pub use ir::Ir;
pub use render::{render, write_atomically, RenderedFile};
