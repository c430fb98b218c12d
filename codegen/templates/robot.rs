{{ banner }}
//! Rigid-body dynamics of the `{{ model_name }}` quadruped, generated from `{{ model_path }}`:
//! the crate `quadbal-generated-{{ model_name }}`, which `quadbal-generated` re-exports as its
//! module `{{ model_name }}` (feature `{{ model_name }}`). One crate per robot, so that changing
//! or adding a robot recompiles that robot's code only.
//!
//! Flat, allocation-free functions of fixed-size arrays, column-major, in the coordinates of
//! quadbal's docs/method.md, section 2: q = [x, y, z, yaw, pitch, roll, then per leg HAA, HFE,
//! KFE], v = dq/dt, with (x, y, z) the body frame's origin. Every Jacobian is in the world
//! frame; the foot point is the centre of the foot's contact sphere.
//!
//! | function | CasADi instructions | operations emitted |
//! |---|---|---|
{%- for row in table %}
{{ row }}
{%- endfor %}
#![forbid(unsafe_code)]
#![allow(
    clippy::approx_constant,
    clippy::excessive_precision,
    clippy::unreadable_literal,
    clippy::too_many_lines,
    clippy::similar_names,
    clippy::many_single_char_names,
    clippy::too_many_arguments
)]

pub mod contact;
pub mod dynamics;
pub mod kinematics;
{%- for r in reexports %}

pub use {{ r.module }}::{ {{- r.names -}} };
{%- endfor %}

// The modules spell their array lengths and the contact set as `crate::...`: the shared
// definitions, one type for every robot, so that a `ContactSet` passes to any robot's code.
pub use quadbal_generated_types::{ContactSet, RobotFunctions, NQ, NV, N_BASE, N_LEGS};
// Every joint's sine and cosine, one call for both (the same bits on any CPU).
use quadbal_generated_types::sin_cos;

/// This robot's functions as one table, the type every robot's is (`RobotFunctions`).
pub static FUNCTIONS: RobotFunctions = RobotFunctions {
    name: MODEL_NAME,
    model_path: MODEL_PATH,
    model_sha256: MODEL_SHA256,
    model_text: MODEL_TEXT,
{%- for f in functions %}
    {{ f }},
{%- endfor %}
};

/// Name of the model the code was generated from.
pub const MODEL_NAME: &str = "{{ model_name }}";
/// Path of the model file, relative to the quadbal repository.
pub const MODEL_PATH: &str = "{{ model_path }}";
/// SHA-256 of the model file's bytes: the runtime refuses a model file that differs.
pub const MODEL_SHA256: &str = "{{ model_sha256 }}";
/// The model file itself, a copy kept beside the code (`model.toml`), so that a robot can be
/// chosen by name alone.
pub const MODEL_TEXT: &str = include_str!("../model.toml");
/// Version of the IR the emitter read.
pub const IR_VERSION: u32 = {{ ir_version }};
/// Tools of the symbolic derivation.
pub const GENERATOR: &[&str] = &[{{ generator }}];
