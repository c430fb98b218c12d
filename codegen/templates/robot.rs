{{ banner }}
//! Rigid-body dynamics of the `{{ model_name }}` quadruped, generated from `{{ model_path }}`.
//!
//! Flat, allocation-free functions of fixed-size arrays, column-major, in the coordinates of
//! the quadbal SPEC: q = [x, y, z, yaw, pitch, roll, then per leg HAA, HFE, KFE], v = dq/dt,
//! with (x, y, z) the body frame's origin. Every Jacobian is in the world frame; the foot point
//! is the centre of the foot's contact sphere.
//!
//! | function | CasADi instructions | operations emitted |
//! |---|---|---|
{%- for row in table %}
{{ row }}
{%- endfor %}

pub mod contact;
pub mod dynamics;
pub mod kinematics;
{%- for r in reexports %}

pub use {{ r.module }}::{ {{- r.names -}} };
{%- endfor %}

/// Name of the model the code was generated from.
pub const MODEL_NAME: &str = "{{ model_name }}";
/// Path of the model file, relative to the quadbal repository.
pub const MODEL_PATH: &str = "{{ model_path }}";
/// SHA-256 of the model file's bytes: the runtime refuses a model file that differs.
pub const MODEL_SHA256: &str = "{{ model_sha256 }}";
/// Version of the IR the emitter read.
pub const IR_VERSION: u32 = {{ ir_version }};
/// Tools of the symbolic derivation.
pub const GENERATOR: &[&str] = &[{{ generator }}];
